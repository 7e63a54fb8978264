//! The fuzz targets' checks, as plain functions over raw bytes: the libFuzzer targets in
//! `fuzz_targets/` call them, and `tests/corpus.rs` replays the committed corpora through them
//! on stable (built without the `libfuzzer` feature).

mod checks;

pub use checks::*;
