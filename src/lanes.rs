//! Batched evaluation of arbitrary points: `Tile::sample` for a slice of points, several at a
//! time.
//!
//! Points are taken [`LANES`] at a time. The lattice split of all of them comes first, written
//! over arrays with one entry per point so that it runs as vector arithmetic; then each point's
//! stencil is summed by the per-point kernel. The points of a chunk are independent, so their
//! coefficient loads overlap (which hides much of the memory latency of a tile larger than the
//! caches). Every lane does exactly the operations of [`sample_point`] in the same order, so
//! every value has the bits of `sample`.
//!
//! Gathering the 27 taps of the lanes into vectors and summing them lane-wise was measured
//! too: on x86-64 without AVX2 gathers the packing costs more than the vector sums save
//! (about twice the time of this layout for a 32^3 tile).

use crate::coord::Coord;
use crate::sample::{sample_point, tap, Split, Stencil};
use crate::{Error, Tile};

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
    let c = &coeffs[..N.pow(D as u32)];
    let large = N.pow(D as u32) * 4 > LARGE_TILE_BYTES;
    let chunks = points.len() / LANES;
    let chunk = |i: usize| -> &[[T; D]; LANES] {
        points[i * LANES..(i + 1) * LANES]
            .try_into()
            .expect("chunks of LANES points")
    };
    // The splits of the next chunk are ready (and, for a large tile, its rows requested)
    // before the current chunk is summed, so the misses of one overlap the sums of the other.
    let mut next = (chunks > 0).then(|| LaneSplits::<D>::of::<T, N>(chunk(0)));
    for i in 0..chunks {
        let current = next.take().expect("split ahead");
        if i + 1 < chunks {
            let following = LaneSplits::<D>::of::<T, N>(chunk(i + 1));
            if let (true, Some(splits)) = (large, &following) {
                splits.touch::<N>(c);
            }
            next = Some(following);
        }
        let o: &mut [f32; LANES] = (&mut out[i * LANES..(i + 1) * LANES])
            .try_into()
            .expect("chunks of LANES values");
        *o = match current {
            Some(splits) => splits.values::<N>(c),
            None => chunk(i).map(|q| sample_point::<T, N, D>(c, q)),
        };
    }
    let done = chunks * LANES;
    for (p, o) in points[done..].iter().zip(&mut out[done..]) {
        *o = sample_point::<T, N, D>(c, *p);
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
        if !p.iter().all(|q| q.iter().all(|x| x.near())) {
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
