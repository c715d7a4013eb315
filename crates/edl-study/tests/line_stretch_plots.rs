//! `line_stretch_<stage>.svg` of `edl run` (crate::run_plots): one per stage that reached line
//! stretch, for the instantaneous model (examples/stratos3_alpha0.ron) and elastic lines
//! (examples/stratos3_elastic.ron), read back from the SVG's own pixels: the axis ticks give
//! the map from data to pixels, and through it
//! - the window is [t_ls − 1 s, t_ls + 1 s] (clipped to the trajectory),
//! - the red limit line lies at the envelope's `max_force.limit` and is labelled with it,
//! - the line stretch is marked where it happened,
//! - each located peak (snatch and inflation peak on elastic lines, the peak otherwise) is a
//!   circle at its summary.json force and time, and the line through the rows never rises
//!   above the highest of them.
//!
//! A stage that never deployed, or never reached line stretch, has no such plot.

use std::path::{Path, PathBuf};

use edl_study::load::Overrides;
use serde_json::Value;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-line-stretch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `edl run` of `case` into a fresh directory: the directory and its summary.json.
fn run(case: &Path, name: &str) -> (PathBuf, Value) {
    let dir = temp_dir(name);
    edl_study::run_case(case, &dir, &Overrides::default()).unwrap();
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    (dir.clone(), serde_json::from_str(&text).unwrap())
}

/// A copy of the example `example` with `from` replaced by `to` once, written into a fresh
/// directory.
fn case_with(example: &str, from: &str, to: &str, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(examples().join(example)).unwrap();
    assert!(text.contains(from), "{example} no longer contains `{from}`");
    let dir = temp_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("case.ron");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

/// The value of attribute `name` in the tag text `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    tag[at..].split('"').next()
}

fn num(tag: &str, name: &str) -> f64 {
    attr(tag, name)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// The `<text>` elements: (opening tag, content).
fn texts(svg: &str) -> Vec<(&str, &str)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|s| {
            let (tag, rest) = s.split_once('>')?;
            Some((tag, rest.split("</text>").next()?.trim()))
        })
        .collect()
}

/// The opening tags of the `<element` elements.
fn tags<'a>(svg: &'a str, element: &str) -> Vec<&'a str> {
    svg.split(&format!("<{element}"))
        .skip(1)
        .filter_map(|s| s.split('>').next())
        .collect()
}

/// The points of a polyline tag.
fn points(tag: &str) -> Vec<(f64, f64)> {
    attr(tag, "points")
        .unwrap_or_default()
        .split_whitespace()
        .filter_map(|p| {
            let (x, y) = p.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

/// The linear map value → pixel of an axis, from its numeric tick labels (value, pixel).
struct Axis {
    offset: f64,
    scale: f64,
}

impl Axis {
    fn from_ticks(ticks: &[(f64, f64)]) -> Axis {
        assert!(ticks.len() >= 3, "{} ticks", ticks.len());
        let (a, b) = (ticks[0], ticks[ticks.len() - 1]);
        let scale = (b.1 - a.1) / (b.0 - a.0);
        Axis {
            offset: a.1 - scale * a.0,
            scale,
        }
    }
    fn pixel(&self, v: f64) -> f64 {
        self.offset + self.scale * v
    }
    fn value(&self, px: f64) -> f64 {
        (px - self.offset) / self.scale
    }
}

/// The plot's axes: x from the labels under the axis (centred, numeric), y from those left of
/// it (right-aligned, numeric, not rotated).
fn axes(svg: &str) -> (Axis, Axis) {
    let ticks = |anchor: &str| -> Vec<(f64, f64)> {
        texts(svg)
            .into_iter()
            .filter(|(tag, _)| attr(tag, "text-anchor") == Some(anchor))
            .filter(|(tag, _)| attr(tag, "transform").is_none())
            .filter_map(|(tag, text)| {
                let v: f64 = text.parse().ok()?;
                Some((
                    v,
                    if anchor == "middle" {
                        num(tag, "x")
                    } else {
                        num(tag, "y")
                    },
                ))
            })
            .collect()
    };
    (
        Axis::from_ticks(&ticks("middle")),
        Axis::from_ticks(&ticks("end")),
    )
}

fn fmt_sig(x: f64) -> String {
    let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{x:.digits$}")
}

/// The rows of trajectory.csv: (time, `column`).
fn rows(dir: &Path, column: &str) -> Vec<(f64, f64)> {
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = |c: &str| header.iter().position(|h| *h == c).unwrap();
    let (kt, kc) = (k("time_s"), k(column));
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            (cells[kt].parse().unwrap(), cells[kc].parse().unwrap())
        })
        .collect()
}

/// Checks `line_stretch_<stage>.svg` of the run in `dir` against its summary (module docs);
/// returns the window shown and the peaks marked (what, force, time).
fn check_plot(dir: &Path, stage: &Value) -> ((f64, f64), Vec<String>) {
    let name = stage["name"].as_str().unwrap();
    let path = dir.join(format!("line_stretch_{name}.svg"));
    let svg = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        svg.starts_with("<svg") && !svg.contains("NaN"),
        "{}",
        path.display()
    );
    let (x, y) = axes(&svg);
    let t_ls = stage["line_stretch"]["time_s"].as_f64().unwrap();
    let trajectory = rows(dir, &format!("force_{name}_N"));
    let t_end = trajectory.last().unwrap().0;
    let window = (t_ls - 1.0, (t_ls + 1.0).min(t_end));

    // The window: the left edge is the y axis, the right edge the end of the limit line
    // (drawn across the window in dashes of 8 px with gaps of 5 px: it may end up to 5 px
    // short). A pixel is 2 s / 795 px = 2.5 ms.
    let y_axis = tags(&svg, "polyline")
        .into_iter()
        .filter(|t| attr(t, "stroke") == Some("#000000"))
        .map(points)
        .find(|p| p.len() == 2 && p[0].0 == p[1].0 && (p[0].1 - p[1].1).abs() > 300.0)
        .unwrap();
    let left = x.value(y_axis[0].0);
    assert!(
        (left - window.0).abs() < 0.006,
        "{name}: window starts at {left}, not {}",
        window.0
    );
    let limit = stage["envelope"]["max_force"]["limit"].as_f64().unwrap();
    let dashes: Vec<Vec<(f64, f64)>> = tags(&svg, "polyline")
        .into_iter()
        .filter(|t| attr(t, "stroke") == Some("#C80000"))
        .map(points)
        .filter(|p| p[0].0 > y_axis[0].0 - 2.0 && p[0].1 == p[1].1)
        .collect();
    // the legend's sample of the limit line is 20 px long; the dashes of the plot 8 px or less
    let dashes: Vec<_> = dashes
        .into_iter()
        .filter(|p| p[1].0 - p[0].0 <= 8.0)
        .collect();
    assert!(dashes.len() > 50, "{name}: {} dashes", dashes.len());
    let right = x.value(dashes.iter().map(|p| p[1].0).fold(0.0, f64::max));
    assert!(
        right <= window.1 + 0.003 && right > window.1 - 0.016,
        "{name}: window ends at {right}, not {}",
        window.1
    );
    // The limit line: at the envelope's limit, labelled with it.
    for d in &dashes {
        assert!(
            (d[0].1 - y.pixel(limit)).abs() <= 1.0,
            "{name}: limit line at {d:?}"
        );
    }
    assert!(
        texts(&svg)
            .iter()
            .any(|(_, t)| *t == format!("{name} force limit {} N", fmt_sig(limit))),
        "{name}: no limit label of {limit} N"
    );
    // The line stretch, marked at its time.
    let mark = texts(&svg)
        .into_iter()
        .find(|(_, t)| t.contains(&format!("{name} line stretch")))
        .unwrap_or_else(|| panic!("{name}: line stretch not marked"));
    assert!((x.value(num(mark.0, "x")) - t_ls).abs() < 0.006);
    // The resolution: the rows in the window, and the largest gap between them.
    let inside: Vec<(f64, f64)> = trajectory
        .iter()
        .copied()
        .filter(|(t, _)| *t >= window.0 && *t <= window.1)
        .collect();
    let gap = inside
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .fold(0.0, f64::max);
    let resolution = format!(
        "time [s]: {} trajectory rows in the window, at most {} s apart; circles: the located peaks",
        inside.len(),
        (gap * 1e3).round() / 1e3
    );
    assert!(
        texts(&svg).iter().any(|(_, t)| *t == resolution),
        "{name}: {resolution}"
    );
    // The peaks, at their summary values, never below the line through the rows.
    let circles: Vec<(f64, f64)> = tags(&svg, "circle")
        .into_iter()
        .map(|t| (num(t, "cx"), num(t, "cy")))
        .collect();
    let line_top = tags(&svg, "polyline")
        .into_iter()
        .filter(|t| attr(t, "stroke") == Some("#1F77B4") && attr(t, "stroke-width") == Some("2"))
        .map(points)
        .filter(|p| p.len() > 2) // not the legend's sample
        .flatten()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    let elastic = stage.get("snatch_force").is_some();
    let keys: &[(&str, &str)] = if elastic {
        &[
            ("snatch_force", "snatch"),
            ("inflation_peak_force", "inflation peak"),
        ]
    } else {
        &[("peak_force", "peak")]
    };
    let mut marked = Vec::new();
    let mut highest = f64::INFINITY;
    for (key, what) in keys {
        let force = stage[key]["force_N"].as_f64().unwrap();
        let time = stage[key]["time_s"].as_f64().unwrap();
        let (px, py) = (x.pixel(time), y.pixel(force));
        assert!(
            circles
                .iter()
                .any(|c| (c.0 - px).abs() <= 1.5 && (c.1 - py).abs() <= 1.5),
            "{name}: no circle at the {what} ({px}, {py}) in {circles:?}"
        );
        highest = highest.min(py);
        let label = format!("{name} {what} {} N at {} s", fmt_sig(force), fmt_sig(time));
        assert!(texts(&svg).iter().any(|(_, t)| *t == label), "{label}");
        marked.push(label);
    }
    // The line through the rows never rises above the highest located peak (pixels grow down).
    assert!(
        highest <= line_top + 1.0,
        "{name}: the line rises above the peaks"
    );
    (window, marked)
}

#[test]
fn a_plot_per_line_stretch_for_both_deployment_models() {
    for example in ["stratos3_alpha0", "stratos3_elastic"] {
        let (dir, summary) = run(&examples().join(format!("{example}.ron")), example);
        let stages = summary["stages"].as_array().unwrap();
        assert_eq!(stages.len(), 2);
        for stage in stages {
            let (window, marked) = check_plot(&dir, stage);
            let t_ls = stage["line_stretch"]["time_s"].as_f64().unwrap();
            assert_eq!(window, (t_ls - 1.0, t_ls + 1.0), "{example}");
            assert_eq!(
                marked.len(),
                if example == "stratos3_elastic" { 2 } else { 1 }
            );
        }
        // In the report, with the other plots.
        let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
        for name in ["drogue", "main"] {
            let caption = format!("<figcaption>line_stretch_{name}.svg</figcaption>");
            assert!(html.contains(&caption), "{example}: {caption}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn no_plot_without_line_stretch_and_the_window_is_clipped() {
    // The main never deployed (its trigger after landing): no plot of it.
    let case = case_with(
        "stratos3_alpha0.ron",
        "trigger: AltitudeBelow(altitude_m: 1000.0)",
        "trigger: TimeAfterRelease(time_s: 5000.0)",
        "never",
    );
    let (dir, summary) = run(&case, "never-out");
    assert_eq!(summary["stages"][1]["deployed"], false);
    assert!(dir.join("line_stretch_drogue.svg").is_file());
    assert!(!dir.join("line_stretch_main.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
    // On elastic lines the main deployed at 1 m and landed before its line stretch: no plot.
    let case = case_with(
        "stratos3_elastic.ron",
        "trigger: AltitudeBelow(altitude_m: 1000.0)",
        "trigger: AltitudeBelow(altitude_m: 1.0)",
        "late-elastic",
    );
    let (dir, summary) = run(&case, "late-elastic-out");
    assert_eq!(summary["stages"][1]["deployed"], true);
    assert!(summary["stages"][1]["line_stretch"].is_null());
    assert!(dir.join("line_stretch_drogue.svg").is_file());
    assert!(!dir.join("line_stretch_main.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
    // Instantaneous line stretch at 5 m, landing within the second after it: the window
    // ends at the landing (and there is no opening plot: the main never opened fully).
    let case = case_with(
        "stratos3_alpha0.ron",
        "trigger: AltitudeBelow(altitude_m: 1000.0)",
        "trigger: AltitudeBelow(altitude_m: 5.0)",
        "late",
    );
    let (dir, summary) = run(&case, "late-out");
    let main = &summary["stages"][1];
    let t_ls = main["line_stretch"]["time_s"].as_f64().unwrap();
    let (window, _) = check_plot(&dir, main);
    let landing = rows(&dir, "force_main_N").last().unwrap().0;
    assert!(landing < t_ls + 1.0);
    assert_eq!(window, (t_ls - 1.0, landing));
    assert!(!dir.join("opening_main.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
