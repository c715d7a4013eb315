//! `edl.Case`, `edl.load_case`, `edl.case_from_dict`, `edl.run` and `edl.RunResult`.
//!
//! A `Case` is a validated case held in memory ([`MemoryCase`]): read from a case file
//! exactly as `edl run` reads it (same errors, relative paths against the file's folder) or
//! built from a dict of the case's JSON shape, the one `to_dict()` returns and a study
//! overrides by path (relative paths against `base_dir`, default the working directory).
//! `run(case)` releases the GIL for the whole simulation and returns a `RunResult` whose
//! trajectory and events are dicts of numpy arrays (text columns as lists of str) and whose
//! summary is summary.json's content without `provenance`. `RunResult.write(dir)` writes what
//! `edl run` writes (the run is repeated by `edl_study::single::run_case`; runs are
//! deterministic).

use std::path::PathBuf;

use edl_study::in_memory::{CaseData, MemoryCase};
use edl_study::load::CaseKind;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{argument_error, case_error, study_error};

/// A validated ParSim or TumSim case.
#[pyclass(frozen, module = "edl")]
#[derive(Debug)]
pub struct Case {
    pub(crate) inner: MemoryCase,
}

fn kind_name(kind: CaseKind) -> &'static str {
    match kind {
        CaseKind::ParSim => "ParSim",
        CaseKind::TumSim => "TumSim",
        CaseKind::Flight => "Flight",
    }
}

#[pymethods]
impl Case {
    /// The simulator: "ParSim" or "TumSim".
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.inner.kind())
    }

    /// The case file, or None for a case built from a dict.
    #[getter]
    fn file(&self) -> Option<PathBuf> {
        self.inner.file().map(PathBuf::from)
    }

    /// The folder relative paths in the case are resolved against (None: the working directory).
    #[getter]
    fn base_dir(&self) -> Option<PathBuf> {
        self.inner.base_dir().map(PathBuf::from)
    }

    /// The case as a dict (its JSON shape, every field with defaults filled in); give it,
    /// changed, to `edl.case_from_dict`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_python(py, self.inner.value())
    }

    fn __repr__(&self) -> String {
        let name = self
            .inner
            .value()
            .get("name")
            .and_then(|v| v.as_str())
            .unwrap_or("");
        match self.inner.file() {
            Some(f) => format!("<edl.Case {} {:?} from {}>", self.kind(), name, f.display()),
            None => format!("<edl.Case {} {:?}>", self.kind(), name),
        }
    }
}

/// Reads and validates a case file (ParSim or TumSim, recognised from its first item).
/// Raises `edl.CaseError` (file, line, column, field, message) on bad input.
#[pyfunction]
pub fn load_case(py: Python<'_>, path: PathBuf) -> PyResult<Case> {
    let loaded = py.detach(|| MemoryCase::load(&path));
    loaded
        .map(|inner| Case { inner })
        .map_err(|p| case_error(py, &p))
}

/// A case from a dict of its JSON shape (`Case.to_dict()`). `kind`: "ParSim" or "TumSim"
/// (None: TumSim when the dict has a `stop` field, ParSim otherwise). Relative paths in the
/// case are resolved against `base_dir` (None: the working directory).
#[pyfunction]
#[pyo3(signature = (d, kind=None, base_dir=None))]
pub fn case_from_dict(
    py: Python<'_>,
    d: &Bound<'_, PyAny>,
    kind: Option<&str>,
    base_dir: Option<PathBuf>,
) -> PyResult<Case> {
    let kind = match kind {
        None => None,
        Some("ParSim") => Some(CaseKind::ParSim),
        Some("TumSim") => Some(CaseKind::TumSim),
        Some("Flight") => Some(CaseKind::Flight),
        Some(other) => {
            return Err(argument_error(
                py,
                "kind",
                format!("{other:?} is not \"ParSim\" or \"TumSim\""),
            ));
        }
    };
    let value = crate::json::from_python(d)
        .map_err(|e| argument_error(py, "d", e.value(py).to_string()))?;
    let built = py.detach(|| MemoryCase::from_value(value, kind, base_dir.as_deref(), "<dict>"));
    built
        .map(|inner| Case { inner })
        .map_err(|p| case_error(py, &p))
}

/// What one run produced.
#[pyclass(frozen, module = "edl")]
#[derive(Debug)]
pub struct RunResult {
    /// The trajectory: {column: numpy array} in trajectory.csv's order (ParSim's `phase` as a
    /// list of str).
    #[pyo3(get)]
    trajectory: Py<PyDict>,
    /// The events: {column: numpy array or list of str} in events.csv's order.
    #[pyo3(get)]
    events: Py<PyDict>,
    /// summary.json's content (without `provenance`).
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The simulator's short report (what `edl run` prints).
    #[pyo3(get)]
    report: String,
    /// The warnings of the run: a list of dicts (code, field, message, ...).
    #[pyo3(get)]
    warnings: Py<PyList>,
    case: Py<Case>,
}

#[pymethods]
impl RunResult {
    /// The trajectory as a pandas DataFrame (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::columns::to_pandas(py, self.trajectory.bind(py).as_any())
    }

    /// The events as a pandas DataFrame (needs pandas).
    fn events_to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::columns::to_pandas(py, self.events.bind(py).as_any())
    }

    /// Writes what `edl run` writes into `dir` (created if needed): trajectory.csv,
    /// events.csv, summary.json (with provenance) and the SVG plots. Returns `dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<PathBuf> {
        let case = self.case.get();
        let written = py.detach(|| case.inner.write(&dir));
        written.map_err(|e| study_error(py, &e))?;
        Ok(dir)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let rows = self
            .trajectory
            .bind(py)
            .values()
            .iter()
            .next()
            .and_then(|c| c.len().ok())
            .unwrap_or(0);
        format!("<edl.RunResult: {rows} trajectory rows>")
    }
}

/// Runs a case (the GIL is released during the simulation); returns a `RunResult`.
/// Raises `edl.RunError` when the run fails.
#[pyfunction]
pub fn run(py: Python<'_>, case: Bound<'_, Case>) -> PyResult<RunResult> {
    let inner = &case.get().inner;
    let data: CaseData = py.detach(|| inner.run()).map_err(|e| study_error(py, &e))?;
    let warnings = PyList::empty(py);
    for w in &data.warnings {
        let value =
            serde_json::to_value(w).map_err(|e| crate::errors::RunError::new_err(e.to_string()))?;
        warnings.append(crate::json::to_python(py, &value)?)?;
    }
    Ok(RunResult {
        trajectory: crate::columns::to_dict(py, data.trajectory)?.unbind(),
        events: crate::columns::to_dict(py, data.events)?.unbind(),
        summary: crate::json::to_python(py, &data.summary)?.unbind(),
        report: data.report,
        warnings: warnings.unbind(),
        case: case.unbind(),
    })
}
