//! The gradient fills over points in the lanes of [`sample_points`](super::sample_points) and
//! [`multiband_points`](super::multiband_points): `D + 1` floats per point, the value then the
//! gradient, with the bits of the per-point calls.

use super::{band_splits, lane_coordinates, lane_indices, lane_sum, LaneSplits, Lanes, LANES};
use crate::bands::{FootprintBands, ShownBands};
use crate::bspline;
use crate::coord::Coord;
use crate::eval::Eval;
use crate::float::Real;
use crate::gradient::write_point;
use crate::sample::sample_point_with_gradient;
use crate::Tile;

/// [`Eval::PlainGradient`] and [`Eval::MultibandGradient`] (offsets) at every point of
/// `points` into `out` (`D + 1` floats per point, checked by the caller) in the lanes, or
/// `false` (nothing written) for the modes and bands that take the per-point path.
#[inline(always)]
pub(crate) fn gradient_points<
    S: AsRef<[f32]>,
    T: Coord,
    const N: usize,
    const D: usize,
    const K: usize,
>(
    tile: &Tile<S, N, D>,
    eval: &Eval<'_, D, K>,
    points: &[[T; D]],
    out: &mut [f32],
) -> bool {
    match eval {
        Eval::PlainGradient => {
            sample_points_with_gradient::<T, N, D>(tile.coefficients_exact(), points, out);
            true
        }
        Eval::MultibandGradient { bands, log2_width } => {
            multiband_points_with_gradient::<T, N, D, K>(
                tile.coefficients_exact(),
                bands,
                *log2_width,
                points,
                out,
                |sum, grad| tile.finish_gradient(sum, grad),
                |p| tile.multiband_with_gradient(p, bands, *log2_width),
            )
        }
        _ => false,
    }
}

/// `sample_with_gradient` at every point of `points`, into `out` (`D + 1` floats per point, the
/// value then the gradient; `out.len() == points.len() * (D + 1)`, checked by the caller), with
/// the bits of the per-point [`sample_point_with_gradient`]: the lanes of [`sample_points`](super::sample_points),
/// whose stencil weights are replaced by their derivatives one axis at a time, as
/// `gradient_exact` replaces them, over the same offsets. Out of line, so that the fills of the
/// other modes keep their stack frames.
#[inline(never)]
pub(crate) fn sample_points_with_gradient<T: Coord, const N: usize, const D: usize>(
    coeffs: &[f32],
    points: &[[T; D]],
    out: &mut [f32],
) {
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return;
    };
    let (point_chunks, point_rest) = points.as_chunks::<LANES>();
    let (out_chunks, out_rest) = split_out::<D>(out, point_chunks.len());
    for (p, o) in point_chunks
        .iter()
        .zip(out_chunks.chunks_exact_mut(LANES * (D + 1)))
    {
        match LaneSplits::<D>::of::<T, N>(p) {
            Some(splits) => {
                let (value, grad) = if lane_indices::<N, D>() {
                    splits.lane_values_with_gradient::<N>(c)
                } else {
                    splits.values_with_gradient::<N>(c)
                };
                write_lanes(o, &value, &grad);
            }
            None => {
                for (q, o) in p.iter().zip(o.chunks_exact_mut(D + 1)) {
                    let (v, g) = sample_point_with_gradient::<T, N, D>(c, *q);
                    write_point(o, v, &g);
                }
            }
        }
    }
    for (q, o) in point_rest.iter().zip(out_rest.chunks_exact_mut(D + 1)) {
        let (v, g) = sample_point_with_gradient::<T, N, D>(c, *q);
        write_point(o, v, &g);
    }
}

/// The multiband values and gradients of `points` into `out` (`D + 1` floats per point, as
/// [`sample_points_with_gradient`]), with the bits of the per-point `gradient_sum`: per band,
/// in band order, `sum += w · v` and `grad += w·2^e · g` lane by lane, then `finish(sum, grad)`
/// (the normalisation and saturation of `multiband_with_gradient`). The shown bands and their
/// offsets are found once, the band points of a chunk reduced lane-wise as in
/// [`multiband_points`](super::multiband_points), and `false` (nothing written) unless the bands are decorrelated by
/// offsets; a chunk with a coordinate that is not finite or beyond the band lanes takes `each`
/// for every point of it, as does the rest of the slice. Out of line, as `multiband_points`.
#[inline(never)]
#[allow(clippy::type_complexity)]
pub(crate) fn multiband_points_with_gradient<
    T: Coord,
    const N: usize,
    const D: usize,
    const K: usize,
>(
    coeffs: &[f32],
    bands: &FootprintBands<K>,
    log2_width: f32,
    points: &[[T; D]],
    out: &mut [f32],
    finish: impl Fn(T::Float, [T::Float; D]) -> (f32, [f32; D]),
    each: impl Fn([T; D]) -> (f32, [f32; D]),
) -> bool {
    let Some(shown) = ShownBands::<D, K, T::Float>::of::<N>(log2_width, bands) else {
        return false;
    };
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return true;
    };
    let shown = &shown;
    let (point_chunks, point_rest) = points.as_chunks::<LANES>();
    let (out_chunks, out_rest) = split_out::<D>(out, point_chunks.len());
    for (p, o) in point_chunks
        .iter()
        .zip(out_chunks.chunks_exact_mut(LANES * (D + 1)))
    {
        match multiband_gradient_chunk::<T, N, D, K>(c, shown, p) {
            Some((sum, grad)) => {
                for (l, o) in o.chunks_exact_mut(D + 1).enumerate().take(LANES) {
                    let mut g = [<T::Float as Real>::ZERO; D];
                    for (g, axis) in g.iter_mut().zip(&grad) {
                        *g = axis.get(l).copied().unwrap_or(<T::Float as Real>::ZERO);
                    }
                    let s = sum.get(l).copied().unwrap_or(<T::Float as Real>::ZERO);
                    let (v, g) = finish(s, g);
                    write_point(o, v, &g);
                }
            }
            None => {
                for (q, o) in p.iter().zip(o.chunks_exact_mut(D + 1)) {
                    let (v, g) = each(*q);
                    write_point(o, v, &g);
                }
            }
        }
    }
    for (q, o) in point_rest.iter().zip(out_rest.chunks_exact_mut(D + 1)) {
        let (v, g) = each(*q);
        write_point(o, v, &g);
    }
    true
}

/// The band value and gradient sums of one chunk of [`multiband_points_with_gradient`], or
/// `None` where a lane cannot vouch for its bits.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn multiband_gradient_chunk<T: Coord, const N: usize, const D: usize, const K: usize>(
    c: &[f32],
    shown: &ShownBands<D, K, T::Float>,
    p: &[[T; D]; LANES],
) -> Option<(Lanes<T::Float>, [Lanes<T::Float>; D])> {
    let x = lane_coordinates(p)?;
    let zero = <T::Float as Real>::ZERO;
    let mut sum = [zero; LANES];
    let mut grad = [[zero; LANES]; D];
    for l in 0..shown.count.min(K) {
        let splits = band_splits::<N, D, K, T::Float>(&x, shown, l)?;
        let (values, gradients) = if lane_indices::<N, D>() {
            splits.lane_values_with_gradient::<N>(c)
        } else {
            splits.values_with_gradient::<N>(c)
        };
        // As `gradient_sum` takes each band: the value term, then `w · 2^e` times each
        // component of the band's gradient.
        let weight = <T::Float as Real>::from_f32(shown.weights[l]);
        let scale = weight.scale(shown.exponents[l]);
        for (s, &v) in sum.iter_mut().zip(&values) {
            *s += weight * <T::Float as Real>::from_f32(v);
        }
        for (acc, g) in grad.iter_mut().zip(&gradients) {
            for (a, &ga) in acc.iter_mut().zip(g) {
                *a += scale * <T::Float as Real>::from_f32(ga);
            }
        }
    }
    Some((sum, grad))
}

/// `out` split after the floats of `chunks` chunks of [`LANES`] points of `D + 1` floats (all of
/// it if it is shorter).
#[inline(always)]
fn split_out<const D: usize>(out: &mut [f32], chunks: usize) -> (&mut [f32], &mut [f32]) {
    let at = chunks.saturating_mul(LANES * (D + 1)).min(out.len());
    out.split_at_mut(at)
}

/// The values and gradients of a chunk's lanes into its `LANES · (D + 1)` floats, point after
/// point.
#[inline(always)]
fn write_lanes<const D: usize>(out: &mut [f32], value: &Lanes<f32>, grad: &[Lanes<f32>; D]) {
    for (l, o) in out.chunks_exact_mut(D + 1).enumerate().take(LANES) {
        if let Some((first, rest)) = o.split_first_mut() {
            *first = value.get(l).copied().unwrap_or(0.0);
            for (o, g) in rest.iter_mut().zip(grad) {
                *o = g.get(l).copied().unwrap_or(0.0);
            }
        }
    }
}

impl<const D: usize> LaneSplits<D> {
    /// The values and gradients of the lanes, lane-wise: [`lane_values`](Self::lane_values)'
    /// sum, and one per axis over the same offsets with that axis' weights replaced by their
    /// derivatives, as [`gradient_exact`](crate::sample::Stencil::gradient_exact) takes them
    /// (the `D + 1` sums share each tap's load): each lane's operations are those of
    /// `value_exact` and `gradient_exact`, so the value and the gradient have their bits.
    #[inline(always)]
    fn lane_values_with_gradient<const N: usize>(
        &self,
        c: &[f32],
    ) -> (Lanes<f32>, [Lanes<f32>; D]) {
        // `D + 1` weight sets, as a constant per dimension (tiles have 1 to 4).
        match D {
            1 => self.lane_gradient_sums::<N, 2>(c),
            2 => self.lane_gradient_sums::<N, 3>(c),
            3 => self.lane_gradient_sums::<N, 4>(c),
            _ => self.lane_gradient_sums::<N, 5>(c),
        }
    }

    /// [`lane_values_with_gradient`](Self::lane_values_with_gradient) with `M = D + 1` weight
    /// sets: the value's, then axis `a`'s derivative in set `a + 1`.
    #[inline(always)]
    fn lane_gradient_sums<const N: usize, const M: usize>(
        &self,
        c: &[f32],
    ) -> (Lanes<f32>, [Lanes<f32>; D]) {
        let (off, w) = self.lane_stencil::<N>();
        let mut sets = [w; M];
        for (axis, t) in self.t.iter().enumerate() {
            if let Some(wa) = sets.get_mut(axis + 1).and_then(|set| set.get_mut(axis)) {
                for l in 0..LANES {
                    let [d0, d1, d2] = bspline::derivative_weights(t[l]);
                    (wa[0][l], wa[1][l], wa[2][l]) = (d0, d1, d2);
                }
            }
        }
        let sums = lane_sum::<N, D, M>(c, &off, &sets);
        let mut grad = [[0.0f32; LANES]; D];
        for (g, sum) in grad.iter_mut().zip(sums.iter().skip(1)) {
            *g = *sum;
        }
        (sums[0], grad)
    }

    /// The values and gradients of the lanes, one stencil per lane (the same bits as
    /// [`lane_values_with_gradient`](Self::lane_values_with_gradient)).
    #[inline(always)]
    fn values_with_gradient<const N: usize>(&self, c: &[f32]) -> (Lanes<f32>, [Lanes<f32>; D]) {
        let mut value = [0.0f32; LANES];
        let mut grad = [[0.0f32; LANES]; D];
        for (l, v) in value.iter_mut().enumerate() {
            let stencil = self.stencil::<N>(l);
            *v = stencil.value_exact::<N>(c);
            for (g, x) in grad.iter_mut().zip(stencil.gradient_exact::<N>(c)) {
                g[l] = x;
            }
        }
        (value, grad)
    }
}
