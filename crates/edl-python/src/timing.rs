//! `edl._edl._rust_run_seconds(case, simulate_only=False)`: the wall-clock time of one run of
//! a case measured in Rust, for the benchmark of the bindings' overhead (tests/test_speed.py,
//! benches/README.md).
//!
//! `simulate_only=False`: `MemoryCase::run` (the simulation plus the trajectory columns,
//! events and summary as Rust data: the work `edl.run` does before converting them to numpy
//! arrays and dicts); `True`: `edl_parsim::run_in` / `edl_tumsim::run_in` alone (the
//! simulation, what `edl run` spends before writing its files). Timed with
//! `std::time::Instant` around the call, with the GIL released, as the Python side times
//! `edl.run(case)` with `time.perf_counter()`; the result is dropped after the clock stops.

use std::time::Instant;

use edl_study::in_memory::TypedCase;
use pyo3::prelude::*;

use crate::case::Case;
use crate::errors::{RunError, study_error};

/// Seconds of one run.
#[pyfunction]
#[pyo3(name = "_rust_run_seconds", signature = (case, simulate_only=false))]
pub fn rust_run_seconds(
    py: Python<'_>,
    case: &Bound<'_, Case>,
    simulate_only: bool,
) -> PyResult<f64> {
    let inner = &case.get().inner;
    let dir = inner.base_dir();
    if simulate_only {
        let (seconds, ok) = py.detach(|| {
            let start = Instant::now();
            let ok = match inner.typed() {
                TypedCase::ParSim(c) => edl_parsim::run_in(c, dir)
                    .map(|o| o.len())
                    .map_err(|e| e.to_string()),
                TypedCase::TumSim(c) => edl_tumsim::run_in(c, dir)
                    .map(|o| o.samples().len())
                    .map_err(|e| e.to_string()),
                TypedCase::Flight(c) => edl_flight::run_in(c, dir)
                    .map(|o| o.events().len())
                    .map_err(|e| e.to_string()),
            };
            (start.elapsed().as_secs_f64(), ok)
        });
        ok.map_err(RunError::new_err)?;
        return Ok(seconds);
    }
    let (seconds, data) = py.detach(|| {
        let start = Instant::now();
        let data = inner.run();
        (start.elapsed().as_secs_f64(), data)
    });
    data.map_err(|e| study_error(py, &e))?;
    Ok(seconds)
}
