//! RON round trips of every ParSim case in examples/ and validation/.
//!
//! - Every `ParSimCase(…)` file parses (as `ParSimCase::from_ron_str` reads it, without the
//!   validation), is written by `ron::ser::to_string_pretty` and parses back to an equal case
//!   (`PartialEq`: every `f64` to the bit, since RON writes the shortest exact text), and the
//!   texts written from the two are equal.
//! - Property: the same holds for random numbers (64 cases, each applied to every file): every
//!   floating-point value of the written case scaled by one random positive factor, and then one
//!   of them replaced by any finite `f64` (any magnitude and sign, zero and subnormals). Where
//!   that one value breaks an invariant checked while parsing (a table axis no longer
//!   increasing), the scaled case alone is checked.

#[path = "../../edl-study/tests/support/ron_round_trip.rs"]
mod support;

use edl_parsim::ParSimCase;
use proptest::prelude::*;
use support::{
    assert_files_round_trip_as_text, files_of_type, mutated, mutated_files_round_trip_as_text,
    mutations, parse, write,
};

/// Parses `text`, writes it and parses that again: the two cases, which must be equal.
fn round_trip(text: &str) -> (ParSimCase, ParSimCase) {
    let case: ParSimCase = parse(text).expect("the case parses");
    let written = write(&case);
    let again: ParSimCase = parse(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
    (case, again)
}

#[test]
fn every_parsim_case_file_round_trips() {
    let files = files_of_type("ParSimCase");
    assert!(files.len() >= 14, "{} ParSim cases found", files.len());
    for (path, text) in &files {
        let (case, again) = round_trip(text);
        assert_eq!(case, again, "{}", path.display());
    }
    // And the written texts agree, as for the types without `PartialEq`.
    assert_files_round_trip_as_text::<ParSimCase>("ParSimCase", 14);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn parsim_cases_with_random_numbers_round_trip(m in mutations()) {
        for (path, text) in files_of_type("ParSimCase") {
            let (case, again) = round_trip(&mutated::<ParSimCase>(&text, m));
            prop_assert_eq!(case, again, "{}", path.display());
        }
        mutated_files_round_trip_as_text::<ParSimCase>("ParSimCase", m)?;
    }
}
