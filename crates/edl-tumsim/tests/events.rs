//! Events and integrator choices: ground impact, stop altitude, report altitudes, end time;
//! DOPRI5 and RK4 against DOP853; wind drift.

use edl_tumsim::{EventKind, TumSimCase};

fn case(extra_stop: &str, integrator: &str, wind: &str) -> TumSimCase {
    let text = format!(
        r#"TumSimCase(
    name: "sphere drop",
    earth: Wgs84,
    wind: {wind},
    body: (mass_kg: 14.5939029, inertia_kg_m2: (ixx: 4.88094, iyy: 4.88094, izz: 4.88094)),
    aero: Drag(reference_area_m2: 0.0182415, cd: Constant(0.47)),
    initial: (latitude_deg: 45.0, longitude_deg: 10.0, altitude_m: 3000.0),
    stop: (end_time_s: 200.0{extra_stop}),
    integrator: {integrator},
    output: (output_step_s: 0.5, report_altitudes_m: [2000.0, 1000.0]),
)"#
    );
    TumSimCase::from_ron_str(&text, "drop.ron").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn ground_impact_and_report_altitudes_are_located() {
    let out = edl_tumsim::run(&case("", "Dop853(rtol: 1e-10, atol: 1e-10)", "None"))
        .unwrap_or_else(|e| panic!("{e}"));
    let kinds: Vec<&EventKind> = out.events().iter().map(|e| &e.kind).collect();
    assert_eq!(kinds.len(), 4, "{kinds:?}");
    assert_eq!(kinds[0], &EventKind::Start);
    assert_eq!(
        kinds[1],
        &EventKind::AltitudeCrossing { altitude_m: 2000.0 }
    );
    assert_eq!(
        kinds[2],
        &EventKind::AltitudeCrossing { altitude_m: 1000.0 }
    );
    assert_eq!(kinds[3], &EventKind::GroundImpact);
    for (e, h) in out.events()[1..].iter().zip([2000.0, 1000.0, 0.0]) {
        assert!(
            (e.sample.altitude_m() - h).abs() < 1e-4,
            "{:?}: {}",
            e.kind,
            e.sample.altitude_m()
        );
    }
    let s = out.summary();
    assert_eq!(s.end_reason, "ground_impact");
    assert_eq!(s.altitude_crossings.len(), 2);
    // The last trajectory sample is the impact.
    let last = out.samples().last().map(|s| s.altitude_m()).unwrap_or(1.0);
    assert!(last.abs() < 1e-4);
    // Times are monotonic and on the 0.5 s grid except the final one.
    let t = out.series("time_s").unwrap_or_default();
    assert!(t.windows(2).all(|w| w[1] > w[0]));
    assert!((t[7] - 3.5).abs() < 1e-12);
}

#[test]
fn stop_altitude_and_end_time_end_the_run() {
    let out = edl_tumsim::run(&case(
        ", stop_altitude_m: 1500.0",
        "Dop853(rtol: 1e-10, atol: 1e-10)",
        "None",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(out.summary().end_reason, "stop_altitude");
    assert!((out.summary().end.altitude_m - 1500.0).abs() < 1e-4);
    assert_eq!(out.summary().altitude_crossings.len(), 1);
    let mut c = case("", "Dop853(rtol: 1e-10, atol: 1e-10)", "None");
    c.stop.end_time_s = 3.0;
    let out = edl_tumsim::run(&c).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(out.summary().end_reason, "end_time");
    assert_eq!(out.samples().len(), 7);
    assert!((out.summary().end.time_s - 3.0).abs() < 1e-12);
}

#[test]
fn dopri5_and_rk4_agree_with_dop853() {
    let reference = edl_tumsim::run(&case("", "Dop853(rtol: 1e-12, atol: 1e-12)", "None"))
        .unwrap_or_else(|e| panic!("{e}"));
    for (integrator, tol_m) in [
        ("Dopri5(rtol: 1e-10, atol: 1e-10)", 1e-4),
        ("Dopri5(rtol: 1e-8, atol: 1e-8, max_step_s: 2.0)", 1e-2),
        ("Rk4(step_s: 0.05)", 1e-4),
    ] {
        let out = edl_tumsim::run(&case("", integrator, "None")).unwrap_or_else(|e| panic!("{e}"));
        let mut worst = 0.0f64;
        for (a, b) in out.samples().iter().zip(reference.samples()) {
            if (a.time_s() - b.time_s()).abs() < 1e-9 {
                worst = worst.max((a.altitude_m() - b.altitude_m()).abs());
            }
        }
        let dt = (out.summary().end.time_s - reference.summary().end.time_s).abs();
        println!(
            "{integrator}: altitude difference {worst:.2e} m, impact time difference {dt:.2e} s"
        );
        assert!(worst < tol_m, "{integrator}: {worst}");
        assert!(dt < 1e-3, "{integrator}: impact time {dt}");
    }
}

#[test]
fn wind_carries_the_body_downwind() {
    let calm = edl_tumsim::run(&case("", "Dop853(rtol: 1e-10, atol: 1e-10)", "None"))
        .unwrap_or_else(|e| panic!("{e}"));
    let windy = edl_tumsim::run(&case(
        "",
        "Dop853(rtol: 1e-10, atol: 1e-10)",
        "Table(altitude_m: [0.0, 3000.0], north_m_s: [0.0, 0.0], east_m_s: [5.0, 15.0])",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let east = |o: &edl_tumsim::RunOutput| o.summary().end.longitude_deg;
    assert!(east(&windy) > east(&calm), "drifts east");
    let ve = windy.summary().end.velocity_ned_m_s[1];
    // Near the ground the terminal-velocity body moves with nearly the local wind (5 m/s).
    assert!(ve > 4.0 && ve < 8.0, "east velocity at impact {ve}");
}

/// The drag sphere thrown down at 400 m/s from 3000 m, faster than its terminal speed (about
/// 190 m/s): it slows, and its Mach number and dynamic pressure fall through the stop values.
/// Its attitude never changes (drag only, no moments) and its base stays 90° from the vertical
/// flow, so an attitude condition "bay–flow angle ≤ 95°" holds from the start.
fn thrown_down(stop: &str) -> TumSimCase {
    let text = format!(
        r#"TumSimCase(
    earth: Wgs84,
    body: (mass_kg: 14.5939029, inertia_kg_m2: (ixx: 4.88094, iyy: 4.88094, izz: 4.88094)),
    aero: Drag(reference_area_m2: 0.0182415, cd: Constant(0.47)),
    initial: (latitude_deg: 45.0, longitude_deg: 10.0, altitude_m: 3000.0, velocity_down_m_s: 400.0),
    stop: (end_time_s: 200.0, {stop}),
    output: (output_step_s: 0.01),
)"#
    );
    TumSimCase::from_ron_str(&text, "thrown.ron").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn mach_dynamic_pressure_and_attitude_stops() {
    let run = |stop: &str| edl_tumsim::run(&thrown_down(stop)).unwrap_or_else(|e| panic!("{e}"));
    // Falling through Mach 0.8: located to 1e-10 s, so the Mach number there is 0.8 to 1e-6;
    // the dynamic-pressure stop, not reached first, is a warning.
    let out = run("stop_mach_below: 0.8, stop_dynamic_pressure_below_Pa: 1000.0");
    let s = out.summary();
    assert_eq!(s.end_reason, "stop_mach");
    assert_eq!(
        out.events().last().map(|e| &e.kind),
        Some(&EventKind::StopMach)
    );
    assert!((s.end.mach - 0.8).abs() < 1e-6, "{}", s.end.mach);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.code == "stop_dynamic_pressure_not_reached")
    );
    assert!(!s.warnings.iter().any(|w| w.code == "stop_mach_not_reached"));
    // Every sample before the stop is faster than Mach 0.8 (a single downward crossing).
    assert!(
        out.samples()
            .iter()
            .all(|x| x.get("mach").unwrap() >= 0.8 - 1e-9)
    );

    let out = run("stop_dynamic_pressure_below_Pa: 40000.0");
    let s = out.summary();
    assert_eq!(s.end_reason, "stop_dynamic_pressure");
    let q = out
        .samples()
        .last()
        .and_then(|x| x.get("dynamic_pressure_Pa"))
        .unwrap();
    assert!((q / 40000.0 - 1.0).abs() < 1e-9, "{q}");

    // Held from t = 0 for 2 s: the run ends at 2 s (to the event tolerance).
    let out = run("stop_attitude: (max_bay_flow_angle_deg: 95.0, hold_s: 2.0)");
    let s = out.summary();
    assert_eq!(s.end_reason, "stop_attitude");
    assert!((s.end.time_s - 2.0).abs() < 1e-9, "{}", s.end.time_s);
    // Never met (90° > 80°): the run goes on to the ground, with a warning.
    let out = run("stop_attitude: (max_bay_flow_angle_deg: 80.0, hold_s: 2.0)");
    assert_eq!(out.summary().end_reason, "ground_impact");
    assert!(
        out.summary()
            .warnings
            .iter()
            .any(|w| w.code == "stop_attitude_not_reached")
    );
    // Armed below 2000 m: held from the crossing of 2000 m, the end 0.5 s later.
    let out = run(
        "stop_attitude: (max_bay_flow_angle_deg: 95.0, hold_s: 0.5, armed_below_altitude_m: 2000.0)",
    );
    let t_2000 = out
        .samples()
        .windows(2)
        .find(|w| w[1].altitude_m() <= 2000.0 && w[0].altitude_m() > 2000.0)
        .map(|w| (w[0].time_s(), w[1].time_s()))
        .expect("fell through 2000 m");
    let began = out.summary().end.time_s - 0.5;
    assert!(
        began >= t_2000.0 && began <= t_2000.1,
        "{began} not in {t_2000:?}"
    );
}
