//! The Stratos III nose cone (examples/stratos3_tumsim.ron): the behaviour the paper describes
//! in section V.iii. From a 0° start (body x horizontal, along the velocity) the nose pitches
//! down and settles nose-first in an oscillatory way; the parachute bay faces away from the flow
//! at drogue deployment; the speed follows the α = 0 point-mass (ParSim-like) run until the
//! dense atmosphere; the oscillation follows the closed-form weathercock frequency of the case's
//! own inputs. The paper's oscillation frequency (≈ 0.04 Hz) is not reproduced with the case's
//! a-priori aerodynamics and inertia: its summary frequencies are pinned as a regression only.

mod common;

use common::load_case;
use edl_tumsim::case::{AeroModel, Coefficient};

#[test]
fn nose_cone_settles_nose_down_in_an_oscillatory_way() {
    let case = load_case("examples/stratos3_tumsim.ron");
    let out = edl_tumsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let s = out.summary();
    println!("{}", out.print_report());
    assert_eq!(s.end_reason, "ground_impact");
    assert!(s.initial.pitch_deg.abs() < 1e-9);
    assert!(s.initial.alpha_total_deg.abs() < 1e-9);

    let t = out.series("time_s").unwrap_or_default();
    let pitch = out.series("pitch_deg").unwrap_or_default();
    let q = out.series("q_deg_s").unwrap_or_default();
    let alpha = out.series("alpha_total_deg").unwrap_or_default();
    let h = out.series("altitude_m").unwrap_or_default();

    // Oscillatory: the pitch rate changes sign many times between 60 s and the end of the
    // high-dynamic-pressure region, and the pitch swings by more than 10° there.
    let in_window: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= 60.0 && t[i] <= 130.0)
        .collect();
    let sign_changes = in_window
        .windows(2)
        .filter(|w| q[w[0]].signum() != q[w[1]].signum())
        .count();
    let (pmin, pmax) = in_window
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &i| {
            (a.min(pitch[i]), b.max(pitch[i]))
        });
    println!(
        "60-130 s: {sign_changes} sign changes of q, pitch between {pmin:.1} and {pmax:.1} deg"
    );
    assert!(sign_changes >= 10, "{sign_changes} sign changes");
    assert!(pmax - pmin > 10.0);

    // Settled nose down below 20 km: pitch below -60°, small total angle of attack, and
    // pitch approaching -90° as the trajectory turns vertical.
    for i in (0..t.len()).filter(|&i| h[i] < 20_000.0) {
        assert!(pitch[i] < -60.0, "t = {}: pitch {}", t[i], pitch[i]);
        assert!(alpha[i] < 3.0, "t = {}: alpha_t {}", t[i], alpha[i]);
    }
    // Drogue deployment altitude: the parachute bay faces away from the flow.
    let drogue = s
        .altitude_crossings
        .first()
        .unwrap_or_else(|| panic!("no 4000 m crossing"));
    assert!((drogue.altitude_m - 4000.0).abs() < 1e-3);
    assert!(
        drogue.pitch_deg < -80.0,
        "pitch at 4000 m {}",
        drogue.pitch_deg
    );
    assert!(drogue.alpha_total_deg < 1.0);
    assert!(drogue.base_faces_away_from_flow);
    // Regression pins (consistency, not a reference: the paper's ≈ 0.04 Hz is not reproduced,
    // see validation/report): the summary's oscillation windows of the case, Fourier and
    // mean-crossing frequencies, to 1e-3 relative.
    let pins = [
        ("q_deg_s", 100.0, 130.0, 0.593_642, 0.683_333),
        ("pitch_deg", 100.0, 130.0, 0.516_950, 0.683_333),
        ("q_deg_s", 60.0, 100.0, 0.093_030, 0.112_500),
    ];
    assert_eq!(s.oscillations.len(), pins.len());
    for (column, start, end, fourier, crossing) in pins {
        let o = s
            .oscillations
            .iter()
            .find(|o| o.column == column && o.start_s == start && o.end_s == end)
            .unwrap_or_else(|| panic!("no oscillation window {column} {start}-{end} s"));
        println!(
            "{column} {start}-{end} s: Fourier {:.6} Hz, crossings {:.6} Hz",
            o.dominant_frequency_hz, o.crossing_frequency_hz
        );
        assert!(
            (o.dominant_frequency_hz / fourier - 1.0).abs() < 1e-3,
            "{column} {start}-{end} s: Fourier {} Hz, pinned {fourier}",
            o.dominant_frequency_hz
        );
        assert!(
            (o.crossing_frequency_hz / crossing - 1.0).abs() < 1e-3,
            "{column} {start}-{end} s: crossings {} Hz, pinned {crossing}",
            o.crossing_frequency_hz
        );
    }
}

/// Linear interpolation in a table's Mach breakpoints of its α_t = 0 column (clamped).
fn at_zero_alpha(c: &Coefficient, m: f64) -> f64 {
    let Coefficient::Table {
        mach,
        alpha_total_deg,
        values,
    } = c
    else {
        panic!("the example tabulates its coefficients")
    };
    let n = alpha_total_deg.len();
    assert_eq!(alpha_total_deg.first().copied(), Some(0.0));
    let col: Vec<f64> = (0..mach.len()).map(|i| values[i * n]).collect();
    let last = mach.len() - 1;
    if m <= mach[0] {
        return col[0];
    }
    if m >= mach[last] {
        return col[last];
    }
    let i = mach.partition_point(|&x| x <= m);
    let f = (m - mach[i - 1]) / (mach[i] - mach[i - 1]);
    col[i - 1] + f * (col[i] - col[i - 1])
}

/// The pitch oscillation follows the closed-form weathercock frequency of the case's own
/// inputs: at small angle of attack the restoring moment about the CG is q̄ S d |C_mα,cg| α,
/// with C_mα,cg = C_mα + C_Zα x_ref / d (the tables' α_t = 0 values, moved from the moment
/// reference x_ref = 0.3638 m ahead of the CG), so f(t) = √(q̄(t) S d |C_mα,cg| / I_yy) / 2π
/// and the number of cycles in a window is ∫ f dt (q̄ changes slowly against one period).
///
/// Window 120–140 s: α_t stays below 2.6°, and the oscillation is well developed (about 20
/// cycles). Tolerance 10 %: the count is an integer (±1 cycle is 5 %), the stiffness grows with
/// α_t in the tables (C_mα,cg at 2.5° is about 1.4 times its α_t = 0 value) and damping lowers
/// the frequency slightly. A wrong moment transfer (C_mα,cg ≈ −5.5 instead of −0.26) or the
/// wrong inertia (I_xx for I_yy) changes the count by a factor of 4 or more. Measured: 22
/// cycles against 21.96.
#[test]
fn pitch_oscillation_follows_the_weathercock_frequency() {
    let case = load_case("examples/stratos3_tumsim.ron");
    let AeroModel::Axisymmetric {
        reference_area_m2,
        reference_diameter_m,
        moment_reference_from_cg_m,
        cz_alpha,
        cm_alpha,
        ..
    } = &case.aero
    else {
        panic!("the example uses the axisymmetric model")
    };
    let (area, d, x_ref) = (
        *reference_area_m2,
        *reference_diameter_m,
        moment_reference_from_cg_m.x_m,
    );
    let iyy = case.body.inertia_kg_m2.iyy;
    let out = edl_tumsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let t = out.series("time_s").unwrap_or_default();
    let q = out.series("q_deg_s").unwrap_or_default();
    let qbar = out.series("dynamic_pressure_Pa").unwrap_or_default();
    let mach = out.series("mach").unwrap_or_default();
    let alpha = out.series("alpha_total_deg").unwrap_or_default();
    let (from, to) = (120.0, 140.0);
    let idx: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= from && t[i] <= to)
        .collect();
    assert!(idx.len() > 100, "{} samples in the window", idx.len());
    let frequency = |i: usize| {
        let cm_cg = at_zero_alpha(cm_alpha, mach[i]) + at_zero_alpha(cz_alpha, mach[i]) * x_ref / d;
        assert!(
            cm_cg < 0.0,
            "statically stable nose first: C_mα,cg = {cm_cg}"
        );
        (qbar[i] * area * d * cm_cg.abs() / iyy).sqrt() / std::f64::consts::TAU
    };
    let predicted: f64 = idx
        .windows(2)
        .map(|w| 0.5 * (t[w[1]] - t[w[0]]) * (frequency(w[0]) + frequency(w[1])))
        .sum();
    let counted = idx
        .windows(2)
        .filter(|w| q[w[0]] < 0.0 && q[w[1]] >= 0.0)
        .count() as f64;
    let max_alpha = idx.iter().map(|&i| alpha[i]).fold(0.0, f64::max);
    println!(
        "{from}-{to} s: {counted} cycles of q counted, {predicted:.2} from the weathercock frequency; max alpha_t {max_alpha:.2} deg"
    );
    assert!(
        max_alpha < 3.0,
        "small-angle window: alpha_t up to {max_alpha}"
    );
    assert!(
        (counted / predicted - 1.0).abs() < 0.10,
        "{counted} cycles against {predicted:.2}"
    );
}

#[test]
fn speed_follows_the_zero_alpha_point_mass_run_until_the_dense_atmosphere() {
    let case = load_case("examples/stratos3_tumsim.ron");
    // The ParSim-like reference: drag only, C_D = C_X(M, α_t = 0) of the same tables.
    let mut point_mass = case.clone();
    let AeroModel::Axisymmetric {
        reference_area_m2,
        cx,
        ..
    } = &case.aero
    else {
        panic!("the example uses the axisymmetric model")
    };
    let Coefficient::Table {
        mach,
        alpha_total_deg,
        values,
    } = cx
    else {
        panic!("the example tabulates C_X")
    };
    let n = alpha_total_deg.len();
    let cd0: Vec<f64> = (0..mach.len()).map(|i| values[i * n]).collect();
    point_mass.aero = AeroModel::Drag {
        reference_area_m2: *reference_area_m2,
        cd: Coefficient::Table {
            mach: mach.clone(),
            alpha_total_deg: vec![0.0],
            values: cd0,
        },
    };
    point_mass.output.oscillation_windows.clear();
    let six = edl_tumsim::run(&case).unwrap_or_else(|e| panic!("{e}"));
    let three = edl_tumsim::run(&point_mass).unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (six.samples(), three.samples());
    let mut worst_thin = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        if x.altitude_m() > 40_000.0 {
            let rel =
                (x.get("speed_m_s").unwrap_or(0.0) / y.get("speed_m_s").unwrap_or(1.0) - 1.0).abs();
            worst_thin = worst_thin.max(rel);
        }
    }
    let (v6, v3) = (
        six.summary().max_speed_m_s.value,
        three.summary().max_speed_m_s.value,
    );
    println!(
        "above 40 km the 6DOF speed is within {:.3} % of the alpha = 0 point mass; max speed 6DOF {v6:.1} m/s, point mass {v3:.1} m/s",
        worst_thin * 100.0
    );
    assert!(
        worst_thin < 0.01,
        "relative speed difference above 40 km: {worst_thin}"
    );
    // The tumbling body has more drag: its maximum speed is not above the point mass's.
    assert!(v6 <= v3 + 0.5, "{v6} vs {v3}");
}
