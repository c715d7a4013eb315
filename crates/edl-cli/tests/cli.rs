//! The `edl` binary end to end: exit codes, outputs, shards and merge.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::{code, edl, examples, temp};
#[path = "../../edl-study/tests/support/output_dirs.rs"]
mod output_dirs;
use output_dirs::assert_same_files;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap_or_default()
}

/// A copy of the α = 0 example with one line replaced, written into `dir`.
fn case_with(dir: &Path, from: &str, to: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let text = std::fs::read_to_string(examples().join("stratos3_alpha0.ron")).unwrap();
    assert!(
        text.contains(from),
        "the example no longer contains `{from}`"
    );
    let path = dir.join("case.ron");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

#[test]
fn check_accepts_examples_and_rejects_bad_cases() {
    let good = examples().join("stratos3_alpha0.ron");
    let o = edl(&["check", s(&good)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = edl(&[
        "check",
        s(&examples().join("stratos3_montecarlo.ron")),
        s(&examples().join("stratos3_grid.ron")),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("study of 10000 runs"));

    let dir = temp("edl-cli", "check");
    let bad = case_with(&dir, "mass_kg: 16.0", "mass_kg: -16.0");
    let o = edl(&["check", s(&bad)]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(
        e.contains("case.ron") && e.contains("mass_kg") && e.contains("-16"),
        "{e}"
    );

    std::fs::write(dir.join("odd.ron"), "// a comment\nSomethingElse(x: 1)\n").unwrap();
    let o = edl(&["check", s(&dir.join("odd.ron"))]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(
        e.contains("odd.ron:2:1") && e.contains("SomethingElse"),
        "{e}"
    );
    let o = edl(&["check", s(&dir.join("missing.ron"))]);
    assert_eq!(code(&o), 2);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn run_writes_outputs_or_nothing() {
    let dir = temp("edl-cli", "run");
    let out = dir.join("out");
    let o = edl(&[
        "run",
        s(&examples().join("stratos3_alpha0.ron")),
        "--out",
        s(&out),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("landing"));
    for f in [
        "trajectory.csv",
        "events.csv",
        "summary.json",
        "altitude.svg",
        "speed.svg",
        "forces.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let v = summary["landing"]["speed_m_s"].as_f64().unwrap();
    assert!((v - 14.0).abs() < 0.7, "landing speed {v}");
    assert_eq!(
        summary["provenance"]["edl_version"],
        env!("CARGO_PKG_VERSION")
    );
    // No temporary files are left behind (`.edl-outputs` is the list of the files written),
    // neither in the output directory nor beside it (the staging directory).
    for d in [&out, &dir] {
        for e in std::fs::read_dir(d).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.starts_with('.') || name == ".edl-outputs", "{name}");
        }
    }

    let bad = case_with(&dir.join("bad"), "area_m2: 2.0", "area_m2: 0.0");
    let out_bad = dir.join("out_bad");
    let o = edl(&["run", s(&bad), "--out", s(&out_bad)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("area"), "{}", stderr(&o));
    assert!(!out_bad.exists(), "a bad case must write nothing");
    let unknown = case_with(
        &dir.join("unknown"),
        "nose_radius_m: 0.015,",
        "nose_radius_m: 0.015, colour: 3,",
    );
    let o = edl(&["run", s(&unknown), "--out", s(&out_bad)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("colour"), "{}", stderr(&o));
    assert!(!out_bad.exists());
    let o = edl(&[
        "run",
        s(&examples().join("stratos3_tumsim.ron")),
        "--out",
        s(&dir.join("tum")),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for f in [
        "trajectory.csv",
        "summary.json",
        "euler_angles.svg",
        "body_rates.svg",
    ] {
        assert!(dir.join("tum").join(f).is_file(), "{f} missing");
    }
    let _ = std::fs::remove_dir_all(dir);
}

fn small_study(dir: &Path, parameter: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let base = examples().join("stratos3_alpha0.ron");
    let text = format!(
        r#"Study(
    base: File("{}"),
    method: MonteCarlo(runs: 24, seed: 7, dispersions: [
        (parameter: "{parameter}", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
        (parameter: "stages[name=main].cd0", mode: Relative, distribution: Normal(std: 0.05)),
    ]),
    constraints: [Envelopes],
)"#,
        base.display()
    );
    let path = dir.join("study.ron");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn study_shards_and_merge() {
    let dir = temp("edl-cli", "study");
    let study = small_study(&dir, "body.mass_kg");
    let single = dir.join("single");
    let o = edl(&["study", s(&study), "--out", s(&single), "--threads", "2"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let runs = std::fs::read_to_string(single.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().filter(|l| !l.starts_with('#')).count(), 25);
    for f in [
        "statistics.csv",
        "violations.csv",
        "sensitivity.csv",
        "summary.md",
        "nominal.csv",
        "landing_range.svg",
    ] {
        assert!(single.join(f).is_file(), "{f} missing");
    }
    let (a, b, c) = (dir.join("a"), dir.join("b"), dir.join("c"));
    for (range, out) in [("0..5", &a), ("5..20", &b), ("20..24", &c)] {
        let o = edl(&[
            "study",
            s(&study),
            "--out",
            s(out),
            "--runs",
            range,
            "--threads",
            "1",
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let merged = dir.join("merged");
    let o = edl(&["study", "merge", s(&c), s(&a), s(&b), "--out", s(&merged)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_same_files(&single, &merged);
    let o = edl(&["study", "merge", s(&a), s(&c), "--out", s(&dir.join("gap"))]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let o = edl(&[
        "study",
        s(&study),
        "--out",
        s(&dir.join("x")),
        "--runs",
        "20..30",
    ]);
    assert_eq!(code(&o), 2);
    let o = edl(&[
        "study",
        s(&study),
        "--out",
        s(&dir.join("x")),
        "--runs",
        "5",
    ]);
    assert_eq!(code(&o), 2);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn study_with_bad_parameter_names_it_and_writes_nothing() {
    let dir = temp("edl-cli", "badstudy");
    let study = small_study(&dir, "body.mas_kg");
    let out = dir.join("out");
    let o = edl(&["study", s(&study), "--out", s(&out)]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(
        e.contains("study.ron:4:") && e.contains("body.mas_kg") && e.contains("body.mass_kg"),
        "{e}"
    );
    assert!(!out.exists());
    let o = edl(&["study", "--out", s(&out)]);
    assert_eq!(code(&o), 2);
    let o = edl(&["run", s(&study), "--out", s(&out)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("study file"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(dir);
}

/// `edl` started in `cwd`.
fn edl_in(cwd: &Path, args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_edl"))
        .current_dir(cwd)
        .args(args)
        .output()
    {
        Ok(o) => o,
        Err(e) => panic!("cannot start edl: {e}"),
    }
}

fn landing_speed(summary_json: &Path) -> f64 {
    let text = std::fs::read_to_string(summary_json).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["landing"]["speed_m_s"].as_f64().unwrap()
}

#[test]
fn relative_sounding_is_read_from_the_case_folder() {
    // dir/cases/case.ron names `relative.csv` (next to it) by a relative path; dir/study.ron
    // names the case by `cases/case.ron`. edl runs in dir/elsewhere, which has neither.
    let dir = temp("edl-cli", "sounding");
    let cases = dir.join("cases");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&cases).unwrap();
    std::fs::create_dir_all(&elsewhere).unwrap();
    // Isothermal 260 K: p = 101 325 Pa · exp(−h/H), H = R T/g0 = 287.05·260/9.80665 m.
    let scale_height = 287.05 * 260.0 / 9.806_65;
    let mut csv = String::from("altitude_m,temperature_K,pressure_Pa\n");
    for k in 0..=64 {
        let h = 500.0 * f64::from(k) - 1000.0;
        csv.push_str(&format!(
            "{h},260.0,{}\n",
            101_325.0 * (-h / scale_height).exp()
        ));
    }
    std::fs::write(cases.join("relative.csv"), csv).unwrap();
    let text = std::fs::read_to_string(examples().join("stratos2plus.ron")).unwrap();
    assert!(text.contains("atmosphere: Us76,"));
    let with = |path: &str| {
        text.replacen(
            "atmosphere: Us76,",
            &format!("atmosphere: Model(Table(path: {path:?})),"),
            1,
        )
    };
    let case = cases.join("case.ron");
    std::fs::write(&case, with("relative.csv")).unwrap();
    let absolute = cases.join("absolute.ron");
    let csv_path = cases.join("relative.csv");
    std::fs::write(&absolute, with(s(&csv_path))).unwrap();

    // `edl run`: the relative file is found, and gives the run of the absolute path.
    let out = dir.join("out_relative");
    let o = edl_in(&elsewhere, &["run", s(&case), "--out", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out_abs = dir.join("out_absolute");
    let o = edl_in(&elsewhere, &["run", s(&absolute), "--out", s(&out_abs)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (v, v_abs) = (
        landing_speed(&out.join("summary.json")),
        landing_speed(&out_abs.join("summary.json")),
    );
    assert_eq!(v.to_bits(), v_abs.to_bits(), "{v} vs {v_abs}");
    // The sounding, not US76: near the ground it is about 6 % denser (1.36 vs 1.225 kg/m³),
    // which slows the main's steady descent, √(2mg/(ρ C_D S)), by about 5 %.
    let out_us76 = dir.join("out_us76");
    let o = edl(&[
        "run",
        s(&examples().join("stratos2plus.ron")),
        "--out",
        s(&out_us76),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v_us76 = landing_speed(&out_us76.join("summary.json"));
    assert!(
        v < v_us76 && (v / v_us76 - 1.0).abs() < 0.1,
        "{v} vs {v_us76}"
    );

    // `edl study`: the base case is relative to the study file, its sounding to the case.
    let study = dir.join("study.ron");
    std::fs::write(
        &study,
        r#"Study(
    base: File("cases/case.ron"),
    method: MonteCarlo(runs: 3, seed: 11, dispersions: [
        (parameter: "body.mass_kg", mode: Relative, distribution: Uniform(low: -0.05, high: 0.05)),
    ]),
)"#,
    )
    .unwrap();
    let out_study = dir.join("out_study");
    let o = edl_in(
        &elsewhere,
        &["study", s(&study), "--out", s(&out_study), "--threads", "1"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let runs = std::fs::read_to_string(out_study.join("runs.csv")).unwrap();
    let rows: Vec<&str> = runs
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("index"))
        .collect();
    assert_eq!(rows.len(), 3, "{runs}");
    assert!(rows.iter().all(|r| r.ends_with(",ok,")), "{runs}");
    let _ = std::fs::remove_dir_all(dir);
}
