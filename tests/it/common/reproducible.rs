//! One proptest configuration for every property suite: a fixed seed (the same cases every
//! run; `PROPTEST_RNG_SEED` cannot silently change them) and failures persisted beside the test
//! file (`tests/it/<suite>.proptest-regressions`, replayed first on the next run: commit them).

use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, RngSeed, TestRunner};

/// The fixed seed of every property suite.
pub const SEED: u64 = 0x7268_656f_6479_6e15;

/// `cases` cases per property from the fixed seed, failures persisted beside the test source.
pub fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..Config::default()
    }
}

/// A runner seeded like a property of [`config`] (for measuring what a strategy produces).
pub fn runner(cases: u32) -> TestRunner {
    TestRunner::new(config(cases))
}
