//! RON round trips of every study file in examples/ and validation/.
//!
//! `StudyFile` has no `PartialEq`, so the round trip compares texts: every `Study(…)` file
//! parses (without the crate's validation), is written by `ron::ser::to_string_pretty`, parsed
//! again and written again, and the two written texts are equal (every `f64` to the bit, since
//! RON writes the shortest exact text).
//!
//! Property: the same holds for random numbers (64 cases, each applied to every file): every
//! floating-point value of the written file scaled by one random positive factor, and then one
//! of them replaced by any finite `f64` (any magnitude and sign, zero and subnormals). Where
//! that one value breaks an invariant checked while parsing, the scaled file alone is checked.

#[path = "support/ron_round_trip.rs"]
mod support;

use edl_study::spec::StudyFile;
use proptest::prelude::*;
use support::{assert_files_round_trip_as_text, mutated_files_round_trip_as_text, mutations};

#[test]
fn every_study_file_round_trips() {
    assert_files_round_trip_as_text::<StudyFile>("Study", 4);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn study_files_with_random_numbers_round_trip(m in mutations()) {
        mutated_files_round_trip_as_text::<StudyFile>("Study", m)?;
    }
}
