//! Running `edl` on one file under a wall-clock timeout and an address-space limit, and
//! classifying what it did against the contract of DESIGN.md §5: a rejection is exit 2 with
//! `FILE:LINE:COL`; an accepted file runs to exit 0 with finite outputs, or fails at run time
//! with exit 1 and a message; anything else (panic, signal, timeout, non-finite output, a
//! rejection by `run` of what `check` accepted, another exit code) is a violation.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use serde_json::Value;

/// How a subprocess is bounded.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Wall-clock time after which it is killed and called a hang.
    pub timeout: Duration,
    /// `prlimit --as` in bytes, when `prlimit` is available.
    pub memory_bytes: Option<u64>,
}

/// How a subprocess ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Exited with this code.
    Exited(i32),
    /// Killed by this signal (not by us).
    Signal(i32),
    /// Killed by us after the timeout.
    TimedOut,
}

/// A finished subprocess.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Its standard output (at most 64 KiB).
    pub stdout: String,
    /// Its standard error (at most 64 KiB).
    pub stderr: String,
}

const CAPTURE_BYTES: u64 = 64 * 1024;

fn read_capped(path: &Path) -> String {
    let mut buf = Vec::new();
    if let Ok(f) = File::open(path) {
        let _ = f.take(CAPTURE_BYTES).read_to_end(&mut buf);
    }
    String::from_utf8_lossy(&buf).into_owned()
}

/// Runs `program args` in `cwd` under `limits`; standard output and error go to files in
/// `cwd` (`.fuzz-stdout`, `.fuzz-stderr`).
pub fn run(program: &Path, args: &[&str], cwd: &Path, limits: &Limits) -> Result<Outcome> {
    let out_path = cwd.join(".fuzz-stdout");
    let err_path = cwd.join(".fuzz-stderr");
    let stdout = File::create(&out_path).context("creating the stdout file")?;
    let stderr = File::create(&err_path).context("creating the stderr file")?;
    let mut cmd = match limits.memory_bytes {
        Some(bytes) => {
            let mut c = Command::new("prlimit");
            c.arg(format!("--as={bytes}")).arg("--").arg(program);
            c
        }
        None => Command::new(program),
    };
    cmd.args(args)
        .current_dir(cwd)
        .env("RUST_BACKTRACE", "0")
        .env_remove("CLICOLOR_FORCE")
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr);
    let mut child = cmd
        .spawn()
        .with_context(|| format!("starting {}", program.display()))?;
    let deadline = Instant::now() + limits.timeout;
    let mut pause = Duration::from_millis(1);
    let status = loop {
        if let Some(s) = child.try_wait().context("waiting for edl")? {
            break match (s.code(), s.signal()) {
                (Some(c), _) => Status::Exited(c),
                (None, Some(sig)) => Status::Signal(sig),
                (None, None) => Status::Signal(0),
            };
        }
        if Instant::now() >= deadline {
            // prlimit execs the program, so this kills edl itself.
            let _ = child.kill();
            let _ = child.wait();
            break Status::TimedOut;
        }
        std::thread::sleep(pause);
        pause = (pause * 2).min(Duration::from_millis(10));
    };
    Ok(Outcome {
        status,
        stdout: read_capped(&out_path),
        stderr: read_capped(&err_path),
    })
}

/// Whether `prlimit` can run a program here.
pub fn prlimit_available() -> bool {
    Command::new("prlimit")
        .args(["--as=1073741824", "--", "true"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The outcome class of a mutant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// Exit 2 with `FILE:LINE:COL`.
    Rejected,
    /// Exit 0, every output finite.
    RanClean,
    /// Accepted by `check`, then exit 1 with a message (a run-time outcome).
    RunFailed,
    /// Exit 0 with a JSON `null` where the unmutated run has a number (for review).
    NullOutput,
    /// Exit 2 without a location.
    RejectedWithoutLocation,
    /// A panic.
    Panic,
    /// Killed by a signal (an abort on allocation failure, the kernel's OOM killer).
    Abort,
    /// Still running at the timeout.
    Hang,
    /// Exit 0 with a non-finite number in an output.
    NonFinite,
    /// `check` accepted it and `run`/`study` rejected it as input (exit 2).
    CheckRunDisagree,
    /// `check` accepted a number replaced by NaN or ±inf (every number has a finite range),
    /// and the run showed nothing worse.
    AcceptedNonFinite,
    /// Any other exit (`check` exiting 1, exit 1 without a message, another code).
    UnexpectedExit,
}

impl Class {
    /// Every class, in report order.
    pub const ALL: [Class; 12] = [
        Class::Rejected,
        Class::RanClean,
        Class::RunFailed,
        Class::NullOutput,
        Class::RejectedWithoutLocation,
        Class::Panic,
        Class::Abort,
        Class::Hang,
        Class::NonFinite,
        Class::CheckRunDisagree,
        Class::AcceptedNonFinite,
        Class::UnexpectedExit,
    ];

    /// Whether it breaks the contract.
    pub fn is_violation(self) -> bool {
        !matches!(
            self,
            Class::Rejected | Class::RanClean | Class::RunFailed | Class::NullOutput
        )
    }

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Class::Rejected => "rejected (file:line:col)",
            Class::RanClean => "ran clean",
            Class::RunFailed => "run failed (exit 1)",
            Class::NullOutput => "ran, null where a number was",
            Class::RejectedWithoutLocation => "rejected WITHOUT line:col",
            Class::Panic => "PANIC",
            Class::Abort => "ABORT/signal",
            Class::Hang => "HANG (timeout)",
            Class::NonFinite => "NON-FINITE output",
            Class::CheckRunDisagree => "check ok, run exit 2",
            Class::AcceptedNonFinite => "check accepted NaN/inf",
            Class::UnexpectedExit => "unexpected exit",
        }
    }

    /// A short tag for finding directory names.
    pub fn tag(self) -> &'static str {
        match self {
            Class::Rejected => "rejected",
            Class::RanClean => "clean",
            Class::RunFailed => "run-failed",
            Class::NullOutput => "null",
            Class::RejectedWithoutLocation => "no-location",
            Class::Panic => "panic",
            Class::Abort => "abort",
            Class::Hang => "hang",
            Class::NonFinite => "non-finite",
            Class::CheckRunDisagree => "check-run",
            Class::AcceptedNonFinite => "accepted-non-finite",
            Class::UnexpectedExit => "unexpected-exit",
        }
    }
}

fn is_panic(o: &Outcome) -> bool {
    o.stderr.contains("panicked") || o.status == Status::Exited(101)
}

/// Whether `stderr` names `file` with a line and column: `file:LINE:COL`.
pub fn has_location(stderr: &str, file: &str) -> bool {
    stderr.match_indices(file).any(|(i, _)| {
        let rest = &stderr[i + file.len()..];
        let mut parts = rest.splitn(3, ':');
        let _ = parts.next(); // empty: rest starts with ':'
        let line = parts.next().unwrap_or("");
        let col: String = parts
            .next()
            .unwrap_or("")
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        rest.starts_with(':')
            && !line.is_empty()
            && line.chars().all(|c| c.is_ascii_digit())
            && !col.is_empty()
    })
}

/// Whether `stderr` names `file` with a line: `file:LINE` (a data file's content).
pub fn has_line(stderr: &str, file: &str) -> bool {
    stderr.match_indices(file).any(|(i, _)| {
        let rest = &stderr[i + file.len()..];
        rest.strip_prefix(':')
            .is_some_and(|r| r.starts_with(|c: char| c.is_ascii_digit()) && !r.starts_with('0'))
    })
}

/// The class of `check`'s outcome on `file`, or `None` when it accepted the file.
pub fn classify_check(o: &Outcome, file: &str) -> Option<Class> {
    Some(match o.status {
        Status::TimedOut => Class::Hang,
        _ if is_panic(o) => Class::Panic,
        Status::Signal(_) => Class::Abort,
        Status::Exited(0) => return None,
        Status::Exited(2) if has_location(&o.stderr, file) => Class::Rejected,
        Status::Exited(2) => Class::RejectedWithoutLocation,
        Status::Exited(_) => Class::UnexpectedExit,
    })
}

/// The class of `run`'s (or `study`'s) outcome after `check` accepted the file; `scanned` is
/// what [`scan_outputs`] found (and the printed report's non-finite words).
pub fn classify_run(o: &Outcome, scanned: &Scanned) -> Class {
    match o.status {
        Status::TimedOut => Class::Hang,
        _ if is_panic(o) => Class::Panic,
        Status::Signal(_) => Class::Abort,
        Status::Exited(0) if !scanned.non_finite.is_empty() => Class::NonFinite,
        Status::Exited(0) if !scanned.nulls.is_empty() => Class::NullOutput,
        Status::Exited(0) => Class::RanClean,
        Status::Exited(1) if !o.stderr.trim().is_empty() => Class::RunFailed,
        Status::Exited(2) => Class::CheckRunDisagree,
        Status::Exited(_) => Class::UnexpectedExit,
    }
}

/// The first meaningful line of an error output: the panic message for a panic, else the first
/// message without miette's decoration (its wrapped continuation lines joined).
pub fn first_line(stderr: &str) -> String {
    let lines: Vec<&str> = stderr.lines().collect();
    if let Some(i) = lines.iter().position(|l| l.contains("panicked at")) {
        let msg = lines.get(i + 1).map_or("", |l| l.trim());
        return format!("panicked: {msg}");
    }
    let strip = |l: &str| {
        l.trim_start_matches(|c: char| c.is_whitespace() || "×│╭─[]".contains(c))
            .trim()
            .to_string()
    };
    let Some(first) = lines.iter().position(|l| !strip(l).is_empty()) else {
        return String::new();
    };
    let mut out = strip(lines[first]);
    for l in &lines[first + 1..] {
        let continued = l.trim_start().starts_with('│') && !strip(l).is_empty();
        if !continued {
            break;
        }
        out.push(' ');
        out.push_str(&strip(l));
    }
    out
}

/// A JSON path with array indices removed (`stages[].peak_force.force_N`), for comparing the
/// keys of a mutant's outputs with those of the unmutated run.
fn json_numbers(v: &Value, path: &str, numeric: &mut BTreeSet<String>, nulls: &mut Vec<String>) {
    match v {
        Value::Number(_) => {
            numeric.insert(path.to_string());
        }
        Value::Null => nulls.push(path.to_string()),
        Value::Array(a) => {
            for x in a {
                json_numbers(x, &format!("{path}[]"), numeric, nulls);
            }
        }
        Value::Object(m) => {
            for (k, x) in m {
                json_numbers(x, &format!("{path}.{k}"), numeric, nulls);
            }
        }
        Value::String(s) => {
            if spells_non_finite(s) {
                nulls.push(format!("{path} = \"{s}\""));
            }
        }
        Value::Bool(_) => {}
    }
}

/// A string that spells a non-finite float (`inf`, `-Infinity`, `NaN`, ...), as a writer that
/// formats a float into text makes it. Not a digit string whose exponent overflows: a hash such
/// as `0477680e18267225` parses as infinity but is no number.
fn spells_non_finite(s: &str) -> bool {
    let word = s.trim().trim_start_matches(['+', '-']).to_ascii_lowercase();
    matches!(word.as_str(), "inf" | "infinity" | "nan")
}

fn files_under(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        let mut paths: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths {
            if p.is_dir() {
                files_under(&p, out);
            } else {
                out.push(p);
            }
        }
    }
}

/// The numeric JSON paths of the outputs under `dir`, as `file:path` (the unmutated run's keys).
pub fn numeric_json_keys(dir: &Path) -> BTreeSet<String> {
    let mut files = Vec::new();
    files_under(dir, &mut files);
    let mut keys = BTreeSet::new();
    for f in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "json"))
    {
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if let Ok(v) = std::fs::read_to_string(f)
            .map_err(anyhow::Error::from)
            .and_then(|t| serde_json::from_str::<Value>(&t).map_err(Into::into))
        {
            let mut numeric = BTreeSet::new();
            json_numbers(&v, "", &mut numeric, &mut Vec::new());
            keys.extend(numeric.into_iter().map(|p| format!("{name}:{p}")));
        }
    }
    keys
}

const MAX_PROBLEMS_PER_FILE: usize = 5;

/// What [`scan_outputs`] found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Scanned {
    /// Certain non-finite numbers: CSV cells that parse as a non-finite number, JSON that does
    /// not parse (a bare `NaN`), a JSON string "inf"/"NaN", `NaN`/`inf` words in Markdown or in
    /// the printed report.
    pub non_finite: Vec<String>,
    /// JSON `null`s where the unmutated run has a number: serde's rendering of a non-finite
    /// float, or a legitimately absent optional value (a canopy that never opened); listed for
    /// review, not a violation by themselves.
    pub nulls: Vec<String>,
}

/// Lines of `text` holding the word `NaN`, `nan`, `inf`, `Infinity` or `infinity`.
pub fn non_finite_words(text: &str) -> Vec<String> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| {
            line.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .any(|w| matches!(w, "NaN" | "nan" | "inf" | "Infinity" | "infinity"))
        })
        .map(|(n, line)| format!("line {}: {}", n + 1, line.trim()))
        .collect()
}

fn capped(rel: &str, found: Vec<String>, out: &mut Vec<String>) {
    let total = found.len();
    for p in found.into_iter().take(MAX_PROBLEMS_PER_FILE) {
        out.push(format!("{rel}: {p}"));
    }
    if total > MAX_PROBLEMS_PER_FILE {
        out.push(format!("{rel}: ... {} more", total - MAX_PROBLEMS_PER_FILE));
    }
}

/// Scans the outputs under `dir` (see [`Scanned`]); `numeric` are the numeric JSON keys of the
/// unmutated run ([`numeric_json_keys`]). A `null` whose key is `optional` (the input field the
/// mutant dropped) is not listed.
pub fn scan_outputs(dir: &Path, numeric: &BTreeSet<String>, optional: Option<&str>) -> Scanned {
    let mut files = Vec::new();
    files_under(dir, &mut files);
    let mut out = Scanned::default();
    for f in files {
        let rel = f.strip_prefix(dir).unwrap_or(&f).display().to_string();
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let ext = f
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut found = Vec::new();
        let mut nulls = Vec::new();
        match ext.as_str() {
            "csv" => scan_csv(&f, &mut found),
            "json" => match std::fs::read_to_string(&f) {
                Ok(t) => match serde_json::from_str::<Value>(&t) {
                    Ok(v) => {
                        let mut all = Vec::new();
                        json_numbers(&v, "", &mut BTreeSet::new(), &mut all);
                        for p in all {
                            if p.contains(" = ") {
                                found.push(format!("non-finite string at {p}"));
                                continue;
                            }
                            let leaf = p.rsplit('.').next().unwrap_or(&p);
                            let exempt = optional.is_some_and(|o| o == leaf);
                            if !exempt && numeric.contains(&format!("{name}:{p}")) {
                                nulls.push(format!("null at {p}"));
                            }
                        }
                    }
                    Err(e) => found.push(format!("invalid JSON: {e}")),
                },
                Err(e) => found.push(format!("unreadable: {e}")),
            },
            "md" => found = non_finite_words(&std::fs::read_to_string(&f).unwrap_or_default()),
            _ => {}
        }
        capped(&rel, found, &mut out.non_finite);
        capped(&rel, nulls, &mut out.nulls);
    }
    out
}

fn scan_csv(path: &Path, found: &mut Vec<String>) {
    let reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .has_headers(true)
        .from_path(path);
    let mut reader = match reader {
        Ok(r) => r,
        Err(e) => {
            found.push(format!("unreadable: {e}"));
            return;
        }
    };
    let headers: Vec<String> = reader
        .headers()
        .map(|h| h.iter().map(str::to_string).collect())
        .unwrap_or_default();
    for (row, record) in reader.records().enumerate() {
        let Ok(record) = record else {
            found.push(format!("row {}: malformed", row + 1));
            continue;
        };
        for (col, cell) in record.iter().enumerate() {
            let cell = cell.trim();
            if cell.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
                let column = headers.get(col).map_or("?", String::as_str);
                found.push(format!("row {} column `{column}` = {cell}", row + 1));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(status: Status, stderr: &str) -> Outcome {
        Outcome {
            status,
            stdout: String::new(),
            stderr: stderr.into(),
        }
    }

    #[test]
    fn locations_are_recognised_after_the_file_name() {
        assert!(has_location("  × a.ron:23:31: field `x`", "a.ron"));
        assert!(has_location("╭─[a.ron:1:1]", "a.ron"));
        assert!(!has_location("a.ron: error", "a.ron"));
        assert!(!has_location("a.ron:12: error", "a.ron"));
        assert!(!has_location("b.ron:1:2", "a.ron"));
        assert!(!has_location("a.ron:x:2", "a.ron"));
    }

    #[test]
    fn check_outcomes_are_classified() {
        let c = |s, e| classify_check(&outcome(s, e), "f.ron");
        assert_eq!(c(Status::Exited(0), ""), None);
        assert_eq!(
            c(Status::Exited(2), "× f.ron:3:4: bad"),
            Some(Class::Rejected)
        );
        assert_eq!(
            c(Status::Exited(2), "× bad"),
            Some(Class::RejectedWithoutLocation)
        );
        assert_eq!(
            c(Status::Exited(101), "thread 'main' panicked at x"),
            Some(Class::Panic)
        );
        assert_eq!(
            c(Status::Signal(6), "memory allocation failed"),
            Some(Class::Abort)
        );
        assert_eq!(c(Status::TimedOut, ""), Some(Class::Hang));
        assert_eq!(c(Status::Exited(1), "× io"), Some(Class::UnexpectedExit));
        for class in [
            Class::Rejected,
            Class::RanClean,
            Class::RunFailed,
            Class::NullOutput,
        ] {
            assert!(!class.is_violation());
        }
        assert_eq!(Class::ALL.iter().filter(|c| c.is_violation()).count(), 8);
    }

    #[test]
    fn run_outcomes_are_classified() {
        let none = Scanned::default();
        let bad = Scanned {
            non_finite: vec!["x".into()],
            nulls: vec!["y".into()],
        };
        let null = Scanned {
            non_finite: vec![],
            nulls: vec!["y".into()],
        };
        let r = |s, e, p: &Scanned| classify_run(&outcome(s, e), p);
        assert_eq!(r(Status::Exited(0), "", &none), Class::RanClean);
        assert_eq!(r(Status::Exited(0), "", &bad), Class::NonFinite);
        assert_eq!(r(Status::Exited(0), "", &null), Class::NullOutput);
        assert_eq!(
            r(Status::Exited(1), "× no landing", &none),
            Class::RunFailed
        );
        assert_eq!(r(Status::Exited(1), "  ", &none), Class::UnexpectedExit);
        assert_eq!(
            r(Status::Exited(2), "× a.ron:1:1", &none),
            Class::CheckRunDisagree
        );
        assert_eq!(r(Status::Signal(9), "", &none), Class::Abort);
        assert_eq!(r(Status::TimedOut, "", &none), Class::Hang);
    }

    #[test]
    fn first_lines_drop_decoration_and_find_panic_messages() {
        assert_eq!(
            first_line("\n  × a.ron:1:2: bad\n  │ value\n\n  more"),
            "a.ron:1:2: bad value"
        );
        assert_eq!(first_line(""), "");
        assert_eq!(
            first_line("\nthread 'main' (1) panicked at src/x.rs:1:2:\ncapacity overflow\n"),
            "panicked: capacity overflow"
        );
    }

    #[test]
    fn outputs_with_non_finite_numbers_are_found() -> Result<()> {
        let dir = std::env::temp_dir().join(format!("edl-fuzz-scan-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        std::fs::write(
            dir.join("summary.json"),
            r#"{"a": 1.5, "b": [{"c": 2}], "d": null}"#,
        )?;
        let numeric = numeric_json_keys(&dir);
        assert_eq!(
            numeric.iter().cloned().collect::<Vec<_>>(),
            ["summary.json:.a", "summary.json:.b[].c"]
        );
        assert_eq!(scan_outputs(&dir, &numeric, None), Scanned::default());

        // A null where the unmutated run has a number; `d` was null there too.
        std::fs::write(
            dir.join("summary.json"),
            r#"{"a": null, "b": [{"c": 2}], "d": null}"#,
        )?;
        std::fs::write(
            dir.join("t.csv"),
            "# c\nx,y,name\n1,2,ok\n3,inf,ok\nNaN,4,failed\n",
        )?;
        std::fs::write(
            dir.join("summary.md"),
            "peak inf kN, infeasible\nall fine\n",
        )?;
        let found = scan_outputs(&dir, &numeric, None);
        assert_eq!(
            found.non_finite,
            [
                "summary.md: line 1: peak inf kN, infeasible",
                "t.csv: row 2 column `y` = inf",
                "t.csv: row 3 column `x` = NaN",
            ]
        );
        assert_eq!(found.nulls, ["summary.json: null at .a"]);
        // The key of a dropped input field may be null.
        assert!(scan_outputs(&dir, &numeric, Some("a")).nulls.is_empty());
        std::fs::write(dir.join("summary.json"), r#"{"a": NaN}"#)?;
        let found = scan_outputs(&dir, &numeric, None);
        assert!(found.non_finite[0].starts_with("summary.json: invalid JSON"));
        std::fs::write(dir.join("summary.json"), r#"{"a": "-inf"}"#)?;
        let found = scan_outputs(&dir, &numeric, None);
        assert_eq!(
            found.non_finite[0],
            "summary.json: non-finite string at .a = \"-inf\""
        );
        // A hash whose digits happen to read as an overflowing float is not a number.
        std::fs::write(
            dir.join("summary.json"),
            r#"{"a": 1.0, "h": "0477680e18267225"}"#,
        )?;
        let found = scan_outputs(&dir, &numeric, None);
        assert!(
            !found
                .non_finite
                .iter()
                .any(|p| p.starts_with("summary.json")),
            "{:?}",
            found.non_finite
        );
        assert_eq!(
            non_finite_words("a\nspeed inf m/s\nNaNx"),
            ["line 2: speed inf m/s"]
        );
        std::fs::remove_dir_all(&dir)?;
        Ok(())
    }
}
