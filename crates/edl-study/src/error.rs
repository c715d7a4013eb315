//! The error type of edl-study, [`StudyError`], and the typed errors its variants carry:
//! [`CaseFailure`] (a case the simulator rejected), [`RunError`] (a run that failed after it
//! started) and [`MergeError`] (shards that cannot be merged, in its own file
//! [`crate::merge_error`]). Each variant prints exactly the
//! message the command line has always printed (the CLI tests and the fuzz suite match on it);
//! the typed parts are there for callers that branch on the reason.

use std::path::PathBuf;

use edl_core::case_error::CaseError;

use crate::merge_error::MergeError;

/// Everything that can go wrong loading, running or writing a case or a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// An input file could not be read (an input error).
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// A study file is not valid RON for the study format (syntax, unknown field, wrong type).
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A study file parses but asks for something impossible.
    #[error("{file}{}: `{field}`: {message}", location(*.line, *.column))]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line, where known.
        line: Option<usize>,
        /// 1-based column, where known.
        column: Option<usize>,
        /// The field (path in the study file) at fault, e.g. `method.dispersions[2].parameter`.
        field: String,
        /// What is wrong, with the offending value.
        message: String,
    },
    /// A case file is bad (the simulator's own message names file, line, column and field).
    #[error(transparent)]
    Case(#[from] CaseFailure),
    /// A case file whose first item is not a known case type.
    #[error(
        "{file}:{line}:{column}: the file starts with `{found}`, expected `ParSimCase(` or `TumSimCase(`{hint}"
    )]
    UnknownCaseKind {
        /// The file.
        file: String,
        /// 1-based line of the first item.
        line: usize,
        /// 1-based column of the first item.
        column: usize,
        /// What the file starts with.
        found: String,
        /// Extra advice (e.g. the simulator was compiled out).
        hint: String,
    },
    /// A command-line argument out of range (`--threads`, `--max-steps`, ...).
    #[error("`{argument}`: {message}")]
    Argument {
        /// The argument, e.g. `--threads`.
        argument: String,
        /// What is wrong, with the value and the allowed range.
        message: String,
    },
    /// Shards that cannot be merged (the reason, with the shard, run and values at fault;
    /// boxed, as it is the largest reason).
    #[error("cannot merge: {0}")]
    Merge(Box<MergeError>),
    /// An output that would hold a non-finite number (NaN, ±inf): refused, never written.
    #[error("{}{}{problem}", file_prefix(file.as_ref()), what.map_or(String::new(), |w| format!("{w}: ")))]
    NonFinite {
        /// The output file that would have held it, where known.
        file: Option<PathBuf>,
        /// What was being written, where it says more than the file (`the run produced a
        /// non-finite result`).
        what: Option<&'static str>,
        /// The key path and the value ([`crate::finite::NonFinite`]: `` `landing.speed_m_s` is
        /// NaN: ... ``), or the serializer's message.
        problem: String,
    },
    /// A single case run that failed after it started (the simulator's message).
    #[error("the run failed: {0}")]
    Run(#[from] RunError),
    /// A study stopped on request (a cancellation flag, e.g. Ctrl-C in the Python bindings)
    /// before all its runs were done: nothing was written.
    #[error("interrupted: the study was cancelled before its runs were done; no outputs written")]
    Interrupted,
}

impl From<MergeError> for StudyError {
    fn from(e: MergeError) -> Self {
        StudyError::Merge(Box::new(e))
    }
}

/// What a summary holding a non-finite number was: the run's result.
pub(crate) const NON_FINITE_RESULT: &str = "the run produced a non-finite result";

fn file_prefix(file: Option<&PathBuf>) -> String {
    file.map_or(String::new(), |f| format!("{}: ", f.display()))
}

/// A case the simulator rejected, or one that does not convert to the study's JSON form.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CaseFailure {
    /// The simulator rejected the case (its message names file, line, column and field).
    #[error(transparent)]
    Rejected(#[from] CaseError),
    /// The base case written inline in a study file does not validate.
    #[error("{file}: base: {source}")]
    Base {
        /// The study file.
        file: String,
        /// The simulator's error.
        #[source]
        source: CaseError,
    },
    /// The case does not convert to or from its JSON value (an override of the wrong type).
    #[error("{file}: {source}")]
    Json {
        /// The case (or study) file.
        file: String,
        /// The serializer's error.
        #[source]
        source: serde_json::Error,
    },
}

/// A single run that failed after it started.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// ParSim's error.
    #[error(transparent)]
    ParSim(#[from] edl_parsim::SimError),
    /// TumSim's error.
    #[error(transparent)]
    TumSim(#[from] edl_tumsim::SimError),
    /// edl-flight's error.
    #[error(transparent)]
    Flight(#[from] edl_flight::FlightError),
    /// A trajectory column asked for by name that the run does not have (or not as numbers).
    #[error("the trajectory has no numeric column `{0}`")]
    NoColumn(String),
    /// The events table of the run could not be written or read back.
    #[error("events: {0}")]
    Events(#[from] csv::Error),
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

impl StudyError {
    /// True for bad input (files, arguments): the CLI exits with 2; false for failures after a
    /// run started or while writing (exit 1).
    pub fn is_input_error(&self) -> bool {
        !matches!(
            self,
            StudyError::Run(_)
                | StudyError::Io { .. }
                | StudyError::NonFinite { .. }
                | StudyError::Interrupted
        )
    }

    /// A value of a simulator's `#[non_exhaustive]` case enum that this edl-study does not
    /// handle (a variant added after it was written): a rejected case naming the field and
    /// the variant.
    pub(crate) fn unsupported(field: &str, variant: &impl std::fmt::Debug) -> Self {
        StudyError::Case(CaseFailure::Rejected(CaseError::invalid(
            field,
            format!("{variant:?}"),
            "is not supported by this version of edl-study",
        )))
    }

    pub(crate) fn read(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Read {
            path: path.into(),
            source,
        }
    }

    /// A non-finite number refused in `file` (None: not known) while writing `what`.
    pub(crate) fn non_finite(
        file: Option<PathBuf>,
        what: Option<&'static str>,
        problem: impl std::fmt::Display,
    ) -> Self {
        StudyError::NonFinite {
            file,
            what,
            problem: problem.to_string(),
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io {
            path: path.into(),
            source,
        }
    }
}

/// 1-based (line, column) of byte offset `at` in `text` (columns count characters).
pub(crate) fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |nl| nl + 1);
    (line, before[start..].chars().count() + 1)
}

/// `text` with every RON comment (`// …` and nested `/* … */`) replaced by spaces of the same
/// byte length (newlines kept), so that a search for a field never lands in a comment and byte
/// offsets, lines and columns stay those of the original text. String literals are kept.
pub(crate) fn mask_comments(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    while i < b.len() {
        if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
        } else if let Some(end) = edl_core::source_location::comment_end(b, i) {
            blank(&mut out, i, end);
            i = end;
        } else {
            i += 1;
        }
    }
    // Only ASCII bytes outside string literals were replaced by ASCII spaces, and multi-byte
    // characters in comments were blanked byte by byte: the result is valid UTF-8 either way.
    String::from_utf8(out).unwrap_or_else(|_| text.to_string())
}

/// 1-based (line, column) of the last needle of `path`, each needle searched (outside
/// comments) after the previous one's position: `["method", "axes", "\"body.mass_kg\"",
/// "count"]` finds the `count` of the axis of `body.mass_kg`. Where a needle is not found,
/// the position of the last one found is returned (None if not even the first is found).
pub(crate) fn locate_path(text: &str, path: &[&str]) -> Option<(usize, usize)> {
    let masked = mask_comments(text);
    let mut at: Option<usize> = None;
    for needle in path {
        let from = at.unwrap_or(0);
        match masked[from..].find(needle) {
            Some(k) => at = Some(from + k),
            None => break,
        }
    }
    at.map(|a| line_col(text, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_skip_comments() {
        let text = "// runs: 5 in a comment\n/* nested /* runs: */ */ Study(\n  runs: 7, name: \"a // b\", count: 1)";
        assert_eq!(locate_path(text, &["runs:"]), Some((3, 3)));
        assert_eq!(locate_path(text, &["name", "count"]), Some((3, 28)));
        assert_eq!(locate_path(text, &["name", "nowhere"]), Some((3, 12)));
        assert_eq!(locate_path(text, &["nowhere"]), None);
        assert_eq!(mask_comments(text).len(), text.len());
    }
}
