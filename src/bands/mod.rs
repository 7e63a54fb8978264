//! Multiband noise: Cook & DeRose 2005, section 3.4 (`WMultibandNoise`), with a continuous
//! fade instead of integer band culling and with per-band decorrelating offsets.
//!
//! - here: the band sets ([`Bands`], [`Decorrelation`], [`BandSet`]) and their limits;
//! - `window`: which bands a footprint `2^log2_width` shows and their faded weights
//!   ([`FadeWindow`], [`FootprintBands`], and `FootprintBands::shown`, the one band loop);
//! - `geometry`: where a band is evaluated (`band_at`: the scaled and reduced point, the
//!   offsets and the rotations);
//! - `sum`: `band_sum`, the scalar sum over the shown bands in band order, which every scalar
//!   multiband evaluation goes through;
//! - `aperiodic`: the blend of [`Decorrelation::Aperiodic`] bands.

mod aperiodic;
mod geometry;
mod sum;
mod window;

pub(crate) use aperiodic::blend_with_gradient;
#[cfg(test)]
pub(crate) use geometry::band_offset;
pub(crate) use geometry::{band_coordinate, band_lanes, band_normal, BandAt, BandRotation};
pub(crate) use sum::{band_sum, shown_at, ShownBands, ShownPoints};
pub(crate) use window::Band;
pub use window::{FadeWindow, FootprintBands};

use crate::Error;
#[cfg(doc)]
use crate::Tile;

/// The smallest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
pub const MIN_BAND: i32 = -1000;
/// The largest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
///
/// The limits keep `N * 2^-exponent` a normal `f64`, which is what makes the coordinate
/// reduction of every band exact.
pub const MAX_BAND: i32 = 1000;

/// The largest number of lookups per band [`FootprintBands::with_max_anisotropy`] allows: a
/// footprint 120 times longer than wide (a plane seen within a fraction of a degree of grazing)
/// still gets probes of its finest bands no further apart than 1.875 times its shorter axis.
pub const MAX_ANISOTROPY: u32 = 64;

/// A set of `K` noise bands: band `b` is the tile evaluated at `p * 2^(first_band + b + 1)`,
/// weighted by `w_b`.
///
/// The weights are stored normalised to unit Euclidean length (computed in `f64` after
/// dividing by the largest magnitude, so weights from `1e-20` to `1e20` neither under- nor
/// overflow); the output of [`Tile::multiband`](crate::Tile::multiband) is then divided by the
/// tile's single-band standard deviation, which gives variance 1 when nothing is culled.
///
/// # Examples
/// ```
/// use wavelet_noise::Bands;
/// // Four octaves with a 1/f spectrum, the lowest at frequency 2^-2 of the tile lattice.
/// let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125])?;
/// assert_eq!(bands.len(), 4);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bands<const K: usize> {
    first_band: i32,
    unit_weights: [f32; K],
    decorrelation: Decorrelation,
}

/// How the bands of a [`Bands`] are kept off each other's lattice.
///
/// Every band is the same tile at another scale, so without decorrelation the lattice points
/// of a coarse band are lattice points of every finer band, and their grid-aligned patterns
/// (a band's variance is about twice as large at lattice points as between them) add up in
/// step.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Decorrelation, Tile};
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3)?;
/// let offsets = Bands::new(-3, [1.0, 0.5, 0.25])?;
/// let rotated = offsets.with_decorrelation(Decorrelation::Rotations);
/// let (a, b) = (tile.multiband([2.5f32, 7.0], &offsets, f32::NEG_INFINITY),
///               tile.multiband([2.5f32, 7.0], &rotated, f32::NEG_INFINITY));
/// assert!(a.is_finite() && b.is_finite() && a != b);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Decorrelation {
    /// A fixed offset per band exponent (the default): the bands' lattices are shifted
    /// against each other but stay parallel.
    #[default]
    Offsets,
    /// The offset and, for `D = 2` and `D = 3`, a fixed rotation per band exponent, so no two
    /// bands share lattice directions either; the variance pattern of a band no longer lines
    /// up with the coordinate grid. The rotations are rational (entries `k / m`, `m` at most
    /// 61) and each band's point is reduced modulo `m * N` before it is rotated, so the
    /// reduction stays exact and the noise stays continuous everywhere. One and four
    /// dimensional tiles use the offsets alone. Costs a 3x3 (2x2) product per band and
    /// rotates the normal of projected noise with the band.
    Rotations,
    /// The offset, and noise that does not repeat: each band's point lies on a grid of cells
    /// of side `C` lattice units (`C` the largest power of two at most `N / 2`) split into
    /// simplices; each simplex vertex draws a random offset into the tile from a fixed integer
    /// hash of its cell coordinates, and the band is the blend of the `D + 1` lookups at the
    /// offset points of the point's simplex, `Σ w_j v_j / sqrt(Σ w_j²)` with continuously
    /// differentiable weights (the variance-preserving blend of Heitz and Neyret, 2018). The
    /// variance, the distribution and the band limits are those of the periodic noise; the
    /// noise at `p` and at `p + L` is uncorrelated for every shift `L` that is a multiple of
    /// `N 2^-exponent` (the period of the band) up to `2^20` periods and beyond: the cells
    /// repeat only after `2^46` cells per axis. The cell coordinates come from the same exact
    /// reduction as the band points, so this holds at every finite point.
    ///
    /// Costs `D + 1` lookups per band (fewer where a vertex's weight is zero), plus a hash per
    /// vertex. A single band that does not repeat is a one-band [`Bands`] with this
    /// decorrelation. The filtered gradients
    /// ([`Tile::multiband_with_gradient`](crate::Tile::multiband_with_gradient) and the others)
    /// and curl noise ([`Tile::curl_footprint`](crate::Tile::curl_footprint)) differentiate the
    /// blend exactly, the weights' gradients included.
    Aperiodic,
}

impl<const K: usize> Bands<K> {
    /// Bands `first_band .. first_band + K` with weights `weights`.
    ///
    /// All-zero weights are accepted and give noise that is zero everywhere.
    ///
    /// # Errors
    /// [`Error::NonFiniteWeight`] for a NaN or infinite weight; [`Error::BandOutOfRange`] if a
    /// band's exponent `first_band + b + 1` leaves [`MIN_BAND`]`..=`[`MAX_BAND`].
    pub fn new(first_band: i32, weights: [f32; K]) -> Result<Self, Error> {
        if let Some(index) = weights.iter().position(|w| !w.is_finite()) {
            return Err(Error::NonFiniteWeight { index });
        }
        let lowest = i64::from(first_band) + 1;
        let highest = lowest + K as i64 - 1;
        if K > 0 && (lowest < i64::from(MIN_BAND) || highest > i64::from(MAX_BAND)) {
            return Err(Error::BandOutOfRange {
                first_band,
                count: K,
            });
        }
        let largest = weights
            .iter()
            .fold(0.0f64, |m, w| m.max(f64::from(w.abs())));
        let mut unit_weights = [0.0f32; K];
        if largest > 0.0 {
            let sum_sq: f64 = weights
                .iter()
                .map(|&w| {
                    let s = f64::from(w) / largest;
                    s * s
                })
                .sum();
            let norm = libm::sqrt(sum_sq);
            for (u, &w) in unit_weights.iter_mut().zip(&weights) {
                *u = (f64::from(w) / largest / norm) as f32;
            }
        }
        Ok(Bands {
            first_band,
            unit_weights,
            decorrelation: Decorrelation::Offsets,
        })
    }

    /// These bands with decorrelation `decorrelation` (the default is
    /// [`Decorrelation::Offsets`]).
    pub const fn with_decorrelation(mut self, decorrelation: Decorrelation) -> Self {
        self.decorrelation = decorrelation;
        self
    }

    /// How the bands are decorrelated.
    pub fn decorrelation(&self) -> Decorrelation {
        self.decorrelation
    }

    /// The index of the first band (the paper's `firstBand`).
    pub fn first_band(&self) -> i32 {
        self.first_band
    }

    /// The number of bands, `K`.
    pub fn len(&self) -> usize {
        K
    }

    /// `true` for `K == 0`.
    pub fn is_empty(&self) -> bool {
        K == 0
    }

    /// The weights scaled to unit Euclidean length (all zero if every weight was zero).
    pub fn unit_weights(&self) -> &[f32; K] {
        &self.unit_weights
    }

    /// These bands with the unit weights outside `range` set to zero (the others unchanged,
    /// not renormalised): the bands one group of anisotropic probes evaluates.
    pub(crate) fn only(mut self, range: core::ops::Range<usize>) -> Self {
        for (b, w) in crate::indexed(self.unit_weights.iter_mut()) {
            if !range.contains(&b) {
                *w = 0.0;
            }
        }
        self
    }

    /// Band `b`'s frequency exponent `first_band + b + 1`: it is evaluated at
    /// `p * 2^exponent(b)`.
    ///
    /// For `b < len()` it lies in [`MIN_BAND`]`..=`[`MAX_BAND`]. Past the last band (which no
    /// evaluation asks for, but a caller may: `first_band` of an empty set is unchecked) the
    /// sum saturates at `i32::MIN` or `i32::MAX` instead of overflowing.
    #[inline]
    pub fn exponent(&self, b: usize) -> i32 {
        let b = i64::try_from(b).unwrap_or(i64::MAX);
        let e = i64::from(self.first_band)
            .saturating_add(b)
            .saturating_add(1);
        e.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }

    /// How much of band `b` a pixel of footprint `2^log2_width` keeps: [`FadeWindow::PAPER`] at `j
    /// = log2_width + first_band + b`, `clamp(-j, 0, 1)`. Equal to the paper's culling rule at
    /// integer `log2_width` and continuous in between, so a band fades out instead of popping.
    /// `log2_width = -inf` keeps every band, `log2_width = +inf` none; a NaN `log2_width` is
    /// treated as `-inf` (nothing culled), the footprint of an unfiltered lookup.
    #[inline]
    pub fn fade(&self, b: usize, log2_width: f32) -> f32 {
        FootprintBands::with_window(*self, FadeWindow::PAPER).fade(b, log2_width)
    }
}

/// A set of bands with the window that fades them: [`Bands`] (the paper's window) or
/// [`FootprintBands`] (its own). The multiband entry points take either.
pub trait BandSet<const K: usize>: sealed::Sealed {
    /// The bands with their window.
    fn footprint_bands(&self) -> FootprintBands<K>;
}

mod sealed {
    pub trait Sealed {}
    impl<const K: usize> Sealed for super::Bands<K> {}
    impl<const K: usize> Sealed for super::FootprintBands<K> {}
}

impl<const K: usize> BandSet<K> for Bands<K> {
    #[inline]
    fn footprint_bands(&self) -> FootprintBands<K> {
        FootprintBands::with_window(*self, FadeWindow::PAPER)
    }
}

impl<const K: usize> BandSet<K> for FootprintBands<K> {
    #[inline]
    fn footprint_bands(&self) -> FootprintBands<K> {
        *self
    }
}
