//! Helpers of the `edl` binary's end-to-end tests: run the binary, its exit code, the
//! examples' folder and a fresh temporary folder.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `edl` binary with `args`.
pub fn edl(args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_edl")).args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot start edl: {e}"),
    }
}

/// The exit code (-1 when ended by a signal).
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// The repository's `examples/` folder.
pub fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// An empty temporary folder `<prefix>-<pid>-<name>` (removed first if it exists).
pub fn temp(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
