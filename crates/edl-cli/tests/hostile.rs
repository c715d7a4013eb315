//! Hostile input to the `edl` binary: one regression test per example of issue 11 on the study,
//! merge, output and CLI side. Each mutates a temporary copy of an example (or a small study
//! made from one) and asserts the contract: exit code 2 with file:line:col, field and range for
//! a rejection; merge refusing tampered shards; no stale or temporary files; a quiet end on a
//! closed pipe.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

mod common;
use common::{code, edl, examples};

/// stderr with miette's line wrapping undone (it wraps at spaces, continuing with `  │ `).
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).replace("\n  │ ", " ")
}

/// A fresh folder holding a copy of the α = 0 case (the studies refer to it by a relative path).
fn temp(name: &str) -> PathBuf {
    let dir = common::temp("edl-hostile", name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        examples().join("stratos3_alpha0.ron"),
        dir.join("stratos3_alpha0.ron"),
    )
    .unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap_or_default()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `line:col` (1-based) of the first `needle` in `text` at or after the first `after`.
fn loc(text: &str, after: &str, needle: &str) -> String {
    let from = text.find(after).unwrap_or_else(|| panic!("no `{after}`"));
    let at = from
        + text[from..]
            .find(needle)
            .unwrap_or_else(|| panic!("no `{needle}`"));
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = at - before.rfind('\n').map_or(0, |n| n + 1) + 1;
    format!("{line}:{col}")
}

/// A copy of example `name` with `from` replaced by `to`, in `dir`; returns its path and text.
fn mutated(dir: &Path, name: &str, from: &str, to: &str) -> (PathBuf, String) {
    let text = read(&examples().join(name));
    assert!(text.contains(from), "{name} no longer contains `{from}`");
    let text = text.replacen(from, to, 1);
    let path = dir.join(format!("mutated_{name}"));
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

/// Asserts a rejection by `edl check` and by `edl study` alike: exit 2, the file, line and
/// column, the field and the given message parts; `edl study` writes nothing.
fn rejected_by_check_and_study(path: &Path, at: &str, field: &str, parts: &[&str]) {
    let out = path.with_extension("out");
    for args in [
        vec!["check", s(path)],
        vec!["study", s(path), "--out", s(&out), "--runs", "0..1"],
    ] {
        let o = edl(&args);
        let e = stderr(&o);
        assert_eq!(code(&o), 2, "{args:?}: {e}");
        assert!(e.contains(&format!("{}:{at}", path.display())), "{at}: {e}");
        assert!(e.contains(field), "{field}: {e}");
        for part in parts {
            assert!(e.contains(part), "`{part}` missing: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        assert!(!out.exists(), "a rejected study must write nothing");
    }
}

#[test]
fn grid_and_monte_carlo_sizes_are_checked_before_allocating() {
    let dir = temp("sizes");
    for count in ["18446744073709551615", "10000000000"] {
        let (path, text) = mutated(
            &dir,
            "stratos3_grid.ron",
            "count: 4)",
            &format!("count: {count})"),
        );
        rejected_by_check_and_study(
            &path,
            &loc(&text, "Linspace", "count"),
            "method.axes[0].values.count",
            &["must lie in [1, 1e6]"],
        );
    }
    // Four axes of 1000 points each: every count within budget, their product (1e12) not.
    let text = read(&examples().join("stratos3_grid.ron"));
    let axes_start = text.find("method: Grid(axes: [").unwrap();
    let close = "\n    ]),";
    let axes_end = text[axes_start..].find(close).unwrap() + axes_start + close.len();
    let axis = |p: &str| {
        format!("(parameter: \"{p}\", values: Linspace(start: 0.1, end: 0.4, count: 1000)),")
    };
    let big = format!(
        "method: Grid(axes: [{}{}{}{}]),",
        axis("stages[name=drogue].area_m2"),
        axis("stages[name=main].area_m2"),
        axis("stages[name=drogue].cd0"),
        axis("stages[name=main].cd0")
    );
    let text = format!("{}{big}{}", &text[..axes_start], &text[axes_end..]);
    let path = dir.join("product.ron");
    std::fs::write(&path, &text).unwrap();
    rejected_by_check_and_study(
        &path,
        &loc(&text, "method", "axes"),
        "method.axes",
        &["1000 × 1000 × 1000 × 1000", "1e6"],
    );
    let (path, text) = mutated(
        &dir,
        "stratos3_montecarlo.ron",
        "runs: 10000,",
        "runs: 100000000,",
    );
    rejected_by_check_and_study(
        &path,
        &loc(&text, "method", "runs"),
        "method.runs",
        &["1e8 must lie in [1, 1e6]"],
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// One mutation of an example: (example, from, to, locate after, locate needle, field,
/// message parts).
type Mutation = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static [&'static str],
);

#[test]
fn check_covers_the_study_with_locations() {
    let dir = temp("check");
    let cases: [Mutation; 8] = [
        (
            "stratos3_grid.ron",
            "Linspace(start: 0.1,",
            "Linspace(start: inf,",
            "Linspace",
            "start",
            "method.axes[0].values.start",
            &["inf is not a finite number"],
        ),
        (
            "stratos3_montecarlo.ron",
            "Uniform(low: -0.10, high: 0.10)",
            "Uniform(low: -0.10, high: 1e308)",
            "Uniform",
            "high",
            "method.dispersions[0].distribution.high",
            &["1e308 must lie in [-1e100, 1e100]"],
        ),
        (
            "stratos3_montecarlo.ron",
            "Normal(std: 2000.0)",
            "Normal(std: 1e99)",
            "\"initial.altitude_m\", mode",
            "distribution",
            "method.dispersions[8].distribution",
            &["a draw can give `initial.altitude_m` the value"],
        ),
        (
            "stratos3_montecarlo.ron",
            "AtMost(metric: \"landing.speed_m_s\"",
            "AtMost(metric: \"landing.speeed_m_s\"",
            "constraints",
            "\"landing.speeed_m_s\"",
            "constraints[1].metric",
            &["unknown metric `landing.speeed_m_s`", "landing.speed_m_s"],
        ),
        (
            "stratos3_grid.ron",
            "Minimize(\"landing.speed_m_s\")",
            "Minimize(\"landing.sped_m_s\")",
            "objective",
            "\"landing.sped_m_s\"",
            "objective",
            &["unknown metric"],
        ),
        (
            "stratos3_montecarlo.ron",
            "[[1.0, -0.5], [-0.5, 1.0]]",
            "[[1.0, -0.5], [-0.4, 1.0]]",
            "correlation",
            "matrix",
            "method.correlation.matrix",
            &["not symmetric"],
        ),
        (
            "stratos3_montecarlo.ron",
            "parameters: [\"initial.altitude_m\", \"initial.speed_m_s\"]",
            "parameters: [\"initial.altitude_m\", \"initial.speeed_m_s\"]",
            "correlation",
            "\"initial.speeed_m_s\"",
            "method.correlation.parameters[1]",
            &["not one of the dispersed parameters"],
        ),
        (
            "stratos3_grid.ron",
            "File(\"stratos3_alpha0.ron\")",
            "File(\".\")",
            "base",
            "\".\"",
            "base",
            &["is a directory, not a case file"],
        ),
    ];
    for (example, from, to, after, needle, field, parts) in cases {
        let (path, text) = mutated(&dir, example, from, to);
        rejected_by_check_and_study(&path, &loc(&text, after, needle), field, parts);
    }
    // Key metrics, and a Monte Carlo without dispersions.
    let (path, text) = mutated(
        &dir,
        "stratos3_grid.ron",
        "\"landing.range_m\",\n",
        "\"landing.rnage_m\",\n",
    );
    rejected_by_check_and_study(
        &path,
        &loc(&text, "key_metrics", "\"landing.rnage_m\""),
        "key_metrics[3]",
        &["unknown metric"],
    );
    let text = read(&examples().join("stratos3_montecarlo.ron"));
    let a = text.find("dispersions: [").unwrap();
    let b = text[a..].find("        ],\n").unwrap() + a + "        ],\n".len();
    let c = text.find("        correlation").unwrap();
    let d = text[c..].find("        )),\n").unwrap() + c + "        )),\n".len();
    assert!(b <= c);
    let text = format!("{}dispersions: [],\n{}", &text[..a], &text[d..]);
    let path = dir.join("none.ron");
    std::fs::write(&path, &text).unwrap();
    rejected_by_check_and_study(
        &path,
        &loc(&text, "method", "dispersions"),
        "method.dispersions",
        &["at least one parameter must be varied"],
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn arguments_out_of_range_name_themselves() {
    let dir = temp("args");
    let grid = examples().join("stratos3_grid.ron");
    let out = dir.join("out");
    for (args, parts) in [
        (
            vec!["study", s(&grid), "--out", s(&out), "--threads", "100000"],
            vec!["`--threads`", "100000 must lie in [1, 1024]"],
        ),
        (
            vec!["study", s(&grid), "--out", s(&out), "--threads", "0"],
            vec!["`--threads`", "[1, 1024]"],
        ),
        (
            vec!["study", s(&grid), "--out", s(&out), "--max-steps", "0"],
            vec!["`--max-steps`", "0 must lie in [1, 1e9] steps"],
        ),
        (
            vec![
                "run",
                s(&dir.join("stratos3_alpha0.ron")),
                "--out",
                s(&out),
                "--max-wall-time-s",
                "-1",
            ],
            vec!["`--max-wall-time-s`", "-1 must lie in [0.001, 86400] s"],
        ),
    ] {
        let o = edl(&args);
        let e = stderr(&o);
        assert_eq!(code(&o), 2, "{args:?}: {e}");
        for part in parts {
            assert!(e.contains(part), "`{part}` missing: {e}");
        }
        assert!(!e.contains(": `"), "an empty file name: {e}");
        assert!(!out.exists());
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// A 2 × 2 grid over the α = 0 case (4 runs) in `dir`.
fn small_grid(dir: &Path) -> PathBuf {
    let path = dir.join("grid.ron");
    std::fs::write(
        &path,
        "Study(\n    base: File(\"stratos3_alpha0.ron\"),\n    method: Grid(axes: [\n        \
         (parameter: \"stages[name=main].area_m2\", values: List([2.0, 3.0])),\n        \
         (parameter: \"stages[name=drogue].trigger.altitude_m\", values: List([3000.0, 4000.0])),\n    \
         ]),\n    constraints: [Envelopes],\n    objective: Some(Minimize(\"landing.speed_m_s\")),\n)\n",
    )
    .unwrap();
    path
}

/// A 4-run Monte Carlo over the α = 0 case with the given seed, in `dir`.
fn small_monte_carlo(dir: &Path, name: &str, seed: u64) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!(
            "Study(\n    base: File(\"stratos3_alpha0.ron\"),\n    method: MonteCarlo(runs: 4, seed: {seed}, dispersions: [\n        \
             (parameter: \"body.mass_kg\", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),\n    \
             ]),\n)\n"
        ),
    )
    .unwrap();
    path
}

fn run_ok(args: &[&str]) -> Output {
    let o = edl(args);
    assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
    o
}

fn shard(study: &Path, out: &Path, range: &str) {
    run_ok(&["study", s(study), "--out", s(out), "--runs", range]);
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Rewrites the checksum shard.json records for `file`, as a forger would.
fn forge_checksum(shard: &Path, file: &str) {
    let path = shard.join("shard.json");
    let mut info: serde_json::Value = serde_json::from_str(&read(&path)).unwrap();
    let bytes = std::fs::read(shard.join(file)).unwrap();
    info["files"][file] = serde_json::Value::String(edl_study::hash::fnv1a64_hex(&bytes));
    std::fs::write(&path, serde_json::to_string_pretty(&info).unwrap()).unwrap();
}

fn merge_fails(shards: &[&Path], out: &Path, part: &str) {
    let mut args = vec!["study", "merge"];
    args.extend(shards.iter().map(|p| s(p)));
    args.extend(["--out", s(out)]);
    let o = edl(&args);
    let e = stderr(&o);
    assert_eq!(code(&o), 2, "{e}");
    assert!(e.contains(part), "`{part}` missing: {e}");
}

/// Copies a shard directory.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

#[test]
fn merge_verifies_shard_content() {
    let dir = temp("merge");
    let study = small_monte_carlo(&dir, "mc.ron", 1);
    let other = small_monte_carlo(&dir, "mc_seed2.ron", 2);
    let (a, b, foreign) = (dir.join("a"), dir.join("b"), dir.join("foreign"));
    shard(&study, &a, "0..2");
    shard(&study, &b, "2..4");
    shard(&other, &foreign, "2..4");
    let good = dir.join("good");
    run_ok(&["study", "merge", s(&a), s(&b), "--out", s(&good)]);

    // A runs.csv copied from a study with another seed: the checksum, and with a forged
    // checksum the header's input_hash, give it away.
    let t = dir.join("t_foreign");
    copy_dir(&b, &t);
    std::fs::copy(foreign.join("runs.csv"), t.join("runs.csv")).unwrap();
    merge_fails(&[&a, &t], &dir.join("m"), "checksum");
    forge_checksum(&t, "runs.csv");
    merge_fails(&[&a, &t], &dir.join("m"), "comes from another study");

    // An edited value: caught by the checksum.
    let t = dir.join("t_edit");
    copy_dir(&b, &t);
    let runs = read(&t.join("runs.csv"));
    let row = runs.lines().nth(2).unwrap();
    let cells: Vec<&str> = row.split(',').collect();
    let edited = row.replacen(cells[1], "17.5", 1);
    std::fs::write(t.join("runs.csv"), runs.replacen(row, &edited, 1)).unwrap();
    merge_fails(&[&a, &t], &dir.join("m"), "checksum");

    // A NaN cell and an ok → failed edit: caught by the content checks even with a forged
    // checksum.
    let t = dir.join("t_nan");
    copy_dir(&b, &t);
    let nan_row = row.replacen(cells[2], "NaN", 1);
    std::fs::write(t.join("runs.csv"), runs.replacen(row, &nan_row, 1)).unwrap();
    forge_checksum(&t, "runs.csv");
    merge_fails(&[&a, &t], &dir.join("m"), "not a finite number");
    let t = dir.join("t_failed");
    copy_dir(&b, &t);
    let failed_row = row.replacen(",ok,", ",failed,", 1);
    assert_ne!(failed_row, row);
    std::fs::write(t.join("runs.csv"), runs.replacen(row, &failed_row, 1)).unwrap();
    forge_checksum(&t, "runs.csv");
    merge_fails(&[&a, &t], &dir.join("m"), "holds metric values");

    // --out naming an input shard, or a folder inside one, is refused and leaves it intact.
    let before = read(&a.join("runs.csv"));
    merge_fails(&[&a, &b], &a, "lies inside the input shard");
    merge_fails(&[&a, &b], &b.join("sub"), "lies inside the input shard");
    assert_eq!(read(&a.join("runs.csv")), before);
    assert!(!b.join("sub").exists());

    // The order the shards are named in does not matter, provenance included (shard b claims
    // another git revision: the merged outputs take the provenance of the shard of run 0).
    let info = read(&b.join("shard.json"));
    let rev: serde_json::Value = serde_json::from_str(&info).unwrap();
    let rev = rev["provenance"]["git_revision"]
        .as_str()
        .unwrap()
        .to_string();
    std::fs::write(
        b.join("shard.json"),
        info.replacen(
            &format!("\"git_revision\": \"{rev}\""),
            "\"git_revision\": \"0123456789ab\"",
            1,
        ),
    )
    .unwrap();
    let (ab, ba) = (dir.join("ab"), dir.join("ba"));
    run_ok(&["study", "merge", s(&a), s(&b), "--out", s(&ab)]);
    run_ok(&["study", "merge", s(&b), s(&a), "--out", s(&ba)]);
    assert_eq!(listing(&ab), listing(&ba));
    for name in listing(&ab) {
        assert_eq!(
            std::fs::read(ab.join(&name)).unwrap(),
            std::fs::read(ba.join(&name)).unwrap(),
            "{name} depends on the shard order"
        );
    }
    assert!(!read(&ab.join("summary.md")).contains("0123456789ab"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn outputs_hold_no_stale_or_temporary_files() {
    let dir = temp("stale");
    let grid = small_grid(&dir);
    let mc = small_monte_carlo(&dir, "mc.ron", 7);
    let out = dir.join("out");
    run_ok(&["study", s(&grid), "--out", s(&out)]);
    assert!(out.join("feasible.csv").is_file());
    // Leftovers of a killed run (dead pids): a staging directory and a partial file.
    std::fs::create_dir_all(dir.join(".out.edl-tmp-4000000000")).unwrap();
    std::fs::write(out.join(".runs.csv.tmp-4000000001"), "partial").unwrap();
    std::fs::write(out.join("notes.txt"), "the user's own file").unwrap();
    run_ok(&["study", s(&mc), "--out", s(&out)]);
    let names = listing(&out);
    assert!(!names.contains(&"feasible.csv".to_string()), "{names:?}");
    assert!(!names.iter().any(|n| n.contains(".tmp-")), "{names:?}");
    assert!(names.contains(&"notes.txt".to_string()), "{names:?}");
    assert!(!listing(&dir).iter().any(|n| n.contains("edl-tmp")));
    // A shard, then the full study: no stale shard.json.
    run_ok(&["study", s(&mc), "--out", s(&out), "--runs", "0..2"]);
    assert!(out.join("shard.json").is_file());
    run_ok(&["study", s(&mc), "--out", s(&out)]);
    assert!(!out.join("shard.json").exists());
    assert!(out.join("summary.md").is_file());
    // A case run, then a rejected one: the previous results stay complete.
    let case = dir.join("stratos3_alpha0.ron");
    let run_out = dir.join("run");
    run_ok(&["run", s(&case), "--out", s(&run_out)]);
    let before = listing(&run_out);
    let summary = read(&run_out.join("summary.json"));
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        read(&case).replacen("mass_kg: 16.0", "mass_kg: -1.0", 1),
    )
    .unwrap();
    let o = edl(&["run", s(&bad), "--out", s(&run_out)]);
    assert_eq!(code(&o), 2);
    assert_eq!(listing(&run_out), before);
    assert_eq!(read(&run_out.join("summary.json")), summary);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn failed_runs_are_recorded_with_their_inputs_and_the_study_goes_on() {
    let dir = temp("failed");
    let path = dir.join("grid.ron");
    // A 10 s time limit: those runs have not landed by then and fail in the simulator.
    std::fs::write(
        &path,
        "Study(\n    base: File(\"stratos3_alpha0.ron\"),\n    method: Grid(axes: [\n        \
         (parameter: \"stages[name=main].area_m2\", values: List([2.0, 3.0])),\n        \
         (parameter: \"integration.max_time_s\", values: List([10.0, 36000.0])),\n    ]),\n)\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = run_ok(&["study", s(&path), "--out", s(&out)]);
    let printed = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(printed.contains("4 runs, 2 failed"), "{printed}");
    let runs = read(&out.join("runs.csv"));
    let rows: Vec<&str> = runs.lines().skip(2).collect();
    assert_eq!(rows.len(), 4);
    for (k, row) in rows.iter().enumerate() {
        let area = if k < 2 { "2.0" } else { "3.0" };
        let time = if k % 2 == 0 { "10.0" } else { "36000.0" };
        assert!(row.starts_with(&format!("{k},{area},{time},")), "{row}");
        let status = if k % 2 == 0 { ",failed," } else { ",ok," };
        assert!(row.contains(status), "{row}");
    }
    let report = read(&out.join("summary.md"));
    assert!(report.contains("failed: 2"), "{report}");
    assert!(report.contains("- run 0 (failed)"), "{report}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Needs the simulators to enforce `budget.max_steps` (edl_core::budget::RunBudget).
#[test]
fn runs_over_budget_are_recorded_as_failed_and_the_study_goes_on() {
    let dir = temp("budget");
    let grid = small_grid(&dir);
    let out = dir.join("out");
    let o = run_ok(&["study", s(&grid), "--out", s(&out), "--max-steps", "20"]);
    let printed = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(printed.contains("4 runs, 4 failed"), "{printed}");
    let runs = read(&out.join("runs.csv"));
    let rows: Vec<&str> = runs.lines().skip(2).collect();
    assert_eq!(rows.len(), 4);
    for (k, (area, altitude)) in [(2.0, 3000.0), (2.0, 4000.0), (3.0, 3000.0), (3.0, 4000.0)]
        .into_iter()
        .enumerate()
    {
        assert!(
            rows[k].starts_with(&format!("{k},{area:?},{altitude:?},")),
            "{}",
            rows[k]
        );
        assert!(rows[k].contains(",failed,"), "{}", rows[k]);
    }
    assert!(read(&out.join("summary.md")).contains("`budget.max_steps=20`"));
    // A single run over budget fails (exit 1) and leaves the previous results complete.
    let case = dir.join("stratos3_alpha0.ron");
    let run_out = dir.join("run");
    run_ok(&["run", s(&case), "--out", s(&run_out)]);
    let before = listing(&run_out);
    let o = edl(&["run", s(&case), "--out", s(&run_out), "--max-steps", "20"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(listing(&run_out), before);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let dir = temp("pipe");
    let case = dir.join("stratos3_alpha0.ron");
    let out = dir.join("out");
    for args in [
        vec!["run", s(&case), "--out", s(&out)],
        vec!["atmosphere", "--step-km", "0.001"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_edl"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end at once, as `| head -0` would.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert_eq!(code(&o), 0, "{args:?}: {e}");
        assert!(!e.contains("panicked") && !e.contains("Broken pipe"), "{e}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn ctrl_c_removes_the_staging_directory() {
    let dir = temp("sigint");
    let (study, _) = mutated(
        &dir,
        "stratos3_montecarlo.ron",
        "runs: 10000,",
        "runs: 200000,",
    );
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_edl"))
        .args(["study", s(&study), "--out", s(&out), "--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the runs have started (the staging directory exists), then interrupt.
    let started = std::time::Instant::now();
    while !listing(&dir).iter().any(|n| n.contains("edl-tmp")) {
        assert!(started.elapsed().as_secs() < 60, "no staging directory");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 130, "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    let left = listing(&dir);
    assert!(!left.iter().any(|n| n.contains("edl-tmp")), "{left:?}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(dir);
}
