//! Helpers shared by the integration tests: locating files, reading NASA's check-case CSVs.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::PathBuf;

/// Feet to metres (exact).
pub const FT: f64 = 0.3048;

/// The workspace root (two levels above this crate).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Loads a case file of the workspace (path relative to the workspace root).
pub fn load_case(relative: &str) -> edl_tumsim::TumSimCase {
    let path = workspace_root().join(relative);
    match edl_tumsim::TumSimCase::from_path(&path) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

#[path = "../../../edl-atmos/tests/support/data_set.rs"]
mod data_set;

/// `EDL_NESC_DIR` for the test `test`: `None` after printing that the test is skipped, a
/// failure (panic) when `CI` is set.
pub fn nesc_dir(test: &str) -> Option<PathBuf> {
    data_set::data_set("EDL_NESC_DIR", test)
}

/// One simulator's time history: rows keyed by the time in tenths of a second (rounded), only
/// the rows on the 0.1 s grid; columns by name.
pub struct SimData {
    pub columns: HashMap<String, usize>,
    pub rows: HashMap<i64, Vec<f64>>,
}

impl SimData {
    pub fn get(&self, tenth: i64, column: &str) -> Option<f64> {
        let c = *self.columns.get(column)?;
        self.rows.get(&tenth).and_then(|r| r.get(c).copied())
    }
}

/// Reads `case_NN/Atmos_NN_sim_MM.csv`, keeping rows whose time (rounded to 1 ms) is a
/// multiple of 0.1 s.
pub fn read_sim(dir: &std::path::Path, case: u32, sim: u32) -> SimData {
    let path = dir.join(format!("case_{case:02}/Atmos_{case:02}_sim_{sim:02}.csv"));
    let mut reader = match csv::ReaderBuilder::new().flexible(true).from_path(&path) {
        Ok(r) => r,
        Err(e) => panic!("cannot read {}: {e}", path.display()),
    };
    let mut columns = HashMap::new();
    if let Ok(h) = reader.headers() {
        for (i, name) in h.iter().enumerate() {
            // The first occurrence wins (SIM 5 repeats feVelocity_ft_s_Z at the end).
            columns.entry(name.trim().to_string()).or_insert(i);
        }
    }
    let mut rows = HashMap::new();
    for rec in reader.records().flatten() {
        let vals: Vec<f64> = rec
            .iter()
            .map(|s| s.trim().parse::<f64>().unwrap_or(f64::NAN))
            .collect();
        let Some(t) = vals.first().copied() else {
            continue;
        };
        let ms = (t * 1000.0).round() as i64;
        if ms % 100 == 0 {
            rows.insert(ms / 100, vals);
        }
    }
    SimData { columns, rows }
}
