//! TumSim with the edl-atmos wind variants: a `Sounding` wind read relative to the case folder
//! (and rejected before the run when bad), a sounding atmosphere checked against the ground, and
//! the surface layer referred to `stop.ground_altitude_m`.

use edl_tumsim::{CaseError, TumSimCase};

/// A 2 kg sphere-like body dropped from 1500 m over a ground at 100 m, with `extra` fields.
fn case_text(extra: &str) -> String {
    format!(
        r#"TumSimCase(
    earth: Spherical(radius_m: 6371000.0, rotation_rad_s: 0.0),
    {extra}
    body: (mass_kg: 2.0, inertia_kg_m2: (ixx: 0.1, iyy: 0.1, izz: 0.1)),
    aero: Drag(reference_area_m2: 0.05, cd: Constant(1.0)),
    initial: (latitude_deg: 37.1, longitude_deg: -6.73, altitude_m: 1500.0),
    stop: (end_time_s: 300.0, ground_altitude_m: 100.0),
    output: (output_step_s: 1.0),
)"#
    )
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-tumsim-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

const DASHES: &str =
    "-----------------------------------------------------------------------------";

/// A UWyo listing with winds at 0, 779 and 1500 geopotential metres (lines 5-7).
fn uwyo(rows: &[&str]) -> String {
    let mut lines = vec![
        DASHES.to_string(),
        "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV".to_string(),
        "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K ".to_string(),
        DASHES.to_string(),
    ];
    lines.extend(rows.iter().map(|r| r.to_string()));
    lines.join("\n") + "\n"
}

const ROWS: [&str; 3] = [
    " 1013.0      0   15.0   10.0     72   7.70    270     20  288.1  310.0  289.5",
    "  925.0    779   11.0    5.0     66   5.89    280     25  291.0  308.6  292.1",
    "  850.0   1500    6.0    0.0     65   4.50    290     30  294.5  307.6  295.3",
];

fn parse(text: &str) -> TumSimCase {
    TumSimCase::from_ron_str(text, "case.ron").unwrap_or_else(|e| panic!("{e}"))
}

/// The error of a case file that parsing (which validates the fields) rejects.
fn rejected(text: &str) -> String {
    match TumSimCase::from_ron_str(text, "case.ron") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted {text}"),
    }
}

fn last(out: &edl_tumsim::RunOutput, column: &str) -> f64 {
    out.series(column)
        .and_then(|s| s.last().copied())
        .unwrap_or_else(|| panic!("no column {column}"))
}

#[test]
fn a_sounding_wind_is_read_relative_to_the_case_folder() {
    let dir = temp_dir("sounding-wind");
    std::fs::write(dir.join("sounding.txt"), uwyo(&ROWS)).unwrap_or_else(|e| panic!("{e}"));
    let case = parse(&case_text("wind: Sounding(path: \"sounding.txt\"),"));
    case.validate_in(Some(&dir))
        .unwrap_or_else(|e| panic!("{e}"));
    // relative to the working directory there is no such file: `wind.path`
    match case.validate_in(None) {
        Err(CaseError::Invalid { field, reason, .. }) => {
            assert_eq!(field, "wind.path");
            assert!(reason.contains("sounding.txt"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let out = edl_tumsim::run_in(&case, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));

    // The same run with the sounding's levels written as a table by hand: geometric altitudes
    // z = R_E·H/(R_E − H) (0, 779.095475, 1500.354037 m), components −s·(cos φ, sin φ) of the
    // speeds 20, 25, 30 kn (× 1852/3600 m/s) from 270°, 280°, 290°.
    let kn = 1852.0 / 3600.0;
    let levels = [
        (0.0, 20.0, 270.0),
        (779.0, 25.0, 280.0),
        (1500.0, 30.0, 290.0),
    ];
    let r_e = 6_356_766.0;
    let alt: Vec<String> = levels
        .iter()
        .map(|l| format!("{:?}", r_e * l.0 / (r_e - l.0)))
        .collect();
    let north: Vec<String> = levels
        .iter()
        .map(|l| format!("{:?}", -l.1 * kn * f64::to_radians(l.2).cos()))
        .collect();
    let east: Vec<String> = levels
        .iter()
        .map(|l| format!("{:?}", -l.1 * kn * f64::to_radians(l.2).sin()))
        .collect();
    let table = parse(&case_text(&format!(
        "wind: Table(altitude_m: [{}], north_m_s: [{}], east_m_s: [{}]),",
        alt.join(", "),
        north.join(", "),
        east.join(", ")
    )));
    let reference = edl_tumsim::run(&table).unwrap_or_else(|e| panic!("{e}"));
    for column in ["latitude_deg", "longitude_deg", "time_s"] {
        let (a, b) = (last(&out, column), last(&reference, column));
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1.0),
            "{column}: {a} vs {b}"
        );
    }
    // and the westerly carried the body east
    let calm = edl_tumsim::run(&parse(&case_text(""))).unwrap_or_else(|e| panic!("{e}"));
    assert!(last(&out, "longitude_deg") > last(&calm, "longitude_deg") + 1e-4);
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_bad_sounding_is_rejected_before_the_run() {
    let dir = temp_dir("bad-sounding");
    // line 6 (the second row) has a direction "2B0"
    let bad = [ROWS[0], &ROWS[1].replacen("    280", "    2B0", 1), ROWS[2]];
    std::fs::write(dir.join("bad.txt"), uwyo(&bad)).unwrap_or_else(|e| panic!("{e}"));
    let case = parse(&case_text("wind: Sounding(path: \"bad.txt\"),"));
    // the fields alone are fine; reading the file is not
    assert!(case.validate().is_ok());
    match case.validate_in(Some(&dir)) {
        Err(CaseError::Invalid { field, reason, .. }) => {
            assert_eq!(field, "wind.path");
            assert!(
                reason.contains("bad.txt:6:") && reason.contains("DRCT"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    // a sounding without wind columns
    std::fs::write(
        dir.join("nowind.txt"),
        "   PRES   HGHT   TEMP\n    hPa     m      C\n-----------------\n 1013.0      0   15.0\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let case = parse(&case_text(
        "wind: Sounding(path: \"nowind.txt\", format: Uwyo),",
    ));
    match case.validate_in(Some(&dir)) {
        Err(CaseError::Invalid { field, reason, .. }) => {
            assert_eq!(field, "wind.path");
            assert!(reason.contains("no wind"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // a field error is found when the case is read (it validates) and names the field, the
    // value and the range
    let message = rejected(&case_text(
        "wind: TableFrom(altitude_m: [0.0, 10.0], speed_m_s: [1.0, -2.0], from_deg: [0.0, 0.0]),",
    ));
    assert!(
        message.contains("`wind.speed_m_s[1]` = -2") && message.contains("[0, 1000] m/s"),
        "{message}"
    );
    let message = rejected(&case_text(
        "wind: ConstantFrom(speed_m_s: 3.0, from_deg: 400.0),",
    ));
    assert!(
        message.contains("`wind.from_deg` = 400") && message.contains("[0, 360) deg"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_sounding_atmosphere_must_reach_the_ground() {
    let dir = temp_dir("sounding-atmos");
    // the lowest level at 779 gpm (779.1 m) is above the ground at 100 m
    std::fs::write(dir.join("high.txt"), uwyo(&ROWS[1..])).unwrap_or_else(|e| panic!("{e}"));
    let case = parse(&case_text("atmosphere: Sounding(path: \"high.txt\"),"));
    match case.validate_in(Some(&dir)) {
        Err(CaseError::Invalid { field, .. }) => assert_eq!(field, "stop.ground_altitude_m"),
        other => panic!("{other:?}"),
    }
    // from 0 m it is accepted, and the same file serves as wind
    std::fs::write(dir.join("full.txt"), uwyo(&ROWS)).unwrap_or_else(|e| panic!("{e}"));
    let case = parse(&case_text(
        "atmosphere: Sounding(path: \"full.txt\"), wind: Sounding(path: \"full.txt\"),",
    ));
    case.validate_in(Some(&dir))
        .unwrap_or_else(|e| panic!("{e}"));
    let out = edl_tumsim::run_in(&case, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));
    assert!((last(&out, "altitude_m") - 100.0).abs() < 1e-6);
    // the blending height is a checked field
    let message = rejected(&case_text(
        "atmosphere: Sounding(path: \"full.txt\", blending_height_m: 1.0),",
    ));
    assert!(
        message.contains("`atmosphere.blending_height_m` = 1"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_surface_layer_is_referred_to_the_cases_ground() {
    // A power law with α = 1 from a ground at 100 m to a single level of 10 m/s from 270° at
    // 500 m is the straight line u = 10·(z − 100)/400: the same wind as the table
    // (100 m: 0, 500 m: 10 m/s) without a layer. Were the layer referred to altitude 0, the
    // wind at 300 m would be 6 m/s instead of 5 and the runs would differ.
    let layer = parse(&case_text(
        "wind: TableFrom(altitude_m: [500.0], speed_m_s: [10.0], from_deg: [270.0], surface_layer: PowerLaw(exponent: 1.0)),",
    ));
    let line = parse(&case_text(
        "wind: Table(altitude_m: [100.0, 500.0], north_m_s: [0.0, 0.0], east_m_s: [0.0, 10.0]),",
    ));
    let (a, b) = (
        edl_tumsim::run(&layer).unwrap_or_else(|e| panic!("{e}")),
        edl_tumsim::run(&line).unwrap_or_else(|e| panic!("{e}")),
    );
    let dlon = last(&a, "longitude_deg") - last(&b, "longitude_deg");
    // 1e-10 deg is 9 µm on the ground (the two runs differ by rounding and the steps the
    // integrator picks)
    assert!(dlon.abs() < 1e-10, "{dlon}");
    assert!((last(&a, "time_s") - last(&b, "time_s")).abs() < 1e-9);
    // the layer referred to altitude 0 instead: the line through (0 m, 0) and (500 m, 10 m/s),
    // a drift more than 1e-6 deg (0.09 m) different
    let ground_zero = parse(&case_text(
        "wind: Table(altitude_m: [0.0, 500.0], north_m_s: [0.0, 0.0], east_m_s: [0.0, 10.0]),",
    ));
    let c = edl_tumsim::run(&ground_zero).unwrap_or_else(|e| panic!("{e}"));
    let wrong = last(&c, "longitude_deg") - last(&a, "longitude_deg");
    assert!(wrong.abs() > 1e-6, "{wrong}");
}
