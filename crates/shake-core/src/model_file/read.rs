//! Reading model text from a file or bytes, with bounded work: at most
//! [`MAX_MODEL_FILE_BYTES`] are read (so `/dev/zero` or a runaway file is
//! rejected after a fixed amount of reading), and the text must be UTF-8.

use crate::error::ModelError;
use std::io::Read;
use std::path::Path;

/// Largest model file accepted, bytes (16 MiB). A model file is a few
/// kilobytes; this leaves room for generated models with thousands of
/// wheels or mounts while bounding the work spent on a wrong file.
pub const MAX_MODEL_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads the model file at `path`: at most [`MAX_MODEL_FILE_BYTES`] + 1 bytes
/// are read, and a longer file, a file that cannot be read or text that is not
/// UTF-8 gives an error naming the file (and, for bad UTF-8, the byte offset).
pub fn read_model_text(path: impl AsRef<Path>) -> Result<String, ModelError> {
    let path = path.as_ref();
    let file = std::fs::File::open(path).map_err(|e| {
        ModelError::new(
            "",
            format!("cannot read model file {}: {e}", path.display()),
        )
    })?;
    let mut bytes = Vec::new();
    file.take(MAX_MODEL_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| {
            ModelError::new(
                "",
                format!("cannot read model file {}: {e}", path.display()),
            )
        })?;
    model_text_from_bytes(bytes, &path.display().to_string())
}

/// Checks raw model bytes from `source` (a file name for messages): no more
/// than [`MAX_MODEL_FILE_BYTES`], and UTF-8. The error names `source` and, for bad UTF-8, the byte offset.
pub fn model_text_from_bytes(bytes: Vec<u8>, source: &str) -> Result<String, ModelError> {
    if bytes.len() as u64 > MAX_MODEL_FILE_BYTES {
        return Err(ModelError::new(
            "",
            format!(
                "model file {source} is larger than the limit of {MAX_MODEL_FILE_BYTES} bytes (16 MiB)"
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        ModelError {
            path: String::new(),
            line: Some(line),
            column: None,
            message: format!("model file {source} is not UTF-8 text: invalid byte at offset {at}"),
        }
    })
}
