//! Batched evaluation of arbitrary points: `Tile::sample` for a slice of points, several at a
//! time.
//!
//! Points are taken [`LANES`] at a time and every step of the per-point kernel is written over
//! arrays with one entry per point: the lattice split, the weights, the 3^D coefficient loads
//! (all issued before any is summed, so the cache misses of a large tile overlap) and the sums,
//! which the compiler turns into vector arithmetic. Each lane does exactly the operations of
//! [`sample_point`] in the same order, so every value has the bits of `sample`.

use crate::coord::{wrap_mid, Coord};
use crate::sample::{sample_point, tap};
use crate::{bspline, Error, Tile};

/// Points evaluated side by side.
const LANES: usize = 8;

/// One value per lane.
type Lanes<V> = [V; LANES];

/// `out[i] = sample(points[i])` over the `N^D` coefficients `coeffs`, for
/// `points.len() == out.len()` (checked by the caller).
pub(crate) fn sample_points<T: Coord, const N: usize, const D: usize>(
    coeffs: &[f32],
    points: &[[T; D]],
    out: &mut [f32],
) {
    let coeffs = &coeffs[..N.pow(D as u32)];
    let mut points_chunks = points.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES);
    for (p, o) in (&mut points_chunks).zip(&mut out_chunks) {
        let p: &[[T; D]; LANES] = p.try_into().expect("chunks of LANES points");
        let o: &mut [f32; LANES] = o.try_into().expect("chunks of LANES values");
        *o = lane_values::<T, N, D>(coeffs, p);
    }
    for (p, o) in points_chunks
        .remainder()
        .iter()
        .zip(out_chunks.into_remainder())
    {
        *o = sample_point::<T, N, D>(coeffs, *p);
    }
}

/// One axis of [`LANES`] stencils: the three neighbour indices (in `0..N`, not yet times the
/// axis stride) and their weights, per lane.
struct AxisLanes {
    index: [Lanes<usize>; 3],
    weight: [Lanes<f32>; 3],
}

/// The values of [`LANES`] points.
#[inline(always)]
fn lane_values<T: Coord, const N: usize, const D: usize>(
    c: &[f32],
    p: &[[T; D]; LANES],
) -> Lanes<f32> {
    let axes: [AxisLanes; D] = core::array::from_fn(|axis| axis_lanes::<T, N, D>(p, axis));
    let sum = lane_sum::<N, D>(c, &axes);
    let mut out = [0.0f32; LANES];
    for l in 0..LANES {
        // A non-finite lane was split at 0 and gives the 0.0 of `sample` instead.
        let finite = p[l].iter().all(|x| x.finite());
        out[l] = if finite { sum[l] } else { 0.0 };
    }
    out
}

/// The stencils of `axis` of the [`LANES`] points, as `Split::stencil` builds them.
#[inline(always)]
fn axis_lanes<T: Coord, const N: usize, const D: usize>(
    p: &[[T; D]; LANES],
    axis: usize,
) -> AxisLanes {
    let mut mid = [0usize; LANES];
    let mut t = [0.0f32; LANES];
    for l in 0..LANES {
        (mid[l], t[l]) = p[l][axis].or_zero().split::<N>();
    }
    let mut index = [[0usize; LANES]; 3];
    let mut weight = [[0.0f32; LANES]; 3];
    for l in 0..LANES {
        let n = neighbours::<N>(mid[l]);
        let w = bspline::weights(t[l]);
        for j in 0..3 {
            index[j][l] = n[j];
            weight[j][l] = w[j];
        }
    }
    AxisLanes { index, weight }
}

/// `mid - 1`, `mid`, `mid + 1` modulo `N` for `mid` in `0..N`, each visibly below `N`.
#[inline(always)]
fn neighbours<const N: usize>(mid: usize) -> [usize; 3] {
    let below = |i: usize| {
        if N.is_power_of_two() {
            i & (N - 1)
        } else {
            i.min(N - 1)
        }
    };
    let m = below(mid);
    [below(wrap_mid::<N>(m + N - 1)), m, below(wrap_mid::<N>(m + 1))]
}

/// `w0 * v0 + w1 * v1 + w2 * v2` lane by lane, as `((w0 v0 + w1 v1) + w2 v2)`.
#[inline(always)]
fn combine(w: &[Lanes<f32>; 3], v0: &Lanes<f32>, v1: &Lanes<f32>, v2: &Lanes<f32>) -> Lanes<f32> {
    let mut out = [0.0f32; LANES];
    for l in 0..LANES {
        out[l] = w[0][l] * v0[l] + w[1][l] * v1[l] + w[2][l] * v2[l];
    }
    out
}

/// `base + index * stride`, lane by lane.
#[inline(always)]
fn shifted(base: &Lanes<usize>, index: &Lanes<usize>, stride: usize) -> Lanes<usize> {
    let mut out = [0usize; LANES];
    for l in 0..LANES {
        out[l] = base[l] + index[l] * stride;
    }
    out
}

/// The three taps of the rows at `base` (one per lane), all loaded before they are combined.
#[inline(always)]
fn lane_row<const N: usize>(c: &[f32], base: &Lanes<usize>, a: &AxisLanes) -> Lanes<f32> {
    let mut v = [[0.0f32; LANES]; 3];
    for (vj, index) in v.iter_mut().zip(&a.index) {
        for l in 0..LANES {
            vj[l] = tap::<N>(c, base[l] + index[l]);
        }
    }
    combine(&a.weight, &v[0], &v[1], &v[2])
}

#[inline(always)]
fn lane_plane<const N: usize>(c: &[f32], base: &Lanes<usize>, axes: &[AxisLanes]) -> Lanes<f32> {
    let a = &axes[1];
    let r0 = lane_row::<N>(c, &shifted(base, &a.index[0], N), &axes[0]);
    let r1 = lane_row::<N>(c, &shifted(base, &a.index[1], N), &axes[0]);
    let r2 = lane_row::<N>(c, &shifted(base, &a.index[2], N), &axes[0]);
    combine(&a.weight, &r0, &r1, &r2)
}

#[inline(always)]
fn lane_volume<const N: usize>(c: &[f32], base: &Lanes<usize>, axes: &[AxisLanes]) -> Lanes<f32> {
    let a = &axes[2];
    let s = N * N;
    let p0 = lane_plane::<N>(c, &shifted(base, &a.index[0], s), axes);
    let p1 = lane_plane::<N>(c, &shifted(base, &a.index[1], s), axes);
    let p2 = lane_plane::<N>(c, &shifted(base, &a.index[2], s), axes);
    combine(&a.weight, &p0, &p1, &p2)
}

/// The canonical 3^D sum (axis 0 innermost) of every lane.
#[inline(always)]
fn lane_sum<const N: usize, const D: usize>(c: &[f32], axes: &[AxisLanes; D]) -> Lanes<f32> {
    let zero = [0usize; LANES];
    match D {
        1 => lane_row::<N>(c, &zero, &axes[0]),
        2 => lane_plane::<N>(c, &zero, axes),
        3 => lane_volume::<N>(c, &zero, axes),
        _ => {
            let a = &axes[3];
            let s = N * N * N;
            let v0 = lane_volume::<N>(c, &shifted(&zero, &a.index[0], s), axes);
            let v1 = lane_volume::<N>(c, &shifted(&zero, &a.index[1], s), axes);
            let v2 = lane_volume::<N>(c, &shifted(&zero, &a.index[2], s), axes);
            combine(&a.weight, &v0, &v1, &v2)
        }
    }
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`sample`](Self::sample) at every point of `points`, into `out` (`out[i]` is the noise
    /// at `points[i]`, with the bits `sample` gives it).
    ///
    /// Points are evaluated several at a time, which hides much of the memory latency of a
    /// tile larger than the caches and lets the weights and sums run as vector arithmetic.
    ///
    /// # Errors
    /// [`Error::FillLength`] unless `out` holds exactly one value per point (`expected` is the
    /// number of points); `out` is untouched then.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 4)?;
    /// let points = [[0.5f32, 1.25, -3.0], [100.0, 7.5, 2.0], [f32::NAN, 0.0, 0.0]];
    /// let mut out = [0.0f32; 3];
    /// tile.sample_points(&points, &mut out)?;
    /// assert_eq!(out[1], tile.sample(points[1]));
    /// assert_eq!(out[2], 0.0);
    /// assert!(tile.sample_points(&points, &mut [0.0; 2]).is_err());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn sample_points<T: Coord>(&self, points: &[[T; D]], out: &mut [f32]) -> Result<(), Error> {
        if points.len() != out.len() {
            return Err(Error::FillLength {
                expected: points.len(),
                actual: out.len(),
            });
        }
        sample_points::<T, N, D>(self.coefficients_exact(), points, out);
        Ok(())
    }
}
