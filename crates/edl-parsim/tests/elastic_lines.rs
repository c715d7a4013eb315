//! Deployment on elastic lines (issue 14, `edl_parsim::deployment`): the snatch against its
//! closed form, the rebound, the energy, the logarithmic decrement, the ejection's momentum,
//! the rigid limit, and the rejection of bad line data. Measured figures are printed with
//! `--nocapture`.
//!
//! The closed-form cases fly over the flat Earth (uniform gravity: the same acceleration on
//! both masses, none on their relative motion) in air of zero density (no drag): the relative
//! motion of canopy and body is then exactly the two-mass oscillator of the module docs.

use std::f64::consts::PI;

mod common;
use common::{event_time, run_ok, series};

use edl_parsim::{CaseError, ParSimCase};

/// Body 10 kg, canopy end m_c = 1 kg (so m_b = 9 kg, μ = 0.9 kg), lines L = 5 m of stiffness
/// `k` and damping ratio `zeta`, `ejection` (RON) at release; `rho` the uniform density and
/// `g` the flat Earth's gravity; the body falls straight down at `v0` from `h0`.
#[allow(clippy::too_many_arguments)]
fn two_mass_case(
    k: f64,
    zeta: f64,
    ejection: &str,
    rho: f64,
    g: f64,
    v0: f64,
    h0: f64,
    output_step_s: f64,
) -> ParSimCase {
    let text = format!(
        r#"ParSimCase(
            earth: (model: Flat, flat_g_m_s2: {g}),
            atmosphere: Constant(density_kg_m3: {rho}, speed_of_sound_m_s: 340.0),
            initial: (altitude_m: {h0}, speed_m_s: {v0}, flight_path_angle_deg: -90.0),
            body: (mass_kg: 10.0, diameter_m: 0.1, nose_radius_m: 0.05, drag: Constant(cd: 0.5),
                   drag_under_canopy: false),
            stages: [(
                name: "main", area_m2: 0.01, cd0: 1.0,
                trigger: TimeAfterRelease(time_s: 0.0),
                inflation: Instant,
                line_length_m: 5.0,
                deployment: Some((
                    canopy_mass_kg: 1.0,
                    ejection: {ejection},
                    lines: (stiffness: Axial(ea_over_l_N_m: {k}), damping_ratio: {zeta}),
                    rigid_after_s: 1000.0,
                )),
            )],
            integration: (rtol: 1e-11, atol: 1e-11, output_step_s: {output_step_s}, max_time_s: 10.0,
                          max_step_free_fall_s: 0.01),
        )"#
    );
    match ParSimCase::from_ron_str(&text, "two_mass.ron") {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

const M_B: f64 = 9.0;
const M_C: f64 = 1.0;
const MU: f64 = M_B * M_C / (M_B + M_C);

/// A mortar at ΔV = 10 m/s on lines of k = 10⁴ N/m without damping: the peak tension is
/// ΔV·√(kμ) = 948.683 N, a quarter period π/2·√(μ/k) = 14.90 ms after line stretch; line
/// stretch itself comes L/ΔV = 0.5 s after the ejection (no drag, uniform gravity). Bar: 0.1 %.
#[test]
fn the_snatch_load_is_the_closed_form() {
    let (k, dv) = (1e4, 10.0);
    let case = two_mass_case(
        k,
        0.0,
        "Some((speed_m_s: 10.0))",
        0.0,
        9.80665,
        50.0,
        200.0,
        0.01,
    );
    let out = run_ok(&case);
    let t_ls = event_time(&out, "line_stretch", 0);
    let stage = &out.summary().stages[0];
    let snatch = stage.snatch_force.expect("a snatch");
    let expected = dv * (k * MU).sqrt();
    let quarter = PI / 2.0 * (MU / k).sqrt();
    let err_peak = snatch.force_n / expected - 1.0;
    let err_time = (snatch.time_s - t_ls) / quarter - 1.0;
    println!(
        "line stretch {t_ls:.9} s (closed form 0.5); snatch {:.6} N vs {expected:.6} N ({err_peak:.2e}), \
         {:.6} ms after line stretch vs {:.6} ms ({err_time:.2e}); stats {:?}",
        snatch.force_n,
        (snatch.time_s - t_ls) * 1e3,
        quarter * 1e3,
        out.summary().stats
    );
    assert!((t_ls - 0.5).abs() < 1e-8, "{t_ls}");
    assert!(err_peak.abs() < 1e-3, "{err_peak}");
    assert!(err_time.abs() < 1e-3, "{err_time}");
    // no drag: every later tension maximum is a further snatch at the same speed
    assert!(stage.peak_force.expect("peak").force_n <= expected * (1.0 + 1e-3));
    assert!(out.summary().stats.elastic_steps > 0 && out.summary().stats.jacobian_evaluations > 0);
}

/// Without damping the line gives back what it took: after the snatch the two masses part at
/// the speed they met it with (−ΔV), and ½m_b v_b² + ½m_c v_c² + ½k x² + m g h is constant
/// over the whole flight (rtol 1e-11: bar 1e-7 relative).
#[test]
fn the_undamped_snatch_rebounds_at_the_meeting_speed_and_keeps_the_energy() {
    let (k, dv, g) = (1e4, 10.0, 9.80665);
    let case = two_mass_case(
        k,
        0.0,
        "Some((speed_m_s: 10.0))",
        0.0,
        g,
        50.0,
        200.0,
        0.001,
    );
    let out = run_ok(&case);
    let t = series(&out, "time_s");
    let v_b = series(&out, "vertical_speed_m_s");
    let v_c = series(&out, "canopy_vertical_speed_m_s");
    let speed_b = series(&out, "speed_m_s");
    let speed_c = series(&out, "canopy_speed_m_s");
    let h_b = series(&out, "altitude_m");
    let h_c = series(&out, "canopy_altitude_m");
    let strain = series(&out, "line_strain");
    let t_ls = event_time(&out, "line_stretch", 0);
    let at = |time: f64| t.iter().position(|&x| x >= time).expect("row");
    let before = at(t_ls - 0.2);
    let after = at(t_ls + 0.3);
    let rel_before = v_c[before] - v_b[before];
    let rel_after = v_c[after] - v_b[after];
    println!("relative vertical speed before {rel_before:.12}, after {rel_after:.12}");
    assert!((rel_before - dv).abs() < 1e-9, "{rel_before}");
    assert!((rel_after + dv).abs() < 1e-6 * dv, "{rel_after}");
    let energy = |i: usize| {
        let x = (strain[i] * 5.0).max(0.0);
        0.5 * M_B * speed_b[i].powi(2)
            + 0.5 * M_C * speed_c[i].powi(2)
            + 0.5 * k * x * x
            + g * (M_B * h_b[i] + M_C * h_c[i])
    };
    let e0 = energy(before);
    let worst = (0..t.len())
        .filter(|&i| t[i] > 0.0 && t[i] < t[t.len() - 1])
        .map(|i| (energy(i) - e0).abs() / e0)
        .fold(0.0, f64::max);
    println!("energy {e0:.6} J, largest relative change over the flight {worst:.2e}");
    assert!(worst < 1e-7, "{worst}");
}

/// A taut, damped line (ζ = 0.05, k = 10⁶ N/m) under the steady pull of a small canopy: the
/// tension's step response oscillates about its mean with the logarithmic decrement
/// δ = 2πζ/√(1 − ζ²) = 0.31455 between consecutive cycles. The air's own damping of the
/// relative motion, ρ·V·C_D·S = 0.2 N·s/m, is 0.2 % of c = 2ζ√(kμ) = 94.9 N·s/m; the
/// extrema are located by a parabola through the rows (every 0.1 ms, 60 a period). Bar: 1 %.
#[test]
fn the_damped_line_decays_with_the_logarithmic_decrement_of_its_damping_ratio() {
    let (k, zeta) = (1e6, 0.05);
    let case = two_mass_case(k, zeta, "None", 1.0, 0.01, 20.0, 1.0, 1e-4);
    let out = run_ok(&case);
    let t = series(&out, "time_s");
    let tension = series(&out, "line_tension_N");
    assert!(out.events().iter().any(|e| e.kind == "line_stretch"));
    // extrema by a parabola through three rows (interior rows only, equal spacing)
    let mut peaks = Vec::new();
    let mut troughs = Vec::new();
    for i in 1..t.len() - 1 {
        let (a, b, c) = (tension[i - 1], tension[i], tension[i + 1]);
        let equal = ((t[i + 1] - t[i]) - (t[i] - t[i - 1])).abs() < 1e-9;
        if !equal || b == 0.0 {
            continue;
        }
        let vertex = b - (c - a).powi(2) / (8.0 * (a - 2.0 * b + c));
        if b > a && b >= c {
            peaks.push(vertex);
        } else if b < a && b <= c {
            troughs.push(vertex);
        }
    }
    assert!(
        peaks.len() >= 4 && troughs.len() >= 4,
        "{peaks:?} {troughs:?}"
    );
    let expected = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
    let amplitude = |j: usize| peaks[j] - troughs[j];
    for j in 0..3 {
        let delta = (amplitude(j) / amplitude(j + 1)).ln();
        println!(
            "cycle {j}: peak {:.6} N, trough {:.6} N, δ = {delta:.6} (closed form {expected:.6}, {:.2e})",
            peaks[j],
            troughs[j],
            delta / expected - 1.0
        );
        assert!(
            (delta / expected - 1.0).abs() < 0.01,
            "{delta} vs {expected}"
        );
    }
    // the tension never pushes, and the line stays taut (the step response's trough > 0)
    assert!(tension.iter().all(|&x| x >= 0.0));
    assert!(troughs[0] > 0.0);
}

/// The ejection conserves momentum: the pack leaves at ΔV relative to the body, the body
/// recoils by m_c/(m_b + m_c)·ΔV, the centre of mass keeps its velocity.
#[test]
fn the_ejection_conserves_momentum() {
    let case = two_mass_case(
        1e4,
        0.0,
        "Some((speed_m_s: 10.0))",
        0.0,
        9.80665,
        50.0,
        200.0,
        0.01,
    );
    let out = run_ok(&case);
    let trigger = out
        .events()
        .iter()
        .find(|e| e.kind == "trigger")
        .expect("trigger");
    let ejection = out
        .events()
        .iter()
        .find(|e| e.kind == "ejection")
        .expect("ejection");
    let recoil = trigger.vertical_speed_m_s - ejection.vertical_speed_m_s;
    println!(
        "body recoil {recoil:.15} m/s (closed form {:.15})",
        10.0 * M_C / (M_B + M_C)
    );
    assert!(
        (recoil - 10.0 * M_C / (M_B + M_C)).abs() < 1e-12,
        "{recoil}"
    );
}

/// With ever stiffer lines and no ejection the opening converges to the rigid model: the
/// Stratos III example with `ejection: None` and C_k = 1 against the instantaneous model, both
/// at rtol 1e-10.
/// In the rigid limit the lines carry T = (D·m_b − F·m_c)/m of the canopy's drag D (the
/// canopy's own mass decelerates with the body; F the other drag on the body: its own and the
/// drogue's): the differences of the peak load from that and of the landing shrink as k grows,
/// to a floor of a few 1e-4 (the canopy flies L = 3.5 m behind the body, in other air).
#[test]
fn stiff_lines_converge_to_the_rigid_model() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("examples/stratos3_alpha0.ron")).expect("example");
    let text = text.replace("shock_load_factor: 2.0", "shock_load_factor: 1.0");
    // tight tolerances on both sides: the differences are the model's, not the integration's
    let end = text.rfind(')').expect("case");
    let text = format!(
        "{}    integration: (rtol: 1e-10, atol: 1e-10),\n{}",
        &text[..end],
        &text[end..]
    );
    let rigid = ParSimCase::from_ron_str(&text, "rigid.ron").expect("case");
    let rigid_out = run_ok(&rigid);
    let with_k = |k: f64| {
        let lines = format!(
            "line_length_m: 3.5,\n deployment: Some((canopy_mass_kg: 0.5, \
             lines: (stiffness: Axial(ea_over_l_N_m: {k}), damping_ratio: 0.5))),"
        );
        let t = text.replacen("line_length_m: 3.5,", &lines, 1);
        run_ok(&ParSimCase::from_ron_str(&t, "elastic.ron").expect("case"))
    };
    let r = rigid_out.summary();
    let (m, m_c) = (16.0, 0.5);
    // the rigid-limit tension at the instantaneous model's main peak
    let force = series(&rigid_out, "force_main_N");
    let total = series(&rigid_out, "total_force_N");
    let time = series(&rigid_out, "time_s");
    let i = force
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .expect("rows");
    let rigid_peak = r.stages[1].peak_force.expect("peak").force_n;
    let expected = (rigid_peak * (m - m_c) - (total[i] - force[i]) * m_c) / m;
    for k in [1e4, 1e5, 1e6, 1e7] {
        let out = with_k(k);
        let s = out.summary();
        let peak = s.stages[1].peak_force.expect("peak");
        let d_peak = peak.force_n / expected - 1.0;
        let d_landing = s.landing.time_s - r.landing.time_s;
        println!(
            "k = {k:.0e} N/m: main peak {:.3} N ({d_peak:+.3e} from the rigid limit {expected:.3} N), \
             at {:.4} s (rigid {:.4} s), landing {:.4} s ({d_landing:+.2e} s)",
            peak.force_n, peak.time_s, time[i], s.landing.time_s
        );
        // bars: 1e-3 of the load, 1 ms and 1e-3 s from k = 1e5 on, 5e-4 from 1e6 on (the
        // floor: the canopy 3.5 m above the body sees a density about 3.7e-4 lower)
        if k >= 1e5 {
            assert!(d_peak.abs() < 1e-3, "{k}: {d_peak}");
            assert!((peak.time_s - time[i]).abs() < 1e-3, "{k}: {}", peak.time_s);
            assert!(d_landing.abs() < 1e-3, "{k}: {d_landing}");
        }
        if k >= 1e6 {
            assert!(d_peak.abs() < 5e-4, "{k}: {d_peak}");
        }
    }
}

/// Bad line data is rejected before any run, with the field, the value and the range.
#[test]
fn bad_line_data_is_rejected_with_field_value_and_range() {
    let good = two_mass_case(1e4, 0.0, "None", 0.0, 9.80665, 50.0, 200.0, 0.01);
    let text = ron::ser::to_string(&good).expect("serialise");
    let cases = [
        (
            "damping_ratio:0.0",
            "damping_ratio:1.5",
            "stages[0].deployment.lines.damping_ratio",
        ),
        (
            "ea_over_l_N_m:10000.0",
            "ea_over_l_N_m:0.5",
            "stages[0].deployment.lines.stiffness.ea_over_l_N_m",
        ),
        (
            "canopy_mass_kg:1.0",
            "canopy_mass_kg:9.5",
            "stages[0].deployment.canopy_mass_kg",
        ),
        (
            "line_length_m:Some(5.0)",
            "line_length_m:None",
            "stages[0].line_length_m",
        ),
        (
            "ejection:None",
            "ejection:Some((speed_m_s:-3.0))",
            "stages[0].deployment.ejection.speed_m_s",
        ),
    ];
    for (from, to, field) in cases {
        assert_eq!(text.matches(from).count(), 1, "{from} in {text}");
        let bad = text.replacen(from, to, 1);
        match ParSimCase::from_ron_str(&bad, "bad.ron") {
            Err(CaseError::Invalid { field: f, .. }) => assert_eq!(f, field),
            Err(e) => panic!("{to}: expected a validation error of {field}, got {e}"),
            Ok(_) => panic!("{to}: accepted"),
        }
    }
}

/// The added mass joins the canopy's inertia, not its weight: a canopy of S0 = 1 m² held open
/// (`Instant`) with k_a = 1 in air of 1.2 kg/m³ carries m_a = k_a·ρ·(4/3)·π·(S0/π)^{3/2}
/// = 0.9027 kg, so the snatch at ΔV = 10 m/s peaks at ΔV·√(k·μ'), μ' the reduced mass of
/// m_c + m_a and m_b (1253.3 N against 948.7 N without it; measured +7.3e-4, the canopy's drag). The body has no drag (C_D = 0),
/// the canopy's C_D·S0 is 1e-3 m² (0.1 % of its drag over the snatch), gravity 0.01 m/s².
/// Bar: 0.5 %.
#[test]
fn the_added_mass_slows_the_canopy_end_of_the_snatch() {
    let text = r#"ParSimCase(
        earth: (model: Flat, flat_g_m_s2: 0.01),
        atmosphere: Constant(density_kg_m3: 1.2, speed_of_sound_m_s: 340.0),
        initial: (altitude_m: 200.0, speed_m_s: 50.0, flight_path_angle_deg: -90.0),
        body: (mass_kg: 10.0, diameter_m: 0.1, nose_radius_m: 0.05, drag: Constant(cd: 0.0),
               drag_under_canopy: false),
        stages: [(
            name: "main", area_m2: 1.0, cd0: 0.001,
            trigger: TimeAfterRelease(time_s: 0.0),
            inflation: Instant,
            line_length_m: 5.0,
            deployment: Some((
                canopy_mass_kg: 1.0,
                ejection: Some((speed_m_s: 10.0)),
                lines: (stiffness: Axial(ea_over_l_N_m: 10000.0)),
                added_mass_coefficient: Some(1.0),
                rigid_after_s: 1000.0,
            )),
        )],
        integration: (rtol: 1e-10, atol: 1e-10, output_step_s: 0.01, max_time_s: 10.0,
                      max_step_free_fall_s: 0.01),
    )"#;
    let case = ParSimCase::from_ron_str(text, "added_mass.ron").expect("case");
    let out = run_ok(&case);
    let m_a = 1.2 * 4.0 / 3.0 * PI * (1.0 / PI).powf(1.5);
    let mu = (M_C + m_a) * M_B / (M_C + m_a + M_B);
    let expected = 10.0 * (1e4 * mu).sqrt();
    let snatch = out.summary().stages[0].snatch_force.expect("a snatch");
    let err = snatch.force_n / expected - 1.0;
    println!(
        "added mass {m_a:.4} kg: snatch {:.3} N against ΔV·√(kμ') = {expected:.3} N ({err:.2e})",
        snatch.force_n
    );
    assert!(err.abs() < 5e-3, "{err}");
}
