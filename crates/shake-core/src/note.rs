//! Notes: what loading a model changed without it being an error, e.g.
//! mount axes given as rounded direction cosines and re-orthogonalised.
//! They name the field and, for text, the line, like errors do; `check`
//! prints them and Python shows them as `Model.notes`.

use std::fmt;

/// Something loading the model adjusted, and by how much.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Note {
    /// Field path, e.g. `mounts[1].axes`.
    pub path: String,
    /// 1-based line in the model text, when known.
    pub line: Option<usize>,
    /// What was done, e.g. `u re-orthogonalised to w: |u . w| was 1.7e-5`.
    pub message: String,
}

impl Note {
    /// A note at `path` with no line yet.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            line: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Note {
    /// One line: `path: message (line L)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}",
            self.path,
            crate::error::one_line(&self.message)
        )?;
        if let Some(l) = self.line {
            write!(f, " (line {l})")?;
        }
        Ok(())
    }
}
