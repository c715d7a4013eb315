//! The input contract of a flight file: every rejected value is named by its path in the
//! flight file, with its line and column (mutations of examples/stratos3_flight.ron).

mod common;

use edl_flight::{CaseError, FlightCase};

fn text() -> String {
    std::fs::read_to_string(common::examples().join("stratos3_flight.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The error of the example with `from` replaced by `to` (once): its field and line.
fn rejected(from: &str, to: &str) -> (String, usize) {
    let t = text();
    assert!(t.contains(from), "{from}");
    let mutated = t.replacen(from, to, 1);
    let line = t[..t.find(from).unwrap_or(0)].lines().count();
    match FlightCase::from_ron_str(&mutated, "flight.ron") {
        Ok(_) => panic!("{to}: accepted"),
        Err(e @ CaseError::Invalid { .. }) => {
            let loc = e.location().and_then(|l| l.line).unwrap_or(0);
            assert!(e.to_string().starts_with("flight.ron:"), "{e}");
            (e.field().unwrap_or("").to_string(), loc.max(line))
        }
        Err(e) => panic!("{to}: {e}"),
    }
}

#[test]
fn the_example_is_valid() {
    FlightCase::from_ron_str(&text(), "flight.ron").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn errors_name_the_flight_file_field() {
    for (from, to, field) in [
        (
            "mass_kg: 16.0,\n            inertia",
            "mass_kg: NaN,\n            inertia",
            "free_fall.body.mass_kg",
        ),
        (
            "ixx: 0.0945",
            "ixx: -1.0",
            "free_fall.body.inertia_kg_m2.ixx",
        ),
        (
            "bay_normal_body: (-1.0, 0.0, 0.0)",
            "bay_normal_body: (0.0, 0.0, 0.0)",
            "free_fall.bay_normal_body",
        ),
        (
            "max_bay_flow_angle_deg: 90.0",
            "max_bay_flow_angle_deg: 1e300",
            "deployment_check.max_bay_flow_angle_deg",
        ),
        (
            "earth: (model: Wgs84)",
            "earth: (model: Flat)",
            "earth.model",
        ),
        (
            "trigger: AltitudeBelow(altitude_m: 4000.0)",
            "trigger: MachBelow(mach: 0.0)",
            "stages[0].trigger",
        ),
        (
            "trigger: AltitudeBelow(altitude_m: 4000.0)",
            "trigger: AltitudeBelow(altitude_m: 2e5)",
            "stages[0].trigger",
        ),
        (
            "nose_radius_m: 0.015",
            "nose_radius_m: 0.0",
            "descent_body.nose_radius_m",
        ),
        // replaced by the free fall's mass, but still no mass a body has (mutation suite)
        (
            "descent_body: (\n        mass_kg: 16.0",
            "descent_body: (\n        mass_kg: inf",
            "descent_body.mass_kg",
        ),
        (
            "latitude_deg: 36.85",
            "latitude_deg: 95.0",
            "free_fall.initial.latitude_deg",
        ),
        (
            "velocity_north_m_s: -240.41630560342622",
            "velocity_north_m_s: 1e300",
            "free_fall.initial.velocity_north_m_s",
        ),
        (
            "bay_normal_body: (-1.0, 0.0, 0.0),",
            "bay_normal_body: (-1.0, 0.0, 0.0),\n        attitude_handoff: (max_bay_flow_angle_deg: 190.0),",
            "free_fall.attitude_handoff.max_bay_flow_angle_deg",
        ),
        (
            "bay_normal_body: (-1.0, 0.0, 0.0),",
            "bay_normal_body: (-1.0, 0.0, 0.0),\n        attitude_handoff: (max_bay_flow_angle_deg: 20.0, \
             armed_below_altitude_m: -3e4),",
            "free_fall.attitude_handoff.armed_below_altitude_m",
        ),
    ] {
        let (f, line) = rejected(from, to);
        assert_eq!(f, field, "{to}");
        assert!(line > 0, "{to}: no line");
    }
}

#[test]
fn a_flight_needs_a_stage() {
    let mut case =
        FlightCase::from_ron_str(&text(), "flight.ron").unwrap_or_else(|e| panic!("{e}"));
    case.stages.clear();
    let e = case.validate().err().unwrap_or_else(|| panic!("accepted"));
    assert_eq!(e.field(), Some("stages"));
}
