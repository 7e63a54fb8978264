//! The scalar band sum: the shown bands of a footprint at a point, in band order.

use super::aperiodic::blend;
use super::geometry::{band_at, band_offset, band_points};
use super::{Band, BandAt, Decorrelation, FootprintBands};
use crate::float::Real;

/// `Σ weight_b · value(band b at p)` over the bands `bands` shows at `log2_width`, in band order,
/// in the point's precision `F`: the sum of every scalar multiband evaluation.
#[inline]
pub(crate) fn band_sum<const N: usize, const D: usize, const K: usize, F: Real>(
    p: [F; D],
    log2_width: f32,
    bands: &FootprintBands<K>,
    mut value: impl FnMut(&BandAt<D, F>) -> f32,
) -> F {
    if let Some(shown) = ShownPoints::<D, K, F>::of::<N>(p, log2_width, bands) {
        let mut sum = F::ZERO;
        for (l, &weight) in shown.weights.iter().enumerate().take(shown.count) {
            let at = BandAt {
                point: shown.point(l),
                rotation: None,
            };
            sum += F::from_f32(weight) * F::from_f32(value(&at));
        }
        return sum;
    }
    if bands.bands().decorrelation() == Decorrelation::Aperiodic {
        return aperiodic_sum::<N, D, K, F>(p, log2_width, bands, value);
    }
    let mut sum = F::ZERO;
    for (band, at) in shown_at::<N, D, K, F>(p, log2_width, bands) {
        sum += F::from_f32(band.weight) * F::from_f32(value(&at));
    }
    sum
}

/// [`band_sum`] of aperiodic bands: each band's blend, in band order. Out of line, so that the
/// periodic sums keep their code and their stack frame.
#[inline(never)]
fn aperiodic_sum<const N: usize, const D: usize, const K: usize, F: Real>(
    p: [F; D],
    log2_width: f32,
    bands: &FootprintBands<K>,
    mut value: impl FnMut(&BandAt<D, F>) -> f32,
) -> F {
    let mut sum = F::ZERO;
    for band in bands.shown::<F>(log2_width) {
        sum += F::from_f32(band.weight) * blend::<N, D, F>(p, band.exponent, &mut value);
    }
    sum
}

/// The bands `bands` shows at `log2_width`, in band order, each with where it is evaluated at
/// the finite point `p`: the band loop of every per-point multiband evaluation.
#[inline]
pub(crate) fn shown_at<'a, const N: usize, const D: usize, const K: usize, F: Real + 'a>(
    p: [F; D],
    log2_width: f32,
    bands: &'a FootprintBands<K>,
) -> impl Iterator<Item = (Band, BandAt<D, F>)> + 'a {
    let decorrelation = bands.bands().decorrelation();
    bands
        .shown::<F>(log2_width)
        .map(move |band| (band, band_at::<N, D, F>(p, band, decorrelation)))
}

/// The bands a footprint shows at a point, with [`Decorrelation::Offsets`]: the first `count`
/// lanes hold each shown band's weight and point, in band order.
pub(crate) struct ShownPoints<const D: usize, const K: usize, F> {
    pub(crate) count: usize,
    pub(crate) weights: [f32; K],
    /// `exponents[l]`: the frequency exponent of lane `l`'s band.
    pub(crate) exponents: [i32; K],
    /// `points[axis][l]`: the band point of lane `l`.
    pub(crate) points: [[F; K]; D],
}

impl<const D: usize, const K: usize, F: Real> ShownPoints<D, K, F> {
    /// The shown bands of `bands` at `log2_width` and their points at `p` (what [`band_at`] gives
    /// each), or `None` for [`Decorrelation::Rotations`] or a point beyond the range of the
    /// lanes (see [`band_points`]), which the band loop takes one band at a time.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(
        p: [F; D],
        log2_width: f32,
        bands: &FootprintBands<K>,
    ) -> Option<Self> {
        let (count, weights, exponents) = shown_offsets::<K, F>(log2_width, bands)?;
        let points = band_points::<N, D, K, F>(p, &exponents, count)?;
        Some(ShownPoints {
            count,
            weights,
            exponents,
            points,
        })
    }

    /// The point of lane `l`.
    #[inline(always)]
    pub(crate) fn point(&self, l: usize) -> [F; D] {
        core::array::from_fn(|axis| self.points[axis][l])
    }
}

/// The bands a footprint shows at one `log2_width`, with [`Decorrelation::Offsets`]: the first
/// `count` lanes hold each shown band's weight, frequency exponent and offset per axis (see
/// [`band_offset`]), in band order. What a batch of points sharing one `log2_width` finds once
/// (per point, [`ShownPoints`] finds them with the band points).
#[derive(Clone, Copy)]
pub(crate) struct ShownBands<const D: usize, const K: usize, F> {
    pub(crate) count: usize,
    pub(crate) weights: [f32; K],
    pub(crate) exponents: [i32; K],
    /// `offsets[axis][l]`: the offset of lane `l`'s band along `axis`.
    pub(crate) offsets: [[F; K]; D],
}

impl<const D: usize, const K: usize, F: Real> ShownBands<D, K, F> {
    /// The bands `bands` shows at `log2_width` for points of precision `F` on an `N^D` tile, or
    /// `None` unless they are decorrelated by [`Decorrelation::Offsets`].
    #[inline(always)]
    pub(crate) fn of<const N: usize>(log2_width: f32, bands: &FootprintBands<K>) -> Option<Self> {
        let (count, weights, exponents) = shown_offsets::<K, F>(log2_width, bands)?;
        let mut offsets = [[F::ZERO; K]; D];
        for (axis, offsets) in crate::indexed(offsets.iter_mut()) {
            for (&e, offset) in exponents.iter().zip(offsets.iter_mut()).take(count) {
                *offset = band_offset::<F>(e, axis, N);
            }
        }
        Some(ShownBands {
            count,
            weights,
            exponents,
            offsets,
        })
    }
}

/// The count, weights and frequency exponents of the bands `bands` shows at `log2_width`, in
/// band order, or `None` unless they are decorrelated by [`Decorrelation::Offsets`].
#[inline(always)]
fn shown_offsets<const K: usize, F: Real>(
    log2_width: f32,
    bands: &FootprintBands<K>,
) -> Option<(usize, [f32; K], [i32; K])> {
    if bands.bands().decorrelation() != Decorrelation::Offsets {
        return None;
    }
    let mut exponents = [0i32; K];
    let mut weights = [0.0f32; K];
    let mut count = 0usize;
    for (band, (e, w)) in bands
        .shown::<F>(log2_width)
        .zip(exponents.iter_mut().zip(&mut weights))
    {
        (*e, *w) = (band.exponent, band.weight);
        // At most `K` (the zip ends with the arrays).
        count = count.saturating_add(1);
    }
    Some((count, weights, exponents))
}
