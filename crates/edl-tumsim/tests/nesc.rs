//! Verification against NASA's 6DOF check-cases (NASA/TM-2015-218675), data from
//! `EDL_NESC_DIR` (see refdata/nesc/README.md). Every 0.1 s of the 30 s runs is compared with
//! SIM 4 and SIM 5 (the tight cluster of NASA's simulators), converted to SI. Run with
//! `--nocapture` to see the measured worst errors.

mod common;

use common::{FT, SimData, load_case, nesc_dir, read_sim};
use edl_core::constants::WGS84_OMEGA;
use edl_core::geodesy::{Ellipsoid, eci_to_ecef};
use edl_core::rotation::{Euler321, quaternion_ned_from_body, rotation_angle_between};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Worst differences over the run against one simulator.
#[derive(Debug, Default)]
struct Worst {
    compared: usize,
    altitude_m: f64,
    north_m: f64,
    east_m: f64,
    attitude_deg: f64,
    rates_deg_s: [f64; 3],
}

fn compare(out: &edl_tumsim::RunOutput, sim: &SimData) -> Worst {
    let mut w = Worst::default();
    for s in out.samples() {
        let tenth = (s.time_s() * 10.0).round() as i64;
        if ((tenth as f64) * 0.1 - s.time_s()).abs() > 1e-9 {
            continue;
        }
        let Some(h_ref) = sim.get(tenth, "altitudeMsl_ft") else {
            continue;
        };
        w.compared += 1;
        let g = |c: &str| s.get(c).unwrap_or(f64::NAN);
        w.altitude_m = w.altitude_m.max((g("altitude_m") - h_ref * FT).abs());

        // Position difference in ECI, resolved in the local north/east axes.
        if let (Some(x), Some(y), Some(z)) = (
            sim.get(tenth, "eiPosition_ft_X"),
            sim.get(tenth, "eiPosition_ft_Y"),
            sim.get(tenth, "eiPosition_ft_Z"),
        ) {
            let d_eci =
                Vector3::new(g("eci_x_m"), g("eci_y_m"), g("eci_z_m")) - Vector3::new(x, y, z) * FT;
            let c_ecef_ned = Ellipsoid::WGS84.ned_to_ecef(
                g("latitude_deg").to_radians(),
                g("longitude_deg").to_radians(),
            );
            let d_ned = c_ecef_ned.transpose() * (eci_to_ecef(s.time_s(), WGS84_OMEGA) * d_eci);
            w.north_m = w.north_m.max(d_ned.x.abs());
            w.east_m = w.east_m.max(d_ned.y.abs());
        }

        if let (Some(yaw), Some(pitch), Some(roll)) = (
            sim.get(tenth, "eulerAngle_deg_Yaw"),
            sim.get(tenth, "eulerAngle_deg_Pitch"),
            sim.get(tenth, "eulerAngle_deg_Roll"),
        ) {
            let q_ref = quaternion_ned_from_body(&Euler321::from_degrees(yaw, pitch, roll));
            let [qw, qx, qy, qz] = s.q_ned_body;
            let q = UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz));
            w.attitude_deg = w
                .attitude_deg
                .max(rotation_angle_between(&q, &q_ref).to_degrees());
        }
        for (k, (ours, theirs)) in [
            ("p_deg_s", "bodyAngularRateWrtEi_deg_s_Roll"),
            ("q_deg_s", "bodyAngularRateWrtEi_deg_s_Pitch"),
            ("r_deg_s", "bodyAngularRateWrtEi_deg_s_Yaw"),
        ]
        .iter()
        .enumerate()
        {
            if let Some(v) = sim.get(tenth, theirs) {
                w.rates_deg_s[k] = w.rates_deg_s[k].max((g(ours) - v).abs());
            }
        }
    }
    w
}

/// Runs validation/cases/nesc_NN.ron and compares with SIM 4 and SIM 5.
/// Runs check-case `case` and compares it with SIM 4 and SIM 5; `None` when `EDL_NESC_DIR` is
/// missing (the test `test` is then skipped locally and fails under CI).
fn check(case: u32, test: &str) -> Option<(Worst, Worst, edl_tumsim::RunOutput)> {
    let dir = nesc_dir(test)?;
    let c = load_case(&format!("validation/cases/nesc_{case:02}.ron"));
    let out = match edl_tumsim::run(&c) {
        Ok(o) => o,
        Err(e) => panic!("case {case}: {e}"),
    };
    assert_eq!(
        out.samples().len(),
        301,
        "case {case}: 0.1 s samples over 30 s"
    );
    let w4 = compare(&out, &read_sim(&dir, case, 4));
    let w5 = compare(&out, &read_sim(&dir, case, 5));
    for (name, w) in [("SIM 4", &w4), ("SIM 5", &w5)] {
        println!(
            "NESC case {case} vs {name} ({} samples): altitude {:.3e} m, north {:.3e} m, east {:.3e} m, attitude {:.3e} deg, rates ({:.3e}, {:.3e}, {:.3e}) deg/s",
            w.compared,
            w.altitude_m,
            w.north_m,
            w.east_m,
            w.attitude_deg,
            w.rates_deg_s[0],
            w.rates_deg_s[1],
            w.rates_deg_s[2]
        );
        assert_eq!(
            w.compared, 301,
            "case {case}: {name} has every 0.1 s sample"
        );
    }
    println!(
        "NESC case {case}: {} steps, {} RHS evaluations",
        out.summary().integrator_stats.accepted_steps,
        out.summary().integrator_stats.rhs_evaluations
    );
    Some((w4, w5, out))
}

#[test]
fn case_01_dragless_sphere() {
    let Some((w4, w5, out)) = check(1, "nesc::case_01_dragless_sphere") else {
        return;
    };
    for w in [&w4, &w5] {
        assert!(w.altitude_m < 1e-3, "altitude error {} m", w.altitude_m);
        assert!(w.east_m < 1e-3, "east position error {} m", w.east_m);
    }
    // End state quoted in the README (SIM 5, t = 30 s).
    let end = out.samples().last().map(|s| s.values).unwrap_or([0.0; 26]);
    assert!((end[3] - 4754.546).abs() < 1e-3, "altitude {}", end[3]);
    assert!((end[6] - 292.697).abs() < 1e-3, "down velocity {}", end[6]);
}

#[test]
fn case_02_tumbling_brick() {
    let Some((w4, w5, out)) = check(2, "nesc::case_02_tumbling_brick") else {
        return;
    };
    for w in [&w4, &w5] {
        assert!(
            w.attitude_deg < 0.01,
            "attitude error {} deg",
            w.attitude_deg
        );
        for r in w.rates_deg_s {
            assert!(r < 0.005, "rate error {r} deg/s");
        }
    }
    let end = out.samples().last().map(|s| s.values).unwrap_or([0.0; 26]);
    for (k, v) in [(13, 12.618424), (14, -17.397444), (15, 31.119603)] {
        assert!((end[k] - v).abs() < 5e-3, "end rate {} vs {v}", end[k]);
    }
}

#[test]
fn case_06_sphere_with_drag() {
    let Some((_w4, w5, _)) = check(6, "nesc::case_06_sphere_with_drag") else {
        return;
    };
    assert!(w5.altitude_m < 5e-3, "altitude error {} m", w5.altitude_m);
}

#[test]
fn case_07_sphere_in_steady_wind() {
    let Some((_w4, w5, out)) = check(7, "nesc::case_07_sphere_in_steady_wind") else {
        return;
    };
    assert!(w5.altitude_m < 5e-3, "altitude error {} m", w5.altitude_m);
    // The wind pushes the sphere east.
    let ve = out.series("velocity_east_m_s").unwrap_or_default();
    assert!(ve.last().copied().unwrap_or(0.0) > 1.0);
}

#[test]
fn case_09_eastward_cannonball() {
    let Some((_w4, w5, _)) = check(9, "nesc::case_09_eastward_cannonball") else {
        return;
    };
    assert!(w5.altitude_m < 1e-2, "altitude error {} m", w5.altitude_m);
    assert!(w5.east_m < 1e-2, "downrange error {} m", w5.east_m);
}

#[test]
fn case_10_northward_cannonball() {
    let Some((_w4, w5, _)) = check(10, "nesc::case_10_northward_cannonball") else {
        return;
    };
    assert!(w5.altitude_m < 1e-2, "altitude error {} m", w5.altitude_m);
    assert!(w5.north_m < 1e-2, "downrange error {} m", w5.north_m);
}

/// The benchmark runs case 2 at the default tolerances (DOP853, rtol = atol = 1e-10): it still
/// meets the bar.
#[test]
fn case_02_at_default_tolerances() {
    let Some(dir) = nesc_dir("nesc::case_02_at_default_tolerances") else {
        return;
    };
    let mut c = load_case("validation/cases/nesc_02.ron");
    c.integrator = edl_tumsim::case::Integrator::default();
    let out = edl_tumsim::run(&c).unwrap_or_else(|e| panic!("{e}"));
    for sim in [4, 5] {
        let w = compare(&out, &read_sim(&dir, 2, sim));
        println!(
            "NESC case 2 at default tolerances vs SIM {sim}: attitude {:.3e} deg, rates ({:.3e}, {:.3e}, {:.3e}) deg/s, {} RHS evaluations",
            w.attitude_deg,
            w.rates_deg_s[0],
            w.rates_deg_s[1],
            w.rates_deg_s[2],
            out.summary().integrator_stats.rhs_evaluations
        );
        assert!(w.attitude_deg < 0.01);
        assert!(w.rates_deg_s.iter().all(|r| *r < 0.005));
    }
}
