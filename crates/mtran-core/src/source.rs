//! Reading RON files with errors that say where: `file:line:column: message`.

use serde::de::DeserializeOwned;
use std::fmt;
use std::path::Path;
use thiserror::Error;

/// A RON file that could not be read or parsed: where, and what was wrong.
///
/// Displays as `file:line:column: message`, the form editors and terminals link to.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub struct SourceError {
    /// The file name as given (or a label such as `<string>` for text not from a file).
    pub file: String,
    /// 1-based line, 0 when the error has no position (the file could not be read).
    pub line: usize,
    /// 1-based column, 0 when the error has no position.
    pub column: usize,
    /// What was wrong.
    pub message: String,
}

impl fmt::Display for SourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(f, "{}:{}:{}: {}", self.file, self.line, self.column, self.message)
        }
    }
}

/// Parses RON `text`, labelling errors with `file`.
pub fn from_ron_str<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, SourceError> {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME).from_str(text).map_err(
        |e| SourceError {
            file: file.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        },
    )
}

/// Reads and parses a RON file.
pub fn from_ron_file<T: DeserializeOwned>(path: &Path) -> Result<T, SourceError> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SourceError {
        file: label.clone(),
        line: 0,
        column: 0,
        message: format!("cannot read the file: {e}"),
    })?;
    from_ron_str(&text, &label)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn syntax_errors_carry_line_and_column() {
        let e = from_ron_str::<Vec<u32>>("[\n 1,\n 2 x]", "t.ron").unwrap_err();
        assert_eq!((e.line, e.file.as_str()), (3, "t.ron"));
        assert!(e.column > 1);
        assert!(e.to_string().starts_with("t.ron:3:"));
    }
}
