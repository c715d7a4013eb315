//! Python bindings of edl (module `edl`, compiled part `edl._edl`): PyO3, abi3 for CPython ≥
//! 3.9, built with maturin (`pip install ./crates/edl-python`).
//!
//! A thin layer over the crates, with no second implementation of anything:
//! - `case`: `load_case`, `case_from_dict`, `Case.to_dict`, `run` → `RunResult`
//!   (edl_study::in_memory::MemoryCase, i.e. the simulators' own run functions);
//! - `study`: `study` → `StudyResult` (edl_study's loader, run loop and analysis), Ctrl-C
//!   interrupting it;
//! - `atmosphere`: `us76` and `atmosphere` over numpy arrays (edl_atmos);
//! - `errors`: `CaseError` and `RunError`; `json` and `columns`: the conversions.
//! - `timing`: the Rust-side timing of a run, for the overhead benchmark.
//!
//! The GIL is released during every run, study, case load and atmosphere evaluation. No
//! input reaches a panic: every conversion returns a Python exception (PyO3 also turns a
//! panic, should one happen, into `pyo3_runtime.PanicException` instead of an abort).
//! The Python package (python/edl/__init__.py) adds the array coercion of `us76` and
//! `atmosphere` and re-exports everything; python/edl/_edl.pyi holds the type stubs.

mod atmosphere;
mod case;
mod columns;
mod errors;
mod json;
mod study;
mod timing;

use pyo3::prelude::*;

/// The compiled part of the `edl` package.
#[pymodule]
fn _edl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CaseError", py.get_type::<errors::CaseError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add_class::<case::Case>()?;
    m.add_class::<case::RunResult>()?;
    m.add_class::<study::StudyResult>()?;
    m.add_function(wrap_pyfunction!(case::load_case, m)?)?;
    m.add_function(wrap_pyfunction!(case::case_from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(case::run, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    m.add_function(wrap_pyfunction!(atmosphere::us76, m)?)?;
    m.add_function(wrap_pyfunction!(atmosphere::atmosphere, m)?)?;
    m.add_function(wrap_pyfunction!(timing::rust_run_seconds, m)?)?;
    Ok(())
}
