//! Case files: parsing, errors with file/line/column/field, validation rules, the JSON round
//! trip the study crate relies on, and the output formats.

use std::path::PathBuf;

use edl_parsim::{CaseError, Inflation, ParSimCase, Trigger, run};

const EXAMPLES: [&str; 7] = [
    "stratos3_alpha0.ron",
    "stratos3_reefed_main.ron",
    "stratos3_alpha90.ron",
    "aspire_sr01.ron",
    "drama_sphere.ron",
    "supermax.ron",
    "stratos2plus.ron",
];

fn text(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(p).unwrap()
}

fn parse(name: &str) -> ParSimCase {
    match ParSimCase::from_ron_str(&text(name), name) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn every_example_parses_validates_and_starts_with_the_struct_name() {
    for name in EXAMPLES {
        let t = text(name);
        let first = t
            .lines()
            .find(|l| !l.trim_start().starts_with("//") && !l.trim().is_empty())
            .unwrap();
        assert!(first.starts_with("ParSimCase("), "{name}");
        let c = parse(name);
        c.validate().unwrap();
    }
}

#[test]
fn json_value_round_trip_is_lossless() {
    for name in EXAMPLES {
        let c = parse(name);
        let v = serde_json::to_value(&c).unwrap();
        let back: ParSimCase = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(back, c, "{name}");
        assert_eq!(serde_json::to_value(&back).unwrap(), v, "{name}");
        // and through RON text
        let ron = c.to_ron_string();
        let again = ParSimCase::from_ron_str(&ron, "roundtrip.ron").unwrap();
        assert_eq!(again, c, "{name}");
    }
}

#[test]
fn override_by_path_on_the_json_value() {
    let c = parse("stratos3_alpha0.ron");
    let mut v = serde_json::to_value(&c).unwrap();
    v["body"]["mass_kg"] = serde_json::json!(20.0);
    v["stages"][1]["area_m2"] = serde_json::json!(3.0);
    v["initial"]["altitude_m"] = serde_json::json!(90000.0);
    v["stages"][0]["trigger"]["AltitudeBelow"]["altitude_m"] = serde_json::json!(5000.0);
    let c2: ParSimCase = serde_json::from_value(v).unwrap();
    assert_eq!(c2.body.mass_kg, 20.0);
    assert_eq!(c2.stages[1].area_m2, Some(3.0));
    assert_eq!(c2.initial.altitude_m, 90000.0);
    assert_eq!(
        c2.stages[0].trigger,
        Trigger::AltitudeBelow { altitude_m: 5000.0 }
    );
    c2.validate().unwrap();
}

fn err(text: &str) -> CaseError {
    match ParSimCase::from_ron_str(text, "bad.ron") {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

fn replace_once(t: &str, from: &str, to: &str) -> String {
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1)
}

#[test]
fn unknown_field_names_file_line_column_and_field() {
    let t = replace_once(
        &text("stratos3_alpha0.ron"),
        "mass_kg: 16.0,",
        "mass_kg: 16.0,\n        colour: 3,",
    );
    let e = err(&t);
    let msg = e.to_string();
    println!("{msg}");
    let loc = e.location().unwrap();
    assert_eq!(loc.file, "bad.ron");
    let line = t.lines().position(|l| l.contains("colour")).unwrap() + 1;
    assert_eq!(loc.line, Some(line));
    assert!(loc.column.is_some());
    assert!(e.field().unwrap().contains("colour"), "{:?}", e.field());
    assert!(msg.contains("bad.ron:"));
}

#[test]
fn negative_mass_is_located() {
    let t = replace_once(
        &text("stratos3_alpha0.ron"),
        "mass_kg: 16.0",
        "mass_kg: -16.0",
    );
    let e = err(&t);
    println!("{e}");
    assert_eq!(e.field(), Some("body.mass_kg"));
    let line = t
        .lines()
        .position(|l| l.contains("mass_kg: -16.0"))
        .unwrap()
        + 1;
    assert_eq!(e.location().unwrap().line, Some(line));
    assert!(e.to_string().contains("-16"));
}

#[test]
fn bad_values_are_rejected_with_their_field() {
    let base = text("stratos3_alpha0.ron");
    let cases: &[(&str, &str, &str)] = &[
        ("area_m2: 0.2,", "area_m2: 0.0,", "stages[0].area_m2"),
        ("diameter_m: 0.278,", "diameter_m: -1.0,", "body.diameter_m"),
        (
            "trigger: AltitudeBelow(altitude_m: 1000.0)",
            "trigger: AltitudeBelow(altitude_m: 0.0)",
            "stages[1].trigger.altitude_m",
        ),
        (
            "trigger: AltitudeBelow(altitude_m: 1000.0)",
            "trigger: MachBelow(mach: 0.0)",
            "stages[1].trigger.mach",
        ),
        (
            "trigger: AltitudeBelow(altitude_m: 1000.0)",
            "trigger: FirstOf(triggers: [])",
            "stages[1].trigger.triggers",
        ),
        (
            "inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 2.0),\n            line_length_m: 3.5",
            "inflation: Paper(inflation_time_s: -0.2, shock_load_factor: 2.0),\n            line_length_m: 3.5",
            "stages[1].inflation.inflation_time_s",
        ),
        (
            "max_force_N: 4000.0",
            "max_force_N: -4000.0",
            "stages[1].envelope.max_force_N",
        ),
        (
            "alpha_deg: 0.0,\n        drag",
            "alpha_deg: 45.0,\n        drag",
            "body.alpha_deg",
        ),
    ];
    for (from, to, field) in cases {
        let e = err(&replace_once(&base, from, to));
        println!("{e}");
        assert_eq!(e.field(), Some(*field), "{e}");
        assert!(matches!(e, CaseError::Invalid { .. }));
        assert!(e.location().unwrap().line.is_some(), "{e}");
    }
}

#[test]
fn non_monotonic_table_is_a_parse_error_with_its_field() {
    let t = replace_once(
        &text("stratos3_alpha0.ron"),
        "x: [0.0, 0.6, 0.8,",
        "x: [0.0, 0.8, 0.6,",
    );
    let e = err(&t);
    println!("{e}");
    assert!(matches!(e, CaseError::Parse { .. }));
    assert!(e.field().unwrap().contains("cd_over_mach"), "{e}");
    assert!(e.location().unwrap().line.is_some());
}

#[test]
fn syntax_error_has_a_position() {
    let t = replace_once(
        &text("aspire_sr01.ron"),
        "mass_kg: 1200.0,",
        "mass_kg: 1200.0,,",
    );
    let e = err(&t);
    println!("{e}");
    let line = t.lines().position(|l| l.contains("1200.0,,")).unwrap() + 1;
    assert_eq!(e.location().unwrap().line, Some(line));
}

#[test]
fn nan_infinity_and_empty_stages_are_rejected() {
    let mut c = parse("stratos3_alpha0.ron");
    c.body.mass_kg = f64::NAN;
    assert_eq!(c.validate().unwrap_err().field(), Some("body.mass_kg"));
    let mut c = parse("stratos3_alpha0.ron");
    c.stages[0].cd0 = f64::INFINITY;
    assert_eq!(c.validate().unwrap_err().field(), Some("stages[0].cd0"));
    let mut c = parse("stratos3_alpha0.ron");
    c.stages.clear();
    let e = c.validate().unwrap_err();
    assert_eq!(e.field(), Some("stages"));
    println!("{e}");
    c.ballistic = true;
    c.validate().unwrap();
    // a run validates first
    let mut c = parse("stratos3_alpha0.ron");
    c.initial.speed_m_s = -1.0;
    assert!(run(&c).is_err());
    // never-firing time trigger
    let mut c = parse("stratos3_alpha0.ron");
    c.stages[0].trigger = Trigger::TimeAfterRelease { time_s: 1e9 };
    assert_eq!(
        c.validate().unwrap_err().field(),
        Some("stages[0].trigger.time_s")
    );
    // fill time: exactly one of t_f and n
    let mut c = parse("stratos3_alpha0.ron");
    c.stages[0].inflation = Inflation::FillTime {
        fill_time_s: None,
        fill_constant: None,
        exponent: 1.0,
        overinflation: None,
    };
    assert_eq!(
        c.validate().unwrap_err().field(),
        Some("stages[0].inflation.fill_time_s")
    );
    // a body angle without a drag table
    let mut c = parse("stratos3_alpha0.ron");
    c.stages[0].body_alpha_after_deg = Some(90.0);
    assert_eq!(
        c.validate().unwrap_err().field(),
        Some("stages[0].body_alpha_after_deg")
    );
}

#[test]
fn no_landing_is_an_error_with_the_state_reached() {
    let mut c = parse("stratos3_alpha0.ron");
    c.integration.max_time_s = 50.0;
    let e = run(&c).unwrap_err();
    println!("{e}");
    match e {
        edl_parsim::SimError::NoLanding { reached, .. } => {
            assert!((reached.time_s - 50.0).abs() < 1e-9);
            assert!(reached.altitude_m > 50_000.0);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn trajectory_columns_summary_keys_and_csv() {
    let out = run(&parse("stratos3_alpha0.ron")).unwrap();
    let cols = out.trajectory_columns();
    let expected = [
        "time_s",
        "altitude_m",
        "range_m",
        "speed_m_s",
        "horizontal_speed_m_s",
        "vertical_speed_m_s",
        "flight_path_angle_deg",
        "mach",
        "dynamic_pressure_Pa",
        "density_kg_m3",
        "body_drag_N",
        "force_drogue_N",
        "force_main_N",
        "total_force_N",
        "deceleration_g",
        "heat_flux_W_m2",
        "latitude_deg",
        "longitude_deg",
        "north_m",
        "east_m",
        "ground_speed_m_s",
        "airspeed_m_s",
        "heading_deg",
        "wind_north_m_s",
        "wind_east_m_s",
        "phase",
    ];
    assert_eq!(cols, expected);
    // every 0.1 s plus the events
    let t = out.series("time_s").unwrap();
    assert!(t.windows(2).all(|w| w[1] >= w[0]));
    let landing = out.summary().landing.time_s;
    let grid = (landing / 0.1).floor() as usize + 1;
    assert!(
        t.len() >= grid && t.len() <= grid + 12,
        "{} {}",
        t.len(),
        grid
    );
    // CSV
    let mut buf = Vec::new();
    out.write_trajectory_csv(&mut buf).unwrap();
    let csv = String::from_utf8(buf).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), expected.join(","));
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(first.len(), expected.len());
    assert_eq!(first[25], "free_fall");
    assert!(csv.contains(",main_open\n"));
    let mut ev = Vec::new();
    out.write_events_csv(&mut ev).unwrap();
    let ev = String::from_utf8(ev).unwrap();
    assert!(ev.starts_with("event,stage,time_s,"));
    assert!(ev.contains("\nline_stretch,drogue,"));
    assert!(ev.contains("\nlanding,,"));
    // summary.json keys fixed for scripts
    let v = serde_json::to_value(out.summary()).unwrap();
    for path in [
        "/landing/time_s",
        "/landing/speed_m_s",
        "/landing/range_m",
        "/max_speed/speed_m_s",
        "/max_speed/time_s",
        "/max_speed/altitude_m",
        "/max_mach",
        "/max_dynamic_pressure_Pa",
        "/max_heat_flux_W_m2",
        "/heat_load_J_m2",
        "/max_deceleration_g",
        "/initial/altitude_m",
        "/stages/0/name",
        "/stages/0/deploy/time_s",
        "/stages/0/deploy/altitude_m",
        "/stages/0/deploy/speed_m_s",
        "/stages/0/deploy/mach",
        "/stages/0/deploy/dynamic_pressure_Pa",
        "/stages/0/peak_force/force_N",
        "/stages/0/peak_force/time_s",
        "/stages/0/envelope/pass",
        "/stages/1/envelope/max_force/margin",
        "/stages/1/envelope/dynamic_pressure/pass",
        "/stages/1/envelope/mach/margin",
    ] {
        let x = v.pointer(path);
        assert!(x.is_some_and(|x| !x.is_null()), "{path}");
    }
    assert_eq!(v["stages"][0]["name"], "drogue");
    let report = out.print_report();
    println!("{report}");
    assert!(report.contains("drogue") && report.contains("landing"));
    // phases in the phase column
    let labels = out.phase_labels();
    for p in [
        "free_fall",
        "drogue_inflating",
        "drogue_open",
        "main_inflating",
        "main_open",
        "landed",
    ] {
        assert!(labels.contains(&p), "{p}");
    }
}

/// The study crate runs cases in parallel: the public types cross threads.
#[test]
fn public_types_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<ParSimCase>();
    check::<edl_parsim::RunOutput>();
    check::<edl_parsim::Summary>();
    check::<CaseError>();
    check::<edl_parsim::SimError>();
    let c = parse("stratos3_alpha0.ron");
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let c = c.clone();
            std::thread::spawn(move || run(&c).map(|o| o.summary().landing.speed_m_s))
        })
        .collect();
    let v: Vec<f64> = handles
        .into_iter()
        .map(|h| h.join().unwrap().unwrap())
        .collect();
    assert_eq!(v[0].to_bits(), v[1].to_bits());
}

#[test]
fn unknown_fields_inside_enum_variants_are_rejected() {
    let t = replace_once(
        &text("stratos3_alpha0.ron"),
        "trigger: AltitudeBelow(altitude_m: 4000.0)",
        "trigger: AltitudeBelow(altitude_m: 4000.0, hysteresis_m: 5.0)",
    );
    let e = err(&t);
    println!("{e}");
    assert!(e.field().unwrap().contains("hysteresis_m"), "{e}");
    let t = replace_once(
        &text("stratos3_alpha0.ron"),
        "shock_load_factor: 2.0),\n            line_length_m: 3.0",
        "shock_load_factor: 2.0, ck: 1.0),\n            line_length_m: 3.0",
    );
    let e = err(&t);
    println!("{e}");
    assert!(e.field().unwrap().contains("ck"), "{e}");
}

#[test]
fn other_atmospheres_parse_round_trip_and_run() {
    for atm in [
        "Constant(density_kg_m3: 1.2, speed_of_sound_m_s: 340.0)",
        "Model(Exponential((surface_density_kg_m3: 1.225, scale_height_m: 7200.0, temperature_k: 288.15)))",
        "Model(Us76)",
        // the edl-atmos spelling of the same models (issue 13: one atmosphere type)
        "Exponential((surface_density_kg_m3: 1.225, scale_height_m: 7200.0, temperature_k: 288.15))",
        "Model(Constant(density_kg_m3: 1.2, speed_of_sound_m_s: 340.0))",
    ] {
        let t = replace_once(
            &text("stratos3_alpha0.ron"),
            "atmosphere: Us76,",
            &format!("atmosphere: {atm},"),
        );
        let c = ParSimCase::from_ron_str(&t, "atm.ron").unwrap();
        let v = serde_json::to_value(&c).unwrap();
        let back: ParSimCase = serde_json::from_value(v).unwrap();
        assert_eq!(back, c);
        let out = run(&c).unwrap();
        let s = out.summary();
        println!(
            "{atm}: landing {:.2} m/s at {:.1} s",
            s.landing.speed_m_s, s.landing.time_s
        );
        assert!(s.landing.speed_m_s > 10.0 && s.landing.speed_m_s < 20.0);
    }
}

#[test]
fn run_in_reads_a_sounding_relative_to_the_case_folder() {
    use edl_atmos::Atmosphere;
    // A US76 sounding, -1 to 30 km every 500 m, next to a case that names it by a relative path.
    let dir = std::env::temp_dir().join(format!("edl-parsim-run-in-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("altitude_m,temperature_K,pressure_Pa\n");
    for k in 0..=62 {
        let h = 500.0 * f64::from(k) - 1000.0;
        let s = edl_atmos::Us76::new().state(h).unwrap();
        csv.push_str(&format!("{h},{},{}\n", s.temperature_k, s.pressure_pa));
    }
    std::fs::write(dir.join("sounding.csv"), csv).unwrap();
    let mut case = parse("stratos2plus.ron");
    case.atmosphere = edl_atmos::AtmosphereModel::Table {
        path: "sounding.csv".into(),
    };
    let case_path = dir.join("case.ron");
    std::fs::write(&case_path, case.to_ron_string()).unwrap();

    // Validation does not read the file; the run reads it from the case's folder.
    let case = ParSimCase::from_path(&case_path).unwrap();
    let out = edl_parsim::run_in(&case, case_path.parent()).unwrap();
    // The same as naming the file by its absolute path and running from anywhere.
    let mut absolute = case.clone();
    absolute.atmosphere = edl_atmos::AtmosphereModel::Table {
        path: dir.join("sounding.csv").display().to_string(),
    };
    let reference = run(&absolute).unwrap();
    assert_eq!(
        serde_json::to_value(out.summary()).unwrap(),
        serde_json::to_value(reference.summary()).unwrap()
    );
    assert_eq!(
        out.series("density_kg_m3"),
        reference.series("density_kg_m3")
    );
    // The sounding reproduces US76 between its levels to well under 1e-3 in the landing speed.
    let us76 = run(&parse("stratos2plus.ron")).unwrap();
    let (a, b) = (
        out.summary().landing.speed_m_s,
        us76.summary().landing.speed_m_s,
    );
    assert!((a / b - 1.0).abs() < 1e-3, "{a} vs {b}");
    // `run` resolves the relative path against the working directory (the crate's), where
    // there is no such file: an input error naming the field.
    match run(&case) {
        Err(edl_parsim::SimError::Case(e)) => assert_eq!(e.field(), Some("atmosphere.path")),
        Err(e) => panic!("expected a case error, got {e}"),
        Ok(_) => panic!("ran without its sounding"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
