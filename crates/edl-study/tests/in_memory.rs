//! The in-memory API (edl_study::in_memory) against the files `edl run` / `edl study` write.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use edl_study::in_memory::{Column, MemoryCase, load_study_value, run_study_in_memory, study_ron};
use edl_study::load::{Overrides, RunOptions, load_study, run_study};
use serde_json::Value;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-in-memory-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Whether `summary` with the `provenance` of `dir/summary.json` is that file, byte for byte
/// (compared as text: serde_json's own float parsing is not correctly rounded).
fn is_summary_json(summary: &Value, dir: &Path) -> bool {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let file: Value = serde_json::from_str(&text).unwrap();
    let mut ours = summary.clone();
    ours.as_object_mut()
        .unwrap()
        .insert("provenance".into(), file["provenance"].clone());
    edl_study::finite::to_string_pretty(&ours).unwrap() == text
}

/// summary equal to summary.json (less provenance) to the bit, trajectory columns equal to
/// trajectory.csv's cells parsed back, for a ParSim and a TumSim case.
#[test]
fn a_run_in_memory_is_the_run_of_edl_run() {
    for name in ["stratos3_alpha0.ron", "stratos3_tumsim.ron"] {
        let path = examples().join(name);
        let case = MemoryCase::load(&path).unwrap();
        let data = case.run().unwrap();
        let dir = temp_dir(name);
        edl_study::run_case(&path, &dir, &Overrides::default()).unwrap();
        assert!(is_summary_json(&data.summary, &dir), "{name}");
        let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let names: Vec<&str> = data.trajectory.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, header, "{name}");
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        for (k, (column, values)) in data.trajectory.iter().enumerate() {
            match values {
                Column::Numbers(v) => {
                    assert_eq!(v.len(), rows.len(), "{name} {column}");
                    for (x, row) in v.iter().zip(&rows) {
                        assert_eq!(x.to_bits(), row[k].parse::<f64>().unwrap().to_bits());
                    }
                }
                text => {
                    assert_eq!(column, "phase");
                    assert_eq!(text.len(), rows.len());
                    assert!((0..rows.len()).all(|i| text.text(i) == Some(rows[i][k])));
                }
            }
        }
        let events = std::fs::read_to_string(dir.join("events.csv")).unwrap();
        assert_eq!(
            data.events.len(),
            events.lines().next().unwrap().split(',').count()
        );
        let event_rows = events.lines().count() - 1;
        assert!(event_rows >= 2, "{name}: {event_rows} events");
        for (column, values) in &data.events {
            assert_eq!(values.len(), event_rows, "{name} {column}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A case rebuilt from its own value runs to the same summary; a value written back through
/// `write` gives the same summary.json values as the file's run.
#[test]
fn a_case_from_its_value_is_the_same_case() {
    let path = examples().join("stratos3_alpha0.ron");
    let case = MemoryCase::load(&path).unwrap();
    let again =
        MemoryCase::from_value(case.value().clone(), None, path.parent(), "<dict>").unwrap();
    assert_eq!(again.value(), case.value());
    let summary = case.run().unwrap().summary;
    assert_eq!(again.run().unwrap().summary, summary);
    let dir = temp_dir("from-value");
    again.write(&dir).unwrap();
    assert!(is_summary_json(&summary, &dir));
    assert!(dir.join("trajectory.csv").is_file() && dir.join("altitude.svg").is_file());
    // The hidden case file is gone.
    let left: Vec<_> = std::fs::read_dir(examples())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".edl-case-"))
        .collect();
    assert!(left.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad input: a located problem, with the field.
#[test]
fn bad_cases_are_located() {
    let path = examples().join("stratos3_alpha0.ron");
    let case = MemoryCase::load(&path).unwrap();
    let mut value = case.value().clone();
    value["body"]["mass_kg"] = Value::from(-3.0);
    let e = MemoryCase::from_value(value, None, None, "<dict>").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("body.mass_kg"), "{e}");
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let at = text.find("mass_kg:").unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let bad = text.replacen("mass_kg:", "mass_kg: -1.0, _was:", 1);
    let bad_path = dir.join("bad.ron");
    std::fs::write(&bad_path, bad).unwrap();
    let e = MemoryCase::load(&bad_path).unwrap_err();
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.column.is_some() && e.text.starts_with(&bad_path.display().to_string()));
    assert!(e.text.ends_with(&e.message));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A study in memory is the study `edl study` writes (runs, statistics); a study from its
/// value is the same study; a set cancellation flag interrupts it; 1 and 2 threads agree.
#[test]
fn a_study_in_memory_is_the_written_study() {
    let path = examples().join("stratos3_grid.ron");
    let study = load_study(&path).unwrap();
    let options = RunOptions {
        threads: Some(2),
        runs: Some(0..24),
        ..RunOptions::default()
    };
    let dir = temp_dir("grid");
    let written = run_study(&study, &dir, &options, None).unwrap();
    let memory =
        run_study_in_memory(&study, &options, None, Some(&AtomicBool::new(false))).unwrap();
    assert_eq!(memory.table, written.table);
    assert!(memory.analysis.is_none());
    let one = run_study_in_memory(
        &study,
        &RunOptions {
            threads: Some(1),
            runs: Some(0..24),
            ..RunOptions::default()
        },
        None,
        None,
    )
    .unwrap();
    assert_eq!(one.table, memory.table);
    let cancelled = run_study_in_memory(&study, &options, None, Some(&AtomicBool::new(true)));
    assert!(matches!(cancelled, Err(edl_study::StudyError::Interrupted)));
    // The study as a JSON value (its base file relative to the examples folder).
    let text = std::fs::read_to_string(&path).unwrap();
    let spec = edl_study::load::parse_study_text(&text, "grid").unwrap();
    let value = serde_json::to_value(&spec).unwrap();
    assert!(study_ron(&value, "<dict>").unwrap().starts_with("Study("));
    let from_value =
        load_study_value(&value, &examples(), "<dict>", &Overrides::default()).unwrap();
    let again = run_study_in_memory(&from_value, &options, None, None).unwrap();
    assert_eq!(again.table, memory.table);
    let full = run_study_in_memory(
        &from_value,
        &RunOptions {
            threads: Some(2),
            runs: None,
            ..RunOptions::default()
        },
        None,
        None,
    )
    .unwrap();
    assert_eq!(full.table.len(), 240);
    let analysis = full.analysis.unwrap();
    assert_eq!(analysis.statistics.len(), full.table.metrics.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A cancellation set during the first chunk stops the study at the chunk's end (64 runs per
/// thread) with no records; an unset flag gives the records of `execute`.
#[test]
fn a_cancelled_study_stops_at_the_end_of_a_chunk() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let study = load_study(&examples().join("stratos3_grid.ron")).unwrap();
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let tick = || {
        if done.fetch_add(1, Ordering::Relaxed) + 1 == 10 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let records = edl_study::load::with_threads(Some(1), || {
        study.execute_until(0..240, Some(&tick), &cancel)
    })
    .unwrap();
    assert!(records.is_none());
    assert_eq!(
        done.load(Ordering::Relaxed),
        edl_study::study::CANCEL_CHUNK_PER_THREAD
    );
    let all = edl_study::load::with_threads(Some(2), || {
        study.execute_until(0..240, None, &AtomicBool::new(false))
    })
    .unwrap()
    .unwrap();
    let reference = edl_study::load::with_threads(Some(1), || study.execute(0..240, None)).unwrap();
    assert_eq!(all.len(), 240);
    for (a, b) in all.iter().zip(&reference) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.inputs, b.inputs);
        assert_eq!(a.outcome, b.outcome);
    }
}
