//! The test kit of wavelet-noise: what its tests, examples, C ABI tests and check programs
//! share, written once. Unpublished.
//!
//! - [`golden`]: the pinned bits (tile hashes, sampled values, fingerprints) and their hash;
//!   `core` only, so the no_std check and the firmware read the same table.
//! - [`determinism`] (feature `std`): the determinism fingerprints, printed by the
//!   `fingerprints` binary on every target CI runs and pinned by the stability tests.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "std")]
pub mod determinism;
pub mod golden;
