//! Verification against NASA's 6DOF check-cases (NASA/TM-2015-218675), data from
//! `EDL_NESC_DIR` (see refdata/nesc/README.md). Every 0.1 s of the 30 s runs is compared with
//! SIM 4 and SIM 5 (the tight cluster of NASA's simulators), converted to SI, with the
//! quantities and gates of edl-validation (`edl_validation::nesc::CASES`) that
//! `cargo xtask validate` reports. Missing data: skipped locally, a failure under `CI`. Run
//! with `--nocapture` to see the measured worst errors.

mod common;

use common::{load_case, nesc_dir};
use edl_validation::nesc::{
    GRID_POINTS, Grid, Outcome, Simulator, compare, edl_samples, on_grid, read_sim,
};

/// edl's run on the comparison grid.
fn grid(out: &edl_tumsim::RunOutput) -> Grid {
    let samples = edl_samples(|name| out.series(name), true).unwrap_or_else(|e| panic!("{e}"));
    on_grid(samples)
}

/// Compares a run of check-case `number` with SIM 4 and SIM 5 of the data set `dir`; asserts
/// that every time is compared and every gate passes, and returns the outcomes.
fn assert_gates(
    number: u32,
    label: &str,
    out: &edl_tumsim::RunOutput,
    dir: &std::path::Path,
) -> Vec<Outcome> {
    let case = edl_validation::nesc::case(number, Simulator::TumSim)
        .unwrap_or_else(|| panic!("case {number} is not flown by TumSim"));
    let edl = grid(out);
    assert_eq!(
        edl.len(),
        GRID_POINTS,
        "case {number}: 0.1 s samples over 30 s"
    );
    let read = |sim| read_sim(dir, number, sim).unwrap_or_else(|e| panic!("{e}"));
    let outcomes = compare(case, &edl, &read(4), &read(5));
    for o in &outcomes {
        println!("NESC case {number}{label} vs {o}");
    }
    let failures: Vec<String> = outcomes.iter().filter_map(Outcome::failure).collect();
    assert!(failures.is_empty(), "case {number}{label}: {failures:?}");
    outcomes
}

/// Runs validation/cases/nesc_NN.ron and asserts the gates against SIM 4 and SIM 5; `None`
/// when `EDL_NESC_DIR` is missing (the test `test` is then skipped locally and fails under CI).
fn check(number: u32, test: &str) -> Option<edl_tumsim::RunOutput> {
    let dir = nesc_dir(test)?;
    let c = load_case(&format!("validation/cases/nesc_{number:02}.ron"));
    let out = edl_tumsim::run(&c).unwrap_or_else(|e| panic!("case {number}: {e}"));
    assert_gates(number, "", &out, &dir);
    println!(
        "NESC case {number}: {} steps, {} RHS evaluations",
        out.summary().integrator_stats.accepted_steps,
        out.summary().integrator_stats.rhs_evaluations
    );
    Some(out)
}

#[test]
fn case_01_dragless_sphere() {
    let Some(out) = check(1, "nesc::case_01_dragless_sphere") else {
        return;
    };
    // End state quoted in the README (SIM 5, t = 30 s).
    let end = out.samples().last().map(|s| s.values).unwrap_or([0.0; 27]);
    assert!((end[3] - 4754.546).abs() < 1e-3, "altitude {}", end[3]);
    assert!((end[6] - 292.697).abs() < 1e-3, "down velocity {}", end[6]);
}

#[test]
fn case_02_tumbling_brick() {
    let Some(out) = check(2, "nesc::case_02_tumbling_brick") else {
        return;
    };
    let end = out.samples().last().map(|s| s.values).unwrap_or([0.0; 27]);
    for (k, v) in [(13, 12.618424), (14, -17.397444), (15, 31.119603)] {
        assert!((end[k] - v).abs() < 5e-3, "end rate {} vs {v}", end[k]);
    }
}

#[test]
fn case_06_sphere_with_drag() {
    check(6, "nesc::case_06_sphere_with_drag");
}

#[test]
fn case_07_sphere_in_steady_wind() {
    let Some(out) = check(7, "nesc::case_07_sphere_in_steady_wind") else {
        return;
    };
    // The wind pushes the sphere east.
    let ve = out.series("velocity_east_m_s").unwrap_or_default();
    assert!(ve.last().copied().unwrap_or(0.0) > 1.0);
}

#[test]
fn case_09_eastward_cannonball() {
    check(9, "nesc::case_09_eastward_cannonball");
}

#[test]
fn case_10_northward_cannonball() {
    check(10, "nesc::case_10_northward_cannonball");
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
    let outcomes = assert_gates(2, " at default tolerances", &out, &dir);
    assert!(outcomes.iter().filter(|o| o.pass == Some(true)).count() == 8);
    println!(
        "NESC case 2 at default tolerances: {} RHS evaluations",
        out.summary().integrator_stats.rhs_evaluations
    );
}
