//! The exceptions of the module and the conversion of edl's errors into them.
//!
//! - `edl.CaseError` (a `ValueError`): bad input — a case or study that does not parse or
//!   validate, a bad argument. Its attributes `file`, `line`, `column` (1-based, None when not
//!   known), `field` (the field path, e.g. `stages[0].area_m2`, or None) and `message` (the
//!   message without its `file:line:column: ` prefix); `str(e)` is what `edl check` prints.
//! - `edl.RunError` (a `RuntimeError`): a run that started and failed (no landing, an
//!   integration failure), a non-finite result, an output that could not be written.
//!
//! A study stopped by Ctrl-C raises `KeyboardInterrupt` (the signal's own exception).

use edl_study::StudyError;
use edl_study::in_memory::CaseProblem;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    edl,
    CaseError,
    PyValueError,
    "Bad input (a case or study that does not parse or validate, a bad argument), located: \
     attributes file, line, column, field, message."
);
pyo3::create_exception!(
    edl,
    RunError,
    PyRuntimeError,
    "A run that started and failed, a non-finite result, or an output that could not be written."
);

/// `edl.CaseError` of a located problem, with its attributes set.
pub fn case_error(py: Python<'_>, problem: &CaseProblem) -> PyErr {
    let err = CaseError::new_err(problem.text.clone());
    let value = err.value(py);
    let file = (!problem.file.is_empty()).then_some(problem.file.as_str());
    let set = || -> PyResult<()> {
        value.setattr("file", file)?;
        value.setattr("line", problem.line)?;
        value.setattr("column", problem.column)?;
        value.setattr("field", problem.field.as_deref())?;
        value.setattr("message", problem.message.as_str())?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The exception of a study error: `CaseError` for bad input, `RunError` otherwise.
pub fn study_error(py: Python<'_>, e: &StudyError) -> PyErr {
    match CaseProblem::from_study_error(e) {
        Some(problem) => case_error(py, &problem),
        None => RunError::new_err(e.to_string()),
    }
}

/// `edl.CaseError` with only a message (an argument of a binding function).
pub fn argument_error(py: Python<'_>, field: &str, message: String) -> PyErr {
    case_error(
        py,
        &CaseProblem {
            file: String::new(),
            line: None,
            column: None,
            field: Some(field.to_string()),
            text: format!("`{field}`: {message}"),
            message,
        },
    )
}
