//! `edl.study` and `edl.StudyResult`.
//!
//! A study is loaded from a study file (`edl_study::load_study`, as `edl study` loads it) or
//! from a dict of its JSON shape (`edl_study::in_memory::load_study_value`: base file and
//! relative paths against `base_dir`, default the working directory; a dict's errors name
//! `<dict>` and the field, without line and column), then run in memory
//! (`run_study_in_memory`) or, with `out`, run and written as `edl study` writes it
//! (`run_study_until`). The runs happen on a worker thread with the GIL released; the calling
//! thread waits for it in steps of [`POLL`], and at each step takes the GIL to call
//! `PyErr_CheckSignals` (Ctrl-C: the study's cancellation flag is set, the runs not started
//! are skipped, nothing is written and the signal's `KeyboardInterrupt` is raised) and, with
//! `progress=True`, to rewrite a progress line on `sys.stderr` (`study: k/n runs`).
//!
//! The tables are dicts of columns with the column names of the CSV files `edl study` writes:
//! - `runs` (runs.csv): `index`, the parameters (float64; a string parameter as a list of
//!   str), the metrics (float64, NaN where a run has no value: a failed run), `warnings`
//!   (int64), `status`, `error` (lists of str);
//! - `nominal`: the nominal run's row as a dict of scalars (same keys);
//! - `statistics` (statistics.csv): metric, n, mean, std, min, p1, p5, p50, p95, p99, max;
//! - `violations` (violations.csv): event, count, runs, probability, ci95_low, ci95_high;
//! - `sensitivity` (sensitivity.csv): metric, rank, input, src, spearman, r_squared;
//! - `landing`: the runs' `landing.*` metric columns (3-D ParSim: latitude_deg, longitude_deg,
//!   north_m, east_m, drift_m, ...), and `landing_spread`, the line `edl study` prints.
//!
//! The analysis tables are None for a shard (`runs=(a, b)`), as `edl study --runs` writes none.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use edl_study::in_memory::{CaseProblem, Column, StudyData, load_study_value, run_study_in_memory};
use edl_study::load::{Overrides, RunOptions, load_study, run_study_until};
use edl_study::output::Analysis;
use edl_study::stats::wilson_interval;
use edl_study::table::ResultTable;
use edl_study::{Study, StudyError};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::errors::{argument_error, study_error};

/// How often the waiting thread checks for signals and redraws the progress line.
pub const POLL: Duration = Duration::from_millis(50);

/// The results of a study.
#[pyclass(frozen, module = "edl")]
#[derive(Debug)]
pub struct StudyResult {
    /// The indexed runs: {column: numpy array or list of str} (runs.csv's columns).
    #[pyo3(get)]
    runs: Py<PyDict>,
    /// The nominal run's row: {column: value}.
    #[pyo3(get)]
    nominal: Py<PyDict>,
    /// Per-metric statistics (statistics.csv's columns), None for a shard.
    #[pyo3(get)]
    statistics: Option<Py<PyDict>>,
    /// Check and constraint violations (violations.csv's columns), None for a shard.
    #[pyo3(get)]
    violations: Option<Py<PyDict>>,
    /// Sensitivity (sensitivity.csv's columns), None for a shard.
    #[pyo3(get)]
    sensitivity: Option<Py<PyDict>>,
    /// The `landing.*` metric columns of the runs.
    #[pyo3(get)]
    landing: Py<PyDict>,
    /// The landing spread line (3-D ParSim runs), None otherwise or for a shard.
    #[pyo3(get)]
    landing_spread: Option<String>,
    /// The landing dispersion (dispersion.json's content as a dict: mean point, covariance,
    /// ellipses with their containment, CEP, zones), None without landing points or for a
    /// shard.
    #[pyo3(get)]
    dispersion: Option<Py<PyAny>>,
    /// The varied parameters (paths), in column order.
    #[pyo3(get)]
    parameters: Vec<String>,
    /// The metric names, in column order.
    #[pyo3(get)]
    metrics: Vec<String>,
    /// Indices of the runs that satisfy every constraint (grid), None for a shard.
    #[pyo3(get)]
    feasible: Option<Vec<usize>>,
    /// Index of the best feasible run (grid with an objective), else None.
    #[pyo3(get)]
    optimum: Option<usize>,
    /// The output directory when `out` was given.
    #[pyo3(get)]
    out: Option<PathBuf>,
}

#[pymethods]
impl StudyResult {
    /// One of the tables as a pandas DataFrame: "runs" (default), "statistics",
    /// "violations", "sensitivity" or "landing" (needs pandas).
    #[pyo3(signature = (table="runs"))]
    fn to_pandas<'py>(&self, py: Python<'py>, table: &str) -> PyResult<Bound<'py, PyAny>> {
        let dict = match table {
            "runs" => Some(&self.runs),
            "landing" => Some(&self.landing),
            "statistics" => self.statistics.as_ref(),
            "violations" => self.violations.as_ref(),
            "sensitivity" => self.sensitivity.as_ref(),
            other => {
                return Err(argument_error(
                    py,
                    "table",
                    format!(
                        "{other:?} is not one of \"runs\", \"statistics\", \"violations\", \"sensitivity\", \"landing\""
                    ),
                ));
            }
        };
        let dict = dict.ok_or_else(|| {
            crate::errors::RunError::new_err(format!("a shard has no {table} table"))
        })?;
        crate::columns::to_pandas(py, dict.bind(py).as_any())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self
            .runs
            .bind(py)
            .get_item("index")
            .ok()
            .flatten()
            .and_then(|c| c.len().ok())
            .unwrap_or(0);
        format!(
            "<edl.StudyResult: {n} runs, {} parameters, {} metrics>",
            self.parameters.len(),
            self.metrics.len()
        )
    }
}

fn numbers(py: Python<'_>, v: Vec<f64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

fn integers(py: Python<'_>, v: Vec<i64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

fn texts(py: Python<'_>, v: Vec<String>) -> PyResult<Bound<'_, PyAny>> {
    Ok(PyList::new(py, v)?.into_any())
}

/// A parameter column: numbers, or the strings of a string parameter.
fn parameter_column(table: &ResultTable, j: usize, inputs: &[f64]) -> Column {
    if table.is_text(j) {
        Column::Text(
            inputs
                .iter()
                .map(|&x| table.label(j, x).unwrap_or_default().to_string())
                .collect(),
        )
    } else {
        Column::Numbers(inputs.to_vec())
    }
}

fn runs_dict<'py>(py: Python<'py>, table: &ResultTable) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rows = || table.rows();
    d.set_item(
        "index",
        integers(py, rows().map(|r| r.index as i64).collect()),
    )?;
    for (j, name) in table.parameters.iter().enumerate() {
        let inputs: Vec<f64> = rows().map(|r| r.inputs[j]).collect();
        crate::columns::set_column(&d, name, parameter_column(table, j, &inputs))?;
    }
    for (k, name) in table.metrics.iter().enumerate() {
        let v: Vec<f64> = rows().map(|r| r.value(k).unwrap_or(f64::NAN)).collect();
        d.set_item(name, numbers(py, v))?;
    }
    d.set_item(
        "warnings",
        integers(py, rows().map(|r| r.warnings as i64).collect()),
    )?;
    d.set_item(
        "status",
        texts(py, rows().map(|r| r.status.as_str().to_string()).collect())?,
    )?;
    d.set_item(
        "error",
        texts(py, rows().map(|r| r.error.to_string()).collect())?,
    )?;
    Ok(d)
}

fn nominal_dict<'py>(py: Python<'py>, table: &ResultTable) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let row = table.nominal();
    d.set_item("index", row.index)?;
    for (j, name) in table.parameters.iter().enumerate() {
        match table.label(j, row.inputs[j]) {
            Some(text) if table.is_text(j) => d.set_item(name, text)?,
            _ => d.set_item(name, row.inputs[j])?,
        }
    }
    for (k, name) in table.metrics.iter().enumerate() {
        d.set_item(name, row.value(k))?;
    }
    d.set_item("warnings", row.warnings)?;
    d.set_item("status", row.status.as_str())?;
    d.set_item("error", row.error)?;
    Ok(d)
}

fn statistics_dict<'py>(
    py: Python<'py>,
    table: &ResultTable,
    a: &Analysis,
) -> PyResult<Bound<'py, PyDict>> {
    let present: Vec<(usize, &edl_study::stats::Summary)> = a
        .statistics
        .iter()
        .enumerate()
        .filter_map(|(k, s)| s.as_ref().map(|s| (k, s)))
        .collect();
    let d = PyDict::new(py);
    d.set_item(
        "metric",
        texts(
            py,
            present
                .iter()
                .map(|(k, _)| table.metrics[*k].clone())
                .collect(),
        )?,
    )?;
    d.set_item(
        "n",
        integers(py, present.iter().map(|(_, s)| s.n as i64).collect()),
    )?;
    let column = |f: &dyn Fn(&edl_study::stats::Summary) -> f64| -> Vec<f64> {
        present.iter().map(|(_, s)| f(s)).collect()
    };
    d.set_item("mean", numbers(py, column(&|s| s.mean)))?;
    d.set_item("std", numbers(py, column(&|s| s.std)))?;
    d.set_item("min", numbers(py, column(&|s| s.min)))?;
    for (q, name) in ["p1", "p5", "p50", "p95", "p99"].iter().enumerate() {
        d.set_item(*name, numbers(py, column(&|s| s.quantiles[q])))?;
    }
    d.set_item("max", numbers(py, column(&|s| s.max)))?;
    Ok(d)
}

fn violations_dict<'py>(py: Python<'py>, a: &Analysis) -> PyResult<Bound<'py, PyDict>> {
    let mut rows: Vec<(String, usize, usize)> =
        vec![("run failed".into(), a.failures.0, a.failures.1)];
    rows.extend(a.violations.iter().cloned());
    let d = PyDict::new(py);
    let intervals: Vec<(f64, f64)> = rows
        .iter()
        .map(|(_, k, n)| wilson_interval(*k, *n))
        .collect();
    d.set_item(
        "event",
        texts(py, rows.iter().map(|r| r.0.clone()).collect())?,
    )?;
    d.set_item(
        "count",
        integers(py, rows.iter().map(|r| r.1 as i64).collect()),
    )?;
    d.set_item(
        "runs",
        integers(py, rows.iter().map(|r| r.2 as i64).collect()),
    )?;
    d.set_item(
        "probability",
        numbers(
            py,
            rows.iter()
                .map(|&(_, k, n)| if n > 0 { k as f64 / n as f64 } else { 0.0 })
                .collect(),
        ),
    )?;
    d.set_item(
        "ci95_low",
        numbers(py, intervals.iter().map(|i| i.0).collect()),
    )?;
    d.set_item(
        "ci95_high",
        numbers(py, intervals.iter().map(|i| i.1).collect()),
    )?;
    Ok(d)
}

fn sensitivity_dict<'py>(
    py: Python<'py>,
    table: &ResultTable,
    a: &Analysis,
) -> PyResult<Bound<'py, PyDict>> {
    let mut ranks = Vec::with_capacity(a.sensitivity.len());
    let (mut rank, mut last) = (0_i64, usize::MAX);
    for e in &a.sensitivity {
        rank = if e.0 == last { rank + 1 } else { 1 };
        last = e.0;
        ranks.push(rank);
    }
    let s = &a.sensitivity;
    let d = PyDict::new(py);
    d.set_item(
        "metric",
        texts(py, s.iter().map(|e| table.metrics[e.0].clone()).collect())?,
    )?;
    d.set_item("rank", integers(py, ranks))?;
    d.set_item(
        "input",
        texts(
            py,
            s.iter().map(|e| table.parameters[e.1].clone()).collect(),
        )?,
    )?;
    d.set_item("src", numbers(py, s.iter().map(|e| e.2).collect()))?;
    d.set_item("spearman", numbers(py, s.iter().map(|e| e.3).collect()))?;
    d.set_item("r_squared", numbers(py, s.iter().map(|e| e.4).collect()))?;
    Ok(d)
}

fn result<'py>(
    py: Python<'py>,
    data: StudyData,
    out: Option<PathBuf>,
    provenance: &edl_study::provenance::Provenance,
) -> PyResult<StudyResult> {
    let table = &data.table;
    let runs = runs_dict(py, table)?;
    let landing = PyDict::new(py);
    for name in table.metrics.iter().filter(|m| m.starts_with("landing.")) {
        if let Some(column) = runs.get_item(name)? {
            landing.set_item(name.trim_start_matches("landing."), column)?;
        }
    }
    let analysis = data.analysis.as_ref();
    Ok(StudyResult {
        nominal: nominal_dict(py, table)?.unbind(),
        statistics: analysis
            .map(|a| statistics_dict(py, table, a).map(Bound::unbind))
            .transpose()?,
        violations: analysis
            .map(|a| violations_dict(py, a).map(Bound::unbind))
            .transpose()?,
        sensitivity: analysis
            .map(|a| sensitivity_dict(py, table, a).map(Bound::unbind))
            .transpose()?,
        landing_spread: analysis.and_then(|a| edl_study::output::landing_spread(table, a)),
        dispersion: analysis
            .and_then(|a| a.landing.as_ref())
            .map(|l| crate::json::to_python(py, &l.to_json(provenance)).map(Bound::unbind))
            .transpose()?,
        feasible: analysis.map(|a| a.feasible.iter().map(|&i| table.row(i).index).collect()),
        optimum: analysis.and_then(|a| a.optimum.map(|i| table.row(i).index)),
        parameters: table.parameters.clone(),
        metrics: table.metrics.clone(),
        runs: runs.unbind(),
        landing: landing.unbind(),
        out,
    })
}

/// `runs`: None, a `range` with step 1, or a pair (start, stop), stop exclusive.
fn run_range(py: Python<'_>, runs: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Range<usize>>> {
    let Some(runs) = runs else {
        return Ok(None);
    };
    if runs.is_none() {
        return Ok(None);
    }
    let bad = || {
        argument_error(
            py,
            "runs",
            format!(
                "{} is not a range(start, stop) or a pair (start, stop) of run indices",
                runs.repr().map_or_else(|_| "?".into(), |r| r.to_string())
            ),
        )
    };
    let (start, stop, step): (usize, usize, i64) = if runs.is_instance_of::<pyo3::types::PyRange>()
    {
        (
            runs.getattr("start")?.extract().map_err(|_| bad())?,
            runs.getattr("stop")?.extract().map_err(|_| bad())?,
            runs.getattr("step")?.extract().map_err(|_| bad())?,
        )
    } else {
        let (a, b): (usize, usize) = runs.extract().map_err(|_| bad())?;
        (a, b, 1)
    };
    if step != 1 || stop <= start {
        return Err(bad());
    }
    Ok(Some(start..stop))
}

/// Runs `work` on a worker thread with the GIL released, polling for signals and drawing the
/// progress line; a signal sets `cancel` and its exception is returned after the worker ends.
fn supervise<T: Send>(
    py: Python<'_>,
    total: usize,
    progress: bool,
    work: impl FnOnce(&AtomicBool, &AtomicUsize) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<()>();
    let started = Instant::now();
    let draw = |py: Python<'_>, last: bool| -> PyResult<()> {
        let stderr = py.import("sys")?.getattr("stderr")?;
        if stderr.is_none() {
            return Ok(());
        }
        let line = format!(
            "\rstudy: {}/{total} runs, {:.1} s{}",
            done.load(Ordering::Relaxed).min(total),
            started.elapsed().as_secs_f64(),
            if last { "\n" } else { "" }
        );
        stderr.call_method1("write", (PyString::new(py, &line),))?;
        stderr.call_method0("flush")?;
        Ok(())
    };
    let (cancel, done, draw) = (&cancel, &done, &draw);
    let (outcome, signal) = py.detach(move || {
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                let out = work(cancel, done);
                let _ = tx.send(());
                out
            });
            let mut signal: Option<PyErr> = None;
            loop {
                let finished =
                    !matches!(rx.recv_timeout(POLL), Err(mpsc::RecvTimeoutError::Timeout));
                Python::attach(|py| {
                    if signal.is_none() {
                        if let Err(e) = py.check_signals() {
                            cancel.store(true, Ordering::Relaxed);
                            signal = Some(e);
                        }
                    }
                    if progress {
                        // A failing sys.stderr must not stop the study.
                        let _ = draw(py, finished);
                    }
                });
                if finished {
                    break;
                }
            }
            (worker.join(), signal)
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    outcome.map_err(|_| crate::errors::RunError::new_err("the study's worker thread panicked"))
}

/// Loads, runs and returns a study; see the module documentation.
#[pyfunction]
#[pyo3(signature = (source, threads=None, runs=None, progress=true, out=None, base_dir=None))]
pub fn study(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    threads: Option<usize>,
    runs: Option<&Bound<'_, PyAny>>,
    progress: bool,
    out: Option<PathBuf>,
    base_dir: Option<PathBuf>,
) -> PyResult<StudyResult> {
    let range = run_range(py, runs)?;
    let loaded: Result<Study, StudyError> = if source.is_instance_of::<PyDict>() {
        let value = crate::json::from_python(source)
            .map_err(|e| argument_error(py, "source", e.value(py).to_string()))?;
        let dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
        py.detach(|| load_study_value(&value, &dir, "<dict>", &Overrides::default()))
    } else {
        let path: PathBuf = source.extract().map_err(|_| {
            argument_error(py, "source", "is neither a path nor a dict".to_string())
        })?;
        py.detach(|| load_study(Path::new(&path)))
    };
    let from_dict = source.is_instance_of::<PyDict>();
    let study = loaded.map_err(|e| match CaseProblem::from_study_error(&e) {
        // Lines and columns of a dict's error would be those of its RON rendering: left out.
        Some(p) if from_dict && p.file == "<dict>" => {
            let text = match &p.field {
                Some(f) => format!("<dict>: `{f}`: {}", p.message),
                None => format!("<dict>: {}", p.message),
            };
            crate::errors::case_error(
                py,
                &CaseProblem {
                    line: None,
                    column: None,
                    text,
                    ..p
                },
            )
        }
        _ => study_error(py, &e),
    })?;
    let options = RunOptions {
        threads,
        runs: range,
        ..RunOptions::default()
    };
    options.check(&study).map_err(|e| study_error(py, &e))?;
    let total = options.runs.as_ref().map_or(study.len(), Range::len);
    let study_ref = &study;
    let options_ref = &options;
    let out_ref = out.as_deref();
    let outcome = supervise(py, total, progress, move |cancel, done| {
        let tick = || {
            done.fetch_add(1, Ordering::Relaxed);
        };
        match out_ref {
            None => run_study_in_memory(study_ref, options_ref, Some(&tick), Some(cancel)),
            Some(dir) => run_study_until(study_ref, dir, options_ref, Some(&tick), Some(cancel))
                .map(|o| StudyData {
                    table: o.table,
                    analysis: o.analysis,
                }),
        }
    })?;
    let data = outcome.map_err(|e| study_error(py, &e))?;
    let dir_of_study = Path::new(&study.file).parent().map(Path::to_path_buf);
    let provenance = edl_study::provenance::Provenance::new(
        study.text.as_bytes(),
        study.seed(),
        dir_of_study.as_deref(),
    );
    result(py, data, out, &provenance)
}
