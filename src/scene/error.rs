//! Scene errors: every one names the file, and where it can, line, column and field.

use std::path::{Path, PathBuf};

use super::locate::{FieldIndex, line_column, offset_of};

/// Why a scene file was refused.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{}: cannot read the scene file: {source}", file.display())]
    Io {
        /// The scene file.
        file: PathBuf,
        /// What reading it gave.
        source: std::io::Error,
    },
    /// The file is not a valid scene.
    #[error("{}:{line}:{column}: {field}: {reason}", file.display())]
    Invalid {
        /// The scene file.
        file: PathBuf,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Path of the field, e.g. `worms[0].gait.resting`.
        field: String,
        /// Why it was refused.
        reason: String,
    },
}

/// A value that breaks a rule of the model, by field path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct Issue {
    /// Path of the field, e.g. `worms[0].gait.resting`.
    pub field: String,
    /// Why the value is refused.
    pub reason: String,
}

impl Issue {
    /// An issue with `field` for `reason`.
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Locates a semantic issue: at its field if spelled out, else at its
/// nearest spelled-out parent (a defaulted field has no text of its own).
pub fn from_issue(issue: Issue, text: &str, index: &FieldIndex, file: &Path) -> SceneError {
    let mut path = issue.field.as_str();
    let offset = loop {
        if let Some(offset) = index.find(path) {
            break offset;
        }
        match path.rfind(['.', '[']) {
            Some(cut) => path = &path[..cut],
            None => break 0,
        }
    };
    let (line, column) = line_column(text, offset);
    SceneError::Invalid {
        file: file.to_path_buf(),
        line,
        column,
        field: issue.field,
        reason: issue.reason,
    }
}

/// An issue at byte `offset` of the text, in the field that holds it.
pub fn at_offset(
    reason: String,
    text: &str,
    index: &FieldIndex,
    offset: usize,
    file: &Path,
) -> SceneError {
    let (line, column) = line_column(text, offset);
    SceneError::Invalid {
        file: file.to_path_buf(),
        line,
        column,
        field: field_at(index, offset),
        reason,
    }
}

/// The path of the field that holds byte `offset`, or `(scene)`.
fn field_at(index: &FieldIndex, offset: usize) -> String {
    index
        .at(offset)
        .map_or_else(|| "(scene)".to_string(), |(p, _)| p.to_string())
}

/// A scene file that is too large or not UTF-8: where it stops being text.
pub fn unreadable(file: &Path, error: &super::input::ReadError) -> SceneError {
    let (line, column) = match *error {
        super::input::ReadError::NotUtf8 { line, column } => (line, column),
        _ => (1, 1),
    };
    SceneError::Invalid {
        file: file.to_path_buf(),
        line,
        column,
        field: "(scene)".to_string(),
        reason: format!("cannot read the scene file: {error}"),
    }
}

/// A syntax or type error from ron, with the field it sits in.
pub fn from_ron(
    error: ron::error::SpannedError,
    text: &str,
    index: &FieldIndex,
    file: &Path,
) -> SceneError {
    let position = error.span.start;
    let offset = offset_of(text, position.line, position.col);
    let field = match &error.code {
        // ron reports a missing field at the end of its struct; name the field itself.
        ron::Error::MissingStructField { field, .. } => field.to_string(),
        _ => field_at(index, offset),
    };
    SceneError::Invalid {
        file: file.to_path_buf(),
        line: position.line,
        column: position.col,
        field,
        reason: arguments_to_a_unit_variant(text, offset).unwrap_or_else(|| error.code.to_string()),
    }
}

/// ron's reason for `Kinematic(input: ..)` is "Expected comma": say instead
/// that the variant takes no fields (and, for the kinematic drive, where an
/// input force belongs).
fn arguments_to_a_unit_variant(text: &str, offset: usize) -> Option<String> {
    let before = text.get(..offset)?;
    if !text.get(offset..)?.starts_with('(') {
        return None;
    }
    let name_start = before
        .char_indices()
        .rfind(|&(_, c)| !(c.is_alphanumeric() || c == '_'))
        .map_or(0, |(i, c)| i + c.len_utf8());
    let name = &before[name_start..];
    let variant = name.chars().next().is_some_and(char::is_uppercase);
    variant.then(|| match name {
        "Kinematic" => "a Kinematic drive takes no fields: its motors prescribe the gait's lengths; an input force (Mimic, Links, Adaptive) belongs in ViscoElastic(stiffness: .., damping: .., input: ..)".to_string(),
        _ => format!("`{name}` takes no fields"),
    })
}
