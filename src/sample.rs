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
    /// The tile size.
    pub(crate) n: usize,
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
            n,
        }
    }

    /// The value of the stencil over `coeffs`, in the canonical order.
    #[inline]
    pub(crate) fn value(&self, coeffs: &[f32]) -> f32 {
        weighted_sum(coeffs, self.n, &self.offsets, &self.weights)
    }

    /// The gradient: one sum per axis with that axis's weights replaced by their derivatives.
    #[inline]
    pub(crate) fn gradient(&self, coeffs: &[f32]) -> [f32; D] {
        let mut grad = [0.0f32; D];
        for (axis, g) in grad.iter_mut().enumerate() {
            let mut w = self.weights;
            w[axis] = bspline::derivative_weights(self.t[axis]);
            *g = weighted_sum(coeffs, self.n, &self.offsets, &w);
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

/// The three taps of the coefficient row starting at `start`: the row is taken as one slice
/// of `n` values, so a single bounds check covers it, and the axis-0 offsets (the same for
/// all rows of a stencil, below `n`) are checked once, or seen in range when `n` is a power
/// of two.
#[inline(always)]
fn row(c: &[f32], start: usize, n: usize, off: &[usize; 3], w: &[f32; 3]) -> f32 {
    let r = &c[start..start + n];
    let mask = if n.is_power_of_two() {
        n - 1
    } else {
        usize::MAX
    };
    w[0] * r[off[0] & mask] + w[1] * r[off[1] & mask] + w[2] * r[off[2] & mask]
}

#[inline(always)]
fn plane(c: &[f32], base: usize, n: usize, off: &[[usize; 3]], w: &[[f32; 3]]) -> f32 {
    let (o, wa) = (&off[1], &w[1]);
    wa[0] * row(c, base + o[0], n, &off[0], &w[0])
        + wa[1] * row(c, base + o[1], n, &off[0], &w[0])
        + wa[2] * row(c, base + o[2], n, &off[0], &w[0])
}

#[inline(always)]
fn volume(c: &[f32], base: usize, n: usize, off: &[[usize; 3]], w: &[[f32; 3]]) -> f32 {
    let (o, wa) = (&off[2], &w[2]);
    wa[0] * plane(c, base + o[0], n, off, w)
        + wa[1] * plane(c, base + o[1], n, off, w)
        + wa[2] * plane(c, base + o[2], n, off, w)
}

#[inline(always)]
fn hypervolume(c: &[f32], n: usize, off: &[[usize; 3]], w: &[[f32; 3]]) -> f32 {
    let (o, wa) = (&off[3], &w[3]);
    wa[0] * volume(c, o[0], n, off, w)
        + wa[1] * volume(c, o[1], n, off, w)
        + wa[2] * volume(c, o[2], n, off, w)
}

/// `Σ Π_axis w[axis][j_axis] · c[Σ offsets[axis][j_axis]]`, nested with axis 0 innermost:
/// `((w0·a + w1·b) + w2·c)` at every level. `offsets[0]` are indices within a row of `n`
/// (below `n`), the others multiples of the axis stride.
#[inline(always)]
pub(crate) fn weighted_sum<const D: usize>(
    c: &[f32],
    n: usize,
    offsets: &[[usize; 3]; D],
    w: &[[f32; 3]; D],
) -> f32 {
    match D {
        1 => row(c, 0, n, &offsets[0], &w[0]),
        2 => plane(c, 0, n, offsets, w),
        3 => volume(c, 0, n, offsets, w),
        _ => hypervolume(c, n, offsets, w),
    }
}
