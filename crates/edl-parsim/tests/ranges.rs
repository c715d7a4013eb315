//! Every number of a ParSim case has a finite range, checked by validation before any run
//! (issue 11, classes 2, 3, 5, 7 and 10): the hostile values of the issue, written into an
//! example's text, are rejected with the file, line, column, the field path, the value in at
//! most 6 significant digits and the allowed range; a typo inside an enum variant is a parse
//! error; and every case file of the repository still validates.

use std::path::{Path, PathBuf};

mod common;
use common::root;

use edl_parsim::{CaseError, ParSimCase};

fn example_text(name: &str) -> String {
    let path = root().join("examples").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `examples/stratos3_alpha0.ron` with `from` replaced by `to` (exactly once).
fn stratos3_with(from: &str, to: &str) -> String {
    let text = example_text("stratos3_alpha0.ron");
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// Parses `text` and expects a located validation error of `field` with `value` whose reason
/// contains `reason`; returns the whole message.
fn rejected(text: &str, field: &str, value: &str, reason: &str) -> String {
    let err = ParSimCase::from_ron_str(text, "case.ron").expect_err("must be rejected");
    let message = err.to_string();
    match &err {
        CaseError::Invalid {
            location,
            field: f,
            value: v,
            reason: r,
        } => {
            assert_eq!(f, field, "{message}");
            assert_eq!(v, value, "{message}");
            assert!(r.contains(reason), "{message}");
            assert_eq!(location.file, "case.ron");
            assert!(
                location.line.is_some() && location.column.is_some(),
                "{message}"
            );
        }
        other => panic!("expected a validation error, got {other}"),
    }
    assert!(
        message.starts_with("case.ron:"),
        "no file:line:col in {message}"
    );
    message
}

#[test]
fn planet_radius_and_mu_of_the_issue_are_rejected_with_their_range() {
    let m = rejected(
        &stratos3_with("radius_m: 6371000.0", "radius_m: 1e-300"),
        "earth.radius_m",
        "1e-300",
        "must lie in [100000, 1e8] m",
    );
    assert!(
        m.starts_with("case.ron:27:31: field `earth.radius_m` = 1e-300"),
        "{m}"
    );
    rejected(
        &stratos3_with("radius_m: 6371000.0", "radius_m: 1e308"),
        "earth.radius_m",
        "1e308",
        "must lie in [100000, 1e8] m",
    );
    rejected(
        &stratos3_with("mu_m3_s2: 3.986004418e14", "mu_m3_s2: 1e308"),
        "earth.mu_m3_s2",
        "1e308",
        "must lie in [1e9, 1e18] m³/s²",
    );
    rejected(
        &stratos3_with("mu_m3_s2: 3.986004418e14", "mu_m3_s2: 1e-300"),
        "earth.mu_m3_s2",
        "1e-300",
        "must lie in [1e9, 1e18]",
    );
}

#[test]
fn mass_diameter_area_drag_and_speed_extremes_are_rejected() {
    for (from, to, field, value, range) in [
        (
            "mass_kg: 16.0",
            "mass_kg: 1e308",
            "body.mass_kg",
            "1e308",
            "[0.001, 1e6] kg",
        ),
        (
            "mass_kg: 16.0",
            "mass_kg: 1e-300",
            "body.mass_kg",
            "1e-300",
            "[0.001, 1e6] kg",
        ),
        (
            "mass_kg: 16.0",
            "mass_kg: 1e-308",
            "body.mass_kg",
            "1e-308",
            "[0.001, 1e6] kg",
        ),
        (
            "diameter_m: 0.278",
            "diameter_m: 1e308",
            "body.diameter_m",
            "1e308",
            "[0.001, 100] m",
        ),
        (
            "diameter_m: 0.278",
            "diameter_m: 1e-300",
            "body.diameter_m",
            "1e-300",
            "[0.001, 100] m",
        ),
        (
            "area_m2: 0.2,",
            "area_m2: 1e308,",
            "stages[0].area_m2",
            "1e308",
            "[0.0001, 10000] m²",
        ),
        (
            "area_m2: 0.2,",
            "area_m2: 1e-300,",
            "stages[0].area_m2",
            "1e-300",
            "[0.0001, 10000] m²",
        ),
        (
            "cd0: 0.2943",
            "cd0: 1e308",
            "stages[0].cd0",
            "1e308",
            "[0.001, 10]",
        ),
        (
            "cd0: 0.2943",
            "cd0: 1e-300",
            "stages[0].cd0",
            "1e-300",
            "[0.001, 10]",
        ),
        (
            "speed_m_s: 340.0",
            "speed_m_s: 1e308",
            "initial.speed_m_s",
            "1e308",
            "[0, 30000] m/s",
        ),
        (
            "speed_m_s: 340.0",
            "speed_m_s: -1e-300",
            "initial.speed_m_s",
            "-1e-300",
            "[0, 30000] m/s",
        ),
        (
            "y: [0.40, 0.40, 0.45",
            "y: [1e308, 0.40, 0.45",
            "body.drag.tables[0].cd_over_mach.y[0]",
            "1e308",
            "[0, 100]",
        ),
        (
            "x: [0.0, 0.6, 0.8",
            "x: [-1e308, 0.6, 0.8",
            "body.drag.tables[0].cd_over_mach.x[0]",
            "-1e308",
            "[0, 200]",
        ),
    ] {
        rejected(
            &stratos3_with(from, to),
            field,
            value,
            &format!("must lie in {range}"),
        );
    }
}

/// Tiny but legal values stay legal: a speed of 1e-300 m/s is a drop from rest (0 is allowed),
/// a body C_D of 1e-300 is no drag (0 is allowed). Both validate and the run lands.
#[test]
fn values_that_are_physically_zero_are_accepted_and_run() {
    for (from, to) in [
        ("speed_m_s: 340.0", "speed_m_s: 1e-300"),
        ("y: [0.40, 0.40, 0.45", "y: [1e-300, 0.40, 0.45"),
    ] {
        let case = ParSimCase::from_ron_str(&stratos3_with(from, to), "case.ron")
            .unwrap_or_else(|e| panic!("{to}: {e}"));
        let out = edl_parsim::run(&case).unwrap_or_else(|e| panic!("{to}: {e}"));
        let landing = out.summary().landing.speed_m_s;
        assert!(
            landing.is_finite() && landing > 10.0 && landing < 20.0,
            "{to}: {landing}"
        );
    }
}

#[test]
fn shock_load_factor_and_opening_times_are_bounded() {
    let text = example_text("stratos3_alpha0.ron");
    let first = "inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 2.0)";
    assert_eq!(text.matches(first).count(), 2);
    let m = rejected(
        &text.replacen(
            first,
            "inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 1e308)",
            1,
        ),
        "stages[0].inflation.shock_load_factor",
        "1e308",
        "must lie in [1, 10]",
    );
    assert!(m.contains("= 1e308: must lie in [1, 10]"), "{m}");
    rejected(
        &text.replacen(
            first,
            "inflation: Paper(inflation_time_s: 1e-300, shock_load_factor: 2.0)",
            1,
        ),
        "stages[0].inflation.inflation_time_s",
        "1e-300",
        "must lie in [0.001, 1000] s",
    );
}

#[test]
fn output_step_is_bounded_by_the_trajectory_size_budget() {
    for step in ["1e-5", "1e-300"] {
        let text = stratos3_with(
            "    ],\n)",
            &format!("    ],\n    integration: (output_step_s: {step}),\n)"),
        );
        let m = rejected(
            &text,
            "integration.output_step_s",
            step,
            "must lie in [0.0001, 10000] s",
        );
        assert!(
            m.contains(&format!("`integration.output_step_s` = {step}")),
            "{m}"
        );
    }
    // In range but more than 2e6 rows over the default 36 000 s: the size budget.
    let text = stratos3_with(
        "    ],\n)",
        "    ],\n    integration: (output_step_s: 0.001),\n)",
    );
    let m = rejected(
        &text,
        "integration.output_step_s",
        "0.001",
        "must be at least integration.max_time_s / 2e6 = 0.018 s",
    );
    assert!(m.contains("size budget"), "{m}");
    // The same step with a shorter time limit fits the budget (1.8e6 rows).
    let text = stratos3_with(
        "    ],\n)",
        "    ],\n    integration: (output_step_s: 0.001, max_time_s: 1800.0),\n)",
    );
    ParSimCase::from_ron_str(&text, "case.ron").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn time_triggers_and_budget_are_checked_against_their_limits() {
    let text = stratos3_with(
        "trigger: AltitudeBelow(altitude_m: 4000.0)",
        "trigger: TimeAfterRelease(time_s: 500.0)",
    );
    let text = text.replacen(
        "    ],\n)",
        "    ],\n    integration: (max_time_s: 400.0),\n)",
        1,
    );
    rejected(
        &text,
        "stages[0].trigger.time_s",
        "500",
        "can never fire: not before integration.max_time_s = 400 s",
    );
    let text = stratos3_with("    ],\n)", "    ],\n    budget: (max_steps: 0),\n)");
    rejected(&text, "budget.max_steps", "0", "must lie in [1, 1e9] steps");
    let text = stratos3_with(
        "    ],\n)",
        "    ],\n    budget: (max_wall_time_s: 1e308),\n)",
    );
    rejected(
        &text,
        "budget.max_wall_time_s",
        "1e308",
        "must lie in [0.001, 86400] s",
    );
}

#[test]
fn mass_margin_must_keep_every_mass_in_range() {
    let text = stratos3_with("mass_kg: 16.0", "mass_kg: 999999.0");
    let text = text.replacen("    ],\n)", "    ],\n    mass_margin: 0.1,\n)", 1);
    rejected(
        &text,
        "mass_margin",
        "0.1",
        "takes the mass to 1.1e6 kg, outside body.mass_kg's range [0.001, 1e6] kg",
    );
    let text = stratos3_with("    ],\n)", "    ],\n    mass_margin: 0.95,\n)");
    rejected(&text, "mass_margin", "0.95", "must lie in [0, 0.9]");
}

#[test]
fn an_exponential_atmosphere_names_its_field_and_range() {
    let text = stratos3_with(
        "atmosphere: Us76,",
        "atmosphere: Model(Exponential((surface_density_kg_m3: 1.225, scale_height_m: 1e-300, temperature_k: 288.15))),",
    );
    rejected(
        &text,
        "atmosphere.scale_height_m",
        "1e-300",
        "must lie in [100, 1e6] m",
    );
}

#[test]
fn a_validation_error_built_in_code_prints_six_digits() {
    let mut case = ParSimCase::from_ron_str(&example_text("stratos3_alpha0.ron"), "x.ron").unwrap();
    case.body.mass_kg = 1.0e300 / 3.0;
    let m = case.validate().unwrap_err().to_string();
    assert!(
        m.contains("`body.mass_kg` = 3.33333e299: must lie in [0.001, 1e6] kg"),
        "{m}"
    );
}

/// Unknown fields inside enum variants with fields are parse errors with line and column
/// (serde applies the enum's `deny_unknown_fields` to its struct variants).
#[test]
fn unknown_fields_in_struct_variants_are_rejected_with_line_and_column() {
    for (from, to, unknown) in [
        (
            "Paper(inflation_time_s: 0.2, shock_load_factor: 2.0)",
            "Paper(inflation_time_s: 0.2, shock_load_factor: 2.0, shock_factor: 3.0)",
            "shock_factor",
        ),
        (
            "AltitudeBelow(altitude_m: 4000.0)",
            "AltitudeBelow(altitude_m: 4000.0, altitude_ft: 1.0)",
            "altitude_ft",
        ),
        (
            "PerAlpha(tables: [",
            "PerAlpha(extra: 1, tables: [",
            "extra",
        ),
    ] {
        let text = example_text("stratos3_alpha0.ron");
        let text = text.replacen(from, to, 1);
        let err = ParSimCase::from_ron_str(&text, "case.ron").expect_err(unknown);
        let CaseError::Parse { location, .. } = &err else {
            panic!("expected a parse error, got {err}");
        };
        assert!(location.line.is_some() && location.column.is_some());
        assert!(err.to_string().contains(unknown), "{err}");
    }
}

#[test]
fn every_parsim_case_file_of_the_repository_validates() {
    let mut count = 0;
    for dir in ["examples", "validation/cases"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        paths.sort();
        for path in paths {
            let text = std::fs::read_to_string(&path).unwrap();
            if !text.contains("ParSimCase(") || text.contains("Study(") {
                continue;
            }
            ParSimCase::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    println!("{count} ParSim case files validate");
    assert!(count >= 9, "{count}");
}

/// A sounding file is checked by `validate_in` (relative to the case's folder), so that a
/// missing one is an input error before the run; `validate` alone cannot know the folder.
#[test]
fn validate_in_reads_the_sounding_relative_to_the_case_folder() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("parsim_ranges_sounding");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("sounding.csv"),
        "altitude_m,temperature_K,pressure_Pa\n0,288.15,101325\n200000,288.15,1\n",
    )
    .unwrap();
    for (file, ok) in [("sounding.csv", true), ("missing.csv", false)] {
        let text = stratos3_with(
            "atmosphere: Us76,",
            &format!("atmosphere: Model(Table(path: \"{file}\")),"),
        );
        let case = ParSimCase::from_ron_str(&text, "case.ron").unwrap_or_else(|e| panic!("{e}"));
        match case.validate_in(Some(&dir)) {
            Ok(()) => assert!(ok, "{file} accepted"),
            Err(e) => {
                assert!(!ok, "{file}: {e}");
                assert_eq!(e.field(), Some("atmosphere.path"));
                assert!(e.to_string().contains("missing.csv"), "{e}");
            }
        }
    }
}

/// A release 1e-300 m above the ground is not a case: from there the ground crossing could not
/// be located and the run fell through the ground until its time limit.
#[test]
fn a_release_on_the_ground_is_rejected() {
    for v in ["1e-300", "1e-12", "0.0009"] {
        let text = stratos3_with("altitude_m: 100000.0", &format!("altitude_m: {v}"));
        rejected(
            &text,
            "initial.altitude_m",
            v,
            "must lie at least 0.001 m above the ground (ground_altitude_m = 0)",
        );
    }
}

/// A field missing at the top level (the mutation suite's `stages` dropped from
/// `supermax.ron`) is located at the start of the case, not left without a line.
#[test]
fn a_missing_top_level_field_is_located_at_the_case() {
    let text = "// a case without stages\nParSimCase(\n    initial: (altitude_m: 1000.0, speed_m_s: 10.0),\n    body: (mass_kg: 1.0, diameter_m: 0.1, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),\n)\n";
    let m = rejected(
        text,
        "stages",
        "[]",
        "a parachute descent needs at least one stage",
    );
    assert!(m.starts_with("case.ron:2:1:"), "{m}");
}

/// `examples/stratos3_reefed_main.ron` with `from` replaced by `to` (exactly once).
fn reefed_with(from: &str, to: &str) -> String {
    let text = example_text("stratos3_reefed_main.ron");
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// Reefing (issue 14): fractions in (0, 1) and increasing, disreef times in (0, 1e4] s and
/// increasing, altitudes finite, in range and above the ground, at most 8 steps, and the
/// step's inflation model with its own ranges.
#[test]
fn reefing_steps_are_checked_field_by_field() {
    let fraction = "drag_area_fraction: 0.25";
    let field = "stages[1].reefing[0].drag_area_fraction";
    for (value, text) in [
        ("0", "0.0"),
        ("1", "1.0"),
        ("1.5", "1.5"),
        ("-0.25", "-0.25"),
    ] {
        let m = rejected(
            &reefed_with(fraction, &format!("drag_area_fraction: {text}")),
            field,
            value,
            "must lie in (0, 1)",
        );
        assert!(m.starts_with("case.ron:"), "{m}");
    }
    for (value, text) in [("NaN", "NaN"), ("inf", "inf")] {
        rejected(
            &reefed_with(fraction, &format!("drag_area_fraction: {text}")),
            field,
            value,
            "must lie in (0, 1)",
        );
    }
    let time = "disreef: TimeAfterLineStretch(time_s: 4.0)";
    let time_field = "stages[1].reefing[0].disreef.time_s";
    for (value, text) in [("0", "0.0"), ("-1", "-1.0"), ("inf", "inf"), ("NaN", "NaN")] {
        rejected(
            &reefed_with(
                time,
                &format!("disreef: TimeAfterLineStretch(time_s: {text})"),
            ),
            time_field,
            value,
            "must lie in (0, 10000] s",
        );
    }
    let altitude_field = "stages[1].reefing[0].disreef.altitude_m";
    for (value, text) in [("inf", "inf"), ("1e308", "1e308"), ("NaN", "NaN")] {
        rejected(
            &reefed_with(time, &format!("disreef: AltitudeBelow(altitude_m: {text})")),
            altitude_field,
            value,
            "must lie in [-20000, 1e7] m",
        );
    }
    rejected(
        &reefed_with(time, "disreef: AltitudeBelow(altitude_m: -10.0)"),
        altitude_field,
        "-10",
        "can never fire",
    );
    rejected(
        &reefed_with(
            "inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 2.0),\n                ),",
            "inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 1e308),\n                ),",
        ),
        "stages[1].reefing[0].inflation.shock_load_factor",
        "1e308",
        "must lie in [1, 10]",
    );
}

/// Step k + 1 after step k: a larger fraction, a later time, a lower altitude; at most
/// [`edl_parsim::MAX_REEFING_STEPS`] steps.
#[test]
fn reefing_steps_must_follow_each_other_and_are_capped() {
    let step = |fraction: f64, disreef: &str| {
        format!(
            "(drag_area_fraction: {fraction:?}, disreef: {disreef}, inflation: Paper(inflation_time_s: 0.2, shock_load_factor: 2.0)),"
        )
    };
    let list = |steps: &[String]| format!("reefing: [\n{}\n            ],", steps.concat());
    let first = "reefing: [";
    let text = example_text("stratos3_reefed_main.ron");
    let (head, tail) = text.split_at(text.find(first).expect("a reefing list"));
    let tail = &tail[tail.find("],").expect("its end") + 2..];
    let with = |steps: &[String]| format!("{head}{}{tail}", list(steps));
    let time = |t: f64| format!("TimeAfterLineStretch(time_s: {t:?})");
    let altitude = |h: f64| format!("AltitudeBelow(altitude_m: {h:?})");
    // a valid two-step list parses
    let ok = with(&[step(0.1, &time(2.0)), step(0.4, &time(6.0))]);
    assert!(ParSimCase::from_ron_str(&ok, "case.ron").is_ok());
    rejected(
        &with(&[step(0.3, &time(2.0)), step(0.3, &time(6.0))]),
        "stages[1].reefing[1].drag_area_fraction",
        "0.3",
        "must exceed reefing[0].drag_area_fraction (0.3)",
    );
    rejected(
        &with(&[step(0.3, &time(6.0)), step(0.5, &time(6.0))]),
        "stages[1].reefing[1].disreef.time_s",
        "6",
        "must exceed reefing[0]'s disreef time (6 s)",
    );
    rejected(
        &with(&[step(0.3, &altitude(800.0)), step(0.5, &altitude(900.0))]),
        "stages[1].reefing[1].disreef.altitude_m",
        "900",
        "must lie below reefing[0]'s disreef altitude (800 m)",
    );
    // a time trigger after an altitude trigger is not compared with it
    let mixed = with(&[step(0.3, &altitude(800.0)), step(0.5, &time(1.0))]);
    assert!(ParSimCase::from_ron_str(&mixed, "case.ron").is_ok());
    let many: Vec<String> = (1..=9)
        .map(|i| step(f64::from(i) / 10.0, &time(f64::from(i))))
        .collect();
    assert!(ParSimCase::from_ron_str(&with(&many[..8]), "case.ron").is_ok());
    rejected(
        &with(&many),
        "stages[1].reefing",
        "9",
        "at most 8 reefing steps",
    );
}
