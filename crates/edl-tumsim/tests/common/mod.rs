//! Helpers shared by the integration tests: locating files and the NESC data set.
#![allow(dead_code)]

use std::path::PathBuf;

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

/// `EDL_NESC_DIR` for the test `test`: `None` after printing that the test is skipped, a
/// failure (panic) when `CI` is set (`edl_validation::data_set::for_test`).
pub fn nesc_dir(test: &str) -> Option<PathBuf> {
    edl_validation::data_set::for_test(edl_validation::data_set::NESC_VAR, test)
}
