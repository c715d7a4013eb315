//! ParSim's 3DOF point mass against NASA's check-cases 6 and 7 (NASA/TM-2015-218675: a sphere
//! with drag over the rotating WGS-84 Earth with J2 gravity and US76, in still air and in a
//! steady 20 ft/s westerly), data from `EDL_NESC_DIR` (see refdata/nesc/README.md). The case
//! files are `validation/cases/nesc_06_parsim.ron` and `nesc_07_parsim.ron`, the same inputs as
//! TumSim's `nesc_06.ron`/`nesc_07.ron`: the sphere's only aerodynamic force is drag along the
//! air-relative velocity, so its attitude does not enter and a point mass flies the same
//! trajectory.
//!
//! Gate (issue 13, as TumSim's rows; `edl_validation::nesc::CASES`, the gates `cargo xtask
//! validate` reports): at every 0.1 s of the reference's 0–30 s, altitude, east position (ECEF
//! y on WGS-84) and north position (the meridian arc a(1 − e²)·φ) within 5 mm of SIM 5.
//! ParSim runs on to the ground; its rows after 30 s have no reference and are not compared.
//! The integration error is measured as the difference to a run at 10× looser tolerances
//! (rtol 1e-12 against the file's 1e-13) and must be far below the gate (0.1 mm,
//! `edl_validation::gates::NESC_PARSIM_INTEGRATION_M`). Missing data: skipped locally, a
//! failure under `CI`. Run with `--nocapture` for the measured errors.

mod common;

use edl_validation::data_set::{NESC_VAR, for_test};
use edl_validation::gates::{NESC_PARSIM_INTEGRATION_M, within};
use edl_validation::nesc::{
    GRID_POINTS, Grid, Outcome, Simulator, compare, edl_samples, max_difference, on_grid, read_sim,
};

/// ParSim's rows on the 0.1 s grid of 0–30 s.
fn parsim_grid(case: &edl_parsim::ParSimCase) -> Grid {
    let out = edl_parsim::run(case).unwrap_or_else(|e| panic!("{e}"));
    let samples = edl_samples(|name| out.series(name), false).unwrap_or_else(|e| panic!("{e}"));
    on_grid(samples)
}

fn check(number: u32, test: &str) {
    let Some(dir) = for_test(NESC_VAR, test) else {
        return;
    };
    let nesc = edl_validation::nesc::case(number, Simulator::ParSim)
        .unwrap_or_else(|| panic!("case {number} is not flown by ParSim"));
    let path = common::root().join(nesc.file());
    let case = edl_parsim::ParSimCase::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
    let edl = parsim_grid(&case);
    assert_eq!(
        edl.len(),
        GRID_POINTS,
        "case {number}: a row every 0.1 s over 0–30 s"
    );
    let read = |sim| read_sim(&dir, number, sim).unwrap_or_else(|e| panic!("{e}"));
    let outcomes = compare(nesc, &edl, &read(4), &read(5));
    for o in &outcomes {
        println!("NESC case {number} (ParSim) vs {o}");
    }
    let failures: Vec<String> = outcomes.iter().filter_map(Outcome::failure).collect();
    assert!(failures.is_empty(), "case {number}: {failures:?}");

    // The integration error: the file's tolerances against ten times looser ones.
    let mut loose = case.clone();
    loose.integration.rtol *= 10.0;
    loose.integration.atol *= 10.0;
    let other = parsim_grid(&loose);
    assert_eq!(other.len(), edl.len());
    for gate in nesc.gates {
        let q = gate.quantity;
        let e = max_difference(q, &edl, &other).map_or(f64::INFINITY, |w| w.0);
        println!(
            "NESC case {number} (ParSim): rtol {:e} against {:e}: {} {e:.3e} {}",
            case.integration.rtol,
            loose.integration.rtol,
            q.name(),
            q.unit()
        );
        assert!(
            within(e, NESC_PARSIM_INTEGRATION_M),
            "case {number}: integration error of the {} {e} m is not far below the gate",
            q.name()
        );
    }
}

#[test]
fn case_06_sphere_with_drag() {
    check(6, "nesc_parsim::case_06_sphere_with_drag");
}

#[test]
fn case_07_sphere_in_steady_wind() {
    check(7, "nesc_parsim::case_07_sphere_in_steady_wind");
}
