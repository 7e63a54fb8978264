//! Plain evaluation of a tile, any dimension: Cook & DeRose 2005, appendix 1 (`WNoise`).
//!
//! A point's value is the tensor-product quadratic B-spline through the tile's coefficients.
//! The 3^D-term sum is evaluated axis by axis, innermost along axis 0: three taps per row, then
//! each level weights the three sums below it. That order is the definition of the value (it is
//! what every fast path must reproduce bit for bit).

use crate::bspline;
use crate::coord::lattice;

/// The per-axis part of a plain evaluation: for each axis the three coefficient offsets
/// (already multiplied by that axis's stride `N^axis`) and their weights.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stencil<const D: usize> {
    pub(crate) offsets: [[usize; 3]; D],
    pub(crate) weights: [[f32; 3]; D],
    /// The `t` of each axis, kept for gradients.
    pub(crate) t: [f32; D],
}

impl<const D: usize> Stencil<D> {
    /// The stencil of a point already reduced into `[0, N)^D`.
    #[inline]
    pub(crate) fn at(reduced: [f64; D], n: usize) -> Self {
        let mut offsets = [[0usize; 3]; D];
        let mut weights = [[0.0f32; 3]; D];
        let mut t = [0.0f32; D];
        let mut stride = 1usize;
        for axis in 0..D {
            let (mid, ta) = lattice(reduced[axis]);
            offsets[axis] = wrapped_neighbours(mid, n).map(|i| i * stride);
            weights[axis] = bspline::weights(ta);
            t[axis] = ta;
            stride *= n;
        }
        Stencil {
            offsets,
            weights,
            t,
        }
    }

    /// The value of the stencil over `coeffs`, in the canonical order.
    #[inline]
    pub(crate) fn value(&self, coeffs: &[f32]) -> f32 {
        weighted_sum(coeffs, &self.offsets, &self.weights)
    }

    /// [`value`](Self::value) over a tile of exactly `coeffs.len() == mask + 1` coefficients
    /// when that is a power of two (`mask = usize::MAX` otherwise): every index is already
    /// below the length, and masking it lets the compiler see that and drop the 3^D bounds
    /// checks. Same terms, same order, same bits.
    #[inline]
    pub(crate) fn value_masked(&self, coeffs: &[f32], mask: usize) -> f32 {
        weighted_sum_masked(coeffs, &self.offsets, &self.weights, mask)
    }

    /// The gradient: one sum per axis with that axis's weights replaced by their derivatives.
    #[inline]
    pub(crate) fn gradient(&self, coeffs: &[f32]) -> [f32; D] {
        let mut grad = [0.0f32; D];
        for (axis, g) in grad.iter_mut().enumerate() {
            let mut w = self.weights;
            w[axis] = bspline::derivative_weights(self.t[axis]);
            *g = weighted_sum(coeffs, &self.offsets, &w);
        }
        grad
    }
}

/// `mid - 1`, `mid`, `mid + 1` modulo `n`, for `mid` in `0..=n`.
#[inline]
pub(crate) fn wrapped_neighbours(mid: usize, n: usize) -> [usize; 3] {
    let m = if mid >= n { mid - n } else { mid };
    let lo = if m == 0 { n - 1 } else { m - 1 };
    let hi = if m + 1 == n { 0 } else { m + 1 };
    [lo, m, hi]
}

#[inline(always)]
fn row(c: &[f32], base: usize, off: &[usize; 3], w: &[f32; 3], mask: usize) -> f32 {
    w[0] * c[(base + off[0]) & mask]
        + w[1] * c[(base + off[1]) & mask]
        + w[2] * c[(base + off[2]) & mask]
}

#[inline(always)]
fn plane(c: &[f32], base: usize, off: &[[usize; 3]], w: &[[f32; 3]], mask: usize) -> f32 {
    let (o, wa) = (&off[1], &w[1]);
    wa[0] * row(c, base + o[0], &off[0], &w[0], mask)
        + wa[1] * row(c, base + o[1], &off[0], &w[0], mask)
        + wa[2] * row(c, base + o[2], &off[0], &w[0], mask)
}

#[inline(always)]
fn volume(c: &[f32], base: usize, off: &[[usize; 3]], w: &[[f32; 3]], mask: usize) -> f32 {
    let (o, wa) = (&off[2], &w[2]);
    wa[0] * plane(c, base + o[0], off, w, mask)
        + wa[1] * plane(c, base + o[1], off, w, mask)
        + wa[2] * plane(c, base + o[2], off, w, mask)
}

#[inline(always)]
fn hypervolume(c: &[f32], off: &[[usize; 3]], w: &[[f32; 3]], mask: usize) -> f32 {
    let (o, wa) = (&off[3], &w[3]);
    wa[0] * volume(c, o[0], off, w, mask)
        + wa[1] * volume(c, o[1], off, w, mask)
        + wa[2] * volume(c, o[2], off, w, mask)
}

/// `Σ Π_axis w[axis][j_axis] · c[Σ offsets[axis][j_axis]]`, nested with axis 0 innermost:
/// `((w0·a + w1·b) + w2·c)` at every level.
#[inline]
pub(crate) fn weighted_sum<const D: usize>(
    c: &[f32],
    offsets: &[[usize; 3]; D],
    w: &[[f32; 3]; D],
) -> f32 {
    weighted_sum_masked(c, offsets, w, usize::MAX)
}

/// [`weighted_sum`] with every index masked by `mask` (a no-op for indices below the length
/// when `c.len() == mask + 1`; see [`Stencil::value_masked`]).
#[inline(always)]
pub(crate) fn weighted_sum_masked<const D: usize>(
    c: &[f32],
    offsets: &[[usize; 3]; D],
    w: &[[f32; 3]; D],
    mask: usize,
) -> f32 {
    match D {
        1 => row(c, 0, &offsets[0], &w[0], mask),
        2 => plane(c, 0, offsets, w, mask),
        3 => volume(c, 0, offsets, w, mask),
        _ => hypervolume(c, offsets, w, mask),
    }
}
