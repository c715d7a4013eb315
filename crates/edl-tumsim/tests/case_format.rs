//! The case file format: parsing, validation messages, the serde_json round trip, outputs.

mod common;

use common::{load_case, workspace_root};
use edl_tumsim::{CaseError, TumSimCase};

const CASES: [&str; 7] = [
    "validation/cases/nesc_01.ron",
    "validation/cases/nesc_02.ron",
    "validation/cases/nesc_06.ron",
    "validation/cases/nesc_07.ron",
    "validation/cases/nesc_09.ron",
    "validation/cases/nesc_10.ron",
    "examples/stratos3_tumsim.ron",
];

const MINIMAL: &str = r#"TumSimCase(
    body: (mass_kg: 2.0, inertia_kg_m2: (ixx: 0.1, iyy: 0.2, izz: 0.25)),
    initial: (latitude_deg: 10.0, longitude_deg: 20.0, altitude_m: 1000.0),
    stop: (end_time_s: 2.0),
)"#;

#[test]
fn every_case_file_parses_and_round_trips_through_json() {
    for path in CASES {
        let case = load_case(path);
        let value = serde_json::to_value(&case).unwrap_or_else(|e| panic!("{path}: {e}"));
        let back: TumSimCase =
            serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("{path}: {e}"));
        let again = serde_json::to_value(&back).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(value, again, "{path}: JSON round trip is lossless");
        // RON round trip too.
        let ron_text = back.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
        assert!(ron_text.starts_with("TumSimCase("));
        let from_ron = TumSimCase::from_ron_str(&ron_text, path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            serde_json::to_value(&from_ron).ok(),
            Some(value),
            "{path}: RON round trip"
        );
    }
}

#[test]
fn options_may_be_written_bare_or_with_some() {
    for stop in ["stop_altitude_m: 1500.0", "stop_altitude_m: Some(1500.0)"] {
        let text = MINIMAL.replace("end_time_s: 2.0", &format!("end_time_s: 2.0, {stop}"));
        let c = TumSimCase::from_ron_str(&text, "o.ron").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.stop.stop_altitude_m, Some(1500.0));
        let again = c.to_ron_string().unwrap_or_else(|e| panic!("{e}"));
        let c2 = TumSimCase::from_ron_str(&again, "o2.ron").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c2.stop.stop_altitude_m, Some(1500.0));
    }
}

#[test]
fn json_path_override_changes_the_case() {
    let case = TumSimCase::from_ron_str(MINIMAL, "minimal.ron").unwrap_or_else(|e| panic!("{e}"));
    let mut v = serde_json::to_value(&case).unwrap_or_default();
    v["body"]["mass_kg"] = serde_json::json!(3.5);
    v["initial"]["altitude_m"] = serde_json::json!(2500.0);
    let c: TumSimCase = serde_json::from_value(v).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.body.mass_kg, 3.5);
    assert_eq!(c.initial.altitude_m, 2500.0);
    assert!(c.validate().is_ok());
}

#[test]
fn defaults_are_documented_values() {
    let c = TumSimCase::from_ron_str(MINIMAL, "minimal.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.output.output_step_s, 0.1);
    assert_eq!(c.earth, edl_tumsim::case::EarthModel::Wgs84);
    assert_eq!(c.gravity, edl_core::gravity::GravityModel::j2_wgs84());
    assert_eq!(c.stop.ground_altitude_m, 0.0);
    assert_eq!(
        c.integrator,
        edl_tumsim::case::Integrator::Dop853 {
            rtol: 1e-10,
            atol: 1e-10,
            max_step_s: None
        }
    );
}

#[test]
fn unknown_field_names_file_line_column_and_field() {
    let text = MINIMAL.replace(
        "stop: (end_time_s: 2.0)",
        "stop: (end_time_s: 2.0, end_tme_s: 3.0)",
    );
    match TumSimCase::from_ron_str(&text, "bad.ron") {
        Err(CaseError::Parse {
            location, field, ..
        }) => {
            assert_eq!(location.file, "bad.ron");
            assert_eq!(location.line, Some(4));
            assert!(location.column > Some(20), "column {:?}", location.column);
            assert_eq!(field, "stop.end_tme_s");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    let e = TumSimCase::from_ron_str(&text, "bad.ron")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(e.starts_with("bad.ron:4:"), "{e}");
}

#[test]
fn invalid_values_are_rejected_with_field_and_location() {
    let cases = [
        ("mass_kg: 2.0", "mass_kg: -2.0", "body.mass_kg", 2),
        ("izz: 0.25", "izz: 0.5", "body.inertia_kg_m2", 2), // 0.5 > 0.1 + 0.2
        (
            "latitude_deg: 10.0",
            "latitude_deg: 100.0",
            "initial.latitude_deg",
            3,
        ),
        (
            "altitude_m: 1000.0",
            "altitude_m: -1.0",
            "initial.altitude_m",
            3,
        ),
        ("end_time_s: 2.0", "end_time_s: 0.0", "stop.end_time_s", 4),
    ];
    for (from, to, field, line) in cases {
        let text = MINIMAL.replace(from, to);
        match TumSimCase::from_ron_str(&text, "v.ron") {
            Err(CaseError::Invalid {
                field: f, location, ..
            }) => {
                assert_eq!(f, field, "{to}");
                assert_eq!(location.line, Some(line), "{to}");
            }
            other => panic!("{to}: expected a validation error, got {other:?}"),
        }
    }
}

#[test]
fn bad_tables_are_rejected() {
    let aero = r#"aero: Axisymmetric(reference_area_m2: 0.06, reference_diameter_m: 0.28,
        cx: Table(mach: [0.0, 2.0, 1.0], alpha_total_deg: [0.0], values: [0.3, 0.4, 0.5]),
        cz_alpha: Constant(2.0), cm_alpha: Constant(-0.5)),
    initial:"#;
    let text = MINIMAL.replace("initial:", aero);
    let err = TumSimCase::from_ron_str(&text, "t.ron").err();
    assert_eq!(
        err.as_ref().and_then(|e| e.field()),
        Some("aero.cx.mach[2]"),
        "{err:?}"
    );
    let text = text
        .replace("[0.0, 2.0, 1.0]", "[0.0, 1.0, 2.0]")
        .replace("[0.3, 0.4, 0.5]", "[0.3, 0.4]");
    let err = TumSimCase::from_ron_str(&text, "t.ron").err();
    assert_eq!(
        err.as_ref().and_then(|e| e.field()),
        Some("aero.cx.values"),
        "{err:?}"
    );
}

#[test]
fn bad_atmosphere_and_wind_are_rejected() {
    let text = MINIMAL.replace(
        "initial:",
        "atmosphere: Exponential((surface_density_kg_m3: 1.225, scale_height_m: -7200.0, temperature_k: 288.15)),\n    initial:",
    );
    let err = TumSimCase::from_ron_str(&text, "a.ron").err();
    assert_eq!(
        err.as_ref().and_then(|e| e.field()),
        Some("atmosphere.scale_height_m"),
        "{err:?}"
    );
    let text = MINIMAL.replace(
        "initial:",
        "wind: Table(altitude_m: [0.0, 0.0], north_m_s: [1.0, 2.0], east_m_s: [0.0, 0.0]),\n    initial:",
    );
    let err = TumSimCase::from_ron_str(&text, "w.ron").err();
    assert_eq!(
        err.as_ref().and_then(|e| e.field()),
        Some("wind.altitude_m[1]"),
        "{err:?}"
    );
}

#[test]
fn run_validates_first() {
    let mut case = TumSimCase::from_ron_str(MINIMAL, "m.ron").unwrap_or_else(|e| panic!("{e}"));
    case.body.mass_kg = f64::NAN;
    assert!(matches!(
        edl_tumsim::run(&case),
        Err(edl_tumsim::SimError::Case(_))
    ));
}

#[test]
fn csv_outputs_have_the_documented_columns() {
    let case = TumSimCase::from_ron_str(MINIMAL, "m.ron").unwrap_or_else(|e| panic!("{e}"));
    let out = edl_tumsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let expected = "time_s,latitude_deg,longitude_deg,altitude_m,velocity_north_m_s,velocity_east_m_s,velocity_down_m_s,speed_m_s,flight_path_angle_deg,heading_deg,yaw_deg,pitch_deg,roll_deg,p_deg_s,q_deg_s,r_deg_s,alpha_total_deg,aero_roll_deg,mach,dynamic_pressure_Pa,eci_x_m,eci_y_m,eci_z_m,eci_vx_m_s,eci_vy_m_s,eci_vz_m_s,bay_flow_angle_deg";
    assert_eq!(out.trajectory_columns().join(","), expected);
    let mut buf = Vec::new();
    out.write_trajectory_csv(&mut buf)
        .unwrap_or_else(|e| panic!("{e}"));
    let text = String::from_utf8(buf).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], expected);
    assert_eq!(lines.len(), 1 + 21, "samples at 0, 0.1, ..., 2.0 s");
    assert!(
        lines[21].starts_with("2,") || lines[21].starts_with("2.0"),
        "{}",
        lines[21]
    );
    let mut ev = Vec::new();
    out.write_events_csv(&mut ev)
        .unwrap_or_else(|e| panic!("{e}"));
    let ev = String::from_utf8(ev).unwrap_or_default();
    assert!(ev.lines().nth(1).is_some_and(|l| l.starts_with("start,")));
    assert!(
        ev.lines()
            .nth(2)
            .is_some_and(|l| l.starts_with("end_time,"))
    );
    assert_eq!(out.series("altitude_m").map(|v| v.len()), Some(21));
    assert!(out.series("nonsense").is_none());
    let json = serde_json::to_string(out.summary()).unwrap_or_default();
    assert!(json.contains("\"max_speed_m_s\""));
    assert!(out.print_report().contains("end_time"));
}

#[test]
fn case_files_exist_where_documented() {
    for path in CASES {
        assert!(workspace_root().join(path).exists(), "{path}");
    }
}

#[test]
fn run_in_reads_a_sounding_relative_to_the_case_folder() {
    let dir = std::env::temp_dir().join(format!("edl-tumsim-run-in-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    // US76 levels (temperature, pressure) at 0, 1 and 2 km.
    let csv = "altitude_m,temperature_K,pressure_Pa\n0,288.15,101325\n1000,281.65,89874.6\n2000,275.15,79495.2\n";
    std::fs::write(dir.join("sounding.csv"), csv).unwrap_or_else(|e| panic!("{e}"));
    let text = MINIMAL.replace(
        "initial:",
        "atmosphere: Table(path: \"sounding.csv\"),\n    aero: Drag(reference_area_m2: 0.05, cd: Constant(1.0)),\n    initial:",
    );
    let case_path = dir.join("case.ron");
    std::fs::write(&case_path, text).unwrap_or_else(|e| panic!("{e}"));

    // Validation does not read the file; the run reads it from the case's folder.
    let case = TumSimCase::from_path(&case_path).unwrap_or_else(|e| panic!("{e}"));
    let out = edl_tumsim::run_in(&case, case_path.parent()).unwrap_or_else(|e| panic!("{e}"));
    // The same as naming the file by its absolute path.
    let mut absolute = case.clone();
    absolute.atmosphere = edl_atmos::AtmosphereModel::Table {
        path: dir.join("sounding.csv").display().to_string(),
    };
    let reference = edl_tumsim::run(&absolute).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        serde_json::to_value(out.summary()).ok(),
        serde_json::to_value(reference.summary()).ok()
    );
    assert_eq!(out.series("speed_m_s"), reference.series("speed_m_s"));
    // `run` resolves the relative path against the working directory, where there is no such
    // file.
    assert!(matches!(
        edl_tumsim::run(&case),
        Err(edl_tumsim::SimError::AtmosphereSetup { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}
