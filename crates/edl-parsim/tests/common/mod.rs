//! Helpers of ParSim's integration tests: the repository root and its example cases.

use std::path::{Path, PathBuf};

use edl_parsim::ParSimCase;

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
