//! Batched evaluation of arbitrary points: `Tile::sample` for a slice of points, several at a
//! time.
//!
//! Points are taken [`LANES`] at a time and every step of the per-point kernel is written over
//! arrays with one entry per point: the lattice split, the weights, the 3^D coefficient loads
//! (all issued before any is summed, so the cache misses of a large tile overlap) and the sums,
//! which the compiler turns into vector arithmetic. Each lane does exactly the operations of
//! [`sample_point`] in the same order, so every value has the bits of `sample`.

use crate::coord::Coord;
use crate::sample::sample_point;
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

/// The values of [`LANES`] points.
#[inline(always)]
fn lane_values<T: Coord, const N: usize, const D: usize>(
    c: &[f32],
    p: &[[T; D]; LANES],
) -> Lanes<f32> {
    let mut finite = [true; LANES];
    // offsets[axis][j][lane] and weights[axis][j][lane], as `Split::stencil` builds them.
    let mut offsets = [[[0usize; LANES]; 3]; D];
    let mut weights = [[[0.0f32; LANES]; 3]; D];
    let mut stride = 1usize;
    for axis in 0..D {
        let mut mid = [0usize; LANES];
        let mut t = [0.0f32; LANES];
        for l in 0..LANES {
            let x = p[l][axis];
            finite[l] &= x.finite();
            // A non-finite lane is split at 0 and its value dropped below.
            (mid[l], t[l]) = x.or_zero().split::<N>();
        }
        for l in 0..LANES {
            let [lo, m, hi] = neighbours::<N>(mid[l]);
            offsets[axis][0][l] = lo * stride;
            offsets[axis][1][l] = m * stride;
            offsets[axis][2][l] = hi * stride;
        }
        for l in 0..LANES {
            let w = bspline::weights(t[l]);
            for j in 0..3 {
                weights[axis][j][l] = w[j];
            }
        }
        stride *= N;
    }
    let sum = lane_sum::<N, D>(c, &offsets, &weights);
    let mut out = [0.0f32; LANES];
    for l in 0..LANES {
        out[l] = if finite[l] { sum[l] } else { 0.0 };
    }
    out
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
    let lo = if m == 0 { N - 1 } else { m - 1 };
    let hi = if m + 1 == N { 0 } else { m + 1 };
    [below(lo), m, below(hi)]
}

/// `a * x + b * y + c * z` lane by lane, as `((a x + b y) + c z)`.
#[inline(always)]
fn combine(w: &[Lanes<f32>; 3], v: [Lanes<f32>; 3]) -> Lanes<f32> {
    let mut out = [0.0f32; LANES];
    for l in 0..LANES {
        out[l] = w[0][l] * v[0][l] + w[1][l] * v[1][l] + w[2][l] * v[2][l];
    }
    out
}

/// The canonical 3^D sum (axis 0 innermost) of every lane; the coefficients of a row are
/// loaded for all lanes before they are combined.
#[inline(always)]
fn lane_sum<const N: usize, const D: usize>(
    c: &[f32],
    off: &[[Lanes<usize>; 3]; D],
    w: &[[Lanes<f32>; 3]; D],
) -> Lanes<f32> {
    let last = c.len() - 1;
    let load = |i: usize| {
        // The index is below N^D by construction; the mask or clamp lets the compiler see it.
        if N.is_power_of_two() {
            c[i & last]
        } else {
            c[i.min(last)]
        }
    };
    let row = |base: &Lanes<usize>| {
        let mut v = [[0.0f32; LANES]; 3];
        for (j, vj) in v.iter_mut().enumerate() {
            for l in 0..LANES {
                vj[l] = load(base[l] + off[0][j][l]);
            }
        }
        combine(&w[0], v)
    };
    let shifted = |base: &Lanes<usize>, o: &Lanes<usize>| {
        let mut s = [0usize; LANES];
        for l in 0..LANES {
            s[l] = base[l] + o[l];
        }
        s
    };
    let plane = |base: &Lanes<usize>| {
        let v = [0, 1, 2].map(|j| row(&shifted(base, &off[1][j])));
        combine(&w[1], v)
    };
    let volume = |base: &Lanes<usize>| {
        let v = [0, 1, 2].map(|j| plane(&shifted(base, &off[2][j])));
        combine(&w[2], v)
    };
    let zero = [0usize; LANES];
    match D {
        1 => row(&zero),
        2 => plane(&zero),
        3 => volume(&zero),
        _ => {
            let v = [0, 1, 2].map(|j| volume(&off[3][j]));
            combine(&w[3], v)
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
