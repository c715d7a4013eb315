//! Zones as constraints of a grid search, the landing outputs of a study, and their merge from
//! shards (byte for byte what one machine writes), on a closed-form "landing" simulator.

use std::path::PathBuf;
use std::sync::Arc;

use edl_study::load::{RunOptions, parse_study_text, run_study};
use edl_study::sim::TypedSim;
use edl_study::study::Study;
use edl_study::{StudyError, merge};
use serde::{Deserialize, Serialize};

/// A case that lands where it is told to.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Drop {
    latitude_deg: f64,
    longitude_deg: f64,
}

fn run(c: &Drop) -> Result<serde_json::Value, edl_study::sim::SimFailure> {
    Ok(serde_json::json!({"landing": {
        "latitude_deg": c.latitude_deg,
        "longitude_deg": c.longitude_deg,
        "speed_m_s": 5.0 + c.latitude_deg - 36.0,
    }}))
}

fn study(text: &str) -> Result<Study, StudyError> {
    let spec = parse_study_text(text, "zones.ron")?;
    let sim = TypedSim::<Drop>::new("drop", |_| Ok(()), run);
    let base = serde_json::to_value(Drop {
        latitude_deg: 36.45,
        longitude_deg: -7.5,
    })
    .unwrap();
    Study::new(spec, text.into(), "zones.ron".into(), Arc::new(sim), base)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-zones-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// An 11 × 11 grid over 36.0…37.0° N, 8…7° W; the recovery zone 36.25…36.65° N,
/// 7.75…7.25° W with a hole 36.35…36.45° N, 7.55…7.45° W; a keep-out circle of 6 km
/// around 36.6° N, 7.3° W.
const GRID: &str = r#"Study(
    base: File("drop.ron"),
    method: Grid(axes: [
        (parameter: "latitude_deg", values: Linspace(start: 36.0, end: 37.0, count: 11)),
        (parameter: "longitude_deg", values: Linspace(start: -8.0, end: -7.0, count: 11)),
    ]),
    constraints: [InRecoveryZone, OutsideKeepOutZones],
    objective: Some(Minimize("landing.speed_m_s")),
    landing: Some((
        recovery_zone: Some((name: "box with a hole", shape: Polygon(coordinates: [
            [[-7.75, 36.25], [-7.25, 36.25], [-7.25, 36.65], [-7.75, 36.65], [-7.75, 36.25]],
            [[-7.55, 36.35], [-7.55, 36.45], [-7.45, 36.45], [-7.45, 36.35], [-7.55, 36.35]],
        ]))),
        keep_out: [(name: "buoy", shape: Circle(latitude_deg: 36.6, longitude_deg: -7.3, radius_m: 6000.0))],
    )),
)"#;

#[test]
fn zones_constrain_a_grid_search() {
    let s = study(GRID).unwrap();
    let dir = temp("grid");
    let out = run_study(&s, &dir, &RunOptions::default(), None).unwrap();
    let a = out.analysis.unwrap();
    // Inside the box: latitudes 36.3, 36.4, 36.5, 36.6 × longitudes −7.7 … −7.3 (20 points),
    // less the hole's (36.4, −7.5): 19; less the keep-out circle's grid points within 6 km of
    // (36.6, −7.3): only (36.6, −7.3) itself (the next, 36.6/−7.4, is 8.95 km away): 18.
    assert_eq!(a.feasible.len(), 18, "{:?}", a.feasible);
    let l = a.landing.as_ref().unwrap();
    let rec = &l.zones[0];
    assert_eq!((rec.count, rec.n), (121 - 19, 121));
    assert_eq!(l.zones[1].count, 1);
    // The optimum: lowest speed = lowest latitude among the feasible: 36.3° N, the first of
    // them in grid order (longitude −7.7°).
    let best = out.table.row(a.optimum.unwrap());
    assert_eq!(best.inputs, vec![36.3, -7.7]);
    let labels: Vec<&str> = a.violations.iter().map(|v| v.0.as_str()).collect();
    assert!(
        labels.contains(&"violates: lands in the recovery zone"),
        "{labels:?}"
    );
    for f in [
        "dispersion.json",
        "landing.geojson",
        "landing.kml",
        "landing_map.svg",
        "feasible.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(summary.contains("## Landing dispersion"));
    assert!(
        summary.contains("landing outside the recovery zone \"box with a hole\" | 102 | 121 |"),
        "{summary}"
    );
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("dispersion.json")).unwrap())
            .unwrap();
    assert_eq!(
        d["zones"][1]["run_indices"],
        serde_json::json!([7 * 11 - 11 + 7])
    );
    // The grid's mean is its centre, 36.5° N, 7.5° W (symmetric in the plane to first order).
    let lat = d["dispersion"]["mean"]["latitude_deg"].as_f64().unwrap();
    let lon = d["dispersion"]["mean"]["longitude_deg"].as_f64().unwrap();
    assert!(
        (lat - 36.5).abs() < 2e-3 && (lon + 7.5).abs() < 1e-6,
        "{lat} {lon}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_merge_into_the_same_landing_outputs() {
    let s = study(GRID).unwrap();
    let whole = temp("whole");
    run_study(&s, &whole, &RunOptions::default(), None).unwrap();
    let (a, b, merged) = (temp("a"), temp("b"), temp("merged"));
    for (dir, range) in [(&a, 0..50), (&b, 50..121)] {
        let o = RunOptions {
            threads: Some(2),
            runs: Some(range),
            ..RunOptions::default()
        };
        run_study(&s, dir, &o, None).unwrap();
        assert!(dir.join("geo.json").is_file());
    }
    merge(&[b.clone(), a.clone()], &merged).unwrap();
    for f in [
        "dispersion.json",
        "landing.geojson",
        "landing.kml",
        "landing_map.svg",
        "summary.md",
        "feasible.csv",
    ] {
        let x = std::fs::read(whole.join(f)).unwrap();
        let y = std::fs::read(merged.join(f)).unwrap();
        assert!(x == y, "{f} differs after the merge");
    }
    // A geo.json edited after the shard was written is caught by its checksum.
    let text = std::fs::read_to_string(a.join("geo.json")).unwrap();
    std::fs::write(a.join("geo.json"), text.replace("buoy", "bouy")).unwrap();
    let e = merge(&[a.clone(), b.clone()], &temp("merged2")).unwrap_err();
    assert!(e.to_string().contains("geo.json"), "{e}");
    for d in [whole, a, b, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn zone_errors_name_their_field_and_place() {
    let bad_radius = GRID.replace("radius_m: 6000.0", "radius_m: -3.0");
    let s = study(&bad_radius).unwrap();
    let e = run_study(&s, &temp("bad"), &RunOptions::default(), None).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("landing.keep_out[0].shape.radius_m"), "{msg}");
    assert!(msg.contains("-3 must lie in [1, 2e7] m"), "{msg}");
    // Line 14 of GRID, the column of `radius_m` in it.
    let col = GRID.lines().nth(13).unwrap().find("radius_m").unwrap() + 1;
    assert!(msg.starts_with(&format!("zones.ron:14:{col}: ")), "{msg}");
    let open_ring = GRID.replace(
        "[-7.75, 36.65], [-7.75, 36.25]],",
        "[-7.75, 36.65], [-7.7, 36.25]],",
    );
    let e = run_study(
        &study(&open_ring).unwrap(),
        &temp("bad2"),
        &RunOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("landing.recovery_zone.shape.coordinates[0]"),
        "{e}"
    );
    assert!(e.to_string().contains("not closed"), "{e}");
    let no_zone = GRID.replace("keep_out: [(name: \"buoy\", shape: Circle(latitude_deg: 36.6, longitude_deg: -7.3, radius_m: 6000.0))],", "");
    let e = run_study(
        &study(&no_zone).unwrap(),
        &temp("bad3"),
        &RunOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("`OutsideKeepOutZones` needs at least one `keep_out` zone"),
        "{e}"
    );
    let bad_p = GRID.replace(
        "landing: Some((",
        "landing: Some((probabilities: [0.5, 1.5],",
    );
    let e = run_study(
        &study(&bad_p).unwrap(),
        &temp("bad4"),
        &RunOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("landing.probabilities[1]")
            && e.to_string().contains("1.5 must lie in [0.01, 0.9999]"),
        "{e}"
    );
    let bad_color = GRID.replace(
        "landing: Some((",
        "landing: Some((color_by: Some(\"landing.sped_m_s\"),",
    );
    let e = run_study(
        &study(&bad_color).unwrap(),
        &temp("bad5"),
        &RunOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("unknown metric `landing.sped_m_s`"),
        "{e}"
    );
}
