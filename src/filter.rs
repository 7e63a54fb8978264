//! Downsample and upsample filters of Cook & DeRose 2005, appendix 1 (`Downsample`,
//! `Upsample`), with the corrected half-open tap loop.
//!
//! A row holds `n` values spaced `stride` apart; indices wrap modulo the row length, so every
//! row is periodic. The public functions validate their arguments and answer with an
//! [`Error`] instead of panicking or indexing out of bounds; the `*_row` kernels used by tile
//! generation work on contiguous rows whose sizes the caller already guarantees.

use crate::float::LANES;
use crate::Error;

/// Radius of the published analysis filter (`ARAD` in the paper).
pub const ANALYSIS_RADIUS: usize = 16;

/// The published analysis coefficients `a[-16..16]`, verbatim (index `k + 16` holds `a[k]`).
///
/// They are the least-squares projection of the quadratic B-spline onto the half-resolution
/// grid, truncated to radius 16 with the tail folded into the end taps. The list is kept as
/// published, including its one asymmetry (`0.003545` at `a[-13]` against `0.003546` at
/// `a[12]`), so that tiles match every other implementation of the paper.
pub const ANALYSIS_COEFFS: [f32; 2 * ANALYSIS_RADIUS] = [
    0.000334, -0.001528, 0.000410, 0.003545, -0.000938, -0.008233, 0.002172, 0.019120, -0.005040,
    -0.044412, 0.011655, 0.103311, -0.025936, -0.243780, 0.033979, 0.655340, 0.655340, 0.033979,
    -0.243780, -0.025936, 0.103311, 0.011655, -0.044412, -0.005040, 0.019120, 0.002172, -0.008233,
    -0.000938, 0.003546, 0.000410, -0.001528, 0.000334,
];

/// The refinement (upsample) coefficients `p[-2..2]` of the quadratic B-spline.
pub const REFINEMENT_COEFFS: [f32; 4] = [0.25, 0.75, 0.75, 0.25];

/// The largest radius an [`AnalysisFilter`] may have (64 taps).
pub const MAX_ANALYSIS_RADIUS: usize = 32;

/// The exact least-squares analysis filter `a[-32..32]` (index `k + 32` holds `a[k]`), rounded
/// to `f32`: the filter that [`ANALYSIS_COEFFS`] truncates.
///
/// Derived offline by `docs/exact_taps.py` (mpmath, 40 significant digits): the Gram system
/// of the quadratic B-spline `phi(x - k)` against the coarse basis `phi(x/2 - i)`, solved on a
/// periodic grid of 256 fine values (the taps decay by about 0.43 every two steps, so the wrap
/// is far below `f32` precision), gives the projection `(UᵀGU)⁻¹UᵀG` whose rows are these taps.
/// The 64 taps sum to `0.9999988`; the taps beyond radius 32 are below `2.1e-7` and dropped.
/// Against the published taps: equal to within `1e-6` for `|k + 1/2| < 9`, within `1e-5` up to
/// radius 15, and the published end taps (`+0.000334`) are the exact ones (`-0.000173`) plus
/// the tail beyond radius 16 on their side (`0.000512`).
pub const EXACT_ANALYSIS_COEFFS: [f32; 2 * MAX_ANALYSIS_RADIUS] = [
    -2.0471596e-7,
    -1.8030693e-6,
    4.7544748e-7,
    4.187581e-6,
    -1.1042143e-6,
    -9.725548e-6,
    2.564509e-6,
    2.2587332e-5,
    -5.956005e-6,
    -5.2458487e-5,
    1.3832667e-5,
    0.000121833466,
    -3.212601e-5,
    -0.00028295504,
    7.461181e-5,
    0.0006571557,
    -0.00017328397,
    -0.001526227,
    0.00040244733,
    0.0035446228,
    -0.0009346696,
    -0.008232308,
    0.002170655,
    0.019119626,
    -0.005039188,
    -0.04441197,
    0.011654616,
    0.10331125,
    -0.025935978,
    -0.24378043,
    0.033978976,
    0.6553403,
    0.6553403,
    0.033978976,
    -0.24378043,
    -0.025935978,
    0.10331125,
    0.011654616,
    -0.04441197,
    -0.005039188,
    0.019119626,
    0.002170655,
    -0.008232308,
    -0.0009346696,
    0.0035446228,
    0.00040244733,
    -0.001526227,
    -0.00017328397,
    0.0006571557,
    7.461181e-5,
    -0.00028295504,
    -3.212601e-5,
    0.000121833466,
    1.3832667e-5,
    -5.2458487e-5,
    -5.956005e-6,
    2.2587332e-5,
    2.564509e-6,
    -9.725548e-6,
    -1.1042143e-6,
    4.187581e-6,
    4.7544748e-7,
    -1.8030693e-6,
    -2.0471596e-7,
];

/// What a filter cut down to a shorter radius does with the taps it drops.
///
/// Every analysis filter of the crate sums to one before it is cut (a constant row stays
/// constant), and the cut taps carry about `1 - Σ` of it: `-0.38` at radius 2, `0.16` at 4,
/// `0.03` at 8, `0.001` at 16.
///
/// Which is better depends on the radius (measured by the energy a tile keeps below its band,
/// docs/tradeoffs.md): [`Drop`](Self::Drop) from radius 4 up, [`Rescale`](Self::Rescale) at
/// radius 2; rescaling the radius-4 taps (sum 0.84) more than doubles the energy below the
/// band, and [`FoldIntoEnds`](Self::FoldIntoEnds) is never the best.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Truncation {
    /// Keep the remaining taps as they are; their sum is no longer one, so the coarse part
    /// misses (or overshoots) the row's mean by `1 - Σ` and the tile keeps that much of its
    /// zero frequency.
    Drop,
    /// Scale the remaining taps so that they sum to one.
    Rescale,
    /// Add half of `1 - Σ` to each end tap, the way the published taps carry the tail beyond
    /// radius 16 (see [`EXACT_ANALYSIS_COEFFS`]).
    FoldIntoEnds,
}

/// The analysis (downsample) filter a tile is generated with: `2r` taps `a[-r..r]`, `r` from 1
/// to [`MAX_ANALYSIS_RADIUS`].
///
/// The filter's share of generation grows linearly with the radius (each downsampled value is a sum
/// of `2r` products); the accuracy (how little of the tile's energy falls below its band) improves
/// little beyond radius 8 and not at all beyond 12. Measured in 2D, N = 64 (mean of four tiles;
/// `cargo run --release -p wavelet-noise-bench --bin tradeoffs`): radius 2 leaves 11.7% of the
/// energy below the band ([`Truncation::Rescale`]: 10.7%), radius 4 4.5%, radius 8 2.2%, radius 16
/// and the exact filter 2.0%. [`AnalysisFilter::PUBLISHED`], the default, is the paper's 32 taps
/// and gives the tiles every other implementation gives.
///
/// # Examples
/// ```
/// use wavelet_noise::filter::{AnalysisFilter, Truncation, ANALYSIS_COEFFS};
/// assert_eq!(AnalysisFilter::default().taps(), &ANALYSIS_COEFFS[..]);
/// let short = AnalysisFilter::exact(4, Truncation::Rescale)?;
/// assert_eq!(short.radius(), 4);
/// let sum: f32 = short.taps().iter().sum();
/// assert!((sum - 1.0).abs() < 1e-6);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalysisFilter {
    /// The taps in `taps[..2 * radius]`; the rest is zero.
    taps: [f32; 2 * MAX_ANALYSIS_RADIUS],
    radius: usize,
}

impl AnalysisFilter {
    /// The published 32 taps, [`ANALYSIS_COEFFS`], verbatim (radius 16).
    pub const PUBLISHED: AnalysisFilter = {
        let mut taps = [0.0f32; 2 * MAX_ANALYSIS_RADIUS];
        let mut i = 0;
        while i < 2 * ANALYSIS_RADIUS {
            taps[i] = ANALYSIS_COEFFS[i];
            i += 1;
        }
        AnalysisFilter {
            taps,
            radius: ANALYSIS_RADIUS,
        }
    };

    /// The published taps cut to `radius` (1 to 16) around their centre. Radius 16 with
    /// [`Truncation::Drop`] is [`PUBLISHED`](Self::PUBLISHED) itself.
    ///
    /// # Errors
    /// [`Error::FilterRadius`] unless `1 <= radius <= 16`.
    pub fn published(radius: usize, truncation: Truncation) -> Result<Self, Error> {
        Self::cut(&ANALYSIS_COEFFS, radius, truncation)
    }

    /// The exact least-squares filter, [`EXACT_ANALYSIS_COEFFS`], cut to `radius` (1 to 32).
    /// Up to radius 8 it equals [`published`](Self::published) to within `1e-6` per tap.
    ///
    /// # Errors
    /// [`Error::FilterRadius`] unless `1 <= radius <= 32`.
    pub fn exact(radius: usize, truncation: Truncation) -> Result<Self, Error> {
        Self::cut(&EXACT_ANALYSIS_COEFFS, radius, truncation)
    }

    /// A filter with the given taps, `taps[j]` being `a[j - taps.len() / 2]`.
    ///
    /// # Errors
    /// [`Error::TapCount`] unless `taps.len()` is even and between 2 and 64;
    /// [`Error::InvalidTap`] for a tap that is not finite or exceeds 1 in magnitude (which
    /// bounds every intermediate value of generation, so tiles stay finite).
    pub fn from_taps(taps: &[f32]) -> Result<Self, Error> {
        let len = taps.len();
        if len == 0 || !len.is_multiple_of(2) || len > 2 * MAX_ANALYSIS_RADIUS {
            return Err(Error::TapCount { len });
        }
        if let Some(index) = taps.iter().position(|a| a.is_nan() || a.abs() > 1.0) {
            return Err(Error::InvalidTap { index });
        }
        let mut filter = AnalysisFilter {
            taps: [0.0; 2 * MAX_ANALYSIS_RADIUS],
            radius: len / 2,
        };
        filter.taps[..len].copy_from_slice(taps);
        Ok(filter)
    }

    /// `source` (symmetric about its middle) cut to `radius`, its dropped part treated as
    /// `truncation` says; the arithmetic runs in `f64` and is rounded once.
    fn cut(source: &[f32], radius: usize, truncation: Truncation) -> Result<Self, Error> {
        let max = source.len() / 2;
        if radius == 0 || radius > max {
            return Err(Error::FilterRadius { radius, max });
        }
        let kept = &source[max - radius..max + radius];
        let mut filter = AnalysisFilter {
            taps: [0.0; 2 * MAX_ANALYSIS_RADIUS],
            radius,
        };
        let sum: f64 = kept.iter().map(|&a| f64::from(a)).sum();
        let last = 2 * radius - 1;
        for (j, (out, &a)) in filter.taps.iter_mut().zip(kept).enumerate() {
            let a = f64::from(a);
            *out = match truncation {
                Truncation::Drop => a,
                Truncation::Rescale => a / sum,
                Truncation::FoldIntoEnds if j == 0 || j == last => a + (1.0 - sum) * 0.5,
                Truncation::FoldIntoEnds => a,
            } as f32;
        }
        Ok(filter)
    }

    /// The taps `a[-r..r]`, `2r` of them.
    pub fn taps(&self) -> &[f32] {
        &self.taps[..2 * self.radius]
    }

    /// The radius `r`: the filter has `2r` taps.
    pub fn radius(&self) -> usize {
        self.radius
    }
}

impl Default for AnalysisFilter {
    /// [`AnalysisFilter::PUBLISHED`].
    fn default() -> Self {
        Self::PUBLISHED
    }
}

/// Downsample a periodic row of `n` values to `n / 2` values.
///
/// `to[i] = Σ a[k - 2i] · from[k mod n]` for `k` in `2i - 16 .. 2i + 16` (half-open: the
/// published loop's `k <= 2i + ARAD` reads one tap past the coefficient array). Element `j` of
/// a row is `from[j * stride]`; `to` receives `n / 2` values at the same stride and no other
/// element of `to` is written.
///
/// # Errors
/// [`Error::RowLength`] if `n` is zero or odd, [`Error::ZeroStride`], [`Error::Overflow`] if
/// the index arithmetic overflows, and [`Error::SliceTooShort`] if `from` holds fewer than
/// `(n - 1) * stride + 1` or `to` fewer than `(n / 2 - 1) * stride + 1` elements.
///
/// # Examples
/// ```
/// use wavelet_noise::filter::downsample;
/// let from = [1.0_f32; 8];
/// let mut to = [0.0_f32; 4];
/// downsample(&from, &mut to, 8, 1)?;
/// // The taps sum to (almost exactly) one, so a constant row stays constant.
/// assert!(to.iter().all(|&v| (v - 1.0).abs() < 1e-5));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn downsample(from: &[f32], to: &mut [f32], n: usize, stride: usize) -> Result<(), Error> {
    check_row_shape(n, stride)?;
    check_slice("from", from.len(), n, stride)?;
    check_slice("to", to.len(), n / 2, stride)?;
    for i in 0..n / 2 {
        to[i * stride] = downsample_tap_sum(&ANALYSIS_COEFFS, i, n, |k| from[k * stride]);
    }
    Ok(())
}

/// Upsample a periodic row of `n / 2` values to `n` values.
///
/// `to[i] = Σ p[i - 2k] · from[k mod n/2]` for `k` in `{i/2, i/2 + 1}`, with
/// `p[-2..2] = 0.25, 0.75, 0.75, 0.25`. `from` holds `n / 2` values at `stride`, `to`
/// receives `n` values at the same stride.
///
/// # Errors
/// As [`downsample`], with the roles of the lengths swapped: `from` needs `n / 2` values and
/// `to` needs `n`.
///
/// # Examples
/// ```
/// use wavelet_noise::filter::upsample;
/// let from = [0.0_f32, 4.0];
/// let mut to = [0.0_f32; 4];
/// upsample(&from, &mut to, 4, 1)?;
/// assert_eq!(to, [1.0, 3.0, 3.0, 1.0]);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn upsample(from: &[f32], to: &mut [f32], n: usize, stride: usize) -> Result<(), Error> {
    check_row_shape(n, stride)?;
    check_slice("from", from.len(), n / 2, stride)?;
    check_slice("to", to.len(), n, stride)?;
    let half = n / 2;
    for i in 0..n {
        let (k0, k1) = upsample_sources(i, half);
        let (p0, p1) = upsample_taps(i);
        to[i * stride] = p0 * from[k0 * stride] + p1 * from[k1 * stride];
    }
    Ok(())
}

/// Check the row length and stride shared by both slices of a filter call.
fn check_row_shape(n: usize, stride: usize) -> Result<(), Error> {
    if n == 0 || !n.is_multiple_of(2) {
        return Err(Error::RowLength { n });
    }
    if stride == 0 {
        return Err(Error::ZeroStride);
    }
    Ok(())
}

/// Check that a slice of `len` elements holds `count >= 1` values spaced `stride` apart.
fn check_slice(which: &'static str, len: usize, count: usize, stride: usize) -> Result<(), Error> {
    let needed = (count - 1)
        .checked_mul(stride)
        .and_then(|v| v.checked_add(1))
        .ok_or(Error::Overflow)?;
    if len < needed {
        return Err(Error::SliceTooShort {
            which,
            needed,
            actual: len,
        });
    }
    Ok(())
}

/// One output of the downsample filter with taps `taps` (`taps.len() == 2r`, `taps[j]` is
/// `a[j - r]`), reading the periodic row of length `n` through `at`.
///
/// The sum runs over `k = 2i - r .. 2i + r` in increasing order, always, so that every caller
/// gets the same bits.
#[inline]
pub(crate) fn downsample_tap_sum(
    taps: &[f32],
    i: usize,
    n: usize,
    at: impl Fn(usize) -> f32,
) -> f32 {
    let r = taps.len() / 2;
    let centre = 2 * i;
    let mut sum = 0.0_f32;
    if centre >= r && centre + r <= n {
        for (j, &a) in taps.iter().enumerate() {
            sum += a * at(centre - r + j);
        }
    } else {
        // Near the row ends the taps wrap (possibly several times round a short row).
        let start = (centre as isize - r as isize).rem_euclid(n as isize) as usize;
        let mut k = start;
        for &a in taps {
            sum += a * at(k);
            k += 1;
            if k == n {
                k = 0;
            }
        }
    }
    sum
}

/// The two coarse indices an upsampled value `i` reads (`i/2` and `i/2 + 1`, wrapped).
#[inline]
pub(crate) fn upsample_sources(i: usize, half: usize) -> (usize, usize) {
    let k0 = (i / 2) % half;
    let k1 = if k0 + 1 == half { 0 } else { k0 + 1 };
    (k0, k1)
}

/// The refinement taps for output `i`: `(p[i - 2k0], p[i - 2k1])`.
#[inline]
pub(crate) fn upsample_taps(i: usize) -> (f32, f32) {
    if i.is_multiple_of(2) {
        (REFINEMENT_COEFFS[2], REFINEMENT_COEFFS[0])
    } else {
        (REFINEMENT_COEFFS[3], REFINEMENT_COEFFS[1])
    }
}

/// Downsample [`LANES`] periodic rows at once: element `j` of row `l` is `from[j][l]`, and
/// `to.len() == from.len() / 2`. Each lane is exactly [`downsample_tap_sum`] of its row (the
/// same taps in the same order, from `0.0`); only the rows run side by side, which
/// vectorises and reads memory in whole cache lines when the rows are strided columns.
pub(crate) fn downsample_lanes(taps: &[f32], from: &[[f32; LANES]], to: &mut [[f32; LANES]]) {
    let n = from.len();
    if n == 0 {
        return;
    }
    let r = taps.len() / 2;
    for (i, out) in to.iter_mut().enumerate() {
        let mut sum = [0.0f32; LANES];
        // (2i - r) mod n, in unsigned arithmetic.
        let mut k = ((2 * i) % n).wrapping_add(n - r % n) % n;
        for &a in taps {
            // k < n always; `get` says so without a panic path.
            let Some(x) = from.get(k) else { return };
            for l in 0..LANES {
                sum[l] += a * x[l];
            }
            k += 1;
            if k == n {
                k = 0;
            }
        }
        *out = sum;
    }
}

/// Upsample [`LANES`] periodic rows at once: `to.len() == 2 * from.len()`, each lane
/// `p0 · from[k0] + p1 · from[k1]` as in [`upsample`].
pub(crate) fn upsample_lanes(from: &[[f32; LANES]], to: &mut [[f32; LANES]]) {
    let half = from.len();
    if half == 0 {
        return;
    }
    for (i, out) in to.iter_mut().enumerate() {
        let (k0, k1) = upsample_sources(i, half);
        let (p0, p1) = upsample_taps(i);
        // Both sources are below `half`; `get` says so without a panic path.
        let (Some(a), Some(b)) = (from.get(k0), from.get(k1)) else {
            return;
        };
        for l in 0..LANES {
            out[l] = p0 * a[l] + p1 * b[l];
        }
    }
}
