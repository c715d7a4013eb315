//! A flight Monte Carlo (examples/stratos3_flight_montecarlo.ron: dispersions in both phases)
//! is bit-identical for 1 and 2 threads, and addresses both phases by path.

use std::path::Path;

use edl_study::load::{load_study, with_threads};
use edl_study::study::Outcome;

#[test]
fn a_flight_monte_carlo_does_not_depend_on_threads() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/stratos3_flight_montecarlo.ron");
    let study = load_study(&path).unwrap_or_else(|e| panic!("{e}"));
    let runs = 40;
    let one =
        with_threads(Some(1), || study.execute(0..runs, None)).unwrap_or_else(|e| panic!("{e}"));
    let two =
        with_threads(Some(2), || study.execute(0..runs, None)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(one, two);
    let completed = one
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Ok(_)))
        .count();
    assert_eq!(completed, runs, "every run of the example completes");
    // both phases are dispersed: the 6DOF inputs and the canopies' differ between runs
    let names: Vec<String> = study
        .parameters()
        .iter()
        .map(|p| p.path.as_str().to_string())
        .collect();
    for needle in [
        "free_fall.body.mass_kg",
        "free_fall.initial.q_deg_s",
        "stages[name=drogue].cd0",
    ] {
        let k = names
            .iter()
            .position(|n| n == needle)
            .unwrap_or_else(|| panic!("{needle} not in {names:?}"));
        assert!(one[1].inputs[k] != one[2].inputs[k]);
    }
}
