//! The property tests of edl-core are reproducible: their shared configuration draws the same
//! cases on every run (a fixed ChaCha seed), whatever `PROPTEST_RNG_SEED` says.

mod common;

use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{RngSeed, TestRunner};

/// The first `n` values a runner with the shared configuration draws.
fn draws(n: usize) -> Vec<(f64, u32)> {
    let mut runner = TestRunner::new(common::proptest_config());
    let strategy = (-1e6..1e6f64, 0..1000u32);
    (0..n)
        .map(|_| match strategy.new_tree(&mut runner) {
            Ok(tree) => tree.current(),
            Err(e) => panic!("{e}"),
        })
        .collect()
}

#[test]
fn shared_config_draws_the_same_cases_every_run() {
    let config = common::proptest_config();
    assert_eq!(config.rng_seed, RngSeed::Fixed(common::PROPTEST_SEED));
    assert!(config.failure_persistence.is_none());
    let (a, b) = (draws(50), draws(50));
    assert_eq!(a, b);
    // Not a constant stream: the draws differ from one another.
    assert!(a.windows(2).any(|w| w[0] != w[1]));
}
