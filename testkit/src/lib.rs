//! The test kit of wavelet-noise: what its tests, examples, measurement programs, C ABI tests
//! and check programs share, written once. Unpublished.
//!
//! - [`golden`]: the pinned bits (tile hashes, sampled values, fingerprints) and their hash;
//!   `core` only, so the no_std check and the firmware read the same table.
//! - [`rng`]: the deterministic generator of test points (xorshift64*).
//! - With the default `std` feature: [`determinism`] (the fingerprints, printed by the
//!   `fingerprints` binary on every target CI runs), [`modes`] (the pins of every other
//!   evaluation path of `f64` points, printed by the same binary), [`reference`] (plain transcriptions the
//!   fast code is checked against), [`published`] (the paper's code, transcribed), [`spectrum`]
//!   (band energy of images and tiles), [`image`] and [`png16`] (PNG output), and [`scene`]
//!   (the rendered test scene of the main job and its acceptance test).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
pub mod determinism;
pub mod golden;
#[cfg(feature = "std")]
pub mod image;
#[cfg(feature = "std")]
pub mod modes;
#[cfg(feature = "std")]
pub mod png16;
#[cfg(feature = "std")]
pub mod published;
#[cfg(feature = "std")]
pub mod reference;
pub mod rng;
#[cfg(feature = "std")]
pub mod scene;
#[cfg(feature = "std")]
pub mod spectrum;
