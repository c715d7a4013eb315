//! Where a reference data set is found, and what happens when it is missing.
//!
//! Reference data (the US76 tables, NASA's check-case CSVs) are read from a folder named by an
//! environment variable ([`US76_VAR`], [`NESC_VAR`]); they are never copied into the
//! repository. A comparison must never pass silently without its data: locally a missing data
//! set is SKIPPED (and said so), and when `CI` is set to anything but "", "0" or "false" it is
//! a failure ([`ci`]). `cargo xtask validate` turns a missing data set into SKIPPED or FAIL
//! rows; a test calls [`for_test`], which prints the skip or fails the test.

use std::io::Write as _;
use std::path::PathBuf;

/// The variable naming the folder of the US76 tables (`reference_table.csv`,
/// `published_levels.csv`).
pub const US76_VAR: &str = "EDL_US76_DIR";

/// The variable naming the folder of NASA's check-case CSVs (`case_NN/Atmos_NN_sim_MM.csv`).
pub const NESC_VAR: &str = "EDL_NESC_DIR";

/// True when the `CI` environment variable is set to anything but "", "0" or "false": a
/// missing reference data set is then a failure, never a skip.
pub fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| is_ci_value(&v))
}

/// Whether a value of `CI` means "running under CI".
pub fn is_ci_value(v: &str) -> bool {
    let v = v.trim();
    !(v.is_empty() || v == "0" || v.eq_ignore_ascii_case("false"))
}

/// The folder named by `var`, or why it is unusable (unset, empty, not a directory).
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

/// For a `#[test]` function: the folder of the data set named by `var`, or `None` after
/// writing to stderr that the test `test` is skipped. Panics, failing the test, when the data
/// set is missing and [`ci`] is true.
pub fn for_test(var: &str, test: &str) -> Option<PathBuf> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ci_values() {
        assert!(is_ci_value("1"));
        assert!(is_ci_value("true"));
        assert!(!is_ci_value(""));
        assert!(!is_ci_value(" 0 "));
        assert!(!is_ci_value("FALSE"));
    }

    /// The lookup tells unset, empty and non-directory apart (cargo sets `CARGO_MANIFEST_DIR`
    /// and `CARGO_PKG_NAME` for the test process).
    #[test]
    fn lookup() {
        assert_eq!(
            locate("EDL_TEST_VARIABLE_THAT_IS_NEVER_SET"),
            Err("EDL_TEST_VARIABLE_THAT_IS_NEVER_SET is not set".to_string())
        );
        assert!(locate("CARGO_MANIFEST_DIR").is_ok_and(|d| d.join("Cargo.toml").is_file()));
        let not_dir = locate("CARGO_PKG_NAME");
        assert!(
            not_dir
                .as_ref()
                .is_err_and(|e| e == "CARGO_PKG_NAME = edl-validation is not a directory"),
            "{not_dir:?}"
        );
    }
}
