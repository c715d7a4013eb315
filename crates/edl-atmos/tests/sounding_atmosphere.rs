//! The atmosphere of a sounding: its levels below the top, continuous at the top, blended into
//! US76 above over the blending height and equal to it beyond; an error below the bottom.

use edl_atmos::{AtmosError, Atmosphere, AtmosphereModel, LoadedAtmosphere, SoundingFormat, Us76};

const R_AIR: f64 = 8314.32 / 28.9644;

fn close_rel(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// A CSV sounding from 100 m to 20 km (every 100 m up to 1 km, then every km): US76 warmer by
/// 5 K and with 2 % more pressure.
fn write_sounding(dir: &std::path::Path) -> std::path::PathBuf {
    let us76 = Us76::new();
    let mut text =
        String::from("# US76 + 5 K, pressure x 1.02\naltitude_m,temperature_k,pressure_pa\n");
    let mut levels: Vec<f64> = (1..=10).map(|k| 100.0 * k as f64).collect();
    levels.extend((2..=20).map(|k| 1000.0 * k as f64));
    for z in levels {
        let s = us76.state(z).unwrap_or_else(|e| panic!("{e}"));
        text.push_str(&format!(
            "{z},{},{}\n",
            s.temperature_k + 5.0,
            s.pressure_pa * 1.02
        ));
    }
    let path = dir.join("warm.csv");
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{e}"));
    path
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-atmos-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

fn model(path: &str, blending_height_m: f64) -> AtmosphereModel {
    AtmosphereModel::Sounding {
        path: path.to_string(),
        format: SoundingFormat::Auto,
        blending_height_m,
    }
}

#[test]
fn the_sounding_below_its_top_then_blended_into_us76() {
    let dir = temp_dir("blend");
    write_sounding(&dir);
    let atmosphere = model("warm.csv", 10_000.0)
        .load(Some(&dir))
        .unwrap_or_else(|e| panic!("{e}"));
    let us76 = Us76::new();
    let us = |z: f64| us76.state(z).unwrap_or_else(|e| panic!("{e}"));
    let at = |z: f64| atmosphere.state(z).unwrap_or_else(|e| panic!("{z}: {e}"));

    // At a level: the file's values; ρ = p/(R T), a = √(1.4 R T), R = 287.053 J/(kg K).
    let s = at(5000.0);
    let t = us(5000.0).temperature_k + 5.0;
    let p = us(5000.0).pressure_pa * 1.02;
    assert!(close_rel(s.temperature_k, t, 1e-12));
    assert!(close_rel(s.pressure_pa, p, 1e-12));
    assert!(close_rel(s.density_kg_m3, p / (R_AIR * t), 1e-12));
    assert!(close_rel(
        s.speed_of_sound_m_s,
        (1.4 * R_AIR * t).sqrt(),
        1e-12
    ));

    // Continuous at the top (20 km): just below and just above agree to the step.
    let (below, above) = (at(20_000.0 - 1e-6), at(20_000.0 + 1e-6));
    assert!((below.temperature_k - above.temperature_k).abs() < 1e-6);
    assert!(close_rel(below.pressure_pa, above.pressure_pa, 1e-9));
    assert!(close_rel(below.density_kg_m3, above.density_kg_m3, 1e-9));
    assert!(close_rel(
        below.speed_of_sound_m_s,
        above.speed_of_sound_m_s,
        1e-9
    ));
    // and at the top itself it is the sounding's level
    assert!(close_rel(
        at(20_000.0).temperature_k,
        us(20_000.0).temperature_k + 5.0,
        1e-12
    ));

    // Halfway through the blending height (25 km): f = 1/2, so T = T_US76 + 2.5 K and
    // p = p_US76·1.02^½.
    let s = at(25_000.0);
    assert!(close_rel(
        s.temperature_k,
        us(25_000.0).temperature_k + 2.5,
        1e-12
    ));
    assert!(close_rel(
        s.pressure_pa,
        us(25_000.0).pressure_pa * 1.02f64.sqrt(),
        1e-12
    ));
    assert!(close_rel(
        s.density_kg_m3,
        s.pressure_pa / (R_AIR * s.temperature_k),
        1e-12
    ));

    // From top + H_b (30 km) up: US76 itself.
    for z in [30_000.0, 30_001.0, 50_000.0, 120_000.0, 900_000.0] {
        assert_eq!(at(z), us(z), "{z}");
    }
    // Above 1000 km: an error, as US76.
    assert!(atmosphere.state(1.1e6).is_err());

    // Below the lowest level (100 m): an error naming the range.
    match atmosphere.state(50.0) {
        Err(AtmosError::OutsideTable { min_m, .. }) => assert_eq!(min_m, 100.0),
        other => panic!("{other:?}"),
    }
    let LoadedAtmosphere::Sounding(a) = &atmosphere else {
        panic!("not a sounding atmosphere");
    };
    assert_eq!(a.sounding_range_m(), (100.0, 20_000.0));
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_example_sounding_serves_as_atmosphere() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/soundings");
    let atmosphere = model("el_arenosillo.txt", 10_000.0)
        .load(Some(&dir))
        .unwrap_or_else(|e| panic!("{e}"));
    // the surface row: 1015.0 hPa, 21.0 °C → 101 500 Pa, 294.15 K, ρ = 101 500/(287.053·294.15)
    let s = atmosphere.state(0.0).unwrap_or_else(|e| panic!("{e}"));
    assert!(close_rel(s.temperature_k, 294.15, 1e-12));
    assert!(close_rel(s.pressure_pa, 101_500.0, 1e-12));
    assert!(
        close_rel(s.density_kg_m3, 1.202_084_481, 1e-9),
        "{}",
        s.density_kg_m3
    );
    // US76 from the top (32 000 gpm = 32 161.9 m) plus 10 km
    let us76 = Us76::new();
    let z = 42_200.0;
    assert_eq!(atmosphere.state(z).ok(), us76.state(z).ok());
}

#[test]
fn bad_sounding_atmospheres_are_rejected() {
    let dir = temp_dir("bad-atmos");
    write_sounding(&dir);
    // the blending height out of range names the field
    match model("warm.csv", 10.0).load(Some(&dir)) {
        Err(e @ AtmosError::InvalidParameter { .. }) => {
            let (field, value, reason) = e.parameter().unwrap_or_default();
            assert_eq!(
                (field.as_str(), value.as_str()),
                ("blending_height_m", "10")
            );
            assert!(reason.contains("[100, 100000] m"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // an empty path
    match model("", 10_000.0).load(Some(&dir)) {
        Err(e) => assert_eq!(e.parameter().map(|p| p.0), Some("path".to_string())),
        Ok(_) => panic!("accepted an empty path"),
    }
    // a sounding with wind only has no atmosphere
    std::fs::write(
        dir.join("wind.csv"),
        "altitude_m,speed_m_s,from_deg\n0,1,0\n100,2,0\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    match model("wind.csv", 10_000.0).load(Some(&dir)) {
        Err(AtmosError::InvalidSounding { reason, .. }) => {
            assert!(reason.contains("at least 2 levels"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    // a missing file
    assert!(matches!(
        model("missing.txt", 10_000.0).load(Some(&dir)),
        Err(AtmosError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_case_file_spelling_has_defaults() {
    let m: AtmosphereModel =
        ron::from_str("Sounding(path: \"s.txt\")").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m, model("s.txt", 10_000.0));
    let m: AtmosphereModel =
        ron::from_str("Sounding(path: \"s.csv\", format: Csv, blending_height_m: 5000.0)")
            .unwrap_or_else(|e| panic!("{e}"));
    let value = serde_json::to_value(&m).unwrap_or_else(|e| panic!("{e}"));
    let back: AtmosphereModel = serde_json::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back, m);
}
