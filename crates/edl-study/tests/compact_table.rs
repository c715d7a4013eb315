//! The compact result table (issue 19): what it keeps per run, the exact runs.csv it writes,
//! and metrics that only some runs produce carried through shards and a merge.

use std::path::PathBuf;
use std::sync::Arc;

use edl_study::finite::WriteError;
use edl_study::in_memory::run_study_in_memory;
use edl_study::load::{RunOptions, parse_study_text, run_study};
use edl_study::merge;
use edl_study::metrics::Metric;
use edl_study::sim::toy::{self, ToyCase};
use edl_study::sim::{RunFailure, SimFailure, TypedSim};
use edl_study::study::{Outcome, RunRecord, Study};
use edl_study::table::{ResultTable, RowSet, write_rows_csv};

#[path = "support/output_dirs.rs"]
mod output_dirs;
use output_dirs::assert_same_files;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-compact-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const STUDY: &str = r#"Study(name: "extra metrics", base: File("toy.ron"),
    method: MonteCarlo(runs: 300, seed: 7, dispersions: [
        (parameter: "mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
        (parameter: "wind_m_s", mode: Absolute, distribution: Uniform(low: 0.0, high: 6.0)),
    ]),
    constraints: [Envelopes])"#;

/// The toy run with two metrics the nominal run (10 kg, 3 m/s of wind) never produces: a
/// number above 10.3 kg and a check above 4 m/s of wind. Below 9.2 kg the run fails.
fn run_with_extras(c: &ToyCase) -> Result<serde_json::Value, SimFailure> {
    let mut summary = toy::run(&ToyCase {
        fail_below_kg: 9.2,
        ..c.clone()
    })?;
    if c.mass_kg > 10.3 {
        summary["z_heavy"] = serde_json::json!({"excess_kg": c.mass_kg - 10.3});
    }
    if c.wind_m_s > 4.0 {
        summary["a_windy_pass"] = serde_json::json!(c.wind_m_s < 5.0);
    }
    Ok(summary)
}

fn extra_study() -> Study {
    let spec = parse_study_text(STUDY, "extra.ron").unwrap();
    let base = serde_json::to_value(ToyCase::nominal()).unwrap();
    let sim = TypedSim::new("toy", |c: &ToyCase| Ok(c.validate()?), run_with_extras);
    Study::new(spec, STUDY.into(), "extra.ron".into(), Arc::new(sim), base).unwrap()
}

fn options(threads: usize, runs: Option<std::ops::Range<usize>>) -> RunOptions {
    RunOptions {
        threads: Some(threads),
        runs,
        ..RunOptions::default()
    }
}

/// Metrics that only some runs produce get their columns after the nominal's, sorted by name
/// (a check among them is a check), absent elsewhere; shards that each see a different set
/// of them merge to the single run's files, byte for byte.
#[test]
fn extra_metrics_are_sorted_after_the_nominal_and_survive_a_merge() {
    let study = extra_study();
    let single = temp_dir("single");
    let outcome = run_study(&study, &single, &options(2, None), None).unwrap();
    let table = &outcome.table;
    let n = table.metrics.len();
    assert_eq!(
        table.metrics[n - 2..],
        ["a_windy_pass".to_string(), "z_heavy.excess_kg".to_string()]
    );
    assert_eq!(table.checks[n - 2..], [true, false]);
    assert_eq!(table.nominal().value(n - 1), None);
    let heavy = table.rows().filter(|r| r.value(n - 1).is_some()).count();
    let windy = table.rows().filter(|r| r.value(n - 2).is_some()).count();
    let failed = table.rows().filter(|r| !r.is_ok()).count();
    assert!(
        heavy > 20 && windy > 20 && failed > 20,
        "{heavy} {windy} {failed}"
    );
    for r in table.rows() {
        let mass = r.inputs[0];
        assert_eq!(
            r.value(n - 1).is_some(),
            r.is_ok() && mass > 10.3,
            "run {}",
            r.index
        );
        assert_eq!(r.is_ok(), mass >= 9.2, "run {}", r.index);
        assert_eq!(r.error.is_empty(), r.is_ok(), "run {}", r.index);
    }
    let violations = std::fs::read_to_string(single.join("violations.csv")).unwrap();
    assert!(violations.contains("a_windy_pass is false"), "{violations}");

    // A one-run shard of a run with neither extra metric: its runs.csv lacks both columns.
    let plain = table
        .rows()
        .position(|r| r.index > 0 && r.value(n - 1).is_none() && r.value(n - 2).is_none())
        .unwrap();
    let ranges = [0..plain, plain..plain + 1, plain + 1..300];
    let shards: Vec<PathBuf> = ranges
        .iter()
        .map(|r| {
            let d = temp_dir(&format!("shard{}", r.start));
            run_study(&study, &d, &options(1, Some(r.clone())), None).unwrap();
            d
        })
        .collect();
    let headers: Vec<String> = shards
        .iter()
        .map(|d| {
            let text = std::fs::read_to_string(d.join("runs.csv")).unwrap();
            text.lines().nth(1).unwrap().to_string()
        })
        .collect();
    assert!(!headers[1].contains("z_heavy") && !headers[1].contains("a_windy"));
    assert!(headers[2].contains("a_windy_pass,z_heavy.excess_kg,warnings"));
    let merged = temp_dir("merged");
    merge(&shards, &merged).unwrap();
    assert_same_files(&single, &merged);
    for d in shards.iter().chain([&single, &merged]) {
        let _ = std::fs::remove_dir_all(d);
    }
}

fn metric(name: &str, value: f64, is_check: bool) -> Metric {
    Metric {
        name: name.into(),
        value,
        is_check,
    }
}

fn record(index: usize, inputs: Vec<f64>, outcome: Outcome, warnings: usize) -> RunRecord {
    RunRecord {
        index,
        inputs,
        outcome,
        warnings,
    }
}

fn csv_text(table: &ResultTable, rows: RowSet<'_>) -> String {
    let mut out = Vec::new();
    write_rows_csv(&mut out, "edl test", table, rows).unwrap();
    String::from_utf8(out).unwrap()
}

/// runs.csv of a known small table, written out by hand: the nominal's metrics in its order,
/// then the others sorted; a metric listed twice by a run keeps its last value; absent cells
/// empty; numbers in shortest round-trip form; a failed run's message quoted (RFC 4180).
#[test]
fn runs_csv_matches_the_reference() {
    let nominal = record(
        0,
        vec![1.0, 2.0],
        Outcome::Ok(vec![
            metric("speed", 14.62, false),
            metric("pass", 1.0, true),
        ]),
        0,
    );
    let records = vec![
        record(
            0,
            vec![1.5, 31000.0],
            Outcome::Ok(vec![
                metric("speed", 1e-7, false),
                metric("pass", 0.0, true),
                metric("zeta", 3.0, false),
            ]),
            2,
        ),
        record(
            1,
            vec![0.25, -4.0],
            Outcome::Failed(RunFailure::Failed("no landing, \"stuck\"".into())),
            0,
        ),
        record(
            2,
            vec![2.0, 0.0],
            Outcome::Ok(vec![
                metric("alpha", 5.0, true),
                metric("speed", 9.0, false),
                metric("speed", 10.5, false),
            ]),
            0,
        ),
    ];
    let table = ResultTable::build(vec!["m".into(), "h".into()], &nominal, &records);
    assert_eq!(table.metrics, ["speed", "pass", "alpha", "zeta"]);
    assert_eq!(table.checks, [false, true, true, false]);
    assert_eq!(
        csv_text(&table, RowSet::All),
        "# edl test\n\
         index,m,h,speed,pass,alpha,zeta,warnings,status,error\n\
         0,1.5,31000.0,1e-7,0.0,,3.0,2,ok,\n\
         1,0.25,-4.0,,,,,0,failed,\"no landing, \"\"stuck\"\"\"\n\
         2,2.0,0.0,10.5,,5.0,,0,ok,\n"
    );
    assert_eq!(
        csv_text(&table, RowSet::Nominal),
        "# edl test\n\
         index,m,h,speed,pass,alpha,zeta,warnings,status,error\n\
         nominal,1.0,2.0,14.62,1.0,,,0,ok,\n"
    );
    assert_eq!(
        csv_text(&table, RowSet::Positions(&[2])).lines().nth(2),
        Some("2,2.0,0.0,10.5,,5.0,,0,ok,")
    );
    // A NaN that is a value (not an absent cell) is refused, naming the run and the column.
    let nan = record(
        0,
        vec![1.0, 2.0],
        Outcome::Ok(vec![metric("speed", f64::NAN, false)]),
        0,
    );
    let table = ResultTable::build(vec!["m".into(), "h".into()], &nominal, &[nan]);
    match write_rows_csv(&mut Vec::new(), "edl test", &table, RowSet::All) {
        Err(WriteError::NotFinite(m)) => assert!(m.contains("run 0: `speed`"), "{m}"),
        other => panic!("{other:?}"),
    }
}

/// The table keeps per run its inputs and metrics as `f64`, its index, warnings (u32) and
/// status (one byte), and nothing else: no name, no `Option`, no text for a finished run,
/// and no spare capacity (the study reserves its number of runs).
#[test]
fn the_table_keeps_a_bounded_number_of_bytes_per_run() {
    let text = r#"Study(base: File("toy.ron"), method: MonteCarlo(runs: 4000, seed: 3, dispersions: [
        (parameter: "mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
        (parameter: "area_m2", mode: Offset, distribution: Normal(std: 0.3)),
        (parameter: "cd", mode: Absolute, distribution: Triangular(low: 0.7, mode: 0.8, high: 0.95)),
    ]))"#;
    let spec = parse_study_text(text, "bytes.ron").unwrap();
    let base = serde_json::to_value(ToyCase::nominal()).unwrap();
    let sim = Arc::new(toy::simulator());
    let study = Study::new(spec, text.into(), "bytes.ron".into(), sim, base).unwrap();
    let options = RunOptions {
        threads: Some(2),
        ..RunOptions::default()
    };
    let table = run_study_in_memory(&study, &options, None, None)
        .unwrap()
        .table;
    let (runs, p, m) = (table.len(), table.parameters.len(), table.metrics.len());
    assert_eq!((runs, p, m), (4000, 3, 5));
    assert!(table.rows().all(|r| r.is_ok()));
    let cells = 8 * (p + m);
    let per_run = cells + 8 + 4 + 1; // index (usize), warnings (u32), status (u8)
    let fixed = (24 + 8) * m; // per metric column: a Vec header and its place in the order
    let bytes = table.heap_bytes();
    assert!(
        bytes <= runs * per_run + fixed,
        "{bytes} bytes for {runs} runs: {} per run, more than {per_run}",
        bytes as f64 / runs as f64
    );
    assert!(bytes >= runs * cells, "{bytes}");
}

/// A study's table reduces each run straight from its summary value
/// ([`Study::execute_compact`]): the same compact runs as reducing each run's record
/// ([`edl_study::columns::Schema::compact`]), with failed runs, warnings and extra metrics.
#[test]
fn runs_compacted_from_their_summaries_equal_those_compacted_from_their_records() {
    // The extra-metric study with a landing-speed limit that about half the runs exceed (a
    // warning each).
    let spec = parse_study_text(STUDY, "extra.ron").unwrap();
    let base = serde_json::to_value(ToyCase {
        max_speed_m_s: 6.3,
        ..ToyCase::nominal()
    })
    .unwrap();
    let sim = TypedSim::new("toy", |c: &ToyCase| Ok(c.validate()?), run_with_extras);
    let study = Study::new(spec, STUDY.into(), "extra.ron".into(), Arc::new(sim), base).unwrap();
    let schema = edl_study::columns::Schema::of(&study.run_nominal());
    let (mut from_records, mut from_summaries) = (Vec::new(), Vec::new());
    let reduce = |r: RunRecord| schema.compact(&r);
    assert!(
        study.execute_chunks(0..study.len(), None, None, &reduce, &mut |c| {
            from_records.extend(c)
        })
    );
    assert!(
        study.execute_compact(0..study.len(), None, None, &schema, &mut |c| {
            from_summaries.extend(c)
        })
    );
    assert!(from_records.iter().any(|r| r.failure.is_some()));
    assert!(from_records.iter().any(|r| !r.extras.is_empty()));
    assert!(from_records.iter().any(|r| r.warnings > 0));
    // Compared bit for bit (an absent cell is a NaN, which `==` never matches).
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(from_records.len(), from_summaries.len());
    for (a, b) in from_records.iter().zip(&from_summaries) {
        assert_eq!(bits(&a.values), bits(&b.values), "run {}", a.index);
        assert_eq!(bits(&a.inputs), bits(&b.inputs), "run {}", a.index);
        assert_eq!(
            (a.index, &a.extras, a.warnings, &a.failure),
            (b.index, &b.extras, b.warnings, &b.failure)
        );
    }
}
