//! Helpers of ParSim's integration tests: the repository root, its example cases, and reading
//! a run's output.

use std::path::{Path, PathBuf};

use edl_parsim::{ParSimCase, RunOutput, run};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `examples/<name>`, parsed and validated.
#[allow(dead_code)]
pub fn example(name: &str) -> ParSimCase {
    match ParSimCase::from_path(&root().join("examples").join(name)) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

/// The run of `case`, or a panic with the error.
#[allow(dead_code)]
pub fn run_ok(case: &ParSimCase) -> RunOutput {
    match run(case) {
        Ok(out) => out,
        Err(e) => panic!("{e}"),
    }
}

/// A trajectory column, or a panic naming it.
#[allow(dead_code)]
pub fn series(out: &RunOutput, column: &str) -> Vec<f64> {
    out.series(column)
        .unwrap_or_else(|| panic!("no column {column}"))
}

/// The time of the `n`-th event of `kind`.
#[allow(dead_code)]
pub fn event_time(out: &RunOutput, kind: &str, n: usize) -> f64 {
    let times: Vec<f64> = out
        .events()
        .iter()
        .filter(|e| e.kind == kind)
        .map(|e| e.time_s)
        .collect();
    *times
        .get(n)
        .unwrap_or_else(|| panic!("no {kind} event {n}: {times:?}"))
}
