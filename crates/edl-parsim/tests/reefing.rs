//! Reefing (issue 14): a stage held at fractions of its drag area, disreefed in steps
//! (`edl_parsim::reefing`). Measured figures are printed with `--nocapture`.

mod common;
use common::{event_time, example, run_ok, series};

use edl_parsim::{ParSimCase, Summary};

/// 4 kg dropped from 6 km over a flat Earth (g = 9.80665 m/s²) in uniform air (ρ = 1.1
/// kg/m³): a canopy of C_D·S0 = 0.8 × 3 m² (body drag off under it), open from release by
/// `opening`, reefed to 0.2 and 0.5 of its drag area and disreefed 60 s and 120 s after line
/// stretch by `disreef`, each long enough to reach the step's terminal speed.
fn two_step_case(opening: &str, disreef: &str) -> ParSimCase {
    let text = format!(
        r#"ParSimCase(
            earth: (model: Flat, flat_g_m_s2: 9.80665),
            atmosphere: Constant(density_kg_m3: 1.1, speed_of_sound_m_s: 340.0),
            initial: (altitude_m: 6000.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
            body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.05, drag: Constant(cd: 0.5),
                   drag_under_canopy: false),
            stages: [(
                name: "main", area_m2: 3.0, cd0: 0.8,
                trigger: TimeAfterRelease(time_s: 0.0),
                inflation: {opening},
                reefing: [
                    (drag_area_fraction: 0.2, disreef: TimeAfterLineStretch(time_s: 60.0),
                     inflation: {disreef}),
                    (drag_area_fraction: 0.5, disreef: TimeAfterLineStretch(time_s: 120.0),
                     inflation: {disreef}),
                ],
                envelope: (max_force_N: 100.0),
            )],
            integration: (output_step_s: 0.01, max_time_s: 2000.0),
        )"#
    );
    match ParSimCase::from_ron_str(&text, "two_steps.ron") {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

/// The last row at or before `t`.
fn row_before(time: &[f64], t: f64) -> usize {
    time.iter().rposition(|&x| x <= t).unwrap_or(0)
}

/// (a) Each step's drag area, held 60 s, gives its terminal speed √(2 m g / (ρ f C_D S0))
/// within 0.1 % (ρ and g are exactly constant here). Measured 0.05 s before each disreef and
/// before the landing: 2.2e-16 (f = 0.2), 0 (f = 0.5), −2.9e-5 under the full area, where the
/// relaxation rate 2g/v_t = 3.6 /s against the 1 s maximum step puts Dopri5 at its stability
/// limit and the speed wanders within its tolerance (rtol 5e-5) about the terminal one.
#[test]
fn each_reefed_step_reaches_its_terminal_speed() {
    let case = two_step_case(
        "Paper(inflation_time_s: 0.5, shock_load_factor: 1.5)",
        "FillTime(fill_time_s: 0.8, exponent: 2.0)",
    );
    let out = run_ok(&case);
    let (m, g, rho, cds0): (f64, f64, f64, f64) = (4.0, 9.80665, 1.1, 0.8 * 3.0);
    let time = series(&out, "time_s");
    let speed = series(&out, "speed_m_s");
    let ends = [
        (0.2, event_time(&out, "disreef", 0)),
        (0.5, event_time(&out, "disreef", 1)),
        (1.0, out.summary().landing.time_s),
    ];
    for (fraction, end) in ends {
        let i = row_before(&time, end - 0.05);
        let terminal = (2.0 * m * g / (rho * fraction * cds0)).sqrt();
        let error = speed[i] / terminal - 1.0;
        println!(
            "fraction {fraction}: {:.9} m/s at t = {:.2} s, terminal {terminal:.9} m/s, relative error {error:.2e}",
            speed[i], time[i]
        );
        assert!(error.abs() < 1e-3, "fraction {fraction}: {error:e}");
    }
    // the disreefs at line stretch (t = 0) + 60 s and + 120 s
    assert!((event_time(&out, "disreef", 0) - 60.0).abs() < 1e-9);
    assert!((event_time(&out, "disreef", 1) - 120.0).abs() < 1e-9);
    let landing = out.summary().landing.speed_m_s;
    let full = (2.0 * m * g / (rho * cds0)).sqrt();
    assert!((landing / full - 1.0).abs() < 1e-3, "{landing} vs {full}");
}

/// The drag area q·CdS inferred from the stage's force over q (the fill-time model reports
/// the drag itself) at row `i` \[m²\].
fn drag_area(force: &[f64], q: &[f64], i: usize) -> f64 {
    force[i] / q[i]
}

/// (b) The drag area is continuous at each disreef: the row at the disreef has the reefed
/// drag area of the step it leaves, as has the row 0.01 s before it, and the row 0.01 s after
/// it has grown by no more than the fill law allows, (f1 − f0)·(0.01/t_f)².
#[test]
fn drag_area_is_continuous_at_each_disreef() {
    let case = two_step_case(
        "FillTime(fill_time_s: 0.5, exponent: 1.0)",
        "FillTime(fill_time_s: 0.8, exponent: 2.0)",
    );
    let out = run_ok(&case);
    let cds0 = 0.8 * 3.0;
    let time = series(&out, "time_s");
    let force = series(&out, "force_main_N");
    let q = series(&out, "dynamic_pressure_Pa");
    for (n, (from, to)) in [(0.2, 0.5), (0.5, 1.0)].into_iter().enumerate() {
        let t = event_time(&out, "disreef", n);
        let at = time
            .iter()
            .position(|&x| x == t)
            .unwrap_or_else(|| panic!("no row at the disreef t = {t}"));
        let before = drag_area(&force, &q, at - 1);
        let here = drag_area(&force, &q, at);
        let after = drag_area(&force, &q, at + 1);
        let dt = time[at + 1] - t;
        let bound = (to - from) * cds0 * (dt / 0.8_f64).powi(2);
        println!(
            "disreef {}: CdS {before:.12} (t − {:.3} s), {here:.12} (t = {t:.3} s), {after:.12} (t + {dt:.3} s) m²; growth bound {bound:.3e}",
            n + 1,
            t - time[at - 1]
        );
        assert!((before / (from * cds0) - 1.0).abs() < 1e-12, "{before}");
        assert!((here / (from * cds0) - 1.0).abs() < 1e-12, "{here}");
        assert!(
            after >= here && after - here <= bound * (1.0 + 1e-9),
            "{after}"
        );
    }
}

/// The stage's peak is the largest of its transitions' peaks, and every peak is at most it.
fn check_peaks(summary: &Summary, stage: usize) -> Vec<(String, f64)> {
    let s = &summary.stages[stage];
    let Some(peak) = s.peak_force else {
        panic!("stage {} has no peak", s.name)
    };
    let largest = s
        .peaks
        .iter()
        .map(|p| p.force_n)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(peak.force_n, largest);
    for p in &s.peaks {
        assert!(p.force_n <= peak.force_n, "{}: {}", p.name, p.force_n);
        let check = p.max_force.expect("the envelope has max_force_N");
        assert_eq!(check.value, p.force_n);
        assert_eq!(check.pass, p.force_n <= check.limit);
    }
    s.peaks
        .iter()
        .map(|p| (p.name.clone(), p.force_n))
        .collect()
}

/// (c) Per-transition peaks: named `opening`, `disreef_1`, …, each ≤ the stage's peak, which
/// is their maximum; on the test case and on `examples/stratos3_reefed_main.ron`.
#[test]
fn each_transition_peak_is_reported_and_bounded_by_the_stage_peak() {
    let case = two_step_case(
        "Paper(inflation_time_s: 0.5, shock_load_factor: 1.5)",
        "Paper(inflation_time_s: 0.8, shock_load_factor: 1.2)",
    );
    let out = run_ok(&case);
    let peaks = check_peaks(out.summary(), 0);
    let names: Vec<&str> = peaks.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["opening", "disreef_1", "disreef_2"]);
    // Each disreef peak: C_k times the drag at the end of its inflation, near the drag at
    // the previous step's terminal speed scaled to the new area: m g·(f1/f0)·C_k·(speed lost).
    let weight = 4.0 * 9.80665;
    for ((name, force), ratio) in peaks.iter().skip(1).zip([0.5 / 0.2, 1.0 / 0.5]) {
        let upper = weight * ratio * 1.2;
        println!("{name}: {force:.3} N (at most C_k·m g·f1/f0 = {upper:.3} N)");
        assert!(*force < upper && *force > weight, "{name}: {force}");
    }
    let reefed = run_ok(&example("stratos3_reefed_main.ron"));
    let peaks = check_peaks(reefed.summary(), 1);
    println!("stratos3_reefed_main, main: {peaks:?}");
    let unreefed = run_ok(&example("stratos3_alpha0.ron"));
    let full = unreefed.summary().stages[1]
        .peak_force
        .expect("the main opens")
        .force_n;
    // reefed to a quarter of its area, the main opens with a fraction of its unreefed load
    assert!(
        peaks.iter().all(|(_, f)| *f < 0.5 * full),
        "{peaks:?} vs {full}"
    );
    assert!(unreefed.summary().stages[1].peaks.is_empty());
}

/// An `AltitudeBelow` disreef is located on the dense output; one met at arming fires at
/// once, so its reefed area is never held (and its peak is its load at that instant).
#[test]
fn altitude_disreefs_are_located_and_fire_at_once_when_met() {
    let mut case = two_step_case(
        "Paper(inflation_time_s: 0.5, shock_load_factor: 1.5)",
        "FillTime(fill_time_s: 0.8)",
    );
    case.stages[0].reefing[0].disreef = edl_parsim::Disreef::AltitudeBelow { altitude_m: 4500.0 };
    let out = run_ok(&case);
    let disreef = out
        .events()
        .iter()
        .find(|e| e.kind == "disreef")
        .expect("a disreef");
    assert!(
        (disreef.altitude_m - 4500.0).abs() < 1e-6,
        "{}",
        disreef.altitude_m
    );
    // above the release: met at line stretch
    case.stages[0].reefing[0].disreef = edl_parsim::Disreef::AltitudeBelow { altitude_m: 5999.0 };
    case.initial.altitude_m = 5000.0;
    let out = run_ok(&case);
    let kinds: Vec<&str> = out
        .events()
        .iter()
        .filter(|e| e.stage == "main")
        .map(|e| e.kind.as_str())
        .collect();
    assert_eq!(
        kinds[..4],
        ["trigger", "line_stretch", "disreef", "reefed_open"]
    );
    let peaks = check_peaks(out.summary(), 0);
    assert_eq!(peaks[0], ("opening".to_string(), 0.0));
}

/// (d) Without reefing nothing changes: `reefing: []` is the stage without the field, and the
/// Stratos III example gives the figures of the code before reefing, bit for bit (values
/// from `edl run examples/stratos3_alpha0.ron` at the commit before).
#[test]
fn no_reefing_gives_the_figures_of_before_bit_for_bit() {
    let case = example("stratos3_alpha0.ron");
    let mut explicit = case.clone();
    explicit.stages[1].reefing = Vec::new();
    let out = run_ok(&case);
    assert_eq!(out.summary(), run_ok(&explicit).summary());
    let s = out.summary();
    let main = s.stages[1].peak_force.expect("the main opens");
    println!(
        "main peak {:?} N at {:?} s, landing {:?} s at {:?} m/s",
        main.force_n, main.time_s, s.landing.time_s, s.landing.speed_m_s
    );
    assert_eq!(main.force_n, MAIN_PEAK_N);
    assert_eq!(s.landing.time_s, LANDING_TIME_S);
    assert_eq!(s.landing.speed_m_s, LANDING_SPEED_M_S);
}

/// `examples/stratos3_alpha0.ron`'s main peak load \[N\], landing time \[s\] and landing speed
/// \[m/s\] before the opening models moved to one home and reefing was added.
const MAIN_PEAK_N: f64 = 3151.3800030777857;
const LANDING_TIME_S: f64 = 317.6873515054857;
const LANDING_SPEED_M_S: f64 = 13.624855722108782;

/// A fill constant's time n·D0/V is undefined at V = 0: a step whose disreef fires at line
/// stretch at a release from rest (an altitude above the release) is rejected by validation,
/// as the stage's own opening is, naming the step's field.
#[test]
fn a_fill_constant_disreefed_at_a_release_from_rest_is_rejected() {
    let mut case = two_step_case("Instant", "FillTime(fill_constant: 8.0)");
    assert!(case.validate().is_ok());
    case.stages[0].reefing[0].disreef = edl_parsim::Disreef::AltitudeBelow { altitude_m: 7000.0 };
    match case.validate() {
        Err(edl_parsim::CaseError::Invalid { field, reason, .. }) => {
            assert_eq!(field, "stages[0].reefing[0].inflation.fill_constant");
            assert!(reason.contains("undefined fill time"), "{reason}");
        }
        other => panic!("expected a validation error, got {other:?}"),
    }
}

/// Two altitude events at the same altitude: the drogue reefed with its disreef at the main's
/// trigger altitude (1000 m). Whichever is located first, the other fires at the same state
/// (a disreef already met after an event fires then), not never.
#[test]
fn a_disreef_coinciding_with_another_event_still_fires() {
    let mut case = example("stratos3_alpha0.ron");
    case.stages[0].reefing = vec![edl_parsim::ReefingStep {
        drag_area_fraction: 0.3,
        disreef: edl_parsim::Disreef::AltitudeBelow { altitude_m: 1000.0 },
        inflation: edl_parsim::Inflation::Paper {
            inflation_time_s: 0.2,
            shock_load_factor: 2.0,
        },
    }];
    let out = run_ok(&case);
    let at = |kind: &str, stage: &str| {
        out.events()
            .iter()
            .find(|e| e.kind == kind && e.stage == stage)
            .unwrap_or_else(|| panic!("no {kind} of {stage}"))
            .altitude_m
    };
    let (disreef, trigger) = (at("disreef", "drogue"), at("trigger", "main"));
    println!("drogue disreef at {disreef} m, main trigger at {trigger} m");
    assert!((disreef - 1000.0).abs() < 1e-6 && (trigger - 1000.0).abs() < 1e-6);
    let names: Vec<&str> = out.summary().stages[0]
        .peaks
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(names, ["opening", "disreef_1"]);
    check_peaks(out.summary(), 0);
}
