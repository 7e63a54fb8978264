//! Downsample and upsample filters of Cook & DeRose 2005, appendix 1 (`Downsample`,
//! `Upsample`), with the corrected half-open tap loop.
//!
//! A row holds `n` values spaced `stride` apart; indices wrap modulo the row length, so every
//! row is periodic. The public functions validate their arguments and answer with an
//! [`Error`] instead of panicking or indexing out of bounds; the `*_row` kernels used by tile
//! generation work on contiguous rows whose sizes the caller already guarantees.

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
    if n == 0 || n % 2 != 0 {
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
    if i % 2 == 0 {
        (REFINEMENT_COEFFS[2], REFINEMENT_COEFFS[0])
    } else {
        (REFINEMENT_COEFFS[3], REFINEMENT_COEFFS[1])
    }
}

/// Rows filtered together by [`downsample_lanes`] and [`upsample_lanes`].
pub(crate) const LANES: usize = 8;

/// Downsample [`LANES`] periodic rows at once: element `j` of row `l` is `from[j][l]`, and
/// `to.len() == from.len() / 2`. Each lane is exactly [`downsample_tap_sum`] of its row (the
/// same taps in the same order, from `0.0`); only the rows run side by side, which
/// vectorises and reads memory in whole cache lines when the rows are strided columns.
pub(crate) fn downsample_lanes(taps: &[f32], from: &[[f32; LANES]], to: &mut [[f32; LANES]]) {
    let n = from.len();
    let r = taps.len() / 2;
    for (i, out) in to.iter_mut().enumerate() {
        let mut sum = [0.0f32; LANES];
        let mut k = (2 * i as isize - r as isize).rem_euclid(n as isize) as usize;
        for &a in taps {
            let x = &from[k];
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
    for (i, out) in to.iter_mut().enumerate() {
        let (k0, k1) = upsample_sources(i, half);
        let (p0, p1) = upsample_taps(i);
        let (a, b) = (&from[k0], &from[k1]);
        for l in 0..LANES {
            out[l] = p0 * a[l] + p1 * b[l];
        }
    }
}
