//! Band-limited wavelet noise (Cook & DeRose, "Wavelet Noise", SIGGRAPH 2005): a `no_std`,
//! allocation-free, deterministic kernel.
//!
//! A [`Tile`] is a periodic grid of `N^D` coefficients built from Gaussian values minus what a
//! half-resolution grid can represent of them; evaluated with quadratic B-splines it gives
//! noise whose energy sits almost entirely in one octave. A renderer can then drop exactly the
//! bands that would alias at a pixel ([`Bands`], [`Tile::multiband`]) and lose nothing else,
//! and project 3D noise onto surfaces ([`Tile::sample_projected`]) so that 2D views of it stay
//! band-limited.
//!
//! Batches of points, whole rows, planes and volumes of regularly spaced points ([`Grid`]) or
//! slices of arbitrary points, fill a caller's buffer in one call ([`Tile::fill`], told what to
//! evaluate by an [`Eval`]), with the bits of the per-point calls and several times their
//! speed.
//!
//! A [`Seamless`] texture maps the noise's period onto any number of texels (rows, 2D
//! textures, volumes, loops in time), so that it wraps without a seam.
//!
//! # Example
//! ```
//! use wavelet_noise::{Bands, Tile};
//!
//! // A 32^3 tile in a caller-supplied buffer (any `AsRef<[f32]> + AsMut<[f32]>` storage).
//! let tile = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 2005)?;
//! let single = tile.sample([1.5f32, 2.25, -7.0]);
//! let on_surface = tile.sample_projected([1.5f32, 2.25, -7.0], [0.0, 0.0, 1.0]);
//!
//! // Five octaves; a pixel that covers 2^-3 units keeps only the bands it can show.
//! let bands = Bands::new(-2, [1.0, 0.5, 0.25, 0.125, 0.0625])?;
//! let pixel = tile.multiband([1.5f32, 2.25, -7.0], &bands, -3.0);
//! assert!(single.is_finite() && on_surface.is_finite() && pixel.is_finite());
//! # Ok::<(), wavelet_noise::Error>(())
//! ```
//!
//! # Determinism
//! The same `(N, D, seed)` gives the same tile bits on every platform and build: the random
//! stream is PCG32, Gaussian values go through `libm` (never the platform's math library), and
//! every sum runs in a fixed order without fused multiply-adds. Evaluation is deterministic in
//! the same way. Golden hashes of tiles are pinned in the tests; a change of tile bits is a
//! breaking change and gets a major version bump.
//!
//! # Features
//! - `std` (default): nothing in the kernel needs it; it only lets `std` users depend on the
//!   crate without thinking about `no_std`. The core never uses `alloc`.
//! - `rayon` (implies `std`): `Tile::par_generate` and `Tile::par_fill` run on the rayon
//!   thread pool and give the bits of their serial twins.
//! - `arbitrary` (implies `std`): `arbitrary::Arbitrary` for [`Bands`], [`FadeWindow`],
//!   [`Footprint`], [`FootprintBands`], [`Grid`] (at most `MAX_ARBITRARY_POINTS` points) and
//!   [`GenerateOptions`], yielding valid values only, for fuzzing harnesses built on the crate.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "arbitrary")]
mod arbitrary;
mod bands;
pub mod bspline;
mod coord;
mod curl;
pub mod distribution;
mod error;
mod eval;
pub mod export;
mod fill;
pub mod filter;
mod float;
mod footprint;
mod gaussian;
mod generate;
mod gradient;
mod lanes;
#[cfg(feature = "rayon")]
mod parallel;
mod projected;
mod sample;
mod seamless;
mod tile;
mod variance;

#[cfg(feature = "arbitrary")]
pub use arbitrary::MAX_ARBITRARY_POINTS;
pub use bands::{
    BandSet, Bands, Decorrelation, FadeWindow, FootprintBands, MAX_ANISOTROPY, MAX_BAND, MIN_BAND,
};
pub use coord::Coord;
pub use curl::curl_offset;
pub use error::Error;
pub use eval::{Eval, PerPoint};
pub use fill::{Batch, Grid};
pub use footprint::Footprint;
pub use gaussian::SEED_STREAM;
pub use generate::{GenerateOptions, RandomSource};
pub use seamless::Seamless;
pub use tile::{tile_len, Tile, MAX_COEFFICIENT, MAX_N};

// The README's Rust snippets run as doctests, so that the front page cannot drift from the API.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// `iter.enumerate()` without an overflow path for the counter (which overflow checks would
/// give `Enumerate`): the index comes from a range, whose end bounds it.
#[inline(always)]
pub(crate) fn indexed<I: Iterator>(iter: I) -> impl Iterator<Item = (usize, I::Item)> {
    (0..usize::MAX).zip(iter)
}
