//! `edl run`, `edl study` and `edl check` on ParSim cases in wind (3-D): the ground-track
//! plot, the landing columns of runs.csv, the landing spread printed, a sounding drawn per run
//! (`Choice`), wind dispersions by parameter path, and bad Choices rejected with their place.
//!
//! The cases are built in a temporary folder from examples/stratos3_alpha0.ron (Stratos III
//! from apogee) with a wind, a release point and a launch site over El Arenosillo, beside a
//! copy of examples/soundings.

mod common;

use std::path::{Path, PathBuf};

use common::{code, edl, examples, temp};

/// The Stratos III α = 0 case released at (37.1° N, 6.73° W) heading 240° with `wind`, the
/// launch site below the release point.
fn wind_case(wind: &str) -> String {
    let text = std::fs::read_to_string(examples().join("stratos3_alpha0.ron")).unwrap();
    let original = "        flight_path_angle_deg: 0.0,\n    ),";
    assert!(text.contains(original));
    text.replacen(
        original,
        "        flight_path_angle_deg: 0.0,\n        latitude_deg: 37.1,\n        longitude_deg: -6.73,\n        heading_deg: 240.0,\n    ),\n    launch_site: Some((latitude_deg: 37.1, longitude_deg: -6.73, altitude_m: 0.0)),",
        1,
    )
    .replacen(
        "    atmosphere: Us76,\n",
        &format!("    atmosphere: Us76,\n    wind: {wind},\n"),
        1,
    )
}

/// A folder with `case.ron` (in `wind`), a copy of examples/soundings and the given files.
fn folder(name: &str, wind: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = temp("edl-wind", name);
    std::fs::create_dir_all(dir.join("soundings")).unwrap();
    for e in std::fs::read_dir(examples().join("soundings")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join("soundings").join(e.file_name())).unwrap();
    }
    std::fs::write(dir.join("case.ron"), wind_case(wind)).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

const SOUNDING: &str = "Sounding(path: \"soundings/el_arenosillo.txt\")";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A valid SVG document: one `<svg` root, closed, no NaN anywhere.
fn assert_svg(path: &Path) -> String {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(svg.starts_with("<svg"), "{}", path.display());
    assert!(svg.trim_end().ends_with("</svg>"), "{}", path.display());
    assert_eq!(svg.matches("<svg").count(), 1);
    assert!(
        !svg.contains("NaN") && !svg.contains("inf\""),
        "{}",
        path.display()
    );
    svg
}

/// `edl run` of a 3-D case: ground_track.svg beside the other plots, with the deployments,
/// the landing and the launch site labelled; the printed report gives the landing point.
#[test]
fn run_writes_the_ground_track() {
    let dir = folder("run", SOUNDING, &[]);
    let out = dir.join("out");
    let o = edl(&["run", s(&dir.join("case.ron")), "--out", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("landing point"), "{}", stdout(&o));
    for plot in ["altitude.svg", "speed.svg", "forces.svg"] {
        assert_svg(&out.join(plot));
    }
    let svg = assert_svg(&out.join("ground_track.svg"));
    for label in [
        "drogue deploys",
        "main deploys",
        "landing",
        "launch site",
        "ground track",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let landing = &summary["landing"];
    let (north, east) = (
        landing["north_m"].as_f64().unwrap(),
        landing["east_m"].as_f64().unwrap(),
    );
    // Released heading 240° (south-west): it lands south-west of the launch site, and the
    // drift is the length of (north, east) (azimuthal equidistant: distance and bearing).
    assert!(north < 0.0 && east < 0.0, "{north} {east}");
    let drift = landing["drift_m"].as_f64().unwrap();
    assert!((drift - north.hypot(east)).abs() < 1e-6 * drift, "{drift}");
    let _ = std::fs::remove_dir_all(&dir);
}

const STUDY: &str = r#"Study(
    base: File("case.ron"),
    method: MonteCarlo(
        runs: 40,
        seed: 3,
        dispersions: [
            (parameter: "wind_perturbation.speed_factor", mode: Absolute,
             distribution: TruncatedNormal(mean: 1.0, std: 0.2, low: 0.4, high: 1.6)),
            (parameter: "wind_perturbation.rotation_deg", mode: Offset, distribution: Normal(std: 15.0)),
            (parameter: "wind.Sounding.path", mode: Absolute, distribution: Choice(values: [
                "soundings/el_arenosillo.txt",
                "soundings/el_arenosillo_autumn.txt",
                "soundings/el_arenosillo_winter.txt",
            ])),
        ],
    ),
)
"#;

fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_string())
        .collect()
}

fn numbers(csv: &str, name: &str) -> Vec<f64> {
    column(csv, name)
        .iter()
        .map(|c| c.parse().unwrap())
        .collect()
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// `edl study` with a sounding drawn per run and the wind scaled and rotated: the same
/// runs.csv with 1 and 2 threads, the drawn paths in their column, the landing columns, the
/// landing scatter, and the printed spread equal to the statistics of runs.csv.
#[test]
fn study_draws_soundings_and_reports_the_landing_spread() {
    let dir = folder("study", SOUNDING, &[("study.ron", STUDY)]);
    let (one, two) = (dir.join("t1"), dir.join("t2"));
    let mut printed = String::new();
    for (out, threads) in [(&one, "1"), (&two, "2")] {
        let o = edl(&[
            "study",
            s(&dir.join("study.ron")),
            "--out",
            s(out),
            "--threads",
            threads,
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        printed = stdout(&o);
    }
    let runs = std::fs::read_to_string(one.join("runs.csv")).unwrap();
    assert_eq!(runs, std::fs::read_to_string(two.join("runs.csv")).unwrap());
    let paths = column(&runs, "wind.Sounding.path");
    assert_eq!(paths.len(), 40);
    for p in &paths {
        assert!(
            [
                "soundings/el_arenosillo.txt",
                "soundings/el_arenosillo_autumn.txt",
                "soundings/el_arenosillo_winter.txt"
            ]
            .contains(&p.as_str()),
            "{p}"
        );
    }
    for name in [
        "landing.latitude_deg",
        "landing.longitude_deg",
        "landing.north_m",
        "landing.east_m",
        "landing.drift_m",
        "landing.bearing_deg",
        "stages[drogue].deploy.north_m",
        "stages[main].deploy.east_m",
    ] {
        assert_eq!(numbers(&runs, name).len(), 40, "{name}");
    }
    // The printed spread is that of the runs (6 significant digits).
    let (mn, sn) = mean_std(&numbers(&runs, "landing.north_m"));
    let (me, se) = mean_std(&numbers(&runs, "landing.east_m"));
    let line = printed
        .lines()
        .find(|l| l.starts_with("Landing points (40 runs): north "))
        .unwrap_or_else(|| panic!("{printed}"));
    let figures: Vec<f64> = line
        .split([' ', ',', '('])
        .filter_map(|w| w.parse::<f64>().ok())
        .collect();
    // 40 (runs), north mean, north std, east mean, east std, then the distance quantiles.
    assert_eq!(figures[0], 40.0);
    for (got, want) in figures[1..5].iter().zip([mn, sn, me, se]) {
        assert!((got - want).abs() <= 1e-5 * want.abs(), "{line}: {want}");
    }
    let svg = assert_svg(&one.join("landing_points.svg"));
    assert!(svg.contains("nominal landing") && svg.contains("landing points (40)"));
    let summary = std::fs::read_to_string(one.join("summary.md")).unwrap();
    assert!(summary.contains(line), "{summary}");
    assert!(summary.contains("By value of `wind.Sounding.path`"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A study path into a wind variant (`wind.Constant.north_m_s`) is an ordinary parameter: a
/// stronger wind towards the north moves the landing north, run by run (Spearman ρ = 1 of
/// landing.north_m on it: everything else is fixed, and the drift under the canopies grows
/// with the wind).
#[test]
fn a_path_into_a_wind_variant_disperses_it() {
    let study = r#"Study(
    base: File("case.ron"),
    method: MonteCarlo(runs: 12, seed: 5, dispersions: [
        (parameter: "wind.Constant.north_m_s", mode: Offset, distribution: Uniform(low: -5.0, high: 5.0)),
    ]),
)
"#;
    let dir = folder(
        "variant",
        "Constant(north_m_s: 0.0, east_m_s: 10.0)",
        &[("study.ron", study)],
    );
    let out = dir.join("out");
    let o = edl(&["study", s(&dir.join("study.ron")), "--out", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut pairs: Vec<(f64, f64)> = numbers(&runs, "wind.Constant.north_m_s")
        .into_iter()
        .zip(numbers(&runs, "landing.north_m"))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(pairs.first().unwrap().0 < 0.0 && pairs.last().unwrap().0 > 0.0);
    for w in pairs.windows(2) {
        assert!(w[1].1 > w[0].1, "{pairs:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad Choices: `edl check` exits 2 naming the study file, line and column, the field and why.
#[test]
fn check_rejects_bad_choices_with_their_place() {
    let cases = [
        (
            "missing",
            "Choice(values: [\"soundings/el_arenosillo.txt\", \"soundings/nowhere.txt\"])",
            "Absolute",
            "`method.dispersions[0].distribution.values[1]`",
            "\"soundings/nowhere.txt\"",
        ),
        (
            "empty",
            "Choice(values: [])",
            "Absolute",
            "`method.dispersions[0].distribution.values`",
            "values",
        ),
        (
            "mode",
            "Choice(values: [\"soundings/el_arenosillo.txt\"])",
            "Offset",
            "`method.dispersions[0].mode`",
            "mode",
        ),
    ];
    for (name, distribution, mode, field, needle) in cases {
        let study = format!(
            "Study(\n    base: File(\"case.ron\"),\n    method: MonteCarlo(runs: 4, seed: 1, dispersions: [\n        (parameter: \"wind.Sounding.path\", mode: {mode}, distribution: {distribution}),\n    ]),\n)\n"
        );
        let line = study.lines().nth(3).unwrap();
        let column = line.find(needle).unwrap() + 1;
        let dir = folder(name, SOUNDING, &[("study.ron", &study)]);
        let path = dir.join("study.ron");
        let o = edl(&["check", s(&path)]);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        let err = stderr(&o);
        let place = format!("{}:4:{column}:", path.display());
        assert!(err.contains(&place), "{name}: expected {place} in {err}");
        assert!(err.contains(field), "{name}: expected {field} in {err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A relative path among a Choice's strings means what the base case's own paths mean:
/// relative to the base case file's folder, not to the study file's (here in a sub-folder).
#[test]
fn choice_paths_are_relative_to_the_base_case_folder() {
    let study = |path: &str| {
        format!(
            "Study(\n    base: File(\"../case.ron\"),\n    method: MonteCarlo(runs: 3, seed: 1, dispersions: [\n        (parameter: \"wind.Sounding.path\", mode: Absolute, distribution: Choice(values: [\"{path}\"])),\n    ]),\n)\n"
        )
    };
    let dir = folder("relative", SOUNDING, &[]);
    std::fs::create_dir_all(dir.join("studies")).unwrap();
    let good = dir.join("studies/good.ron");
    let bad = dir.join("studies/bad.ron");
    std::fs::write(&good, study("soundings/el_arenosillo_winter.txt")).unwrap();
    std::fs::write(&bad, study("../soundings/el_arenosillo_winter.txt")).unwrap();
    let o = edl(&["check", s(&good)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = dir.join("out");
    let o = edl(&["study", s(&good), "--out", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(
        column(&runs, "wind.Sounding.path"),
        ["soundings/el_arenosillo_winter.txt"; 3]
    );
    let o = edl(&["check", s(&bad)]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("values[0]") && stderr(&o).contains("el_arenosillo_winter.txt"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
