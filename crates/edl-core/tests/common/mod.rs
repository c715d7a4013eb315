//! Helpers shared by the integration tests of edl-core.

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// The seed of every property test. Fixed, so that a run is reproducible: the same commit
/// draws the same cases on every machine and every run, and a failure reported by CI fails
/// the same way locally. Change it (or the number of cases) to explore other inputs.
pub const PROPTEST_SEED: u64 = 0x0ed1_2018;

/// The property-test settings of every test file: 2000 cases drawn by ChaCha from
/// [`PROPTEST_SEED`] (the seed is set here, so `PROPTEST_RNG_SEED` in the environment does not
/// change it), and no failure-persistence files (nothing is left behind; with the fixed seed a
/// failing case is found again by rerunning the test, and proptest prints its minimal input).
pub fn proptest_config() -> Config {
    Config {
        cases: 2000,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(PROPTEST_SEED),
        ..Config::default()
    }
}
