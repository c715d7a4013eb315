//! Real GIS software reads every export (issue 16): GDAL's `ogrinfo` opens the landing.geojson
//! and landing.kml of a Monte Carlo (examples/stratos3_dispersion.ron with 30 runs) and the
//! trajectory.geojson and trajectory.kml of a run (examples/stratos3_wind.ron); the feature
//! counts per layer (`ogrinfo -al -so`), the geometry counts per type and a landing point read
//! back (`ogrinfo -al -q`, within 1e-7°) are checked.
//!
//! Without `ogrinfo` (Debian package gdal-bin, installed by .ci/run) the test fails under CI
//! (the environment variable `CI` set) and is skipped with a note otherwise.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use common::{code, edl, examples, temp};

fn ogrinfo(args: &[&str], file: &Path) -> String {
    let out = Command::new("ogrinfo")
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("cannot start ogrinfo: {e}"));
    assert!(
        out.status.success(),
        "ogrinfo {args:?} {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Whether to run: ogrinfo present; absent, a failure under CI and a skip otherwise.
fn have_ogrinfo() -> bool {
    let present = Command::new("ogrinfo")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !present {
        assert!(
            std::env::var_os("CI").is_none(),
            "ogrinfo (GDAL, Debian package gdal-bin) is missing, and CI is set: .ci/run installs it"
        );
        eprintln!(
            "note: ogrinfo (GDAL, package gdal-bin) not found: the GIS read-back test is skipped"
        );
    }
    present
}

/// Feature count per layer from `ogrinfo -al -so`.
fn layer_counts(file: &Path) -> BTreeMap<String, usize> {
    let text = ogrinfo(&["-al", "-so"], file);
    let mut out = BTreeMap::new();
    let mut layer = String::new();
    for line in text.lines() {
        if let Some(name) = line.strip_prefix("Layer name: ") {
            layer = name.trim().to_string();
        } else if let Some(n) = line.strip_prefix("Feature Count: ") {
            out.insert(layer.clone(), n.trim().parse().unwrap());
        }
    }
    out
}

/// Geometry count per WKT type and the features' text blocks from `ogrinfo -al -q`.
fn features(file: &Path) -> (BTreeMap<String, usize>, Vec<String>) {
    let text = ogrinfo(&["-al", "-q"], file);
    let blocks: Vec<String> = text
        .split("OGRFeature(")
        .skip(1)
        .map(str::to_string)
        .collect();
    let mut types = BTreeMap::new();
    for b in &blocks {
        for line in b.lines() {
            let t = line.trim_start();
            for kind in ["POINT", "LINESTRING", "POLYGON", "MULTIPOLYGON"] {
                if t.starts_with(&format!("{kind} ")) {
                    *types.entry(kind.to_string()).or_insert(0) += 1;
                }
            }
        }
    }
    (types, blocks)
}

/// (longitude, latitude) of the POINT of the feature whose block holds `needle`.
fn point_of(blocks: &[String], needle: &str) -> (f64, f64) {
    let b = blocks
        .iter()
        .find(|b| b.contains(needle))
        .unwrap_or_else(|| panic!("no feature with {needle}"));
    let line = b
        .lines()
        .map(str::trim_start)
        .find(|l| l.starts_with("POINT "))
        .unwrap_or_else(|| panic!("no POINT in {b}"));
    let inner = line.split(['(', ')']).nth(1).unwrap();
    let v: Vec<f64> = inner
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    (v[0], v[1])
}

fn csv_column(text: &str, name: &str, row: usize) -> f64 {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    let line = lines.nth(row).unwrap();
    line.split(',').nth(k).unwrap().parse().unwrap()
}

fn counts(pairs: &[(&str, usize)]) -> BTreeMap<String, usize> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

#[test]
fn ogrinfo_reads_every_export() {
    if !have_ogrinfo() {
        return;
    }
    let dir = temp("edl-gis", "exports");
    std::fs::create_dir_all(&dir).unwrap();
    let ex = examples().canonicalize().unwrap();
    let text = std::fs::read_to_string(ex.join("stratos3_dispersion.ron")).unwrap();
    assert!(text.contains("runs: 2000,") && text.contains("base: File(\"stratos3_wind.ron\")"));
    let text = text.replace("runs: 2000,", "runs: 30,").replace(
        "base: File(\"stratos3_wind.ron\")",
        &format!("base: File(\"{}\")", ex.join("stratos3_wind.ron").display()),
    );
    let study = dir.join("study.ron");
    std::fs::write(&study, text).unwrap();
    let out = dir.join("study");
    let o = edl(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(
        printed.contains("Landing dispersion (30 runs)"),
        "{printed}"
    );
    assert!(
        printed.contains("P(landing outside the recovery zone \"recovery area at sea\")"),
        "{printed}"
    );

    // 30 landings, the nominal landing, the mean, 6 ellipses, 2 zones, the launch site and
    // the nominal trajectory.
    let geojson = out.join("landing.geojson");
    assert_eq!(layer_counts(&geojson), counts(&[("landing", 42)]));
    let (types, blocks) = features(&geojson);
    assert_eq!(
        types,
        counts(&[("POINT", 33), ("POLYGON", 8), ("LINESTRING", 1)])
    );
    let kml = out.join("landing.kml");
    assert_eq!(
        layer_counts(&kml),
        counts(&[
            ("Landing points", 30),
            ("Dispersion", 8),
            ("Zones", 2),
            ("Nominal flight", 2)
        ])
    );
    let (kml_types, kml_blocks) = features(&kml);
    assert_eq!(
        kml_types,
        counts(&[("POINT", 33), ("POLYGON", 8), ("LINESTRING", 1)])
    );
    // Run 7's landing point read back from both, against runs.csv (17 significant digits).
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let (lat, lon) = (
        csv_column(&runs, "landing.latitude_deg", 7),
        csv_column(&runs, "landing.longitude_deg", 7),
    );
    for (what, b) in [("GeoJSON", &blocks), ("KML", &kml_blocks)] {
        let (x, y) = point_of(b, "= run 7\n");
        assert!(
            (x - lon).abs() < 1e-7 && (y - lat).abs() < 1e-7,
            "{what}: ({x}, {y}) vs ({lon}, {lat})"
        );
    }

    let run = dir.join("run");
    let o = edl(&[
        "run",
        ex.join("stratos3_wind.ron").to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let lat = summary["landing"]["latitude_deg"].as_f64().unwrap();
    let lon = summary["landing"]["longitude_deg"].as_f64().unwrap();
    for (file, layer) in [
        ("trajectory.geojson", "trajectory"),
        ("trajectory.kml", "Nominal flight"),
    ] {
        let path = run.join(file);
        assert_eq!(layer_counts(&path), counts(&[(layer, 3)]), "{file}");
        let (types, blocks) = features(&path);
        assert_eq!(types, counts(&[("POINT", 2), ("LINESTRING", 1)]), "{file}");
        let (x, y) = point_of(&blocks, "= landing\n");
        assert!(
            (x - lon).abs() < 1e-7 && (y - lat).abs() < 1e-7,
            "{file}: ({x}, {y}) vs ({lon}, {lat})"
        );
        let (x, y) = point_of(&blocks, "= launch site\n");
        assert!(
            (x + 6.734).abs() < 1e-9 && (y - 37.0967).abs() < 1e-9,
            "{file}: site ({x}, {y})"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
