//! Hard cases stay numerically stable: every case below asserts a numerical bound.
//!
//! The reference for plain and projected noise is an independent `f64` evaluation of the
//! paper's formulas at the exactly reduced point (computed here with integer arithmetic), so a
//! bound `|kernel - reference| <= k * u * Σ|w·c|` (`u = 2^-24`, the `f32` unit roundoff, and
//! `Σ|w·c|` the sum of the magnitudes of the terms) measures the error the kernel adds itself.
//! Each test prints its worst measured error next to the asserted bound:
//! `cargo test --test suite stability:: -- --nocapture --test-threads 1 | grep stability:`.
//!
//! `tests/suite/basics.rs` covers the basic properties (filters against naive sums, spectrum,
//! lattice weights, periodicity, gradient against differences, storage, golden values); this
//! module covers what happens at the edges, one submodule per kind of input.

use wavelet_noise_testkit::{determinism as fingerprint, golden};

mod bounds;
mod points;
mod reference;

mod accumulation;
mod bands;
mod continuity;
mod coordinates;
mod determinism;
mod filters;
mod normals;
mod tiles;
mod variance;

use bounds::*;
use points::*;
use reference::*;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rand_core::{Infallible, TryRng};
use std::sync::atomic::{AtomicU64, Ordering};
use wavelet_noise::{Bands, Error, Tile, MAX_BAND, MIN_BAND};
