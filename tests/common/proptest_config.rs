//! One proptest configuration for every suite: a fixed seed (so CI is reproducible,
//! case for case, on every machine), overridable for exploratory runs, with failures
//! persisted in the one committed folder `tests/proptest-regressions/`.
//!
//! * `DYNBOOK_PROPTEST_SEED=<u64>` replaces the fixed seed (`random` for a fresh one);
//! * `DYNBOOK_PROPTEST_CASES=<n>` replaces every suite's case count.
#![allow(dead_code)]

use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, RngSeed};

/// The seed CI uses.
pub const FIXED_SEED: u64 = 0x6479_6e62_6f6f_6b13;

/// The configuration of a suite with `cases` cases, failures persisted in
/// `tests/proptest-regressions/<suite>.txt`.
pub fn config(suite: &'static str, cases: u32) -> Config {
    let seed = match std::env::var("DYNBOOK_PROPTEST_SEED").ok().as_deref() {
        Some("random") => RngSeed::Random,
        Some(s) => RngSeed::Fixed(s.trim().parse().unwrap_or(FIXED_SEED)),
        None => RngSeed::Fixed(FIXED_SEED),
    };
    let cases = std::env::var("DYNBOOK_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(cases);
    let path: &'static str = Box::leak(
        format!(
            "{}/tests/proptest-regressions/{suite}.txt",
            env!("CARGO_MANIFEST_DIR")
        )
        .into_boxed_str(),
    );
    Config {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: seed,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(path))),
        ..Config::default()
    }
}
