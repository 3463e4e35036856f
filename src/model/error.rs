//! Typed errors of the case loader: every one names the file, the line and column where there
//! is one, the key, what is wrong and what would be valid.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in the case file a problem is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl Location {
    /// Line and column (both from 1) of a byte offset into `text`.
    pub fn of_offset(text: &str, offset: usize) -> Location {
        let offset = offset.min(text.len());
        // step back to a char boundary so slicing cannot panic
        let mut o = offset;
        while o > 0 && !text.is_char_boundary(o) {
            o -= 1;
        }
        let before = &text[..o];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }
}

/// One problem with a case file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// The case file.
    pub file: PathBuf,
    /// Where in it, when the problem is at a place in the text.
    pub location: Option<Location>,
    /// Dotted key path, e.g. `support[2].stiffness` (arrays of tables counted from 1).
    pub key: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = &self.location {
            write!(f, ":{}:{}", l.line, l.column)?;
        }
        if self.key.is_empty() {
            write!(f, ": {}", self.message)
        } else {
            write!(f, ": `{}`: {}", self.key, self.message)
        }
    }
}

/// Errors of loading a case.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    #[error("{}: cannot read the case file: {source}", path.display())]
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        #[source]
        /// The I/O error.
        source: std::io::Error,
    },
    #[error("{0}")]
    /// The content is invalid.
    Invalid(Box<Diagnostic>),
}

impl CaseError {
    /// An [`CaseError::Invalid`] at byte range `span` of `text` (line and column computed).
    pub fn invalid(
        file: &Path,
        text: &str,
        span: Option<std::ops::Range<usize>>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> CaseError {
        CaseError::Invalid(Box::new(Diagnostic {
            file: file.to_path_buf(),
            location: span.map(|s| Location::of_offset(text, s.start)),
            key: key.into(),
            message: message.into(),
        }))
    }

    /// The diagnostic, when the error is about the file's content.
    pub fn diagnostic(&self) -> Option<&Diagnostic> {
        match self {
            CaseError::Invalid(d) => Some(d),
            CaseError::Read { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_to_lines_and_columns() {
        let t = "a = 1\nbb = 2\n  c = 3";
        assert_eq!(Location::of_offset(t, 0), Location { line: 1, column: 1 });
        assert_eq!(Location::of_offset(t, 6), Location { line: 2, column: 1 });
        assert_eq!(Location::of_offset(t, 15), Location { line: 3, column: 3 });
        assert_eq!(Location::of_offset(t, 999).line, 3);
    }
}
