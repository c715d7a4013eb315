//! Study machinery tested end to end on the closed-form toy simulator.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use edl_study::dist::Distribution;
use edl_study::load::{RunOptions, parse_study_text, run_study, with_threads};
use edl_study::sim::toy::{ToyCase, simulator};
use edl_study::stats::{pearson, summarize};
use edl_study::study::{Outcome, Study};
use edl_study::{MergeError, RangeProblem, StudyError, merge};

#[path = "support/output_dirs.rs"]
mod output_dirs;
use output_dirs::assert_same_files;

fn toy_study(text: &str) -> Result<Study, StudyError> {
    let spec = parse_study_text(text, "toy_study.ron")?;
    let base = serde_json::to_value(ToyCase::nominal()).unwrap();
    Study::new(
        spec,
        text.to_string(),
        "toy_study.ron".into(),
        Arc::new(simulator()),
        base,
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn mc_text(runs: usize, dispersions: &str, extra: &str) -> String {
    format!(
        "Study(base: File(\"toy.ron\"), method: MonteCarlo(runs: {runs}, seed: 42, dispersions: [{dispersions}]{extra}), \
         constraints: [Envelopes, AtMost(metric: \"stages[main].peak_force.force_N\", value: 4000.0)])"
    )
}

const DISPERSIONS: &str = r#"
    (parameter: "mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
    (parameter: "area_m2", mode: Offset, distribution: Normal(std: 0.3)),
    (parameter: "cd", mode: Absolute, distribution: Triangular(low: 0.7, mode: 0.8, high: 0.95)),
    (parameter: "wind_m_s", mode: Absolute, distribution: TruncatedNormal(mean: 3.0, std: 2.0, low: 0.0, high: 6.0)),
    (parameter: "altitude_m", mode: Factor, distribution: LogNormal(sigma_ln: 0.05)),
"#;

/// Sample mean and variance of each input over `n` runs against the distributions' moments.
/// Tolerances: 5 standard errors of the mean (σ/√n) and of the variance (σ²√(2/n), a
/// generous bound for these light-tailed laws).
#[test]
fn distribution_moments_match_theory() {
    let n = 40_000;
    let study = toy_study(&mc_text(n, DISPERSIONS, "")).unwrap();
    let nominal = ToyCase::nominal();
    // (distribution of the parameter value itself, for each dispersion)
    let expected = [
        Distribution::Uniform {
            low: 0.9 * nominal.mass_kg,
            high: 1.1 * nominal.mass_kg,
        },
        Distribution::Normal {
            mean: nominal.area_m2,
            std: 0.3,
        },
        Distribution::Triangular {
            low: 0.7,
            mode: 0.8,
            high: 0.95,
        },
        Distribution::TruncatedNormal {
            mean: 3.0,
            std: 2.0,
            low: 0.0,
            high: 6.0,
        },
        Distribution::LogNormal {
            median: nominal.altitude_m,
            sigma_ln: 0.05,
        },
    ];
    let samples: Vec<Vec<f64>> = (0..n).map(|i| study.inputs(i)).collect();
    for (k, d) in expected.iter().enumerate() {
        let column: Vec<f64> = samples.iter().map(|s| s[k]).collect();
        let s = summarize(&column).unwrap();
        let (mean, var) = d.mean_variance();
        let se_mean = (var / n as f64).sqrt();
        let se_var = var * (2.0 / n as f64).sqrt();
        assert!(
            (s.mean - mean).abs() < 5.0 * se_mean,
            "{d:?}: mean {} vs {mean}",
            s.mean
        );
        assert!(
            (s.std * s.std - var).abs() < 5.0 * se_var,
            "{d:?}: variance {} vs {var}",
            s.std * s.std
        );
        if let Distribution::TruncatedNormal { low, high, .. }
        | Distribution::Uniform { low, high } = *d
        {
            assert!(s.min >= low && s.max <= high);
        }
    }
}

/// A correlation of 0.7 between two normal inputs is recovered within 5 standard errors of the
/// sample correlation, (1 − ρ²)/√n; an uncorrelated third input stays near 0.
#[test]
fn correlation_is_recovered() {
    let n = 20_000;
    let d = r#"
        (parameter: "mass_kg", mode: Offset, distribution: Normal(std: 1.0)),
        (parameter: "area_m2", mode: Offset, distribution: Normal(std: 0.2)),
        (parameter: "cd", mode: Relative, distribution: Uniform(low: -0.05, high: 0.05)),
    "#;
    let corr = r#", correlation: Some((parameters: ["area_m2", "mass_kg"], matrix: [[1.0, 0.7], [0.7, 1.0]]))"#;
    let study = toy_study(&mc_text(n, d, corr)).unwrap();
    let samples: Vec<Vec<f64>> = (0..n).map(|i| study.inputs(i)).collect();
    let col = |k: usize| samples.iter().map(|s| s[k]).collect::<Vec<f64>>();
    let rho = pearson(&col(0), &col(1));
    let se = (1.0 - 0.49) / (n as f64).sqrt();
    assert!((rho - 0.7).abs() < 5.0 * se, "correlation {rho}");
    assert!(pearson(&col(0), &col(2)).abs() < 5.0 / (n as f64).sqrt());
    // The marginals keep their standard deviations.
    assert!((summarize(&col(0)).unwrap().std - 1.0).abs() < 0.03);
    assert!((summarize(&col(1)).unwrap().std - 0.2).abs() < 0.006);
}

#[test]
fn bad_correlation_and_paths_are_load_errors() {
    let corr = r#", correlation: Some((parameters: ["mass_kg", "area_m2"], matrix: [[1.0, 1.2], [1.2, 1.0]]))"#;
    let e = toy_study(&mc_text(10, DISPERSIONS, corr))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("method.correlation.matrix") && e.contains("1.2"),
        "{e}"
    );
    let bad = DISPERSIONS.replace("\"mass_kg\"", "\"mas_kg\"");
    let e = toy_study(&mc_text(10, &bad, "")).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("toy_study.ron:2:")
            && text.contains("mas_kg")
            && text.contains("nearest valid parameters: mass_kg"),
        "{text}"
    );
    let bad = DISPERSIONS.replace("std: 0.3", "std: -0.3");
    let e = toy_study(&mc_text(10, &bad, "")).unwrap_err().to_string();
    assert!(
        e.contains("method.dispersions[1].distribution") && e.contains("-0.3"),
        "{e}"
    );
    let e = toy_study("Study(base: File(\"x\"), method: MonteCarlo(runs: 10, seed: 1, dispersions: [], bogus: 1))").unwrap_err();
    assert!(matches!(e, StudyError::Parse { line: 1, .. }), "{e}");
    assert!(e.to_string().contains("bogus"), "{e}");
}

fn csv_bytes(study: &Study, threads: usize, dir: &Path) -> Vec<u8> {
    run_study(
        study,
        dir,
        &RunOptions {
            threads: Some(threads),
            runs: None,
            ..RunOptions::default()
        },
        None,
    )
    .unwrap();
    std::fs::read(dir.join("runs.csv")).unwrap()
}

/// Results are bit-identical for 1, 2 and 5 threads and for runs done one by one in reverse.
#[test]
fn results_do_not_depend_on_threads_or_order() {
    let study = toy_study(&mc_text(3000, DISPERSIONS, "")).unwrap();
    let reference = with_threads(Some(1), || study.execute(0..3000, None)).unwrap();
    for threads in [2, 5] {
        let other = with_threads(Some(threads), || study.execute(0..3000, None)).unwrap();
        assert_eq!(reference.len(), other.len());
        for (a, b) in reference.iter().zip(&other) {
            assert_eq!(a.index, b.index);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.inputs), bits(&b.inputs));
            match (&a.outcome, &b.outcome) {
                (Outcome::Ok(x), Outcome::Ok(y)) => {
                    assert_eq!(x.len(), y.len());
                    for (m, n) in x.iter().zip(y) {
                        assert_eq!(
                            (m.name.as_str(), m.value.to_bits()),
                            (n.name.as_str(), n.value.to_bits())
                        );
                    }
                }
                (x, y) => assert_eq!(x, y),
            }
        }
    }
    for i in (0..3000).rev().step_by(7) {
        assert_eq!(study.run_with(i, study.inputs(i)), reference[i]);
    }
    let (d1, d2) = (temp_dir("threads1"), temp_dir("threads2"));
    assert_eq!(csv_bytes(&study, 1, &d1), csv_bytes(&study, 2, &d2));
    for file in [
        "statistics.csv",
        "sensitivity.csv",
        "violations.csv",
        "summary.md",
    ] {
        assert_eq!(
            std::fs::read(d1.join(file)).unwrap(),
            std::fs::read(d2.join(file)).unwrap(),
            "{file}"
        );
    }
    let _ = std::fs::remove_dir_all(d1);
    let _ = std::fs::remove_dir_all(d2);
}

/// Three shards merged give byte-identical files to a single run, failures included.
#[test]
fn shards_merge_to_the_single_run() {
    // Masses below 9.3 kg fail: some runs fail and must be carried through the merge.
    let mut text = mc_text(500, DISPERSIONS, "");
    text = text.replace("Study(", "Study(name: \"toy\", ");
    let study = toy_study(&text).unwrap();
    let mut base = study.base().clone();
    base["fail_below_kg"] = serde_json::json!(9.3);
    let study = Study::new(
        study.spec.clone(),
        text.clone(),
        study.file.clone(),
        Arc::new(simulator()),
        base,
    )
    .unwrap();
    let single = temp_dir("single");
    let outcome = run_study(
        &study,
        &single,
        &RunOptions {
            threads: Some(2),
            runs: None,
            ..RunOptions::default()
        },
        None,
    )
    .unwrap();
    let failed = outcome.table.rows().filter(|r| !r.is_ok()).count();
    assert!(failed > 50 && failed < 200, "{failed} failed runs");
    let bad = outcome.table.rows().find(|r| !r.is_ok()).unwrap();
    assert_eq!(bad.status.as_str(), "failed");
    assert!(bad.error.contains("no landing") && bad.inputs[0] < 9.3);
    let shard_dirs: Vec<PathBuf> = [(0, 170), (170, 171), (171, 500)]
        .iter()
        .map(|&(a, b)| {
            let d = temp_dir(&format!("shard{a}"));
            run_study(
                &study,
                &d,
                &RunOptions {
                    threads: Some(1),
                    runs: Some(a..b),
                    ..RunOptions::default()
                },
                None,
            )
            .unwrap();
            d
        })
        .collect();
    let merged = temp_dir("merged");
    // Order of the arguments does not matter.
    merge(
        &[
            shard_dirs[2].clone(),
            shard_dirs[0].clone(),
            shard_dirs[1].clone(),
        ],
        &merged,
    )
    .unwrap();
    assert_same_files(&single, &merged);
    // A missing shard or an overlap is refused, with the shard's runs and the runs expected.
    let range = |e: &StudyError| match e {
        StudyError::Merge(m) => match **m {
            MergeError::Range {
                start,
                end,
                problem,
                expected_start,
                expected_end,
                ..
            } => Some((start, end, problem, expected_start, expected_end)),
            _ => None,
        },
        _ => None,
    };
    let e = merge(
        &[shard_dirs[0].clone(), shard_dirs[2].clone()],
        &temp_dir("gap"),
    )
    .unwrap_err();
    assert_eq!(
        range(&e),
        Some((171, 500, RangeProblem::Gap, 170, 171)),
        "{e}"
    );
    assert!(
        e.to_string()
            .ends_with("(runs 171..500) leaves a gap before it: runs 170..171 expected next"),
        "{e}"
    );
    let e = merge(
        &[
            shard_dirs[0].clone(),
            shard_dirs[0].clone(),
            shard_dirs[1].clone(),
            shard_dirs[2].clone(),
        ],
        &temp_dir("overlap"),
    )
    .unwrap_err();
    assert_eq!(
        range(&e),
        Some((0, 170, RangeProblem::Overlaps, 170, 170)),
        "{e}"
    );
    assert!(e.to_string().contains("overlaps the previous shard"), "{e}");
    let e = merge(&[], &temp_dir("none")).unwrap_err();
    assert!(
        matches!(&e, StudyError::Merge(m) if matches!(**m, MergeError::NoShards)),
        "{e}"
    );
    assert_eq!(e.to_string(), "cannot merge: no shard directories given");
    for d in shard_dirs.into_iter().chain([single, merged]) {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Grid: the optimum of min landing speed subject to the speed envelope (v ≤ 7 m/s) and a
/// force limit, checked against the closed form of the toy.
#[test]
fn grid_feasible_set_and_optimum() {
    let text = r#"Study(
        base: File("toy.ron"),
        method: Grid(axes: [
            (parameter: "area_m2", values: Linspace(start: 2.0, end: 8.0, count: 7)),
            (parameter: "mass_kg", values: List([8.0, 10.0])),
        ]),
        constraints: [Envelopes, AtMost(metric: "stages[main].peak_force.force_N", value: 4000.0)],
        objective: Some(Minimize("landing.speed_m_s")),
    )"#;
    let study = toy_study(text).unwrap();
    assert_eq!(study.len(), 14);
    assert_eq!(study.inputs(3), [3.0, 10.0]);
    let dir = temp_dir("grid");
    let out = run_study(&study, &dir, &RunOptions::default(), None).unwrap();
    let a = out.analysis.unwrap();
    // Force ½ ρ 40² 0.8 S ≤ 4000 N ⇔ S ≤ 5.102 m²; speed √(2 m g/(ρ 0.8 S)) ≤ 7 ⇔
    // S ≥ 3.267 m² (8 kg) resp. 4.084 m² (10 kg). Feasible: S ∈ {4, 5} for 8 kg, {5} for 10 kg.
    let feasible: Vec<(f64, f64)> = a
        .feasible
        .iter()
        .map(|&i| (out.table.row(i).inputs[0], out.table.row(i).inputs[1]))
        .collect();
    assert_eq!(feasible, [(4.0, 8.0), (5.0, 8.0), (5.0, 10.0)]);
    let best = out.table.row(a.optimum.unwrap());
    assert_eq!(best.inputs, [5.0, 8.0]);
    let v = (2.0 * 8.0 * 9.806_65 / (1.225 * 0.8 * 5.0_f64)).sqrt();
    let k = out.table.metric_index("landing.speed_m_s").unwrap();
    assert!((best.value(k).unwrap() - v).abs() < 1e-12);
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(
        md.contains("3 of 14 grid points")
            && md.contains("Optimum (minimising `landing.speed_m_s`): run 6"),
        "{md}"
    );
    let feasible_csv = std::fs::read_to_string(dir.join("feasible.csv")).unwrap();
    assert_eq!(
        feasible_csv.lines().filter(|l| !l.starts_with('#')).count(),
        4
    );
    // An unknown metric in the objective is an input error naming it, found after the nominal run.
    let e = run_study(
        &toy_study(&text.replace(
            "Minimize(\"landing.speed_m_s\")",
            "Minimize(\"landing.sped_m_s\")",
        ))
        .unwrap(),
        &temp_dir("grid2"),
        &RunOptions::default(),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("landing.sped_m_s") && e.contains("landing.speed_m_s"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// Violation probability of the speed envelope against the closed form: v > 6.5 m/s ⇔
/// m > 6.5² ρ C_D S/(2 g) = 10.555 kg with m uniform on [9, 11]: p = 0.2224.
#[test]
fn violation_probability_and_provenance() {
    let d =
        r#"(parameter: "mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1))"#;
    let text = mc_text(4000, d, "");
    let study = toy_study(&text).unwrap();
    let mut base = study.base().clone();
    base["max_speed_m_s"] = serde_json::json!(6.5);
    let study = Study::new(
        study.spec.clone(),
        text,
        study.file.clone(),
        Arc::new(simulator()),
        base,
    )
    .unwrap();
    let dir = temp_dir("viol");
    let outcome = run_study(&study, &dir, &RunOptions::default(), None).unwrap();
    // Every run landing faster than the envelope carries one warning: counted per run in
    // runs.csv and in the report.
    let table = &outcome.table;
    let pass = table.metric_index("stages[main].envelope.pass").unwrap();
    let fast = table.rows().filter(|r| r.value(pass) == Some(0.0)).count();
    assert!(fast > 500, "{fast}");
    for r in table.rows() {
        assert_eq!(
            r.warnings,
            usize::from(r.value(pass) == Some(0.0)),
            "run {}",
            r.index
        );
    }
    let report = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(
        report.contains(&format!(
            "Runs with warnings: {fast} of 4000 ({fast} warnings in all"
        )),
        "{report}"
    );
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert!(
        runs.lines()
            .nth(1)
            .unwrap()
            .ends_with(",warnings,status,error")
    );
    let v = std::fs::read_to_string(dir.join("violations.csv")).unwrap();
    let line = v
        .lines()
        .find(|l| l.starts_with("stages[main].envelope.pass is false"))
        .unwrap();
    let cols: Vec<&str> = line.split(',').collect();
    let p: f64 = cols[3].parse().unwrap();
    let (lo, hi): (f64, f64) = (cols[4].parse().unwrap(), cols[5].parse().unwrap());
    let m_crit = 6.5 * 6.5 * 1.225 * 0.8 * 5.0 / (2.0 * 9.806_65);
    let exact = (11.0 - m_crit) / 2.0;
    assert!(
        (p - exact).abs() < 4.0 * (0.25_f64 / 4000.0).sqrt(),
        "p = {p}, exact {exact}"
    );
    assert!(lo < exact && exact < hi);
    let hash = edl_study::hash::fnv1a64_hex(study.text.as_bytes());
    for f in [
        "runs.csv",
        "statistics.csv",
        "violations.csv",
        "sensitivity.csv",
        "summary.md",
        "hist_landing_speed_m_s.svg",
        "landing_range.svg",
    ] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(
            text.contains(&hash) && text.contains("edl"),
            "{f} lacks the provenance"
        );
    }
    // Sensitivity: landing speed ∝ √m, monotone: Spearman 1 and SRC ≈ 1.
    let s = std::fs::read_to_string(dir.join("sensitivity.csv")).unwrap();
    let row = s
        .lines()
        .find(|l| l.starts_with("landing.speed_m_s,1,mass_kg"))
        .unwrap();
    let cols: Vec<f64> = row.split(',').skip(3).map(|c| c.parse().unwrap()).collect();
    assert!(
        (cols[0] - 1.0).abs() < 1e-3 && (cols[1] - 1.0).abs() < 1e-12,
        "{row}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
