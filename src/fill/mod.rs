//! Batched evaluation: rows, planes and volumes of regularly spaced points written into a
//! caller's buffer, with the bits of the per-point calls and nothing allocated.
//!
//! A point's value is defined by the per-point call alone, so a batch may share any work that
//! gives the same intermediate values. For grids whose first step runs along axis 0 (the usual
//! case: a row of texels), every point of a row has the same lattice position on the other
//! axes, and the three-tap sums along axis 0 (the innermost level of the canonical order, see
//! `sample.rs`) depend on the coefficient row and on the point's axis-0 position only. They
//! are computed once per coefficient row and reused by every output row that needs that
//! coefficient row, which leaves about three taps per point instead of 27 in 3D.

mod cache;
pub(crate) mod footprint;
mod grid;
mod kernel;
mod points;
mod rows;

pub use grid::Grid;

use crate::eval::Eval;
use crate::tile::Tile;
use crate::Error;

mod sealed {
    pub trait Sealed {}
    impl<const D: usize, const G: usize> Sealed for super::Grid<D, G> {}
    impl<T: crate::coord::Coord, const D: usize> Sealed for [[T; D]] {}
}

/// A batch of points that [`Tile::fill`] evaluates: a [`Grid`] (rows, planes, volumes of
/// regularly spaced points) or a slice of arbitrary points `[[T; D]]` (particles, deferred
/// shading), written in order into the output.
pub trait Batch<const D: usize>: sealed::Sealed {
    /// The number of points, or `None` if it overflows `usize`.
    fn point_count(&self) -> Option<usize>;

    /// The batch as `(points per part, parts)`: the units a parallel fill hands out.
    #[doc(hidden)]
    fn parts(&self) -> (usize, usize);

    /// Parts that share work when they are evaluated together (a volume's blocks of output
    /// rows, see `Grid::blocked_rows`): a parallel fill hands out multiples of this.
    #[doc(hidden)]
    fn parts_per_block(&self) -> usize {
        1
    }

    /// Evaluate the parts `parts` into `out` (exactly their points), for a checked `eval`.
    #[doc(hidden)]
    fn fill_parts<S: AsRef<[f32]>, const N: usize, const K: usize>(
        &self,
        tile: &Tile<S, N, D>,
        eval: &Eval<'_, D, K>,
        parts: core::ops::Range<usize>,
        out: &mut [f32],
    );
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Evaluate `eval` at every point of `batch` (a [`Grid`] or a slice of points) into
    /// `out`, in the batch's order, with the bits of the per-point calls. The gradient modes
    /// ([`Eval::multiband_with_gradient`] and the others) write
    /// [`Eval::floats_per_point`] floats per point, `[value, gradient…]`, point after point.
    ///
    /// Grids whose first step runs along axis 0 share the axis-0 work of each point between
    /// all the output rows (and, when no other step moves along axis 0, between all of them):
    /// in 3D about three taps per point instead of 27, for plain and multiband noise; projected
    /// noise shares its per-normal constants when the normal is the same for every point.
    /// Plain noise at a slice of points is [`sample_points`](Self::sample_points), the same
    /// batched lookup without an [`Eval`].
    ///
    /// # Errors
    /// Nothing is written on an error:
    /// - [`Error::FillLength`] unless `out.len()` is the number of points times
    ///   [`Eval::floats_per_point`], [`Error::Overflow`] if that number overflows `usize`;
    /// - [`Error::NotThreeDimensional`] for a projected mode on a tile that is not 3D;
    /// - [`Error::PerPointLength`] for per-point normals or footprints whose count is not the
    ///   number of points.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Eval, Grid, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3)?;
    /// let grid = Grid::row([0.5f64, 2.0, 3.0], [0.25, 0.0, 0.0], 100);
    /// let mut out = vec![0.0f32; 100];
    /// tile.fill(&grid, &Eval::plain(), &mut out)?;
    /// assert!((0..100).all(|i| out[i] == tile.sample(grid.point([i]))));
    /// assert!(tile.fill(&grid, &Eval::plain(), &mut out[..99]).is_err());
    ///
    /// // Arbitrary points, each with its own normal.
    /// let points = [[0.5f32, 1.0, 2.0], [7.25, -3.0, 0.5]];
    /// let normals = [[0.0f32, 0.0, 1.0], [0.6, 0.8, 0.0]];
    /// let mut values = [0.0f32; 2];
    /// tile.fill(&points[..], &Eval::projected(&normals[..]), &mut values)?;
    /// assert_eq!(values[1], tile.sample_projected(points[1], normals[1]));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn fill<B: Batch<D> + ?Sized, const K: usize>(
        &self,
        batch: &B,
        eval: &Eval<'_, D, K>,
        out: &mut [f32],
    ) -> Result<(), Error> {
        let (_, parts) = self.check_batch(batch, eval, out)?;
        batch.fill_parts(self, eval, 0..parts, out);
        Ok(())
    }

    /// The checks of [`fill`](Self::fill): the batch's `(points per part, parts)` if `out`
    /// and `eval` fit it.
    pub(crate) fn check_batch<B: Batch<D> + ?Sized, const K: usize>(
        &self,
        batch: &B,
        eval: &Eval<'_, D, K>,
        out: &[f32],
    ) -> Result<(usize, usize), Error> {
        let points = batch.point_count().ok_or(Error::Overflow)?;
        let expected = points
            .checked_mul(eval.floats_per_point())
            .ok_or(Error::Overflow)?;
        if out.len() != expected {
            return Err(Error::FillLength {
                expected,
                actual: out.len(),
            });
        }
        eval.check(points)?;
        Ok(batch.parts())
    }
}
