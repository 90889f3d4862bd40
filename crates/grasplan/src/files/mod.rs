//! File formats: hand files (and, on top of them, scene files). Each format is a set of serde
//! types with a versioned `schema` and `deny_unknown_fields`, converted into the model types
//! once, at load time, with every length and angle converted to the caller's units.

pub mod batch;
pub mod contacts;
mod document;
pub mod hand;
pub mod limits;
pub mod object;
pub mod placement;
pub mod robot;
pub mod scene;

use std::path::{Path, PathBuf};
use thiserror::Error;

/// A problem with an input file: which file, where in it, which field, and what is wrong.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default(), field.as_ref().map(|f| format!(": field `{f}`")).unwrap_or_default())]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// The field (a dotted path such as `finger[1].joint[0].limits`), when known.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl FileError {
    /// An error about a field of `path`.
    pub fn field(path: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        FileError {
            path: path.to_path_buf(),
            line: None,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// An error about the whole file.
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        FileError {
            path: path.to_path_buf(),
            line: None,
            field: None,
            message: message.into(),
        }
    }

    /// A TOML syntax or schema error, with its line.
    pub fn toml(path: &Path, text: &str, err: &toml::de::Error) -> Self {
        let line = err
            .span()
            .map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1);
        FileError {
            path: path.to_path_buf(),
            line,
            field: None,
            message: err.message().trim().to_string(),
        }
    }
}

/// Parses the TOML `text` of `path` as a `T`, and checks that every number in it is finite
/// and in range ([`limits::MAX_NUMBER`]). The document it returns locates the errors found
/// later by their field ([`document::Document::locate`]).
pub(crate) fn parse_toml<'a, T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &'a str,
) -> Result<(T, document::Document<'a>), FileError> {
    let file: T = toml::from_str(text).map_err(|e| FileError::toml(path, text, &e))?;
    let doc = document::Document::parse(text);
    doc.check_numbers(path)?;
    Ok((file, doc))
}

/// Reads a file to a string, with a clear error.
pub fn read(path: &Path) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|e| FileError::file(path, format!("cannot read: {e}")))
}

pub use crate::units::{AngleUnit, LengthUnit};

/// The `[units]` table of a file.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// Unit of every length in the file.
    pub length: LengthUnit,
    /// Unit of every angle in the file.
    pub angle: AngleUnit,
}
