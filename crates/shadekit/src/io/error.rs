//! The one error type of the loaders: what went wrong, in which file, and where in it.
//!
//! Every variant prints as a single line that starts with the file name, so a user can jump to
//! the place: `FILE:LINE:COL: message` for JSON syntax errors (the position serde_json reports),
//! `FILE: at /json/pointer: message` for values that parse but mean nothing valid (an RFC 6901
//! pointer such as `/objects/2/geometry/widthSegments`), `FILE: cannot read: ...` for I/O, and
//! `FILE: message` for problems with the file as a whole (too large, unsupported format).

use std::fmt;
use std::path::{Path, PathBuf};

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Io { file: PathBuf, source: std::io::Error },
    /// The text is not valid JSON (line and column are 1-based, as serde_json gives them).
    #[error("{}:{line}:{column}: {message}", file.display())]
    Syntax { file: PathBuf, line: usize, column: usize, message: String },
    /// The JSON parses but a value is invalid or unsupported; `pointer` is an RFC 6901 JSON
    /// pointer (`""` for the whole document).
    #[error("{}: {}: {message}", file.display(), Place(pointer))]
    Invalid { file: PathBuf, pointer: String, message: String },
    /// A problem with the file as a whole: too large, not a supported format.
    #[error("{}: {message}", file.display())]
    File { file: PathBuf, message: String },
}

/// Displays a pointer as `at /a/b`, or `at the top level` for the root pointer.
struct Place<'a>(&'a str);

impl fmt::Display for Place<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            f.write_str("at the top level")
        } else {
            write!(f, "at {}", self.0)
        }
    }
}

impl LoadError {
    /// The file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            LoadError::Io { file, .. }
            | LoadError::Syntax { file, .. }
            | LoadError::Invalid { file, .. }
            | LoadError::File { file, .. } => file,
        }
    }

    /// The JSON pointer of the offending value, for [`LoadError::Invalid`].
    pub fn pointer(&self) -> Option<&str> {
        match self {
            LoadError::Invalid { pointer, .. } => Some(pointer),
            _ => None,
        }
    }

    /// Line and column (1-based) of a syntax error.
    pub fn line_column(&self) -> Option<(usize, usize)> {
        match self {
            LoadError::Syntax { line, column, .. } => Some((*line, *column)),
            _ => None,
        }
    }

    /// The message without the file name and place.
    pub fn message(&self) -> String {
        match self {
            LoadError::Io { source, .. } => format!("cannot read: {source}"),
            LoadError::Syntax { message, .. }
            | LoadError::Invalid { message, .. }
            | LoadError::File { message, .. } => message.clone(),
        }
    }

    /// A JSON syntax error, from serde_json's error, with its " at line L column C" suffix moved
    /// to the front as `FILE:L:C:`. `text` is the document, used to explain `NaN`/`Infinity`.
    pub(crate) fn syntax(file: &Path, text: &str, err: &serde_json::Error) -> Self {
        let (line, column) = (err.line(), err.column());
        let full = err.to_string();
        let suffix = format!(" at line {line} column {column}");
        let mut message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
        if message == "number out of range" {
            message.push_str(" (numbers must be finite and fit a 64-bit float)");
        } else if (message == "expected value" || message == "invalid number") && non_json_number_at(text, line, column)
        {
            message = "expected value (NaN and Infinity are not JSON numbers; numbers must be finite)".into();
        }
        LoadError::Syntax { file: file.to_path_buf(), line, column, message }
    }
}

/// Whether the token at (or just before) the 1-based byte `column` of `line` is `NaN`,
/// `Infinity` or `-Infinity` (serde_json reports those as "expected value" or "invalid number").
fn non_json_number_at(text: &str, line: usize, column: usize) -> bool {
    let Some(row) = line.checked_sub(1).and_then(|l| text.split('\n').nth(l)) else {
        return false;
    };
    let mut end = column.min(row.len());
    while !row.is_char_boundary(end) {
        end -= 1;
    }
    let start =
        row[..end].rfind(|c: char| c.is_whitespace() || matches!(c, ':' | ',' | '[' | '{')).map_or(0, |i| i + 1);
    let token = row[start..].trim_start_matches(['-', '+']);
    ["NaN", "nan", "Infinity", "infinity", "inf"].iter().any(|w| token.starts_with(w))
}
