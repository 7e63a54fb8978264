//! The gradient fills over points in the lanes of [`sample_points`](super::sample_points) and
//! [`multiband_points`](super::multiband_points): `D + 1` floats per point, the value then the
//! gradient, with the bits of the per-point calls.

use super::{band_splits, lane_coordinates, lane_indices, lane_sum, LaneSplits, Lanes, LANES};
use crate::bands::{FootprintBands, ShownBands};
use crate::bspline;
use crate::coord::Coord;
use crate::eval::{Eval, PerPoint};
use crate::fill::footprint;
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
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
        Eval::FootprintGradient {
            footprint: PerPoint::All(footprint),
            bands,
            normal: None,
        } => footprint_points_with_gradient::<T, N, D, K>(
            tile.coefficients_exact(),
            footprint,
            bands,
            points,
            out,
            |sum, grad| tile.finish_gradient(sum, grad),
            |p| tile.multiband_footprint_with_gradient(p, footprint, bands),
        ),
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
    gradient_chunks(
        points,
        out,
        each,
        |p| band_gradient_sums::<N, D, K, T::Float>(c, shown, &lane_coordinates(p)?),
        finish,
    );
    true
}

/// `D + 1` floats per point of `points` into `out` (the value then the gradient): for each
/// whole chunk of [`LANES`] points the sums `chunk` gives, made floats by `finish` lane by lane,
/// or, where it returns `None` (a lane that cannot vouch for its bits), `each` for every point
/// of that chunk, as for the rest of the slice.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn gradient_chunks<T: Coord, const D: usize>(
    points: &[[T; D]],
    out: &mut [f32],
    each: impl Fn([T; D]) -> (f32, [f32; D]),
    mut chunk: impl FnMut(&[[T; D]; LANES]) -> Option<(Lanes<T::Float>, [Lanes<T::Float>; D])>,
    finish: impl Fn(T::Float, [T::Float; D]) -> (f32, [f32; D]),
) {
    let (point_chunks, point_rest) = points.as_chunks::<LANES>();
    let (out_chunks, out_rest) = split_out::<D>(out, point_chunks.len());
    for (p, o) in point_chunks
        .iter()
        .zip(out_chunks.chunks_exact_mut(LANES * (D + 1)))
    {
        match chunk(p) {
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
}

/// The band value and gradient sums of the shown bands `shown` at the finite points `x` (per
/// axis and lane), in band order, as `gradient_sum` forms them, or `None` where a band point is
/// beyond the range of the band lanes: a chunk of [`multiband_points_with_gradient`], or the
/// probes of a footprint.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn band_gradient_sums<const N: usize, const D: usize, const K: usize, F: Real>(
    c: &[f32],
    shown: &ShownBands<D, K, F>,
    x: &[Lanes<F>; D],
) -> Option<(Lanes<F>, [Lanes<F>; D])> {
    // The tile's length again: the callers' closures that take this are not always inlined
    // into the function that checked it, and the taps' indices are in range only for it.
    let c = c.get(..N.pow(D as u32))?;
    let mut sum = [F::ZERO; LANES];
    let mut grad = [[F::ZERO; LANES]; D];
    for l in 0..shown.count.min(K) {
        let splits = band_splits::<N, D, K, F>(x, shown, l)?;
        let (values, gradients) = if lane_indices::<N, D>() {
            splits.lane_values_with_gradient::<N>(c)
        } else {
            splits.values_with_gradient::<N>(c)
        };
        // As `gradient_sum` takes each band: the value term, then `w · 2^e` times each
        // component of the band's gradient.
        let weight = F::from_f32(shown.weights[l]);
        let scale = weight.scale(shown.exponents[l]);
        for (s, &v) in sum.iter_mut().zip(&values) {
            *s += weight * F::from_f32(v);
        }
        for (acc, g) in grad.iter_mut().zip(&gradients) {
            for (a, &ga) in acc.iter_mut().zip(g) {
                *a += scale * F::from_f32(ga);
            }
        }
    }
    Some((sum, grad))
}

/// The footprint values and gradients of `points` into `out` (`D + 1` floats per point, as
/// [`sample_points_with_gradient`]) for one footprint and bands decorrelated by offsets (else
/// `false`, nothing written), with the bits of the per-point `multiband_footprint_with_gradient`:
/// the probes and each group's shown bands once for the batch, as the footprint fill finds them
/// (`fill::footprint`), the probe points of a chunk placed lane-wise and their band sums and
/// gradients taken as [`multiband_points_with_gradient`] takes a point's, the means formed
/// component by component in the order of `Probes::mean`, then `finish(sum, grad)`. An isotropic
/// footprint is the multiband gradient fill at its width; a chunk with a coordinate or a probe
/// that is not finite or beyond the band lanes takes `each` for every point of it, as does the
/// rest of the slice. Out of line, as `multiband_points`.
#[inline(never)]
#[allow(clippy::type_complexity)]
pub(crate) fn footprint_points_with_gradient<
    T: Coord,
    const N: usize,
    const D: usize,
    const K: usize,
>(
    coeffs: &[f32],
    footprint: &Footprint<D>,
    bands: &FootprintBands<K>,
    points: &[[T; D]],
    out: &mut [f32],
    finish: impl Fn(T::Float, [T::Float; D]) -> (f32, [f32; D]),
    each: impl Fn([T; D]) -> (f32, [f32; D]),
) -> bool {
    // The five components of a mean below hold the gradients of tiles of up to four dimensions.
    if D > 4 {
        return false;
    }
    let Some(probes) = Probes::<D, T::Float>::of(footprint, bands) else {
        let log2_width = footprint.log2_width_in::<T::Float>();
        return multiband_points_with_gradient::<T, N, D, K>(
            coeffs, bands, log2_width, points, out, finish, each,
        );
    };
    let Some(groups) = footprint::groups::<N, D, K, T::Float>(&probes, bands) else {
        return false;
    };
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return true;
    };
    gradient_chunks(
        points,
        out,
        each,
        |p| {
            let x = lane_coordinates(p)?;
            // The value and up to four gradient components as five, as the per-point mean takes
            // them (tiles have one to four dimensions).
            let m =
                footprint::probe_means::<D, K, 5, T::Float>(&probes, &groups, &x, |shown, q| {
                    let (sum, grad) = band_gradient_sums::<N, D, K, T::Float>(c, shown, q)?;
                    let mut m = [[<T::Float as Real>::ZERO; LANES]; 5];
                    m[0] = sum;
                    for (m, g) in m[1..].iter_mut().zip(grad) {
                        *m = g;
                    }
                    Some(m)
                })?;
            let mut grad = [[<T::Float as Real>::ZERO; LANES]; D];
            for (g, m) in grad.iter_mut().zip(&m[1..]) {
                *g = *m;
            }
            Some((m[0], grad))
        },
        finish,
    );
    true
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
