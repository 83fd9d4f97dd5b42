//! Reading a text input file with bounded work: at most `max_bytes` are
//! read (so `/dev/zero` or a runaway file is refused after a fixed amount
//! of reading), and the text must be UTF-8. Model files, measured tables,
//! road tables and amplitude tables are all read here; each caller words
//! its own errors from [`ReadError`].

use std::io::Read;
use std::path::Path;

/// Why a file could not be read as text.
#[derive(Debug)]
pub enum ReadError {
    /// Opening failed.
    Open(std::io::Error),
    /// Reading failed.
    Read(std::io::Error),
    /// The file holds more than the byte limit.
    TooLarge,
    /// Not UTF-8: the first invalid byte's offset and its 1-based line.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
        /// 1-based line of that byte.
        line: usize,
    },
}

/// Reads `path` as UTF-8 text, refusing more than `max_bytes` (bounded
/// work for any path, `/dev/zero` included).
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    let file = std::fs::File::open(path).map_err(ReadError::Open)?;
    let mut bytes = Vec::new();
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Read)?;
    text_from_bytes(bytes, max_bytes)
}

/// Reads standard input as UTF-8 text, refusing more than `max_bytes`
/// (for a `-` input on the command line).
pub fn read_stdin(max_bytes: u64) -> Result<String, ReadError> {
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Read)?;
    text_from_bytes(bytes, max_bytes)
}

/// `bytes` as text: no more than `max_bytes`, and UTF-8.
pub fn text_from_bytes(bytes: Vec<u8>, max_bytes: u64) -> Result<String, ReadError> {
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge);
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        ReadError::NotUtf8 { offset, line }
    })
}

#[cfg(test)]
mod tests {
    //! Invariant: at most `max_bytes` are accepted, and bad UTF-8 is
    //! refused at its byte offset and line.
    use super::*;

    #[test]
    fn bounded_utf8_text() {
        assert_eq!(text_from_bytes(b"ab\n".to_vec(), 3).unwrap(), "ab\n");
        assert!(matches!(
            text_from_bytes(b"ab\nc".to_vec(), 3),
            Err(ReadError::TooLarge)
        ));
        assert!(matches!(
            text_from_bytes(b"a\nb\n\xffc".to_vec(), 100),
            Err(ReadError::NotUtf8 { offset: 4, line: 3 })
        ));
        assert!(matches!(
            read_text(Path::new("/dev/zero"), 1000),
            Err(ReadError::TooLarge)
        ));
    }
}
