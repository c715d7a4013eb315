//! Every number of a TumSim case has a finite range, checked by validation before any run
//! (issue 11, classes 5, 7 and 10): the issue's hostile values, written into a case file's
//! text, are rejected with file, line, column, the field path, the value (6 significant
//! digits) and the allowed range; an inertia tensor no rigid body has is rejected by
//! validation, not found "singular" at run time; typos inside enum variants are parse errors;
//! and every TumSim case file of the repository still validates.

use std::path::{Path, PathBuf};

use edl_tumsim::{CaseError, TumSimCase};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn text_of(relative: &str) -> String {
    let path = root().join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `relative` with `from` replaced by `to` (exactly once).
fn with(relative: &str, from: &str, to: &str) -> String {
    let text = text_of(relative);
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

const STRATOS: &str = "examples/stratos3_tumsim.ron";
const INERTIA: &str = "inertia_kg_m2: (ixx: 0.0945, iyy: 1.5460, izz: 1.5460)";

/// Expects a located validation error of `field` with `value` whose reason contains `reason`.
fn rejected(text: &str, field: &str, value: &str, reason: &str) -> String {
    let err = TumSimCase::from_ron_str(text, "case.ron").expect_err("must be rejected");
    let message = err.to_string();
    match &err {
        CaseError::Invalid {
            location,
            field: f,
            value: v,
            reason: r,
        } => {
            assert_eq!(location.file, "case.ron");
            assert_eq!(f, field, "{message}");
            assert_eq!(v, value, "{message}");
            assert!(r.contains(reason), "{message}");
        }
        other => panic!("expected a located validation error, got {other}"),
    }
    message
}

#[test]
fn inertia_of_the_issue_is_rejected_by_validation_with_its_range() {
    let m = rejected(
        &with(
            STRATOS,
            INERTIA,
            "inertia_kg_m2: (ixx: 1e-300, iyy: 1.5460, izz: 1.5460)",
        ),
        "body.inertia_kg_m2.ixx",
        "1e-300",
        "must lie in [1e-10, 1e10] kg·m²",
    );
    assert!(m.starts_with("case.ron:"), "{m}");
    // All three tiny: in no range either.
    rejected(
        &with(
            STRATOS,
            INERTIA,
            "inertia_kg_m2: (ixx: 1e-300, iyy: 1e-300, izz: 1e-300)",
        ),
        "body.inertia_kg_m2.ixx",
        "1e-300",
        "must lie in",
    );
}

#[test]
fn an_inertia_no_rigid_body_has_is_rejected_by_validation() {
    // Triangle inequality: izz > ixx + iyy.
    let m = rejected(
        &with(
            STRATOS,
            INERTIA,
            "inertia_kg_m2: (ixx: 0.1, iyy: 0.2, izz: 1.0)",
        ),
        "body.inertia_kg_m2",
        "(ixx: 0.1, iyy: 0.2, izz: 1, ixy: 0, ixz: 0, iyz: 0)",
        "violates the triangle inequality",
    );
    assert!(m.contains("principal moments"), "{m}");
    // Not positive definite through the products.
    rejected(
        &with(
            STRATOS,
            INERTIA,
            "inertia_kg_m2: (ixx: 1.0, iyy: 1.0, izz: 1.0, ixy: 2.0)",
        ),
        "body.inertia_kg_m2",
        "(ixx: 1, iyy: 1, izz: 1, ixy: 2, ixz: 0, iyz: 0)",
        "is not positive definite",
    );
    // Each moment in range, but a ratio of 1e8 between them.
    rejected(
        &with(
            STRATOS,
            INERTIA,
            "inertia_kg_m2: (ixx: 1e-8, iyy: 1.0, izz: 1.0)",
        ),
        "body.inertia_kg_m2",
        "(ixx: 1e-8, iyy: 1, izz: 1, ixy: 0, ixz: 0, iyz: 0)",
        "principal moment ratio of 1e8, above 1e6",
    );
}

#[test]
fn mass_speed_and_rates_are_bounded() {
    for (from, to, field, value, range) in [
        (
            "mass_kg: 16.0",
            "mass_kg: 1e-308",
            "body.mass_kg",
            "1e-308",
            "[0.001, 1e6] kg",
        ),
        (
            "mass_kg: 16.0",
            "mass_kg: 1e308",
            "body.mass_kg",
            "1e308",
            "[0.001, 1e6] kg",
        ),
        (
            "velocity_north_m_s: 340.0",
            "velocity_north_m_s: 1e308",
            "initial.velocity_north_m_s",
            "1e308",
            "[-30000, 30000] m/s",
        ),
        (
            "reference_area_m2: 0.0606987",
            "reference_area_m2: 1e-300",
            "aero.reference_area_m2",
            "1e-300",
            "[1e-6, 10000] m²",
        ),
        (
            "end_time_s: 900.0",
            "end_time_s: 1e308",
            "stop.end_time_s",
            "1e308",
            "[0.001, 1e6] s",
        ),
    ] {
        rejected(
            &with(STRATOS, from, to),
            field,
            value,
            &format!("must lie in {range}"),
        );
    }
}

#[test]
fn the_initial_speed_is_bounded_as_a_whole() {
    let text = with(
        STRATOS,
        "velocity_north_m_s: 340.0",
        "velocity_north_m_s: 25000.0",
    )
    .replacen("velocity_east_m_s: 0.0", "velocity_east_m_s: 25000.0", 1);
    rejected(
        &text,
        "initial",
        "(velocity_north_m_s: 25000, velocity_east_m_s: 25000, velocity_down_m_s: 0)",
        "gives the initial speed 35355.3 m/s: it must not exceed 30000 m/s",
    );
}

#[test]
fn output_step_and_rk4_steps_have_size_budgets() {
    let text = text_of(STRATOS);
    let output = text
        .lines()
        .find(|l| l.contains("output_step_s"))
        .expect("the example sets output_step_s")
        .trim()
        .trim_end_matches(',')
        .to_string();
    for step in ["1e-300", "1e-7"] {
        let t = text.replacen(&output, &format!("output_step_s: {step}"), 1);
        rejected(
            &t,
            "output.output_step_s",
            step,
            "must lie in [1e-6, 10000] s",
        );
    }
    // 900 s / 1e-4 s = 9e6 samples > 1e6 (edl_tumsim::MAX_TRAJECTORY_SAMPLES).
    let t = text.replacen(&output, "output_step_s: 0.0001", 1);
    rejected(
        &t,
        "output.output_step_s",
        "0.0001",
        "must be at least stop.end_time_s / 1e6 = 0.0009 s",
    );
    // RK4 at 1e-4 s over 900 s is 9e6 steps, over the default budget of 2e6.
    let t = with(
        STRATOS,
        "integrator: Dop853(rtol: 1e-8, atol: 1e-8)",
        "integrator: Rk4(step_s: 0.0001)",
    );
    rejected(
        &t,
        "integrator.step_s",
        "0.0001",
        "needs 9e6 steps to stop.end_time_s = 900 s, more than budget.max_steps = 2e6",
    );
}

#[test]
fn wind_gravity_and_atmosphere_fields_are_named() {
    rejected(
        &with(
            STRATOS,
            "wind: None",
            "wind: Constant(north_m_s: 1e308, east_m_s: 0.0)",
        ),
        "wind.north_m_s",
        "1e308",
        "must lie in [-1000, 1000] m/s",
    );
    rejected(
        &with(
            STRATOS,
            "wind: None",
            "wind: Table(altitude_m: [0.0, 1e300], north_m_s: [0.0, 1.0], east_m_s: [0.0, 0.0])",
        ),
        "wind.altitude_m[1]",
        "1e300",
        "must lie in [-20000, 1e7] m",
    );
    rejected(
        &with(
            STRATOS,
            "gravity: Wgs84Normal",
            "gravity: PointMass(mu_m3_s2: 1e308)",
        ),
        "gravity.mu_m3_s2",
        "1e308",
        "must lie in [1e9, 1e18] m³/s²",
    );
    rejected(
        &with(
            STRATOS,
            "atmosphere: Us76",
            "atmosphere: Exponential((surface_density_kg_m3: 1e308, scale_height_m: 7200.0, temperature_k: 288.15))",
        ),
        "atmosphere.surface_density_kg_m3",
        "1e308",
        "must lie in [1e-9, 1000] kg/m³",
    );
    rejected(
        &with(
            STRATOS,
            "earth: Wgs84",
            "earth: Spherical(radius_m: 1e-300, rotation_rad_s: 0.0)",
        ),
        "earth.radius_m",
        "1e-300",
        "must lie in [100000, 1e8] m",
    );
}

#[test]
fn aerodynamic_coefficients_are_bounded() {
    let text = with(STRATOS, "cmq: Constant(-5.0)", "cmq: Constant(1e308)");
    rejected(&text, "aero.cmq", "1e308", "must lie in [-10000, 10000]");
}

/// The issue's typo: serde applies the enum's `deny_unknown_fields` to its struct variants.
#[test]
fn unknown_fields_inside_variants_are_parse_errors_with_line_and_column() {
    let text = with(
        STRATOS,
        "integrator: Dop853(rtol: 1e-8, atol: 1e-8)",
        "integrator: Dop853(rtol: 1e-8, atol: 1e-8, max_stepp_s: 0.001)",
    );
    let err = TumSimCase::from_ron_str(&text, "case.ron").expect_err("typo");
    match &err {
        CaseError::Parse {
            location, field, ..
        } => {
            assert_eq!(
                (location.line, location.column),
                (Some(143), Some(48)),
                "{err}"
            );
            assert_eq!(field, "integrator.max_stepp_s");
        }
        other => panic!("expected a parse error, got {other}"),
    }
    assert!(err.to_string().starts_with("case.ron:143:48: "), "{err}");
    // An extra field in BodyAxis(..) (NESC case 2).
    let text = with(
        "validation/cases/nesc_02.ron",
        "span_m: 0.101599,",
        "span_m: 0.101599, spam_m: 1.0,",
    );
    let err = TumSimCase::from_ron_str(&text, "nesc_02.ron").expect_err("extra field");
    let CaseError::Parse {
        field, location, ..
    } = &err
    else {
        panic!("expected a parse error, got {err}");
    };
    assert_eq!(field, "aero.spam_m");
    assert_eq!(location.line, Some(26), "{err}");
    // Inside a coefficient's Table(..) variant.
    let text = text_of(STRATOS).replacen("cx: Table(", "cx: Table(extra: 1, ", 1);
    let err = TumSimCase::from_ron_str(&text, "case.ron").expect_err("extra field");
    assert!(
        matches!(&err, CaseError::Parse { field, .. } if field == "aero.cx.extra"),
        "{err}"
    );
}

#[test]
fn every_tumsim_case_file_of_the_repository_validates() {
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
            if !text.contains("TumSimCase(") || text.contains("Manifest(") {
                continue;
            }
            TumSimCase::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    println!("{count} TumSim case files validate");
    assert!(count >= 7, "{count}");
}

/// A sounding file is checked by `validate_in` (relative to the case's folder), so that a
/// missing one is an input error before the run; `validate` alone cannot know the folder.
#[test]
fn validate_in_reads_the_sounding_relative_to_the_case_folder() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("tumsim_ranges_sounding");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("sounding.csv"),
        "altitude_m,temperature_K,pressure_Pa\n0,288.15,101325\n200000,288.15,1\n",
    )
    .unwrap();
    for (file, ok) in [("sounding.csv", true), ("missing.csv", false)] {
        let text = with(
            STRATOS,
            "atmosphere: Us76",
            &format!("atmosphere: Table(path: \"{file}\")"),
        );
        let case = TumSimCase::from_ron_str(&text, "case.ron").unwrap_or_else(|e| panic!("{e}"));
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

/// A start on the ground without climbing is not a case: from there the impact was not located
/// and the body fell 4.4 km through the ground until the end time, with exit 0.
#[test]
fn a_start_on_the_ground_is_rejected() {
    for v in ["0.0", "1e-300"] {
        let text = with(
            "validation/cases/nesc_02.ron",
            "altitude_m: 9144.0",
            &format!("altitude_m: {v}"),
        );
        let value = if v == "0.0" { "0" } else { v };
        rejected(
            &text,
            "initial.altitude_m",
            value,
            "must lie at least 0.001 m above the ground (stop.ground_altitude_m = 0) unless the \
             body climbs",
        );
    }
    // A launch from the ground (NESC case 9 starts at 0 m climbing) stays valid.
    let case = TumSimCase::from_path(&root().join("validation/cases/nesc_09.ron"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.initial.altitude_m, 0.0);
}
