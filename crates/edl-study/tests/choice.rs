//! `Choice` dispersions: uniform, reproducible draws of numbers or strings (a sounding file per
//! run), their checks (each distinct string once, with its files), their errors with
//! line:column, and string columns in runs.csv, sensitivity and merged shards.
//!
//! The simulator here is a small stand-in whose case names a "sounding" file by a string
//! field inside an enum variant (`wind: Sounding(path: ..)`, as a ParSim case does); its
//! file check accepts only the names of [`KNOWN`] and counts its calls.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use edl_study::load::{RunOptions, parse_study_text, run_study, with_threads};
use edl_study::sim::{RunFailure, Simulator};
use edl_study::study::Study;
use edl_study::{StudyError, merge};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// The "files" the stand-in's file check finds, and the drift each gives.
const KNOWN: [(&str, f64); 4] = [
    ("a.txt", 1.0),
    ("b.txt", 2.0),
    ("c.txt", 4.0),
    ("d.txt", 8.0),
];

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
enum Wind {
    Sounding { path: String },
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    mass_kg: f64,
    factor: f64,
    wind: Wind,
}

#[derive(Debug, Default)]
struct FileSim {
    file_checks: AtomicUsize,
}

impl FileSim {
    fn typed(case: &Value) -> Result<Case, RunFailure> {
        serde_json::from_value(case.clone()).map_err(|e| RunFailure::Invalid(e.to_string()))
    }
}

impl Simulator for FileSim {
    fn name(&self) -> &'static str {
        "filesim"
    }
    fn check(&self, case: &Value) -> Result<(), RunFailure> {
        Self::typed(case).map(|_| ())
    }
    fn check_files(&self, case: &Value) -> Result<(), RunFailure> {
        self.file_checks.fetch_add(1, Ordering::SeqCst);
        let Wind::Sounding { path } = Self::typed(case)?.wind;
        if KNOWN.iter().any(|(k, _)| *k == path) {
            Ok(())
        } else {
            Err(RunFailure::Invalid(format!(
                "wind.path: {path}: cannot read: No such file"
            )))
        }
    }
    fn run(&self, case: &Value) -> Result<Value, RunFailure> {
        let c = Self::typed(case)?;
        let Wind::Sounding { path } = &c.wind;
        let drift = KNOWN
            .iter()
            .find(|(k, _)| k == path)
            .map(|(_, d)| *d)
            .ok_or_else(|| RunFailure::Failed(format!("no file {path}")))?;
        Ok(json!({
            "landing": {"speed_m_s": c.mass_kg * c.factor, "drift_m": drift * c.factor},
            "warnings": [],
        }))
    }
}

fn base() -> Value {
    serde_json::to_value(Case {
        mass_kg: 10.0,
        factor: 1.0,
        wind: Wind::Sounding {
            path: "a.txt".into(),
        },
    })
    .unwrap()
}

const FILE: &str = "choice_study.ron";

fn study_with(text: &str, sim: Arc<FileSim>) -> Result<Study, StudyError> {
    let spec = parse_study_text(text, FILE)?;
    Study::new(spec, text.to_string(), FILE.into(), sim, base())
}

fn study(text: &str) -> Result<Study, StudyError> {
    study_with(text, Arc::new(FileSim::default()))
}

fn mc(runs: usize, dispersions: &str, extra: &str) -> String {
    format!(
        "Study(\n    base: File(\"case.ron\"),\n    method: MonteCarlo(\n        runs: {runs},\n        seed: 7,\n        dispersions: [\n{dispersions}\n        ],{extra}\n    ),\n)\n"
    )
}

const SOUNDINGS: &str = r#"            (parameter: "wind.Sounding.path", mode: Absolute, distribution: Choice(values: ["a.txt", "b.txt", "c.txt", "d.txt"])),
            (parameter: "mass_kg", mode: Relative, distribution: Uniform(low: -0.1, high: 0.1)),
            (parameter: "factor", mode: Absolute, distribution: Choice(values: [0.5, 1, 2.0]))"#;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-choice-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Pearson's χ² statistic of `counts` against equal expected counts.
fn chi_square(counts: &[usize]) -> f64 {
    let n: usize = counts.iter().sum();
    let e = n as f64 / counts.len() as f64;
    counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum()
}

/// 40 000 draws of a 4-string and a 3-number Choice: each value's count passes Pearson's χ²
/// test at the 0.1 % level (χ²(3 dof) < 16.27, χ²(2 dof) < 13.82); the draws are the
/// values of the lists and nothing else; and the two Choices are independent (the χ² of the
/// 4 × 3 contingency table, 6 dof, below 22.46, its 0.1 % point).
#[test]
fn choice_draws_are_uniform_and_independent() {
    let n = 40_000;
    let s = study(&mc(n, SOUNDINGS, "")).unwrap();
    let mut strings = [0usize; 4];
    let mut numbers = [0usize; 3];
    let mut joint = [[0usize; 3]; 4];
    for i in 0..n {
        let x = s.inputs(i);
        let k = x[0] as usize;
        assert_eq!(x[0], k as f64);
        let f = [0.5, 1.0, 2.0]
            .iter()
            .position(|&v| v == x[2])
            .unwrap_or_else(|| panic!("run {i}: factor {} is not a listed value", x[2]));
        strings[k] += 1;
        numbers[f] += 1;
        joint[k][f] += 1;
    }
    assert!(chi_square(&strings) < 16.27, "{strings:?}");
    assert!(chi_square(&numbers) < 13.82, "{numbers:?}");
    let mut independence = 0.0;
    for (k, row) in joint.iter().enumerate() {
        for (f, &c) in row.iter().enumerate() {
            let e = strings[k] as f64 * numbers[f] as f64 / n as f64;
            independence += (c as f64 - e).powi(2) / e;
        }
    }
    assert!(independence < 22.46, "{joint:?}");
    // The nominal input is the base case's string ("a.txt", position 0) and its number.
    assert_eq!(s.nominal_inputs(), [0.0, 10.0, 1.0]);
    assert_eq!(s.parameters()[0].label(3.0), Some("d.txt"));
}

/// Same seed and run index, same bits: for any thread count, and run by run in any order; the
/// case of a run holds the drawn string.
#[test]
fn choice_draws_do_not_depend_on_threads() {
    let s = study(&mc(2000, SOUNDINGS, "")).unwrap();
    let one = with_threads(Some(1), || s.execute(0..2000, None)).unwrap();
    let two = with_threads(Some(2), || s.execute(0..2000, None)).unwrap();
    assert_eq!(one, two);
    for i in (0..2000).rev().step_by(13) {
        assert_eq!(s.run_with(i, s.inputs(i)), one[i]);
        let again = study(&mc(2000, SOUNDINGS, "")).unwrap();
        let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(again.inputs(i)), bits(s.inputs(i)));
    }
    let mut case = base();
    let x = s.inputs(5);
    s.parameters()[0].apply(&mut case, x[0]).unwrap();
    assert_eq!(
        case["wind"]["Sounding"]["path"],
        json!(s.parameters()[0].label(x[0]).unwrap())
    );
}

/// runs.csv holds the drawn strings in the parameter's column, and the same bytes with 1
/// and 2 threads; sensitivity leaves the string parameter out; shards merge to the same
/// runs.csv.
#[test]
fn string_columns_in_outputs_and_merge() {
    let s = study(&mc(400, SOUNDINGS, "")).unwrap();
    let dir1 = temp_dir("t1");
    let dir2 = temp_dir("t2");
    for (dir, threads) in [(&dir1, 1), (&dir2, 2)] {
        run_study(
            &s,
            dir,
            &RunOptions {
                threads: Some(threads),
                runs: None,
                ..RunOptions::default()
            },
            None,
        )
        .unwrap();
    }
    let runs = std::fs::read_to_string(dir1.join("runs.csv")).unwrap();
    assert_eq!(
        runs,
        std::fs::read_to_string(dir2.join("runs.csv")).unwrap()
    );
    let mut lines = runs.lines().skip(1);
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..4],
        ["index", "wind.Sounding.path", "mass_kg", "factor"]
    );
    let mut seen = std::collections::BTreeSet::new();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let drift: f64 = cells[header.iter().position(|h| *h == "landing.drift_m").unwrap()]
            .parse()
            .unwrap();
        let factor: f64 = cells[3].parse().unwrap();
        let expected = KNOWN.iter().find(|(k, _)| *k == cells[1]).unwrap().1 * factor;
        assert_eq!(drift, expected, "{line}");
        seen.insert(cells[1].to_string());
    }
    assert_eq!(seen.len(), 4);
    let nominal = std::fs::read_to_string(dir1.join("nominal.csv")).unwrap();
    assert!(
        nominal
            .lines()
            .nth(2)
            .unwrap()
            .starts_with("nominal,a.txt,10.0,1.0,")
    );
    let sensitivity = std::fs::read_to_string(dir1.join("sensitivity.csv")).unwrap();
    assert!(sensitivity.contains(",factor,"), "{sensitivity}");
    assert!(!sensitivity.contains("wind.Sounding.path"), "{sensitivity}");
    let summary = std::fs::read_to_string(dir1.join("summary.md")).unwrap();
    assert!(
        summary.contains("| `wind.Sounding.path` | \"a.txt\" |"),
        "{summary}"
    );

    // Two shards merged: the same runs.csv as the single run.
    let (sa, sb, merged) = (temp_dir("sa"), temp_dir("sb"), temp_dir("merged"));
    for (dir, range) in [(&sa, 0..150), (&sb, 150..400)] {
        run_study(
            &s,
            dir,
            &RunOptions {
                threads: Some(2),
                runs: Some(range),
                ..RunOptions::default()
            },
            None,
        )
        .unwrap();
    }
    merge(&[sa.clone(), sb.clone()], &merged).unwrap();
    assert_eq!(
        std::fs::read_to_string(merged.join("runs.csv")).unwrap(),
        runs
    );
    for d in [dir1, dir2, sa, sb, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A base case string that is not among the Choice's values is the nominal run's (the last
/// label), never drawn.
#[test]
fn a_nominal_string_outside_the_list_is_never_drawn() {
    let text = mc(
        3000,
        r#"            (parameter: "wind.Sounding.path", mode: Absolute, distribution: Choice(values: ["b.txt", "c.txt"]))"#,
        "",
    );
    let s = study(&text).unwrap();
    assert_eq!(
        s.parameters()[0].labels().unwrap(),
        ["b.txt", "c.txt", "a.txt"]
    );
    assert_eq!(s.nominal_inputs(), [2.0]);
    assert!((0..3000).all(|i| s.inputs(i)[0] < 2.0));
}

/// Every distinct string is checked once with its files, however often it is listed and
/// however many runs there are.
#[test]
fn each_distinct_string_is_checked_once() {
    let sim = Arc::new(FileSim::default());
    let text = mc(
        10_000,
        r#"            (parameter: "wind.Sounding.path", mode: Absolute, distribution: Choice(values: ["a.txt", "b.txt", "a.txt", "c.txt", "b.txt"]))"#,
        "",
    );
    let s = study_with(&text, sim.clone()).unwrap();
    assert_eq!(sim.file_checks.load(Ordering::SeqCst), 3);
    // Repeating a value weights it: "a.txt" and "b.txt" 2/5 each, "c.txt" 1/5.
    let counts = (0..10_000).fold([0usize; 3], |mut c, i| {
        let k = s.inputs(i)[0] as usize;
        c[["a.txt", "b.txt", "c.txt"]
            .iter()
            .position(|t| Some(*t) == s.parameters()[0].label(k as f64))
            .unwrap()] += 1;
        c
    });
    // χ² against 4000/4000/2000 (2 dof, 0.1 % point 13.82).
    let chi: f64 = counts
        .iter()
        .zip([4000.0, 4000.0, 2000.0])
        .map(|(&c, e)| (c as f64 - e).powi(2) / e)
        .sum();
    assert!(chi < 13.82, "{counts:?}");
}

/// The error of a study, its location and field, from a dispersion list.
fn error_of(dispersions: &str, extra: &str) -> (usize, usize, String, String) {
    match study(&mc(10, dispersions, extra)) {
        Err(StudyError::Invalid {
            line: Some(line),
            column: Some(column),
            field,
            message,
            ..
        }) => (line, column, field, message),
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("accepted: {dispersions}"),
    }
}

/// The 1-based column of the first `needle` in `line` at or after `after`.
fn col(line: &str, after: &str, needle: &str) -> usize {
    let from = line.find(after).unwrap_or(0);
    from + line[from..].find(needle).unwrap() + 1
}

/// Bad Choices are refused with the line and column of the field at fault, the field and the
/// reason.
#[test]
fn bad_choices_are_located_errors() {
    let d = "            (parameter: \"wind.Sounding.path\", ";
    // The dispersion starts on line 7 of the study text.
    let line = format!("{d}mode: Absolute, distribution: Choice(values: []))");
    let (l, c, f, m) = error_of(&line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (
            7,
            col(&line, "Choice", "values"),
            "method.dispersions[0].distribution.values"
        )
    );
    assert!(m.contains("the list of values is empty"), "{m}");

    let line = format!("{d}mode: Relative, distribution: Choice(values: [\"a.txt\"]))");
    let (l, c, f, m) = error_of(&line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (7, col(&line, "", "mode"), "method.dispersions[0].mode")
    );
    assert!(m.contains("mode Absolute") && m.contains("Relative"), "{m}");

    let line = format!("{d}mode: Absolute, distribution: Choice(values: [\"a.txt\", \"x.txt\"]))");
    let (l, c, f, m) = error_of(&line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (
            7,
            col(&line, "", "\"x.txt\""),
            "method.dispersions[0].distribution.values[1]"
        )
    );
    assert!(m.contains("x.txt") && m.contains("No such file"), "{m}");

    let line = format!("{d}mode: Absolute, distribution: Choice(values: [\"a.txt\", 2.0]))");
    let (l, c, f, m) = error_of(&line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (
            7,
            col(&line, "Choice", "values"),
            "method.dispersions[0].distribution.values"
        )
    );
    assert!(m.contains("value 1 is the number 2"), "{m}");

    // Strings for a numeric field, numbers for a string field.
    let line = "            (parameter: \"mass_kg\", mode: Absolute, distribution: Choice(values: [\"a.txt\"]))";
    let (l, c, f, m) = error_of(line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (
            7,
            col(line, "", "\"mass_kg\""),
            "method.dispersions[0].parameter"
        )
    );
    assert!(m.contains("is a number, not a string"), "{m}");
    let line = format!("{d}mode: Absolute, distribution: Choice(values: [1.0, 2.0]))");
    let (l, c, f, m) = error_of(&line, "");
    assert_eq!(
        (l, c, f.as_str()),
        (
            7,
            col(&line, "", "\"wind"),
            "method.dispersions[0].parameter"
        )
    );
    assert!(m.contains("is a string, not a number"), "{m}");

    // A Choice in a correlation (the correlation is on line 10).
    let correlation = "        correlation: Some((parameters: [\"mass_kg\", \"wind.Sounding.path\"], matrix: [[1.0, 0.5], [0.5, 1.0]])),";
    let (l, c, f, m) = error_of(
        &format!(
            "{d}mode: Absolute, distribution: Choice(values: [\"a.txt\"])),\n            (parameter: \"mass_kg\", mode: Offset, distribution: Normal(std: 1.0))"
        ),
        &format!("\n{correlation}"),
    );
    assert_eq!(
        (l, c, f.as_str()),
        (
            10,
            col(correlation, "", "\"wind"),
            "method.correlation.parameters[1]"
        )
    );
    assert!(m.contains("cannot be correlated"), "{m}");
}
