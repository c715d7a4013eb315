//! Steady drift under a canopy in a uniform wind (issue 13, "Validation").
//!
//! 1. Flat Earth, constant gravity and density, a canopy open from release, a wind of
//!    10 m/s from the west (`ConstantFrom(speed_m_s: 10, from_deg: 270)`: the air moves east).
//!    The drag acts along −v_air, v_air = v − w, so the only steady state is v_air vertical:
//!    the ground-relative horizontal velocity equals the wind, (north, east) = (0, 10) m/s. The
//!    body starts with no horizontal velocity; the horizontal air-relative velocity decays at
//!    the rate ρ·ΣC_D S·V/(2m) ≈ g/v_t (1.3 /s here), so after 60 s it is below e^-78 of its
//!    start: every row from then on must hold the wind within 1e-6 m/s. The ground velocity is
//!    read from the trajectory columns `ground_speed_m_s` and `heading_deg` (course over
//!    ground, clockwise from north): (north, east) = V_g·(cos χ, sin χ).
//! 2. Non-rotating sphere (R = 6 371 km), the same canopy and wind, released on the equator
//!    already moving with the air (10 m/s east plus the vertical terminal speed), so there is
//!    no start transient. Air that moves at w (east) at radius r = R + h crosses the ground
//!    beneath at w·R/r (the same angular rate seen from the centre). The body does not quite
//!    move with the air: falling, it keeps its angular momentum r·u about the centre unless a
//!    force acts, so holding u ≈ w needs the horizontal drag f = −u·ṙ/r = w·V/r per unit mass
//!    (V = −ṙ the descent speed), which the drag gives only at a lead u − w = f/λ over the
//!    wind, λ = ρ·ΣC_D S·V/(2m) = g/V the relaxation rate of the horizontal air-relative
//!    velocity (quadratic drag, horizontal part small; terminal descent ρ·ΣC_D S·V² = 2 m g).
//!    So u − w = w·V²/(g·r) = w·L/r with L = 2m/(ρ·ΣC_D S) (5.4 m here: 1.3e-6 of w at 3 km's
//!    radius, a few millimetres over the descent). The drift of a descent from 3 km is
//!    D = ∫ w·(1 + L/r)·R/r dt; it must equal `landing.east_m` (and `drift_m`) to 1e-8
//!    relative, the integral taken by the trapezoidal rule over the trajectory's rows (h(t) is
//!    nearly linear: the rule's error is below 1e-10 relative). The plain ∫ w dt = w·T (T the
//!    landing time) exceeds it by a fraction below h₀/R = 4.7e-4, which bounds how far the
//!    naive drift estimate is off.

use edl_parsim::{ParSimCase, RunOutput, run};
use serde_json::Value;

const WIND_EAST_M_S: f64 = 10.0;

fn case(text: &str) -> ParSimCase {
    ParSimCase::from_ron_str(text, "steady_drift.ron").unwrap_or_else(|e| panic!("{e}"))
}

fn column(out: &RunOutput, name: &str) -> Vec<f64> {
    out.series(name)
        .unwrap_or_else(|| panic!("no trajectory column `{name}`"))
}

fn summary_number(out: &RunOutput, path: &str) -> f64 {
    let v = serde_json::to_value(out.summary()).unwrap_or(Value::Null);
    let mut at = &v;
    for key in path.split('.') {
        at = &at[key];
    }
    at.as_f64()
        .unwrap_or_else(|| panic!("summary.json has no number `{path}`"))
}

/// The canopy: 4 kg under 1.2 m² of C_D·S, open from release (`Instant` at t = 0).
const BODY_AND_CANOPY: &str = "
    body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),
    stages: [(name: \"main\", area_m2: 1.5, cd0: 0.8,
              trigger: TimeAfterRelease(time_s: 0.0), inflation: Instant)],
    wind: ConstantFrom(speed_m_s: 10.0, from_deg: 270.0),
    integration: (rtol: 1e-12, atol: 1e-10, output_step_s: 0.5),
";

#[test]
fn ground_velocity_equals_the_wind_once_the_transient_has_died() {
    let c = case(&format!(
        "ParSimCase(
            earth: (model: Flat, flat_g_m_s2: 9.80665),
            atmosphere: Constant(density_kg_m3: 1.225, speed_of_sound_m_s: 340.294),
            initial: (altitude_m: 1500.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
            {BODY_AND_CANOPY}
        )"
    ));
    let out = run(&c).unwrap_or_else(|e| panic!("{e}"));
    let (t, v, chi) = (
        column(&out, "time_s"),
        column(&out, "ground_speed_m_s"),
        column(&out, "heading_deg"),
    );
    let (w_n, w_e) = (
        column(&out, "wind_north_m_s"),
        column(&out, "wind_east_m_s"),
    );
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for i in 0..t.len() {
        // The wind columns carry the wind at the body: 10 m/s towards the east everywhere.
        assert!((w_n[i]).abs() < 1e-12 && (w_e[i] - WIND_EAST_M_S).abs() < 1e-12);
        if t[i] < 60.0 {
            continue;
        }
        let (s, c) = chi[i].to_radians().sin_cos();
        let (north, east) = (v[i] * c, v[i] * s);
        worst = worst.max(north.abs()).max((east - WIND_EAST_M_S).abs());
        rows += 1;
    }
    println!("steady drift (flat): {rows} rows after 60 s, largest |v_ground − w| {worst:.3e} m/s");
    assert!(
        rows > 100,
        "the descent is long enough to be steady ({rows} rows)"
    );
    assert!(
        worst < 1e-6,
        "ground velocity differs from the wind by {worst} m/s"
    );
}

#[test]
fn drift_of_a_long_descent_on_the_sphere_is_the_integral_of_the_wind() {
    let radius = 6_371_000.0;
    // Start moving with the air: 10 m/s east and the terminal speed downwards,
    // v_t = √(2 m g / (ρ ΣC_D S)) with g = μ/(R + h)² at the start (no transient).
    let (mass, rho, mu, h0) = (4.0, 1.225, 3.986_004_418e14, 3000.0);
    let cds = 1.5 * 0.8 + 0.5 * std::f64::consts::PI * 0.15 * 0.15 / 4.0;
    let g0 = mu / ((radius + h0) * (radius + h0));
    let vt = (2.0 * mass * g0 / (rho * cds)).sqrt();
    let speed = (vt * vt + WIND_EAST_M_S * WIND_EAST_M_S).sqrt();
    let gamma = -(vt / WIND_EAST_M_S).atan().to_degrees();
    let c = case(&format!(
        "ParSimCase(
            earth: (model: Spherical, radius_m: {radius:?}, mu_m3_s2: {mu:?}),
            atmosphere: Constant(density_kg_m3: {rho:?}, speed_of_sound_m_s: 340.294),
            initial: (altitude_m: {h0:?}, speed_m_s: {speed:?}, flight_path_angle_deg: {gamma:?},
                      latitude_deg: 0.0, longitude_deg: 0.0, heading_deg: 90.0),
            {BODY_AND_CANOPY}
        )"
    ));
    let out = run(&c).unwrap_or_else(|e| panic!("{e}"));
    let (t, h) = (column(&out, "time_s"), column(&out, "altitude_m"));
    let landing_t = summary_number(&out, "landing.time_s");
    let east = summary_number(&out, "landing.east_m");
    let north = summary_number(&out, "landing.north_m");
    let drift = summary_number(&out, "landing.drift_m");
    let bearing = summary_number(&out, "landing.bearing_deg");
    // D = ∫ w (1 + L/r) R/r dt over the rows (the last row is the landing).
    assert!(
        (t[t.len() - 1] - landing_t).abs() < 1e-9,
        "the last row is the landing"
    );
    let lead = 2.0 * mass / (rho * cds);
    let factor = |h: f64| (1.0 + lead / (radius + h)) * radius / (radius + h);
    let expected: f64 = (1..t.len())
        .map(|i| 0.5 * (t[i] - t[i - 1]) * WIND_EAST_M_S * (factor(h[i]) + factor(h[i - 1])))
        .sum();
    let naive = WIND_EAST_M_S * (landing_t - c.initial.time_s);
    println!(
        "steady drift (sphere): landing after {landing_t:.3} s, east {east:.6} m, ∫ w (1 + L/r) R/r dt {expected:.6} m ({:+.3e} relative), w·T {naive:.6} m ({:+.3e})",
        east / expected - 1.0,
        naive / expected - 1.0
    );
    assert!(
        (east / expected - 1.0).abs() < 1e-8,
        "east drift {east} m against {expected} m"
    );
    assert!((drift / expected - 1.0).abs() < 1e-8, "drift_m {drift}");
    assert!(
        north.abs() < 1e-6 * expected,
        "north {north} m: the wind is due east"
    );
    assert!((bearing - 90.0).abs() < 1e-6, "bearing {bearing}");
    assert!(naive > expected && naive / expected - 1.0 < h0 / radius);
}
