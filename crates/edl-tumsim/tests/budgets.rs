//! Bounded work, finite outputs and warnings of TumSim runs (issue 11), through the public API.
//! Cases that validation rejects run past it in the unit tests of `run.rs`.

use std::path::PathBuf;

use edl_tumsim::{SimError, TumSimCase, run};

fn stratos3() -> TumSimCase {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/stratos3_tumsim.ron");
    match TumSimCase::from_path(&p) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn a_step_budget_of_ten_steps_fails_naming_the_limit() {
    let mut case = stratos3();
    case.budget.max_steps = 10;
    let e = run(&case).unwrap_err();
    match &e {
        SimError::BudgetExceeded {
            limit,
            phase,
            time_s,
            altitude_m,
        } => {
            assert_eq!(limit, "step budget (budget.max_steps = 10)");
            assert_eq!(phase, "free_fall");
            assert!(*time_s > 0.0 && *time_s < 900.0, "{time_s}");
            assert!(altitude_m.is_finite());
        }
        other => panic!("expected BudgetExceeded, got {other}"),
    }
    assert!(
        e.to_string().starts_with(
            "run over its step budget (budget.max_steps = 10) in phase `free_fall` at t = "
        ),
        "{e}"
    );
}

#[test]
fn a_wall_clock_budget_of_one_millisecond_fails_cleanly() {
    let mut case = stratos3();
    case.budget.max_wall_time_s = 1e-3;
    let t0 = std::time::Instant::now();
    match run(&case) {
        Err(SimError::BudgetExceeded { limit, .. }) => {
            assert_eq!(
                limit,
                "wall-clock budget (budget.max_wall_time_s = 0.001 s)"
            )
        }
        other => panic!("expected BudgetExceeded, got {other:?}"),
    }
    assert!(t0.elapsed().as_secs_f64() < 1.0);
}

/// A report altitude below the ground is never crossed, a stop altitude below the ground never
/// reached: each is a warning in the summary (and the run still lands).
#[test]
fn altitudes_never_reached_warn() {
    let mut case = stratos3();
    assert!(run(&case).unwrap().summary().warnings.is_empty());
    case.output.report_altitudes_m = vec![1000.0, -50.0];
    case.stop.stop_altitude_m = Some(-100.0);
    let out = run(&case).unwrap();
    let s = out.summary();
    assert_eq!(s.end_reason, "ground_impact");
    let codes: Vec<(&str, &str)> = s
        .warnings
        .iter()
        .map(|w| (w.code.as_str(), w.field.as_str()))
        .collect();
    assert_eq!(
        codes,
        [
            ("stop_altitude_not_reached", "stop.stop_altitude_m"),
            (
                "report_altitude_not_crossed",
                "output.report_altitudes_m[1]"
            ),
        ]
    );
    let json = serde_json::to_value(s).unwrap();
    assert_eq!(json["warnings"][1]["code"], "report_altitude_not_crossed");
}
