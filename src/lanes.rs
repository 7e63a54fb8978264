//! Batched evaluation of arbitrary points: `Tile::sample` for a slice of points, several at a
//! time.
//!
//! Points are taken [`LANES`] at a time. The lattice split of all of them comes first, written
//! over arrays with one entry per point so that it runs as vector arithmetic; then the weights,
//! offsets and the products and sums of the lanes' stencils are written lane-wise too
//! ([`LaneSplits::lane_values`]), level by level in the order of the per-point kernel, so that
//! they run as vector arithmetic as well; only the loads of the taps stay one per lane. The
//! points of a chunk are independent, so their coefficient loads overlap (which hides much of
//! the memory latency of a tile larger than the caches). Every lane does exactly the
//! operations of [`sample_point`] in the same order, so every value has the bits of `sample`.
//!
//! No fused multiply-add is ever formed (Rust does not contract a product and a sum, even where
//! FMA is enabled), so the bits do not depend on the target features of the build.

use crate::bands::{band_lanes, FootprintBands, ShownBands, ShownPoints};
use crate::bspline;
use crate::coord::{wrap_mid, Coord};
use crate::float::Real;
use crate::sample::{sample_point, tap, Split, Stencil};
use crate::{Error, Tile};

use crate::float::LANES;

/// One value per lane.
type Lanes<V> = [V; LANES];

/// `out[i] = sample(points[i])` over the `N^D` coefficients `coeffs`, for
/// `points.len() == out.len()` (checked by the caller).
pub(crate) fn sample_points<T: Coord, const N: usize, const D: usize>(
    coeffs: &[f32],
    points: &[[T; D]],
    out: &mut [f32],
) {
    // A shorter slice is not a tile's coefficients (the tile checks them): nothing to write.
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return;
    };
    let large = N.pow(D as u32) * 4 > LARGE_TILE_BYTES;
    let (point_chunks, point_rest) = points.as_chunks::<LANES>();
    let (out_chunks, out_rest) = out.as_chunks_mut::<LANES>();
    let mut chunks = point_chunks
        .iter()
        .zip(out_chunks)
        .map(|(p, o)| (p, o, LaneSplits::<D>::of::<T, N>(p)));
    // The splits of the next chunk are ready (and, for a large tile, its rows requested)
    // before the current chunk is summed, so the misses of one overlap the sums of the other.
    let mut next = chunks.next();
    while let Some((p, o, current)) = next {
        next = chunks.next();
        if let (true, Some((_, _, Some(splits)))) = (large, &next) {
            splits.touch::<N>(c);
        }
        *o = match current {
            Some(splits) if VECTOR_UNITS && lane_indices::<N, D>() => splits.lane_values::<N>(c),
            Some(splits) => splits.values::<N>(c),
            None => p.map(|q| sample_point::<T, N, D>(c, q)),
        };
    }
    for (p, o) in point_rest.iter().zip(out_rest) {
        *o = sample_point::<T, N, D>(c, *p);
    }
}

/// `out[i] = Σ weight_b · sample(band b's point of points[i])` over the bands `bands` shows at
/// `log2_width` (decorrelated by offsets; else `false`, nothing written), in band order and in
/// the points' precision, then `finish(sum)`: the multiband values of `points` (`finish`
/// normalises), with the bits of the per-point [`ShownPoints::value_sum`]. A chunk
/// with a coordinate that is not finite, or beyond the range of the band lanes (see
/// [`band_lanes`]), takes `each` for every point of it, as does the rest of the slice.
///
/// The shown bands and their offsets are found once for the batch; per chunk and band the band
/// points of the [`LANES`] points are reduced lane-wise, then their stencils are summed
/// lane-wise, as [`sample_points`] sums the points' own. Out of line, so that the fills of the
/// other modes keep their stack frames.
#[inline(never)]
pub(crate) fn multiband_points<T: Coord, const N: usize, const D: usize, const K: usize>(
    coeffs: &[f32],
    bands: &FootprintBands<K>,
    log2_width: f32,
    points: &[[T; D]],
    out: &mut [f32],
    finish: impl Fn(T::Float) -> f32,
    each: impl Fn([T; D]) -> f32,
) -> bool {
    let Some(shown) = ShownBands::<D, K, T::Float>::of::<N>(log2_width, bands) else {
        return false;
    };
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return true;
    };
    let shown = &shown;
    by_chunks(points, out, each, |p| {
        let x = lane_coordinates(p)?;
        Some(band_sums::<N, D, K, T::Float>(c, shown, &x)?.map(&finish))
    });
    true
}

/// `out[i]` for every point of `points`: `chunk` for each whole chunk of [`LANES`] points, or,
/// where it returns `None` (a lane that cannot vouch for its bits), `each` for every point of
/// that chunk, as for the rest of the slice.
#[inline(always)]
pub(crate) fn by_chunks<T: Coord, const D: usize>(
    points: &[[T; D]],
    out: &mut [f32],
    each: impl Fn([T; D]) -> f32,
    mut chunk: impl FnMut(&[[T; D]; LANES]) -> Option<Lanes<f32>>,
) {
    let (point_chunks, point_rest) = points.as_chunks::<LANES>();
    let (out_chunks, out_rest) = out.as_chunks_mut::<LANES>();
    for (p, o) in point_chunks.iter().zip(out_chunks) {
        *o = chunk(p).unwrap_or_else(|| p.map(&each));
    }
    for (p, o) in point_rest.iter().zip(out_rest) {
        *o = each(*p);
    }
}

/// The coordinates of a chunk of points in their precision, per axis and lane, or `None` if
/// one is not finite.
#[inline(always)]
pub(crate) fn lane_coordinates<T: Coord, const D: usize>(
    p: &[[T; D]; LANES],
) -> Option<[Lanes<T::Float>; D]> {
    let mut x = [[<T::Float as Real>::ZERO; LANES]; D];
    let mut finite = true;
    for (lane, q) in p.iter().enumerate() {
        for (x, c) in x.iter_mut().zip(q) {
            x[lane] = c.to_float();
            finite &= x[lane].is_finite();
        }
    }
    finite.then_some(x)
}

/// `Σ weight_b · sample(band b's point)` of the shown bands `shown` at the finite points `x`
/// (per axis and lane), in band order, or `None` where a band point is beyond the range of
/// the band lanes: the multiband sums of a chunk of [`multiband_points`], or of the probes of
/// a footprint.
#[inline(always)]
pub(crate) fn band_sums<const N: usize, const D: usize, const K: usize, F: Real>(
    c: &[f32],
    shown: &ShownBands<D, K, F>,
    x: &[Lanes<F>; D],
) -> Option<Lanes<F>> {
    let mut sum = [F::ZERO; LANES];
    for l in 0..shown.count.min(K) {
        let splits = band_splits::<N, D, K, F>(x, shown, l)?;
        let values = if lane_indices::<N, D>() {
            splits.lane_values::<N>(c)
        } else {
            splits.values::<N>(c)
        };
        let weight = F::from_f32(shown.weights[l]);
        for (s, &v) in sum.iter_mut().zip(&values) {
            *s += weight * F::from_f32(v);
        }
    }
    Some(sum)
}

/// The lattice splits of band `l`'s points of the chunk coordinates `x`, or `None` if a lane's
/// band point is beyond the range of the band lanes (see [`band_lanes`]).
#[inline(always)]
fn band_splits<const N: usize, const D: usize, const K: usize, F: Real>(
    x: &[Lanes<F>; D],
    shown: &ShownBands<D, K, F>,
    l: usize,
) -> Option<LaneSplits<D>> {
    let mut splits = LaneSplits::<D> {
        mid: [[0usize; LANES]; D],
        t: [[0.0f32; LANES]; D],
    };
    let mut near = true;
    for (axis, x) in crate::indexed(x.iter()) {
        let (w, w_near) = band_lanes::<N, LANES, _>(x, shown.exponents[l], shown.offsets[axis][l]);
        near &= w_near;
        // A band point is in [0, N), below 2^51: split_point is split_near there.
        for (lane, w) in w.iter().enumerate() {
            (splits.mid[axis][lane], splits.t[axis][lane]) = w.split_near::<N>();
        }
    }
    near.then_some(splits)
}

/// The targets with vector units for the lane-wise arithmetic, written once: `$yes` compiled
/// for them, `$no` for the others.
macro_rules! vector_units {
    ({ $($yes:item)* } else { $($no:item)* }) => {
        vector_units! {
            @ (any(
                target_arch = "x86",
                target_arch = "x86_64",
                target_arch = "aarch64",
                all(target_arch = "arm", target_feature = "neon"),
                all(target_arch = "wasm32", target_feature = "simd128"),
                target_arch = "powerpc64",
            ))
            { $($yes)* } { $($no)* }
        }
    };
    (@ $targets:tt { $($yes:item)* } { $($no:item)* }) => {
        $( #[cfg $targets] $yes )*
        $( #[cfg(not $targets)] $no )*
    };
}

vector_units! {
    {
        /// Whether the target has vector units for [`LaneSplits::lane_values`]'s lane-wise
        /// arithmetic. Without them (a Cortex-M, for example) the lane-wise arrays cost more
        /// than they save, and the lanes take the per-lane stencils, which give the same bits.
        pub(crate) const VECTOR_UNITS: bool = true;

        // The gradient fills over points (`gradients.rs` beside this file), compiled only for
        // these targets: elsewhere even calls behind `if VECTOR_UNITS` moved the code the
        // optimiser lays out for the other entry points (the Cortex-M4F firmware's instruction
        // counts).
        mod gradients;
        pub(crate) use gradients::gradient_points;
    } else {
        /// Whether the target has vector units (see the other targets' definition): no.
        pub(crate) const VECTOR_UNITS: bool = false;

        /// Where the targets have no vector units, the gradient fills over points take the
        /// per-point path (`false`: nothing written).
        #[inline(always)]
        pub(crate) fn gradient_points<
            S: AsRef<[f32]>,
            T: Coord,
            const N: usize,
            const D: usize,
            const K: usize,
        >(
            _tile: &Tile<S, N, D>,
            _eval: &crate::eval::Eval<'_, D, K>,
            _points: &[[T; D]],
            _out: &mut [f32],
        ) -> bool {
            false
        }
    }
}

/// Whether the coefficient indices of an `N^D` tile fit the `u32` lanes of
/// [`LaneSplits::lane_values`] (at most `2^31` coefficients: 8 GiB).
const fn lane_indices<const N: usize, const D: usize>() -> bool {
    match N.checked_pow(D as u32) {
        Some(count) => count <= 1 << 31,
        None => false,
    }
}

/// Tiles above this size (in bytes) miss the caches at random points.
const LARGE_TILE_BYTES: usize = 1 << 20;

/// The lattice split of [`LANES`] points, per axis and lane.
struct LaneSplits<const D: usize> {
    mid: [Lanes<usize>; D],
    t: [Lanes<f32>; D],
}

impl<const D: usize> LaneSplits<D> {
    /// The splits of `p`, branch-free and written lane-wise so that it runs as vector
    /// arithmetic, or `None` if a coordinate is NaN, infinite or too large for the branch-free
    /// split (rare: `sample` gives that chunk its values).
    #[inline(always)]
    fn of<T: Coord, const N: usize>(p: &[[T; D]; LANES]) -> Option<Self> {
        // One test of all the coordinates (no branch per coordinate).
        let mut near = true;
        for q in p {
            for x in q {
                near &= x.near();
            }
        }
        if !near {
            return None;
        }
        let mut mid = [[0usize; LANES]; D];
        let mut t = [[0.0f32; LANES]; D];
        for axis in 0..D {
            for l in 0..LANES {
                (mid[axis][l], t[axis][l]) = p[l][axis].split_near::<N>();
            }
        }
        Some(LaneSplits { mid, t })
    }

    /// The stencil of lane `l`.
    #[inline(always)]
    fn stencil<const N: usize>(&self, l: usize) -> Stencil<D> {
        let split = Split::<D> {
            mid: core::array::from_fn(|axis| self.mid[axis][l]),
            t: core::array::from_fn(|axis| self.t[axis][l]),
        };
        split.stencil::<N>()
    }

    /// Request the rows of every lane's stencil from memory (see [`touch_rows`]).
    #[inline(always)]
    fn touch<const N: usize>(&self, c: &[f32]) {
        let mut seen = 0u32;
        for l in 0..LANES {
            seen |= touch_rows::<N, D>(c, &self.stencil::<N>(l));
        }
        core::hint::black_box(seen);
    }

    /// The values of the lanes; their loads and sums are independent and overlap.
    #[inline(always)]
    fn values<const N: usize>(&self, c: &[f32]) -> Lanes<f32> {
        let mut out = [0.0f32; LANES];
        for (l, v) in out.iter_mut().enumerate() {
            *v = self.stencil::<N>(l).value_exact::<N>(c);
        }
        out
    }
}

impl<const D: usize> LaneSplits<D> {
    /// The values of the lanes with the arithmetic written lane-wise, so that it runs as
    /// vector arithmetic: the weights and offsets of every axis, then the products and sums of
    /// the stencil in `tile_sum`'s order, level by level. Each lane's operations are those of
    /// [`value_exact`](crate::sample::Stencil::value_exact) on the stencil
    /// [`Split::stencil`] builds, so each value has its bits; only the loads of the taps stay
    /// one per lane.
    ///
    /// For tiles of at most `2^31` coefficients (the indices are `u32` lanes).
    #[inline(always)]
    fn lane_values<const N: usize>(&self, c: &[f32]) -> Lanes<f32> {
        let (off, w) = self.lane_stencil::<N>();
        let [value] = lane_sum::<N, D, 1>(c, &off, &[w]);
        value
    }

    /// The offsets and weights of the lanes' stencils, lane-wise, as [`Split::stencil`] builds
    /// each lane's.
    #[inline(always)]
    fn lane_stencil<const N: usize>(&self) -> LaneStencil<D> {
        let mut off = [[[0u32; LANES]; 3]; D];
        let mut w = [[[0.0f32; LANES]; 3]; D];
        let mut stride = 1u32;
        for axis in 0..D {
            for l in 0..LANES {
                // As `Split::stencil` builds them; every index is below N, and N^D <= 2^31.
                let m = below::<N>(self.mid[axis][l]);
                let lo = below::<N>(wrap_mid::<N>(m + N - 1));
                let hi = below::<N>(wrap_mid::<N>(m + 1));
                off[axis][0][l] = (lo as u32).wrapping_mul(stride);
                off[axis][1][l] = (m as u32).wrapping_mul(stride);
                off[axis][2][l] = (hi as u32).wrapping_mul(stride);
                let [w0, w1, w2] = bspline::weights(self.t[axis][l]);
                (w[axis][0][l], w[axis][1][l], w[axis][2][l]) = (w0, w1, w2);
            }
            stride = stride.wrapping_mul(N as u32);
        }
        (off, w)
    }
}

/// The offsets (times the axis strides) and weights of [`LANES`] stencils, per axis, tap and
/// lane.
type LaneStencil<const D: usize> = ([[Lanes<u32>; 3]; D], [[Lanes<f32>; 3]; D]);

/// The lanes' sums `Σ Π_axis w[m][axis][j_axis] · c[Σ off[axis][j_axis]]` in `tile_sum`'s
/// order, level by level, for each of the `M` weight sets `w[m]` over the same offsets (each
/// tap is loaded once for all of them); for tiles of at most `2^31` coefficients.
#[inline(always)]
fn lane_sum<const N: usize, const D: usize, const M: usize>(
    c: &[f32],
    off: &[[Lanes<u32>; 3]; D],
    w: &[[[Lanes<f32>; 3]; D]; M],
) -> [Lanes<f32>; M] {
    match D {
        1 => lane_row::<N, D, M>(c, &[0; LANES], &off[0], w),
        2 => lane_plane::<N, D, M>(c, &[0; LANES], off, w),
        3 => lane_volume::<N, D, M>(c, &[0; LANES], off, w),
        _ => {
            // No closures (`array::from_fn`) here or below: a closure that is not inlined
            // is compiled without the caller's target features.
            let mut acc = lane_first(w, 3, &lane_volume::<N, D, M>(c, &off[3][0], off, w));
            lane_then(
                &mut acc,
                w,
                3,
                1,
                &lane_volume::<N, D, M>(c, &off[3][1], off, w),
            );
            lane_then(
                &mut acc,
                w,
                3,
                2,
                &lane_volume::<N, D, M>(c, &off[3][2], off, w),
            );
            acc
        }
    }
}

/// The middle index of a split kept visibly below `N` (a no-op on the splits' indices), as
/// `Split::stencil` keeps it.
#[inline(always)]
fn below<const N: usize>(i: usize) -> usize {
    if N.is_power_of_two() {
        i & (N - 1)
    } else {
        i.min(N - 1)
    }
}

/// `(w[0]·v[0] + w[1]·v[1]) + w[2]·v[2]` lane by lane: one level of the stencil's sum.
#[inline(always)]
fn lane_weighted(w: &[Lanes<f32>; 3], v: &[Lanes<f32>; 3]) -> Lanes<f32> {
    let mut sum = [0.0f32; LANES];
    for l in 0..LANES {
        sum[l] = w[0][l] * v[0][l] + w[1][l] * v[1][l] + w[2][l] * v[2][l];
    }
    sum
}

/// The first term of a level of the stencil's sum along `axis`, for each weight set:
/// `w[m][axis][0] · part[m]` lane by lane. With [`lane_then`] for the second and the third, the
/// level is `(w0·v0 + w1·v1) + w2·v2`, [`lane_weighted`]'s order, with one sum below it live at
/// a time.
#[inline(always)]
fn lane_first<const D: usize, const M: usize>(
    w: &[[[Lanes<f32>; 3]; D]; M],
    axis: usize,
    part: &[Lanes<f32>; M],
) -> [Lanes<f32>; M] {
    let mut acc = [[0.0f32; LANES]; M];
    for ((acc, w), part) in acc.iter_mut().zip(w).zip(part) {
        let w = &w[axis][0];
        for l in 0..LANES {
            acc[l] = w[l] * part[l];
        }
    }
    acc
}

/// `acc[m] + w[m][axis][j] · part[m]` lane by lane: term `j` of a level added (see
/// [`lane_first`]).
#[inline(always)]
fn lane_then<const D: usize, const M: usize>(
    acc: &mut [Lanes<f32>; M],
    w: &[[[Lanes<f32>; 3]; D]; M],
    axis: usize,
    j: usize,
    part: &[Lanes<f32>; M],
) {
    for ((acc, w), part) in acc.iter_mut().zip(w).zip(part) {
        let w = &w[axis][j];
        for l in 0..LANES {
            acc[l] += w[l] * part[l];
        }
    }
}

/// One level of the stencil's sum along `axis` for each weight set: [`lane_weighted`] of set
/// `m`'s weights of `axis` and the three sums `parts[j][m]` below.
#[inline(always)]
fn lane_level<const D: usize, const M: usize>(
    w: &[[[Lanes<f32>; 3]; D]; M],
    axis: usize,
    parts: &[[Lanes<f32>; M]; 3],
) -> [Lanes<f32>; M] {
    let mut sums = [[0.0f32; LANES]; M];
    let [p0, p1, p2] = parts;
    // Zipped rather than indexed by `m`: with overflow checks, an enumerated index is a
    // counter that the no-panic proof cannot bound.
    for ((((sum, w), v0), v1), v2) in sums.iter_mut().zip(w).zip(p0).zip(p1).zip(p2) {
        if let Some(w) = w.get(axis) {
            *sum = lane_weighted(w, &[*v0, *v1, *v2]);
        }
    }
    sums
}

/// `a + b` lane by lane (coefficient indices, below `2^31`).
#[inline(always)]
fn lane_add(a: &Lanes<u32>, b: &Lanes<u32>) -> Lanes<u32> {
    let mut sum = [0u32; LANES];
    for l in 0..LANES {
        sum[l] = a[l].wrapping_add(b[l]);
    }
    sum
}

/// The axis-0 sums of the rows starting at `base` (per lane): three taps each, loaded once
/// for the `M` weight sets.
#[inline(always)]
fn lane_row<const N: usize, const D: usize, const M: usize>(
    c: &[f32],
    base: &Lanes<u32>,
    off: &[Lanes<u32>; 3],
    w: &[[[Lanes<f32>; 3]; D]; M],
) -> [Lanes<f32>; M] {
    let mut taps = [[0.0f32; LANES]; 3];
    for (lane_taps, o) in taps.iter_mut().zip(off) {
        for l in 0..LANES {
            lane_taps[l] = tap::<N>(c, base[l].wrapping_add(o[l]) as usize);
        }
    }
    let mut sums = [[0.0f32; LANES]; M];
    for (sum, w) in sums.iter_mut().zip(w) {
        *sum = lane_weighted(&w[0], &taps);
    }
    sums
}

/// The sums over axes 0 and 1 from `base`.
#[inline(always)]
fn lane_plane<const N: usize, const D: usize, const M: usize>(
    c: &[f32],
    base: &Lanes<u32>,
    off: &[[Lanes<u32>; 3]; D],
    w: &[[[Lanes<f32>; 3]; D]; M],
) -> [Lanes<f32>; M] {
    let mut acc = lane_first(
        w,
        1,
        &lane_row::<N, D, M>(c, &lane_add(base, &off[1][0]), &off[0], w),
    );
    lane_then(
        &mut acc,
        w,
        1,
        1,
        &lane_row::<N, D, M>(c, &lane_add(base, &off[1][1]), &off[0], w),
    );
    lane_then(
        &mut acc,
        w,
        1,
        2,
        &lane_row::<N, D, M>(c, &lane_add(base, &off[1][2]), &off[0], w),
    );
    acc
}

/// The sums over axes 0, 1 and 2 from `base`.
#[inline(always)]
fn lane_volume<const N: usize, const D: usize, const M: usize>(
    c: &[f32],
    base: &Lanes<u32>,
    off: &[[Lanes<u32>; 3]; D],
    w: &[[[Lanes<f32>; 3]; D]; M],
) -> [Lanes<f32>; M] {
    let planes = [
        lane_plane::<N, D, M>(c, &lane_add(base, &off[2][0]), off, w),
        lane_plane::<N, D, M>(c, &lane_add(base, &off[2][1]), off, w),
        lane_plane::<N, D, M>(c, &lane_add(base, &off[2][2]), off, w),
    ];
    lane_level::<D, M>(w, 2, &planes)
}

/// Read both ends of every coefficient row a stencil uses (the OR of their bits, which the
/// caller keeps): the reads are independent of each other and of any sum, so the cache misses
/// of a whole chunk are in flight together while the previous chunk is summed (a sum waits
/// for its loads and keeps the out-of-order window from reaching the next point's rows). The
/// sums then find the rows in the cache. Only the time changes, not a value.
#[inline(always)]
fn touch_rows<const N: usize, const D: usize>(c: &[f32], s: &Stencil<D>) -> u32 {
    let mut seen = 0u32;
    for row in 0..3usize.pow(D as u32 - 1) {
        let mut base = 0;
        let mut digits = row;
        for axis in 1..D {
            base += s.offsets[axis][digits % 3];
            digits /= 3;
        }
        seen |= tap::<N>(c, base + s.offsets[0][0]).to_bits();
        seen |= tap::<N>(c, base + s.offsets[0][2]).to_bits();
    }
    seen
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`sample`](Self::sample) at every point of `points`, into `out` (`out[i]` is the noise
    /// at `points[i]`, with the bits `sample` gives it).
    ///
    /// Points are evaluated several at a time, which hides much of the memory latency of a
    /// tile larger than the caches and lets the weights and sums run as vector arithmetic.
    /// This is [`fill`](Self::fill) over the slice with [`Eval::plain`](crate::Eval::plain),
    /// which takes the same lanes; the other modes batch arbitrary points through `fill`.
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

impl<const D: usize, const K: usize, F: Real> ShownPoints<D, K, F> {
    /// `Σ weight_l · value_reduced(point_l)` over the lanes, in band order (the terms of
    /// `band_sum` for plain multiband noise): the lattice splits of all the bands are taken
    /// lane-wise first, then the stencils are summed, independent of each other.
    #[inline(always)]
    pub(crate) fn value_sum<const N: usize>(&self, c: &[f32]) -> F {
        // A reduced point is in [0, N), below 2^51: split_point is split_near there.
        let mut mid = [[0usize; K]; D];
        let mut t = [[0.0f32; K]; D];
        for axis in 0..D {
            for l in 0..self.count.min(K) {
                (mid[axis][l], t[axis][l]) = self.points[axis][l].split_near::<N>();
            }
        }
        let mut sum = F::ZERO;
        for (l, &weight) in self.weights.iter().enumerate().take(self.count) {
            let split = Split::<D> {
                mid: core::array::from_fn(|axis| mid[axis][l]),
                t: core::array::from_fn(|axis| t[axis][l]),
            };
            let value = split.stencil::<N>().value_exact::<N>(c);
            sum += F::from_f32(weight) * F::from_f32(value);
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use crate::bands::{band_coordinate, band_offset, Bands, FootprintBands, ShownPoints};
    use crate::coord::{exact_reciprocal, pow2, reduce, reduce_lane, reduce_scaled};
    use crate::float::Real;
    use crate::sample::{sample_point, value_reduced};

    extern crate std;
    use std::{vec, vec::Vec};

    /// xorshift64*.
    struct Bits(u64);

    impl Bits {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }

        /// Finite coordinates of every magnitude from 2^-1074 to 2^60 and either sign, and
        /// multiples of 1/2 and 1/256 (lattice points, tile boundaries) and their neighbours.
        fn coordinate(&mut self) -> f64 {
            let r = self.next();
            let sign = if r & 1 == 0 { 1.0 } else { -1.0 };
            match (r >> 1) % 4 {
                0 => {
                    let exponent = (r >> 8) % 1084; // 2^-1074 ..= 2^9 as raw exponents
                    sign * f64::from_bits(((r >> 20) & 0x000f_ffff_ffff_ffff) | exponent << 52)
                }
                1 => {
                    sign * ((r >> 11) as f64 / (1u64 << 53) as f64)
                        * 2f64.powi(((r >> 3) % 61) as i32)
                }
                2 => {
                    let k = ((r >> 16) % 100_000) as f64 / 256.0;
                    let steps = ((r >> 8) % 7) as i64 - 3;
                    f64::from_bits(((sign * k).to_bits() as i64 + steps) as u64)
                }
                _ => sign * f32::from_bits((r >> 32) as u32 & 0x7f7f_ffff) as f64 % 1e6,
            }
        }
    }

    /// Coordinates of every kind for the plain batches: those of [`Bits::coordinate`], lattice
    /// and half-lattice points, signed zeros, huge and non-finite values.
    fn point_coordinate(bits: &mut Bits) -> f64 {
        let r = bits.next();
        match r % 16 {
            0 => ((r >> 8) % 800) as f64 * 0.5 - 200.0,
            1 => [0.0, -0.0, f64::MIN_POSITIVE, -f64::MIN_POSITIVE][(r >> 8) as usize % 4],
            2 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -3e38][(r >> 8) as usize % 5],
            3 => ((r >> 11) as f64 / (1u64 << 53) as f64) * 200.0,
            _ => bits.coordinate(),
        }
    }

    /// A batch on one path: coefficients, points, output.
    type Run<T, const D: usize> = dyn FnMut(&[f32], &[[T; D]], &mut [f32]);

    /// The batched values on one of the vector paths (`run`) against `sample_point`, bit for
    /// bit, for f64 points and their f32 narrowing, every lane of every chunk.
    fn check_plain_path<const N: usize, const D: usize>(
        seed: u64,
        run64: &mut Run<f64, D>,
        run32: &mut Run<f32, D>,
    ) {
        let mut bits = Bits(seed);
        let c: Vec<f32> = (0..N.pow(D as u32))
            .map(|_| (bits.next() >> 40) as f32 / (1u64 << 24) as f32 - 0.5)
            .collect();
        // Runs of 64 points whose coordinates stay moderate (the chunks of the lanes) alternate
        // with runs that mix in every kind of coordinate (the chunks of the fallback).
        let points: Vec<[f64; D]> = (0..4099)
            .map(|i| {
                core::array::from_fn(|_| {
                    let x = point_coordinate(&mut bits);
                    if (i / 64) % 2 == 0 && (x.is_nan() || x.abs() >= 1e6) {
                        ((bits.next() >> 11) as f64 / (1u64 << 53) as f64) * 200.0
                    } else {
                        x
                    }
                })
            })
            .collect();
        let points32: Vec<[f32; D]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
        let mut out = vec![f32::NAN; points.len()];
        run64(&c, &points, &mut out);
        for (p, v) in points.iter().zip(&out) {
            let want = sample_point::<f64, N, D>(&c, *p);
            assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} p={p:?}");
        }
        run32(&c, &points32, &mut out);
        let mut nonzero = 0;
        for (p, v) in points32.iter().zip(&out) {
            let want = sample_point::<f32, N, D>(&c, *p);
            assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} p={p:?}");
            nonzero += usize::from(*v != 0.0);
        }
        assert!(nonzero > points.len() / 2, "{nonzero} nonzero values");
    }

    /// Every `N` and `D` of the check on one path: `$run` maps the coefficients, points and
    /// output of a `(T, N, D)` to a batch.
    macro_rules! check_plain_paths {
        ($run:ident) => {{
            check_plain_path::<32, 3>(1, &mut $run::<f64, 32, 3>, &mut $run::<f32, 32, 3>);
            check_plain_path::<6, 3>(2, &mut $run::<f64, 6, 3>, &mut $run::<f32, 6, 3>);
            check_plain_path::<16, 1>(3, &mut $run::<f64, 16, 1>, &mut $run::<f32, 16, 1>);
            check_plain_path::<30, 1>(4, &mut $run::<f64, 30, 1>, &mut $run::<f32, 30, 1>);
            check_plain_path::<10, 2>(5, &mut $run::<f64, 10, 2>, &mut $run::<f32, 10, 2>);
            check_plain_path::<30, 3>(6, &mut $run::<f64, 30, 3>, &mut $run::<f32, 30, 3>);
            check_plain_path::<8, 4>(7, &mut $run::<f64, 8, 4>, &mut $run::<f32, 8, 4>);
            check_plain_path::<6, 4>(8, &mut $run::<f64, 6, 4>, &mut $run::<f32, 6, 4>);
        }};
    }

    #[test]
    fn the_lanes_have_the_bits_of_sample() {
        use super::sample_points as run;
        check_plain_paths!(run);
    }

    /// The band coordinate, one band at a time: what the lanes must give.
    fn canonical_band_coordinate<const N: usize, F: Real>(x: F, e: i32, axis: usize) -> F {
        let n = F::from_usize(N);
        reduce(reduce_scaled(x, e, n) + band_offset::<F>(e, axis, N), n)
    }

    /// A test coordinate in `F`: [`Bits::coordinate`], rounded to `f32` for `f32`.
    trait FromTest: Real {
        fn from_test(x: f64) -> Self;
        fn bits(self) -> u64;
    }
    impl FromTest for f64 {
        fn from_test(x: f64) -> Self {
            x
        }
        fn bits(self) -> u64 {
            self.to_bits()
        }
    }
    impl FromTest for f32 {
        fn from_test(x: f64) -> Self {
            x as f32
        }
        fn bits(self) -> u64 {
            u64::from(self.to_bits())
        }
    }

    #[test]
    fn the_lane_reduction_has_the_bits_of_reduce() {
        let mut bits = Bits(0x9e37_79b9_7f4a_7c15);
        let (mut taken, mut total) = (0u32, 0u32);
        for _ in 0..400_000 {
            let x = bits.coordinate();
            for e in [0, 1, 3, 17] {
                for (period, reciprocal) in [
                    (32.0 * pow2(-e), exact_reciprocal::<32, f64>(e)),
                    (32.0 * pow2(-e), None),
                    (6.0 * pow2(-e), None),
                    (4096.0, exact_reciprocal::<4096, f64>(0)),
                ] {
                    let (r, near) = reduce_lane(x, period, reciprocal);
                    if x >= 0.0 && (x / period).abs() < 1_099_511_627_776.0 {
                        (taken, total) = (taken + u32::from(near), total + 1);
                    }
                    if near {
                        assert_eq!(
                            r.to_bits(),
                            reduce(x, period).to_bits(),
                            "x = {x:e}, period = {period}"
                        );
                    } else if reciprocal.is_some() && x >= 0.0 {
                        // The lanes fall back only beyond 2^40 periods for these.
                        assert!((x / period).abs() >= 1_099_511_627_776.0, "x = {x:e}");
                    }
                }
            }
        }
        // Below 2^40 periods the lanes are the path for x >= 0 (the misses: quotients rounded
        // up to an integer by the division); negative x within an ulp of the period of zero
        // need the fix-up.
        assert!(taken > total / 100 * 99, "{taken} of {total}");
    }

    fn check_band_coordinates<const N: usize, F: FromTest>() {
        let mut bits = Bits(0x1234_5678_9abc_def1 ^ N as u64);
        for i in 0..200_000 {
            let x = F::from_test(bits.coordinate());
            let e = match i % 4 {
                0 => (bits.next() % 2001) as i32 - 1000,
                _ => (bits.next() % 24) as i32 - 16,
            };
            let axis = i % 4;
            let got = band_coordinate::<N, F>(x, e, axis);
            assert_eq!(
                got.bits(),
                canonical_band_coordinate::<N, F>(x, e, axis).bits(),
                "x = {x:?}, e = {e}, axis = {axis}"
            );
            assert!(
                got >= F::ZERO && got < F::from_usize(N),
                "x = {x:?}, e = {e}"
            );
        }
    }

    #[test]
    fn band_coordinates_have_the_bits_of_the_scalar_reductions() {
        check_band_coordinates::<32, f64>();
        check_band_coordinates::<6, f64>();
        check_band_coordinates::<4096, f64>();
        check_band_coordinates::<32, f32>();
        check_band_coordinates::<6, f32>();
        check_band_coordinates::<4096, f32>();
    }

    #[test]
    fn the_band_lanes_have_the_bits_of_the_band_loop() {
        band_lanes::<f64>();
        band_lanes::<f32>();
    }

    fn band_lanes<F: FromTest>() {
        const N: usize = 8;
        let mut bits = Bits(0x0dd_ba11);
        let coeffs: [f32; N * N * N] =
            core::array::from_fn(|_| (bits.next() >> 40) as f32 / (1u64 << 24) as f32 - 0.5);
        let weights = [1.0, -0.5, 0.25, 0.0, 0.0625, 3.0, 0.015625, 0.5];
        let (mut laned, mut tried) = (0u32, 0u32);
        for first_band in [-9, -4, -1, 3, -1000, 992] {
            let bands = FootprintBands::new(Bands::new(first_band, weights).unwrap());
            for i in 0..20_000 {
                let p = [bits.coordinate(), bits.coordinate(), bits.coordinate()];
                let p = p.map(F::from_test);
                let s = [f32::NEG_INFINITY, -3.5, 0.25, 2.0, f32::NAN][i % 5];
                let mut expected = F::ZERO;
                for band in bands.shown::<F>(s) {
                    let point = core::array::from_fn(|a| {
                        canonical_band_coordinate::<N, F>(p[a], band.exponent, a)
                    });
                    expected += F::from_f32(band.weight)
                        * F::from_f32(value_reduced::<N, 3, F>(&coeffs, point));
                }
                tried += 1;
                if let Some(shown) = ShownPoints::<3, 8, F>::of::<N>(p, s, &bands) {
                    laned += 1;
                    assert_eq!(
                        shown.value_sum::<N>(&coeffs).bits(),
                        expected.bits(),
                        "p = {p:?}, s = {s}, first band {first_band}"
                    );
                }
            }
        }
        assert!(laned > tried / 4, "{laned} of {tried} on the lanes");
    }
}
