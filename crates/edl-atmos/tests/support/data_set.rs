//! Where a reference test finds its data set, and what it does when the data set is missing.
//!
//! Reference tests read published data (the US76 tables, NASA's check-case CSVs) from a folder
//! named by an environment variable; the data are never copied into the repository. A
//! reference test must never pass silently without its data: locally a missing data set skips
//! the test with a line on stderr naming the test and the variable (shown without
//! `--nocapture`); when `CI` is set (to anything but "", "0" or "false") it fails the test.
//! Shared by the reference tests of edl-atmos and (through `#[path]`) of edl-tumsim.

#![allow(dead_code)]

use std::io::Write as _;
use std::path::PathBuf;

/// True when the `CI` environment variable is set to anything but "", "0" or "false".
pub fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| {
        let v = v.trim();
        !(v.is_empty() || v == "0" || v.eq_ignore_ascii_case("false"))
    })
}

/// Why the data set named by `var` is unusable, or its folder.
pub fn locate(var: &str) -> Result<PathBuf, String> {
    match std::env::var_os(var) {
        None => Err(format!("{var} is not set")),
        Some(v) if v.is_empty() => Err(format!("{var} is empty")),
        Some(v) => {
            let dir = PathBuf::from(v);
            if dir.is_dir() {
                Ok(dir)
            } else {
                Err(format!("{var} = {} is not a directory", dir.display()))
            }
        }
    }
}

/// The folder of the data set named by `var` for the test `test`, or `None` after printing
/// that the test is skipped. Panics (fails the test) when the data set is missing and `CI`
/// is set.
pub fn data_set(var: &str, test: &str) -> Option<PathBuf> {
    match locate(var) {
        Ok(dir) => Some(dir),
        Err(why) => {
            assert!(
                !ci(),
                "{test}: {why}, and CI is set: a reference test must not pass without its data"
            );
            // Written to the stderr handle, not with eprintln!: the test harness captures the
            // print macros of passing tests, and a skip must show without --nocapture. One
            // write, so that the line is not interleaved with the harness's output.
            let line = format!("SKIPPED {test}: {why} (set {var} to run this reference test)\n");
            let _ = std::io::stderr().write_all(line.as_bytes());
            None
        }
    }
}
