//! The integration tests: one module per file, in one test binary, so that the generic code
//! they share (every tile size, dimension and mode they instantiate) is compiled and linked
//! once. `cargo test --test suite NAME::` runs one file's tests.
//!
//! `tests/modes.rs` (the golden table of every mode, also run without default features) and
//! `tests/parallel.rs` (the `rayon` build) are binaries of their own.

mod anisotropy;
mod aperiodic;
mod basics;
mod canonical;
mod common;
mod culling;
mod curl;
mod distribution;
mod eval;
mod export;
mod f32_points;
mod fill;
mod footprint;
mod gradient;
mod points;
mod published;
mod rounding;
mod scene;
mod seamless;
mod stability;
mod tradeoffs;
mod wgsl;
