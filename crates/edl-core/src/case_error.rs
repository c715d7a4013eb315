//! [`CaseError`]: a case file that cannot be read, parsed or accepted, the one error type of
//! both simulators' case files, and the reading of a case from RON text or a file
//! ([`case_from_ron`], [`case_from_path`]) that both simulators share.
//!
//! Every error that comes from a text names its place: `file:line:column: message`, the first
//! line of what users see (the fuzz suite and the CLI tests parse it). A parse error is placed
//! where the RON parser stopped, with the field path there ([`field_path_at`]); a validation
//! error ([`CaseError::invalid`]) is built without a place and placed at its field's key in
//! the text by [`CaseError::located`] ([`locate_field`]); one that already has a place (a
//! sounding file's own line) keeps it.
//!
//! # Why this crate depends on `ron`
//! The two simulators read their cases with the same RON options (`implicit_some`) and turn
//! RON's errors into a [`CaseError`] the same way; that mapping needs RON's error type, so it
//! lives here, below both simulators, rather than twice above. `ron` is small (serde and a few
//! utility crates) and keeps edl-core light.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::limits::format_number;
use crate::source_location::{SourceLocation, field_path_at, locate_field};

/// The file name of a case built in code (no text to locate a field in).
pub const IN_CODE: &str = "<case>";

/// A case file that cannot be read, parsed or accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CaseError {
    /// The file could not be read (or the case not written as text).
    #[error("{file}: cannot read the case file: {message}")]
    Io {
        /// The path.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not a valid case (syntax, unknown or missing field, wrong type, a table
    /// that fails its own validation).
    #[error("{location}: {message} (field `{field}`)")]
    Parse {
        /// File, line and column of the error.
        location: Box<SourceLocation>,
        /// The field path at the error (`stages[1].trigger`), or `<top level>`.
        field: String,
        /// The parser's message.
        message: String,
    },
    /// A field holds a value the simulator rejects (negative mass, a trigger that can never
    /// fire, ...).
    #[error("{location}: field `{field}` = {value}: {reason}")]
    Invalid {
        /// File, line and column of the field (line/column known when read from text).
        location: Box<SourceLocation>,
        /// The field path, e.g. `stages[0].area_m2`.
        field: String,
        /// The offending value as text.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
}

impl CaseError {
    /// The field path the error names.
    pub fn field(&self) -> Option<&str> {
        match self {
            CaseError::Io { .. } => None,
            CaseError::Parse { field, .. } | CaseError::Invalid { field, .. } => Some(field),
        }
    }

    /// The location (file, line, column), if any.
    pub fn location(&self) -> Option<&SourceLocation> {
        match self {
            CaseError::Io { .. } => None,
            CaseError::Parse { location, .. } | CaseError::Invalid { location, .. } => {
                Some(location)
            }
        }
    }

    /// A validation error of `field`, not yet placed (file [`IN_CODE`]: [`CaseError::located`]
    /// places it). Numbers are printed with [`format_number`] (at most 6 significant digits).
    pub fn invalid(field: impl Into<String>, value: impl ValueText, reason: &str) -> Self {
        CaseError::Invalid {
            location: Box::new(SourceLocation {
                file: IN_CODE.to_string(),
                line: None,
                column: None,
            }),
            field: field.into(),
            value: value.value_text(),
            reason: reason.to_string(),
        }
    }

    /// The error placed in `text` (read from `file_name`): a validation error without a place
    /// gets the file, line and column of its field's key; any other error is returned as is.
    pub fn located(self, text: &str, file_name: &str) -> Self {
        match self {
            CaseError::Invalid {
                location,
                field,
                value,
                reason,
            } if location.line.is_none() && location.file == IN_CODE => {
                let pos = locate_field(text, &field);
                CaseError::Invalid {
                    location: Box::new(SourceLocation {
                        file: file_name.to_string(),
                        line: pos.map(|p| p.0),
                        column: pos.map(|p| p.1),
                    }),
                    field,
                    value,
                    reason,
                }
            }
            other => other,
        }
    }
}

/// How a rejected value is printed in a [`CaseError::Invalid`]: numbers with at most 6
/// significant digits (never a 300-digit decimal), text as given.
pub trait ValueText {
    /// The value as message text.
    fn value_text(&self) -> String;
}

impl ValueText for f64 {
    fn value_text(&self) -> String {
        format_number(*self)
    }
}

impl ValueText for &f64 {
    fn value_text(&self) -> String {
        format_number(**self)
    }
}

impl ValueText for bool {
    fn value_text(&self) -> String {
        self.to_string()
    }
}

impl ValueText for &str {
    fn value_text(&self) -> String {
        (*self).to_string()
    }
}

impl ValueText for String {
    fn value_text(&self) -> String {
        self.clone()
    }
}

impl ValueText for &String {
    fn value_text(&self) -> String {
        (*self).clone()
    }
}

/// A case of type `T` from RON `text` read from `file_name`, then checked by `check` (the
/// simulator's validation); every error is placed in the text. `Option` fields may be written
/// bare (`area_m2: 0.2`) or as `Some(0.2)` (RON's `implicit_some`).
pub fn case_from_ron<T: DeserializeOwned>(
    text: &str,
    file_name: &str,
    check: impl FnOnce(&T) -> Result<(), CaseError>,
) -> Result<T, CaseError> {
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let case: T = options
        .from_str(text)
        .map_err(|e| parse_error(&e, text, file_name))?;
    check(&case).map_err(|e| e.located(text, file_name))?;
    Ok(case)
}

/// [`case_from_ron`] on the file at `path`; `check` is also given the file's folder (against
/// which the files a case names are read).
pub fn case_from_path<T: DeserializeOwned>(
    path: &Path,
    check: impl FnOnce(&T, Option<&Path>) -> Result<(), CaseError>,
) -> Result<T, CaseError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
        file: file.clone(),
        message: e.to_string(),
    })?;
    case_from_ron(&text, &file, |case| check(case, path.parent()))
}

/// RON's error placed where the parser stopped, with the field path there (joined with the
/// unknown or missing field the error names).
fn parse_error(e: &ron::error::SpannedError, text: &str, file_name: &str) -> CaseError {
    let (line, column) = (e.span.start.line, e.span.start.col);
    let mut field = field_path_at(text, line, column);
    match &e.code {
        ron::Error::NoSuchStructField { found, .. } => field = join_path(&field, found),
        ron::Error::MissingStructField { field: f, .. } => field = join_path(&field, f),
        _ => {}
    }
    if field.is_empty() {
        field = "<top level>".to_string();
    }
    CaseError::Parse {
        location: Box::new(SourceLocation {
            file: file_name.to_string(),
            line: Some(line),
            column: Some(column),
        }),
        field,
        message: e.code.to_string(),
    }
}

/// `base.leaf`, or `base` when it already ends with the leaf (the parser stopped on its key).
fn join_path(base: &str, leaf: &str) -> String {
    if base.is_empty() {
        leaf.to_string()
    } else if base.ends_with(leaf) {
        base.to_string()
    } else {
        format!("{base}.{leaf}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Body {
        mass_kg: f64,
        area_m2: Option<f64>,
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Case {
        body: Body,
    }

    fn positive_mass(c: &Case) -> Result<(), CaseError> {
        if c.body.mass_kg > 0.0 {
            Ok(())
        } else {
            Err(CaseError::invalid(
                "body.mass_kg",
                c.body.mass_kg,
                "must be > 0",
            ))
        }
    }

    #[test]
    fn reads_a_case_with_implicit_some() {
        let text = "(body: (mass_kg: 2.5, area_m2: 0.2))";
        let case: Case = case_from_ron(text, "c.ron", positive_mass).expect("valid");
        assert_eq!((case.body.mass_kg, case.body.area_m2), (2.5, Some(0.2)));
    }

    #[test]
    fn parse_errors_name_file_line_column_and_field_path() {
        let text = "(\n  body: (mass_kg: 2.5, aera_m2: 0.2),\n)";
        let err = case_from_ron::<Case>(text, "c.ron", positive_mass).expect_err("typo");
        assert_eq!(err.field(), Some("body.aera_m2"));
        let loc = err.location().expect("placed");
        assert_eq!((loc.line, loc.column), (Some(2), Some(24)));
        assert!(err.to_string().starts_with("c.ron:2:24: "), "{err}");
    }

    #[test]
    fn validation_errors_are_placed_at_their_field() {
        let text = "(\n  body: (\n    mass_kg: -1.0,\n  ),\n)";
        let err = case_from_ron::<Case>(text, "c.ron", positive_mass).expect_err("mass");
        assert_eq!(
            err.to_string(),
            "c.ron:3:5: field `body.mass_kg` = -1: must be > 0"
        );
        // Built in code, it has no place until located.
        let unplaced = CaseError::invalid("body.mass_kg", -1.0, "must be > 0");
        assert_eq!(
            unplaced.to_string(),
            "<case>: field `body.mass_kg` = -1: must be > 0"
        );
    }

    #[test]
    fn unreadable_files_are_io_errors() {
        let err = case_from_path::<Case>(Path::new("/nonexistent/c.ron"), |c, _| positive_mass(c))
            .expect_err("no file");
        assert!(matches!(err, CaseError::Io { .. }), "{err}");
        assert!(
            err.to_string()
                .starts_with("/nonexistent/c.ron: cannot read the case file: ")
        );
    }
}
