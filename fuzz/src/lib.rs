//! # owc-fuzz — mutation fuzzing of the case checker, the table and BEM parsers and the files a
//! case reads (docs/FUZZING.md)
//!
//! Stable toolchain, no instrumentation: a seed corpus (`fuzz/corpus/<target>/`) is mutated by
//! structure-aware text operators ([`mutate`]), each input runs in process under
//! `catch_unwind` ([`targets`]), and the driver (`src/main.rs`) adds what a panic hook cannot
//! see — hangs (a per-input time limit on a worker thread) and memory blow-ups (each batch in a
//! child process under an address-space limit). Everything is deterministic from a seed.
//!
//! Data flow: corpus → [`mutate::mutate`] (seeded [`Rng`]) → [`targets::Target::run`] →
//! [`targets::Outcome`] (accepted, rejected with a message) or a panic (a crash, saved).

/// The targets of a case's other input files (spectrum, scatter, validation), through a fixed
/// case that reads them.
pub mod input_files;
/// Structure-aware mutation operators on text.
pub mod mutate;
/// A target's outcome on one input, and what a refusal must name.
pub mod outcome;
/// What each fuzz target runs, and the properties it asserts.
pub mod targets;

/// A small deterministic generator (SplitMix64): the same seed gives the same inputs.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform index in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability 1/`n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }

    /// One element of a non-empty slice.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// The workspace root (the parent of this crate's folder).
pub fn workspace() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default()
}
