//! RON round trips of every TumSim case in examples/ and validation/.
//!
//! `TumSimCase` has no `PartialEq`, so the round trip compares texts: every `TumSimCase(…)` file
//! parses (without the crate's validation), is written by `ron::ser::to_string_pretty`, parsed
//! again and written again, and the two written texts are equal (every `f64` to the bit, since
//! RON writes the shortest exact text).
//!
//! Property: the same holds for random numbers (64 cases, each applied to every file): every
//! floating-point value of the written file scaled by one random positive factor, and then one
//! of them replaced by any finite `f64` (any magnitude and sign, zero and subnormals). Where
//! that one value breaks an invariant checked while parsing, the scaled file alone is checked.

#[path = "../../edl-study/tests/support/ron_round_trip.rs"]
mod support;

use edl_tumsim::TumSimCase;
use proptest::prelude::*;
use support::{files_of_type, mutate, mutations, parse, write};

/// Parses `text` and writes it, then parses and writes that: the two texts, which must be
/// equal.
fn round_trip(text: &str) -> (String, String) {
    let written = write(&parse::<TumSimCase>(text).expect("the file parses"));
    let again = parse::<TumSimCase>(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
    (written, write(&again))
}

#[test]
fn every_tumsim_file_round_trips() {
    let files = files_of_type("TumSimCase");
    assert!(files.len() >= 7, "{} files found", files.len());
    for (path, text) in &files {
        let (written, again) = round_trip(text);
        assert_eq!(written, again, "{}", path.display());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn tumsim_files_with_random_numbers_round_trip(m in mutations()) {
        for (path, text) in files_of_type("TumSimCase") {
            let (scaled, replaced) = mutate(&round_trip(&text).0, m);
            let mutated = if parse::<TumSimCase>(&replaced).is_ok() { replaced } else { scaled };
            let (written, again) = round_trip(&mutated);
            prop_assert_eq!(written, again, "{}", path.display());
        }
    }
}
