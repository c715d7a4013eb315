//! Every example's report.html loads in a real browser (issue 18): headless Chromium renders
//! the report of a ParSim run (examples/stratos3_wind.ron), a TumSim run
//! (examples/stratos3_tumsim.ron), a grid search (examples/stratos3_grid.ron) and a Monte
//! Carlo (examples/stratos3_dispersion.ron with 200 runs, so that the test stays short) and
//! the 10 000-run Monte Carlo of the speed target (examples/stratos3_montecarlo.ron), and:
//! - `--dump-dom`: the page's section headings are there, it has no `<img>` and no `<script>`,
//!   and every inline `<svg>` has drawn content (paths, lines, rectangles, circles or text);
//! - `--screenshot`: the PNG (decoded here: zlib through miniz_oxide, the five PNG filters
//!   undone) is not blank — more than 30 distinct colours and more than 2 % of the pixels not
//!   white.
//!
//! `edl run` and `edl study` name report.html in their last line; with `--no-report` they
//! write none, do not name it, and a study's other outputs are the same byte for byte.
//!
//! Without Chromium (Debian package chromium, installed by .ci/run) the test fails under CI
//! (the environment variable `CI` set) and is skipped with a note otherwise.

mod common;

use std::collections::HashSet;
use std::path::Path;
use std::process::Command;

use common::{code, edl, examples, temp};

/// The browser's command, if one is installed.
fn chromium() -> Option<&'static str> {
    let found = ["chromium", "chromium-browser"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium (Debian package chromium) is missing, and CI is set: .ci/run installs it"
        );
        eprintln!("note: chromium not found: the HTML report test is skipped");
    }
    found
}

fn browse(browser: &str, args: &[&str], page: &Path) -> Vec<u8> {
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap_or_else(|e| panic!("cannot start {browser}: {e}"));
    assert!(
        out.status.success(),
        "{browser} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The pixels (RGBA) of an 8-bit RGB or RGBA PNG, and its width.
fn decode_png(bytes: &[u8]) -> (Vec<[u8; 4]>, usize) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    let (mut at, mut idat) = (8, Vec::new());
    let (mut width, mut height, mut channels) = (0, 0, 0);
    while at + 8 <= bytes.len() {
        let len = u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let kind = &bytes[at + 4..at + 8];
        let data = &bytes[at + 8..at + 8 + len];
        match kind {
            b"IHDR" => {
                width = u32::from_be_bytes(data[0..4].try_into().unwrap()) as usize;
                height = u32::from_be_bytes(data[4..8].try_into().unwrap()) as usize;
                assert_eq!(data[8], 8, "bit depth");
                channels = match data[9] {
                    2 => 3,
                    6 => 4,
                    t => panic!("PNG colour type {t}"),
                };
            }
            b"IDAT" => idat.extend_from_slice(data),
            _ => {}
        }
        at += 12 + len;
    }
    let raw = miniz_oxide::inflate::decompress_to_vec_zlib(&idat).expect("zlib data");
    let stride = width * channels;
    assert_eq!(raw.len(), height * (stride + 1));
    let mut pixels = Vec::with_capacity(width * height);
    let mut prev = vec![0u8; stride];
    for row in raw.chunks(stride + 1) {
        let (filter, data) = (row[0], &row[1..]);
        let mut line = vec![0u8; stride];
        for i in 0..stride {
            let a = if i >= channels { line[i - channels] } else { 0 };
            let b = prev[i];
            let c = if i >= channels { prev[i - channels] } else { 0 };
            let predictor = match filter {
                0 => 0,
                1 => a,
                2 => b,
                3 => ((u16::from(a) + u16::from(b)) / 2) as u8,
                4 => {
                    let p = i16::from(a) + i16::from(b) - i16::from(c);
                    let (pa, pb, pc) = (
                        (p - i16::from(a)).abs(),
                        (p - i16::from(b)).abs(),
                        (p - i16::from(c)).abs(),
                    );
                    if pa <= pb && pa <= pc {
                        a
                    } else if pb <= pc {
                        b
                    } else {
                        c
                    }
                }
                f => panic!("PNG filter {f}"),
            };
            line[i] = data[i].wrapping_add(predictor);
        }
        for p in line.chunks(channels) {
            pixels.push([p[0], p[1], p[2], if channels == 4 { p[3] } else { 255 }]);
        }
        prev = line;
    }
    (pixels, width)
}

/// Checks the rendered page (module docs).
fn check_report(browser: &str, dir: &Path, headings: &[&str]) {
    let page = dir.join("report.html");
    assert!(page.is_file(), "{} missing", page.display());
    let dom = String::from_utf8_lossy(&browse(browser, &["--dump-dom"], &page)).into_owned();
    for h in headings {
        assert!(
            dom.contains(&format!("<h2>{h}</h2>")),
            "{}: heading {h} missing",
            page.display()
        );
    }
    assert!(
        !dom.contains("<img") && !dom.contains("<script"),
        "{}",
        page.display()
    );
    let svgs: Vec<&str> = dom.split("<svg").skip(1).collect();
    assert!(!svgs.is_empty(), "{}: no plots", page.display());
    for (k, svg) in svgs.iter().enumerate() {
        let body = &svg[..svg.find("</svg>").unwrap_or(svg.len())];
        assert!(
            ["<path", "<polyline", "<rect", "<circle", "<line", "<text"]
                .iter()
                .filter(|t| body.contains(*t))
                .count()
                >= 2,
            "{}: plot {k} has no content",
            page.display()
        );
    }
    let png = dir.join("report.png");
    let shot = format!("--screenshot={}", png.display());
    browse(browser, &[&shot, "--window-size=1100,2400"], &page);
    let (pixels, width) = decode_png(&std::fs::read(&png).unwrap());
    assert_eq!(width, 1100);
    let colours: HashSet<[u8; 4]> = pixels.iter().copied().collect();
    let inked = pixels.iter().filter(|p| p[..3] != [255, 255, 255]).count();
    assert!(
        colours.len() > 30,
        "{}: {} colours",
        png.display(),
        colours.len()
    );
    assert!(
        inked as f64 > 0.02 * pixels.len() as f64,
        "{}: {inked} of {} pixels not white",
        png.display(),
        pixels.len()
    );
}

#[test]
fn every_examples_report_loads_in_a_browser() {
    let Some(browser) = chromium() else {
        return;
    };
    let dir = temp("edl-html", "reports");
    std::fs::create_dir_all(&dir).unwrap();
    let ex = examples().canonicalize().unwrap();
    let run = ["Summary", "Events", "Warnings", "Plots", "Provenance"];
    for (case, extra) in [
        ("stratos3_wind", Some("Envelope checks")),
        ("stratos3_tumsim", None),
        ("payload_attitude_handoff", Some("Hand-off")),
    ] {
        let out = dir.join(case);
        let file = ex.join(format!("{case}.ron"));
        let o = edl(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
        let wrote = last_line(&o);
        assert!(
            wrote.starts_with("wrote ") && wrote.contains(", report.html and plots to "),
            "{wrote}"
        );
        let mut headings = run.to_vec();
        headings.extend(extra);
        check_report(browser, &out, &headings);
    }
    let text = std::fs::read_to_string(ex.join("stratos3_dispersion.ron")).unwrap();
    assert!(text.contains("runs: 2000,") && text.contains("base: File(\"stratos3_wind.ron\")"));
    let text = text.replace("runs: 2000,", "runs: 200,").replace(
        "base: File(\"stratos3_wind.ron\")",
        &format!("base: File(\"{}\")", ex.join("stratos3_wind.ron").display()),
    );
    let dispersion = dir.join("dispersion.ron");
    std::fs::write(&dispersion, text).unwrap();
    let study = [
        "Summary",
        "Envelope checks and constraints",
        "Key metrics",
        "Warnings and notes",
        "Plots",
        "Provenance",
    ];
    // The 10 000-run Monte Carlo of the speed target (issue 18) renders too.
    for (file, extra) in [
        (ex.join("stratos3_grid.ron"), "Optimum"),
        (dispersion, "Landing dispersion"),
        (ex.join("stratos3_montecarlo.ron"), "Landing dispersion"),
    ] {
        let out = dir.join(file.file_stem().unwrap());
        let o = study_run(&file, &out, &[]);
        let report = format!(
            "report: {} and {}",
            out.join("report.html").display(),
            out.join("summary.md").display()
        );
        assert_eq!(last_line(&o), report);
        let mut headings = study.to_vec();
        headings.push(extra);
        check_report(browser, &out, &headings);
    }
    // --no-report leaves it out, of a run and of a study, and changes nothing else.
    let out = dir.join("no_report");
    let file = ex.join("stratos3_wind.ron");
    let o = edl(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-report",
    ]);
    assert_eq!(code(&o), 0);
    assert!(out.join("summary.json").is_file() && !out.join("report.html").exists());
    assert!(!last_line(&o).contains("report.html"), "{}", last_line(&o));
    let out = dir.join("grid_no_report");
    let o = study_run(&ex.join("stratos3_grid.ron"), &out, &["--no-report"]);
    assert_eq!(
        last_line(&o),
        format!("report: {}", out.join("summary.md").display())
    );
    assert!(!out.join("report.html").exists());
    let with_report = outputs_but_the_report(&dir.join("stratos3_grid"));
    let without = outputs_but_the_report(&out);
    assert!(with_report.len() > 10, "{} files", with_report.len());
    assert_eq!(
        with_report.iter().map(|f| &f.0).collect::<Vec<_>>(),
        without.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for (a, b) in with_report.iter().zip(&without) {
        assert!(a.1 == b.1, "{} differs with --no-report", a.0);
    }
}

/// The last line `edl` printed on stdout.
fn last_line(o: &std::process::Output) -> String {
    let text = String::from_utf8_lossy(&o.stdout);
    text.lines().last().unwrap_or_default().to_string()
}

/// `edl study FILE --out OUT ARGS...`, which must succeed.
fn study_run(file: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec![
        "study",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend(args);
    let o = edl(&all);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// The files of an output folder by name, with their bytes, without report.html (and the
/// test's report.png); the list of outputs (`.edl-outputs`) with report.html's line removed.
fn outputs_but_the_report(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .map(|e| (e.file_name().into_string().unwrap(), e.path()))
        .filter(|(name, _)| name != "report.html" && name != "report.png")
        .map(|(name, path)| {
            let bytes = std::fs::read(path).unwrap();
            let bytes = if name == ".edl-outputs" {
                String::from_utf8(bytes)
                    .unwrap()
                    .lines()
                    .filter(|l| *l != "report.html")
                    .collect::<Vec<_>>()
                    .join("\n")
                    .into_bytes()
            } else {
                bytes
            };
            (name, bytes)
        })
        .collect();
    files.sort();
    files
}
