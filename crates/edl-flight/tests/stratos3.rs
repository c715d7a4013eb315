//! Stratos III (examples/stratos3_flight.ron): the nose cone's 6DOF free fall from apogee to
//! the drogue at 4000 m, then drogue and main, in the El Arenosillo sounding wind, against the
//! pure ParSim runs of the same release, planet, wind and canopies with the body at a constant
//! α = 0 (examples/stratos3_wind.ron) and α = 90 (the broadside drag table of
//! examples/stratos3_alpha90.ron). The comparison is in the crate's README ("Stratos III").

mod common;

use common::{examples, flight_example, parsim_example};
use edl_parsim::ParSimCase;

fn parsim_alpha(alpha_deg: f64) -> ParSimCase {
    let mut p = parsim_example("stratos3_wind.ron");
    if alpha_deg != 0.0 {
        let broadside = parsim_example("stratos3_alpha90.ron");
        p.body.drag = broadside.body.drag;
        p.body.alpha_deg = alpha_deg;
    }
    p
}

struct Figures {
    drogue_s: f64,
    drogue_speed_m_s: f64,
    landing_s: f64,
    landing_speed_m_s: f64,
    north_m: f64,
    east_m: f64,
}

fn figures(s: &edl_parsim::Summary) -> Figures {
    let deploy = s.stages[0]
        .deploy
        .unwrap_or_else(|| panic!("drogue not deployed"));
    Figures {
        drogue_s: deploy.time_s,
        drogue_speed_m_s: deploy.speed_m_s,
        landing_s: s.landing.time_s,
        landing_speed_m_s: s.landing.speed_m_s,
        north_m: s.landing.north_m,
        east_m: s.landing.east_m,
    }
}

#[test]
fn stratos3_flight_against_parsim_alpha_0_and_90() {
    let dir = examples();
    let flight = flight_example("stratos3_flight.ron");
    let out = edl_flight::run_in(&flight, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let h = out.handoff();
    let f = figures(&out.summary().descent);
    let runs: Vec<(f64, Figures)> = [0.0, 90.0]
        .iter()
        .map(|&a| {
            let s = edl_parsim::run_in(&parsim_alpha(a), Some(&dir))
                .unwrap_or_else(|e| panic!("{e}"))
                .summary()
                .clone();
            (a, figures(&s))
        })
        .collect();
    println!(
        "hand-off: t {:.3} s, {:.2} m/s, bay-flow angle {:.4} deg, alpha_t {:.4} deg, \
         |w| {:.4} deg/s, deployment {}",
        h.time_s,
        h.speed_m_s,
        h.bay_flow_angle_deg,
        h.alpha_total_deg,
        h.rate_deg_s,
        h.deployment.pass
    );
    let row = |name: &str, x: &Figures| {
        println!(
            "{name}: drogue {:.2} s at {:.2} m/s; landing {:.2} s at {:.3} m/s, {:.1} m N, {:.1} m E",
            x.drogue_s, x.drogue_speed_m_s, x.landing_s, x.landing_speed_m_s, x.north_m, x.east_m
        );
    };
    row("flight", &f);
    let mut misses = Vec::new();
    for (a, x) in &runs {
        row(&format!("ParSim alpha {a}"), x);
        let miss = (f.north_m - x.north_m).hypot(f.east_m - x.east_m);
        println!("  flight landing point {miss:.1} m from ParSim alpha {a}'s");
        misses.push(miss);
    }
    // The default bay is the base: its angle to the flow is the total angle of attack.
    assert!((h.bay_flow_angle_deg - h.alpha_total_deg).abs() < 1e-9);
    // Released nose first without rates, the statically stable nose cone stays nose first
    // (measured: α_t 0.0012° and |ω| 0.049°/s at the drogue): the deployment check passes and
    // the flight is ParSim's α = 0 run to within what the small attitude excursions change
    // (measured: the drogue 0.04 s later, the landing 1.9 m apart, the same landing speed to
    // 1 mm/s); the α = 90 run (a body held broadside) deploys the drogue 166 s later and lands
    // 5.6 km away.
    assert!(h.deployment.pass);
    assert!(h.alpha_total_deg < 0.01 && h.rate_deg_s < 0.1, "{h:?}");
    let zero = &runs[0].1;
    assert!((f.drogue_s - zero.drogue_s).abs() < 0.1);
    assert!((f.landing_speed_m_s - zero.landing_speed_m_s).abs() < 0.01);
    assert!(misses[0] < 5.0, "{misses:?}");
    let ninety = &runs[1].1;
    assert!(ninety.drogue_s - f.drogue_s > 150.0);
    assert!(misses[1] > 5000.0, "{misses:?}");
}

/// A tumbling release (30°/s in pitch): the attitude at the drogue is what the deployment check
/// is for. Printed, and the bay angle checked against its definition.
#[test]
fn a_tumbling_release_reports_its_attitude_at_the_drogue() {
    let dir = examples();
    let mut flight = flight_example("stratos3_flight.ron");
    flight.free_fall.initial.q_deg_s = 30.0;
    flight.free_fall.bay_normal_body = [0.0, 0.0, 1.0];
    let out = edl_flight::run_in(&flight, Some(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let h = out.handoff();
    let s = out.summary();
    println!(
        "tumbling release, bay on +z: hand-off t {:.3} s, bay-flow angle {:.3} deg, \
         alpha_t {:.3} deg, |w| {:.3} deg/s, deployment {}; landing {:.2} s at {:.3} m/s, \
         {:.1} m N, {:.1} m E; max alpha_t in the free fall {:.1} deg",
        h.time_s,
        h.bay_flow_angle_deg,
        h.alpha_total_deg,
        h.rate_deg_s,
        h.deployment.pass,
        s.descent.landing.time_s,
        s.descent.landing.speed_m_s,
        s.descent.landing.north_m,
        s.descent.landing.east_m,
        s.free_fall.max_alpha_total_deg.value
    );
    // a bay on +z is 90° from the base: its angle to the flow lies within α_t of 90°
    assert!((h.bay_flow_angle_deg - 90.0).abs() <= h.alpha_total_deg + 1e-9);
    assert!(s.free_fall.max_alpha_total_deg.value > 10.0);
}
