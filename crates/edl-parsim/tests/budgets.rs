//! Bounded work, finite outputs and warnings of ParSim runs (issue 11), through the public API.
//!
//! The cases that validation rejects (a 1e-300 m planet, a 1e308 shock factor) are run past
//! validation in the crate's unit tests (`sim.rs`); here every case is valid.

mod common;
use common::example;

use edl_parsim::{SimError, Trigger, case_warnings, run};

fn codes(w: &[edl_core::warning::Warning]) -> Vec<(&str, &str)> {
    w.iter()
        .map(|w| (w.code.as_str(), w.field.as_str()))
        .collect()
}

#[test]
fn a_step_budget_of_ten_steps_fails_naming_the_limit() {
    let mut case = example("stratos3_alpha0.ron");
    case.budget.max_steps = 10;
    let e = run(&case).unwrap_err();
    let msg = e.to_string();
    match &e {
        SimError::BudgetExceeded {
            limit,
            phase,
            time_s,
            reached,
        } => {
            assert_eq!(limit, "step budget (budget.max_steps = 10)");
            assert_eq!(phase, "free_fall");
            assert!(*time_s > 0.0 && *time_s < 30.0, "{time_s}");
            // the last accepted state, not the phase start
            assert_eq!(reached.time_s, *time_s);
        }
        other => panic!("expected BudgetExceeded, got {other}"),
    }
    assert!(
        msg.starts_with(
            "run over its step budget (budget.max_steps = 10) in phase `free_fall` at t = "
        ),
        "{msg}"
    );
}

/// The step budget counts every phase: exactly the steps of the nominal run pass, one fewer
/// fails (in the last phase).
#[test]
fn the_step_budget_is_cumulative_over_all_phases() {
    let case = example("stratos3_alpha0.ron");
    let s = run(&case).unwrap().summary().stats;
    let steps = s.accepted_steps + s.rejected_steps;
    assert!(s.phases > 3);
    let mut exact = case.clone();
    exact.budget.max_steps = steps;
    let out = run(&exact).unwrap();
    assert_eq!(out.summary().stats, s);
    let mut short = case;
    short.budget.max_steps = steps - 1;
    match run(&short) {
        Err(SimError::BudgetExceeded { phase, .. }) => assert_eq!(phase, "main_open"),
        other => panic!("expected BudgetExceeded, got {other:?}"),
    }
}

#[test]
fn a_wall_clock_budget_of_one_millisecond_fails_cleanly() {
    let mut case = example("stratos3_alpha0.ron");
    // about 300 000 steps: far more than a millisecond on any machine
    case.integration.max_step_free_fall_s = 1e-3;
    case.budget.max_wall_time_s = 1e-3;
    let t0 = std::time::Instant::now();
    let e = run(&case).unwrap_err();
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    match &e {
        SimError::BudgetExceeded { limit, .. } => {
            assert_eq!(
                limit,
                "wall-clock budget (budget.max_wall_time_s = 0.001 s)"
            )
        }
        other => panic!("expected BudgetExceeded, got {other}"),
    }
}

/// Run-time messages: 6 significant digits, and the state reached is the last accepted one.
#[test]
fn no_landing_reports_the_last_accepted_state_in_six_digits() {
    let mut case = example("stratos3_alpha0.ron");
    case.integration.max_time_s = 50.123_456_789;
    let e = run(&case).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with(
            "no landing before the time limit of 50.1235 s; state reached: t = 50.1235 s, altitude "
        ),
        "{msg}"
    );
}

/// Issue 11's example: a main at AltitudeBelow(4000) under a drogue at AltitudeBelow(1000)
/// fires together with the drogue.
#[test]
fn triggers_out_of_order_warn() {
    let mut case = example("stratos3_alpha0.ron");
    case.stages[0].trigger = Trigger::AltitudeBelow { altitude_m: 1000.0 };
    case.stages[1].trigger = Trigger::AltitudeBelow { altitude_m: 4000.0 };
    let w = case_warnings(&case);
    assert_eq!(codes(&w), [("trigger_order", "stages[1].trigger")]);
    assert_eq!(
        w[0].message,
        "stage `main` triggers below 4000 m but is armed only when `drogue` fires at 1000 m: it fires together with `drogue`"
    );
    let out = run(&case).unwrap();
    let s = out.summary();
    assert_eq!(codes(&s.warnings), [("trigger_order", "stages[1].trigger")]);
    // and so it does
    let (d, m) = (s.stages[0].deploy.unwrap(), s.stages[1].deploy.unwrap());
    assert_eq!(d.time_s, m.time_s);
    // the summary JSON lists it
    let json = serde_json::to_value(s).unwrap();
    assert_eq!(json["warnings"][0]["code"], "trigger_order");
}

/// A first stage whose altitude trigger lies above the release altitude fires at release.
#[test]
fn a_trigger_true_at_release_warns() {
    let mut case = example("stratos3_alpha0.ron");
    case.stages[0].trigger = Trigger::FirstOf {
        triggers: vec![
            Trigger::MachBelow { mach: 0.5 },
            Trigger::AltitudeBelow {
                altitude_m: case.initial.altitude_m + 1.0,
            },
        ],
    };
    assert_eq!(
        codes(&case_warnings(&case)),
        [("trigger_true_when_armed", "stages[0].trigger")]
    );
}

/// Issue 11's example: a drogue trigger at 1e-300 m never fires, so no canopy opens and the
/// body lands at its free-fall speed.
#[test]
fn a_canopy_that_never_opens_and_a_fast_landing_warn() {
    let mut case = example("stratos3_alpha0.ron");
    case.stages[0].trigger = Trigger::AltitudeBelow { altitude_m: 1e-300 };
    // the main, armed only when the drogue fires, is out of order too
    assert_eq!(
        codes(&case_warnings(&case)),
        [("trigger_order", "stages[1].trigger")]
    );
    let out = run(&case).unwrap();
    let s = out.summary();
    assert_eq!(
        codes(&s.warnings),
        [
            ("trigger_order", "stages[1].trigger"),
            ("canopy_never_opened", "stages[0].trigger"),
            ("canopy_never_opened", "stages[1].trigger"),
            ("landing_faster_than_steady_descent", ""),
        ]
    );
    let v = s.landing.speed_m_s;
    assert!(v > 100.0 && v < 110.0, "{v}");
    assert!(
        s.warnings[1]
            .message
            .starts_with("stage `drogue` was never deployed before landing")
    );
    assert!(
        s.warnings[3].message.ends_with("(at most 66.0174 m/s)"),
        "the drogue's steady descent at sea level without body drag: {}",
        s.warnings[3].message
    );
}

/// The examples are not suspicious: no warnings, and their results are finite (they run).
#[test]
fn the_examples_have_no_warnings() {
    for name in [
        "stratos3_alpha0.ron",
        "stratos3_reefed_main.ron",
        "stratos3_alpha90.ron",
        "aspire_sr01.ron",
        "drama_sphere.ron",
        "supermax.ron",
        "stratos2plus.ron",
    ] {
        let case = example(name);
        assert!(case_warnings(&case).is_empty(), "{name}");
        let out = run(&case).unwrap();
        assert!(
            out.summary().warnings.is_empty(),
            "{name}: {:?}",
            out.summary().warnings
        );
        for v in &out.summary().mass_variants {
            assert!(v.summary.warnings.is_empty(), "{name}");
        }
    }
}
