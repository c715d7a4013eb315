//! `edl._edl._rust_run_seconds(case)`: the wall-clock time of one run of a case measured in
//! Rust, for the benchmark of the bindings' overhead (tests/test_speed.py, benches/README.md).
//!
//! Returns (simulate, in_memory): `simulate` is `edl_parsim::run_in` / `edl_tumsim::run_in`
//! alone (the simulation, what `edl run` spends before writing files), `in_memory` is
//! `MemoryCase::run` (the simulation plus the trajectory columns, events and summary as Rust
//! data: what `edl.run` converts to Python objects). Both are timed with `std::time::Instant`
//! around the call, with the GIL released, like the Python side's `time.perf_counter()` around
//! `edl.run(case)`.

use std::time::Instant;

use edl_study::in_memory::TypedCase;
use pyo3::prelude::*;

use crate::case::Case;
use crate::errors::{RunError, study_error};

/// (simulate, in_memory) seconds of one run each.
#[pyfunction]
#[pyo3(name = "_rust_run_seconds")]
pub fn rust_run_seconds(py: Python<'_>, case: &Bound<'_, Case>) -> PyResult<(f64, f64)> {
    let inner = &case.get().inner;
    let dir = inner.base_dir();
    let simulate = py.detach(|| {
        let start = Instant::now();
        let ok = match inner.typed() {
            TypedCase::ParSim(c) => edl_parsim::run_in(c, dir)
                .map(|o| o.len())
                .map_err(|e| e.to_string()),
            TypedCase::TumSim(c) => edl_tumsim::run_in(c, dir)
                .map(|o| o.samples().len())
                .map_err(|e| e.to_string()),
        };
        (start.elapsed().as_secs_f64(), ok)
    });
    let seconds = simulate.0;
    simulate.1.map_err(RunError::new_err)?;
    let memory = py.detach(|| {
        let start = Instant::now();
        let data = inner.run();
        (
            start.elapsed().as_secs_f64(),
            data.map(|d| d.trajectory.len()),
        )
    });
    memory.1.map_err(|e| study_error(py, &e))?;
    Ok((seconds, memory.0))
}
