//! The fuzz targets' checks. They live in `checks.rs` and `checks/` so that
//! `tests/fuzz_corpus.rs` of the main crate can include the same module on stable and replay
//! the corpora through it.

mod checks;

pub use checks::*;
