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
use crate::sample::{sample_point, Split};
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
    if !p.iter().all(|q| q.iter().all(|x| x.near())) {
        // Rare: a NaN, infinite or huge coordinate; `sample` gives the chunk its values.
        return p.map(|q| sample_point::<T, N, D>(c, q));
    }
    // The lattice split of every lane and axis first, branch-free and written lane-wise so
    // that it runs as vector arithmetic; then the stencils, whose loads and sums of the lanes
    // are independent and overlap.
    let mut mid = [[0usize; LANES]; D];
    let mut t = [[0.0f32; LANES]; D];
    for axis in 0..D {
        for l in 0..LANES {
            (mid[axis][l], t[axis][l]) = p[l][axis].split_near::<N>();
        }
    }
    let mut out = [0.0f32; LANES];
    for (l, v) in out.iter_mut().enumerate() {
        let split = Split::<D> {
            mid: core::array::from_fn(|axis| mid[axis][l]),
            t: core::array::from_fn(|axis| t[axis][l]),
        };
        *v = split.stencil::<N>().value_exact::<N>(c);
    }
    out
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
