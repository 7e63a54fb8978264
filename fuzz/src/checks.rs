//! The invariants the fuzz targets check, as plain functions over raw bytes.
//!
//! Each `check_*` function decodes its input with [`Bytes`] and panics when the crate breaks a
//! promise; the libFuzzer targets in `fuzz_targets/` are one-line wrappers, and
//! `tests/corpus.rs` replays the committed corpora through them on stable. The checks therefore depend on nothing but `wavelet_noise`
//! (with its `arbitrary` feature), `arbitrary` and `std`. This file holds the input decoding; each target's checks are a submodule named
//! for what they exercise.

use std::sync::OnceLock;

use arbitrary::{Arbitrary, Unstructured};

use wavelet_noise::distribution::{
    inverse_normal_cdf, normal_cdf, threshold_for_coverage, to_uniform, Quantiles,
};
use wavelet_noise::filter::{downsample, upsample, ANALYSIS_COEFFS, REFINEMENT_COEFFS};
use wavelet_noise::{
    Bands, Decorrelation, Error, FadeWindow, Footprint, FootprintBands, GenerateOptions, Grid,
    Tile, MAX_BAND, MAX_COEFFICIENT, MIN_BAND,
};

mod distribution;
mod evaluate;
mod fills;
mod filters;
mod footprint;
mod raw;
mod tiles;

pub use distribution::check_distribution;
pub use evaluate::check_evaluate;
pub use fills::check_fills;
pub use filters::{check_filters, naive_downsample, naive_upsample, PUBLISHED_ANALYSIS};
pub use footprint::check_footprint;
pub use raw::check_raw;
pub use tiles::{check_tiles, check_tiles3d};

/// A reader over fuzz input that never fails: past the end every read gives zero, so every
/// input, including the empty one, decodes to some case.
///
/// It reads through an [`Unstructured`], so that a check can also take one of the crate's
/// parameter types whole, through its `Arbitrary` impl ([`structured`](Self::structured)):
/// a valid value of any shape, where the raw decoders below aim at the edges and at invalid
/// input. Both read the same bytes in turn; the raw reads are the little-endian,
/// zero-padded integers `Unstructured` gives, so a raw-only input decodes as it always did.
pub struct Bytes<'a> {
    data: Unstructured<'a>,
}

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes {
            data: Unstructured::new(data),
        }
    }

    /// A valid value of one of the crate's parameter types, from its `Arbitrary` impl.
    ///
    /// # Panics
    /// If the impl fails: they promise a valid value for every input, the empty one too.
    pub fn structured<T: Arbitrary<'a>>(&mut self) -> T {
        match T::arbitrary(&mut self.data) {
            Ok(value) => value,
            Err(e) => panic!("Arbitrary for {} failed: {e}", std::any::type_name::<T>()),
        }
    }

    /// The next byte, or 0.
    pub fn u8(&mut self) -> u8 {
        self.array::<1>()[0]
    }

    fn array<const K: usize>(&mut self) -> [u8; K] {
        let mut out = [0u8; K];
        // `fill_buffer` copies what is left and zeroes the rest; it never fails.
        let _ = self.data.fill_buffer(&mut out);
        out
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.array())
    }

    /// The next four bytes, little-endian.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }

    /// The next eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.array())
    }

    /// An arbitrary `f32` bit pattern.
    pub fn f32(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }

    /// An arbitrary `f64` bit pattern.
    pub fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }

    /// An `f32` that is often special: a tag byte picks NaN, an infinity, a huge, tiny or
    /// boundary value, or (for most tags) the raw bits that follow. The fuzzer finds the edge
    /// cases from one byte instead of four.
    pub fn f32_edgy(&mut self) -> f32 {
        match self.u8() {
            0 => 0.0,
            1 => -0.0,
            2 => f32::NAN,
            3 => f32::INFINITY,
            4 => f32::NEG_INFINITY,
            5 => f32::MAX,
            6 => f32::MIN,
            7 => MAX_COEFFICIENT,
            8 => -MAX_COEFFICIENT,
            9 => f32::from_bits(MAX_COEFFICIENT.to_bits() + 1),
            10 => f32::from_bits(1), // the smallest subnormal
            11 => f32::MIN_POSITIVE,
            12 => f32::EPSILON,
            13 => 1.0,
            14 => -1.0,
            15 => 0.5,
            16..=63 => f32::from(self.u8() as i8) * 0.125,
            _ => self.f32(),
        }
    }

    /// An `f64` that is often special (as [`f32_edgy`](Self::f32_edgy)).
    pub fn f64_edgy(&mut self) -> f64 {
        match self.u8() {
            0 => 0.0,
            1 => -0.0,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => f64::MAX,
            6 => f64::MIN,
            7 => 9.007_199_254_740_992e15, // 2^53
            8 => -1.0e300,
            9 => f64::from_bits(1),
            10 => f64::MIN_POSITIVE,
            11 => f64::EPSILON,
            12 => -f64::EPSILON,
            13 => 0.5,
            14 => -0.5,
            15 => 1.0 - f64::EPSILON / 2.0, // just below 1
            16..=63 => f64::from(self.u16() as i16) * (1.0 / 64.0),
            _ => self.f64(),
        }
    }

    /// A length near `around`: usually `around` shifted by a small signed delta (so that both
    /// the exact length and its neighbours come up often), sometimes anything up to `max`.
    pub fn len_near(&mut self, around: usize, max: usize) -> usize {
        let tag = self.u8();
        let len = if tag < 192 {
            let delta = self.u8() as i8 as isize;
            let delta = if tag < 128 { 0 } else { delta };
            (around as isize).saturating_add(delta).max(0) as usize
        } else {
            self.u16() as usize
        };
        len.min(max)
    }
}

/// `a == b` as values, bit for bit, except that the sign of a zero and the payload of a NaN
/// do not count: the crate and the naive sums below run the same operations in the same
/// order, so they agree exactly, but the naive sums start from their first term while the
/// crate's start from `+0.0`.
fn same_value(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0) || (a.is_nan() && b.is_nan())
}
