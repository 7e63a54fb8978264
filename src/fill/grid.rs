//! Regular grids of points and their fills: the per-mode dispatch to the row kernels.

use super::kernel::{Y_WAYS, Z_WAYS};
use super::Batch;
use crate::bands::Decorrelation;
use crate::coord::Coord;
use crate::eval::{Eval, PerPoint};
use crate::footprint::Probes;
use crate::indexed;
use crate::projected::unit_normal;
use crate::tile::Tile;

/// A regular grid of `G` dimensions (1: row, 2: plane, 3: volume) of points in `D`
/// dimensions: the point of index `[i0, i1, …]` is `origin + i0·steps[0] + i1·steps[1] + …`,
/// evaluated per coordinate in `f64` in that order (see [`point`](Self::point)).
///
/// A fill writes the value of point `[i0, i1, i2]` at `i0 + dims[0]·(i1 + dims[1]·i2)`
/// (index 0 fastest, like the tile itself).
///
/// A seamless grid, made by [`Seamless`](crate::Seamless), spans one period of the noise on
/// each axis and wraps its indices (see [`point`](Self::point)).
///
/// # Examples
/// ```
/// use wavelet_noise::{Grid, Tile};
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 1)?;
/// // A 4 x 3 plane of points half a lattice unit apart.
/// let grid = Grid::plane([0.25f32, 1.0], [[0.5, 0.0], [0.0, 0.5]], 4, 3);
/// let mut out = [0.0f32; 12];
/// tile.fill(&grid, &wavelet_noise::Eval::plain(), &mut out)?;
/// assert_eq!(out[4 * 2 + 1], tile.sample(grid.point([1, 2])));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<const D: usize, const G: usize> {
    origin: [f64; D],
    /// The step of each grid axis, or for an axis that wraps its span (one period).
    steps: [[f64; D]; G],
    dims: [usize; G],
    /// Per grid axis: whether its index wraps (a seamless grid, see [`Seamless`](crate::Seamless)).
    wraps: [bool; G],
}

impl<const D: usize> Grid<D, 1> {
    /// `count` points `start + i·step`.
    pub fn row<T: Coord>(start: [T; D], step: [T; D], count: usize) -> Self {
        Grid {
            origin: start.map(Coord::to_f64),
            steps: [step.map(Coord::to_f64)],
            dims: [count],
            wraps: [false],
        }
    }
}

impl<const D: usize> Grid<D, 2> {
    /// `width × height` points `origin + i·steps[0] + j·steps[1]`, `i` fastest.
    pub fn plane<T: Coord>(
        origin: [T; D],
        steps: [[T; D]; 2],
        width: usize,
        height: usize,
    ) -> Self {
        Grid {
            origin: origin.map(Coord::to_f64),
            steps: steps.map(|s| s.map(Coord::to_f64)),
            dims: [width, height],
            wraps: [false; 2],
        }
    }
}

impl<const D: usize> Grid<D, 3> {
    /// `dims[0] × dims[1] × dims[2]` points `origin + i·steps[0] + j·steps[1] + k·steps[2]`.
    pub fn volume<T: Coord>(origin: [T; D], steps: [[T; D]; 3], dims: [usize; 3]) -> Self {
        Grid {
            origin: origin.map(Coord::to_f64),
            steps: steps.map(|s| s.map(Coord::to_f64)),
            dims,
            wraps: [false; 3],
        }
    }
}

impl<const D: usize, const G: usize> Grid<D, G> {
    /// A grid that wraps: grid axis `g` runs along tile axis `g` and spans exactly `period`
    /// in `dims[g]` points (see [`point`](Self::point)); the tile axes `G..D` stay at
    /// `origin`. `origin` is reduced modulo `period` on the wrapped axes, into `[0, period)`.
    ///
    /// The caller ([`Seamless`](crate::Seamless)) passes a finite positive period that is
    /// `N · 2^k`, so that `i · period` is exact for every index (checked here all the same).
    pub(crate) fn seamless(
        origin: [f64; D],
        period: f64,
        dims: [usize; G],
    ) -> Result<Self, crate::Error> {
        use crate::Error;
        if G == 0 || G > D {
            return Err(Error::SeamlessShape { axis: G, size: 0 });
        }
        if let Some(axis) = origin.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFiniteOrigin { axis });
        }
        // `i · period` is exact while `i` times the period's significand stays within 53
        // bits; the points, below `2 · period`, must stay finite and the steps normal.
        let significand = (period.to_bits() & ((1u64 << 52) - 1)) | (1u64 << 52);
        let bits = 53 - significand.trailing_zeros();
        let exact_limit = 1u64 << (53 - bits.min(53));
        for (axis, &d) in dims.iter().enumerate() {
            let size = d as f64;
            let fits = d > 0
                && (d as u64) <= exact_limit
                && period.is_finite()
                && period > 0.0
                && (2.0 * period).is_finite()
                && period / size >= f64::MIN_POSITIVE;
            if !fits {
                return Err(Error::SeamlessShape { axis, size: d });
            }
        }
        let mut steps = [[0.0f64; D]; G];
        for (g, step) in steps.iter_mut().enumerate() {
            step[g] = period;
        }
        let mut origin = origin;
        for x in origin.iter_mut().take(G) {
            *x = crate::coord::reduce(*x, period);
        }
        Ok(Grid {
            origin,
            steps,
            dims,
            wraps: [true; G],
        })
    }

    /// The grid of `G` dimensions with these parts (the constructors above, for any `G`).
    #[cfg(feature = "arbitrary")]
    pub(crate) fn from_parts(origin: [f64; D], steps: [[f64; D]; G], dims: [usize; G]) -> Self {
        Grid {
            origin,
            steps,
            dims,
            wraps: [false; G],
        }
    }

    /// The number of points, or `None` if it overflows `usize`. A grid with a zero dimension
    /// has 0 points, whatever the product of the others.
    pub fn len(&self) -> Option<usize> {
        if self.is_empty() {
            return Some(0);
        }
        self.dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d))
    }

    /// `true` if some dimension is 0.
    pub fn is_empty(&self) -> bool {
        self.dims.contains(&0)
    }

    /// The number of points along each grid axis.
    pub fn dims(&self) -> [usize; G] {
        self.dims
    }

    /// The point of index `index`: coordinate `a` is
    /// `((origin[a] + i0·steps[0][a]) + i1·steps[1][a]) + …` in `f64`, each index converted
    /// exactly. A fill writes `tile.sample(grid.point(index))` (or the multiband or projected
    /// value there) bit for bit.
    ///
    /// On a seamless grid ([`Seamless::grid`](crate::Seamless::grid)) the term of grid axis `g` is instead
    /// `((i_g mod dims[g]) · period) / dims[g]` along tile axis `g`: the index wraps, and the
    /// product is exact, so the term is the correctly rounded `i_g · period / dims[g]` (at
    /// `i_g = dims[g]`, unreduced, it would be exactly `period`).
    pub fn point(&self, index: [usize; G]) -> [f64; D] {
        core::array::from_fn(|a| self.coordinate(index, a))
    }

    /// Coordinate `a` of [`point`](Self::point).
    #[inline]
    pub(super) fn coordinate(&self, index: [usize; G], a: usize) -> f64 {
        let mut x = self.origin[a];
        for (g, &i) in index.iter().enumerate() {
            x += if self.wraps[g] {
                let d = self.dims[g];
                // A seamless grid has no zero dimension (`seamless` checks it).
                (i.checked_rem(d).unwrap_or(0) as f64 * self.steps[g][a]) / d as f64
            } else {
                i as f64 * self.steps[g][a]
            };
        }
        x
    }

    /// Whether each grid axis wraps: `true` on every axis of a seamless grid
    /// ([`Seamless::grid`](crate::Seamless::grid)), whose index `i` is then `i mod dims[g]`.
    pub fn wraps(&self) -> [bool; G] {
        self.wraps
    }

    /// The points per output row (`dims[0]`) and the number of rows: none for an empty
    /// grid, whose other dimensions may multiply past `usize` (the fills check `len` only).
    pub(crate) fn shape(&self) -> (usize, usize) {
        let rows = self.dims[1..]
            .iter()
            .try_fold(1usize, |n, &d| n.checked_mul(d))
            .filter(|_| !self.is_empty())
            .unwrap_or(0);
        (self.dims[0], rows)
    }

    /// The grid index of element `i0` of output row `row`.
    pub(super) fn index(&self, i0: usize, row: usize) -> [usize; G] {
        let mut index = [0usize; G];
        index[0] = i0;
        let mut rest = row;
        for (slot, &d) in index.iter_mut().zip(&self.dims).skip(1) {
            // An empty grid has no rows to ask for; `checked_` keeps that out of the panics.
            *slot = rest.checked_rem(d).unwrap_or(0);
            rest = rest.checked_div(d).unwrap_or(0);
        }
        index
    }

    /// `f` at every point of the output rows `rows`, in order; `out` holds exactly those rows.
    /// The fallback of every fill whose points share nothing that could be reused.
    /// `f` gets each point and its index in the grid's output order.
    pub(super) fn per_point_rows(
        &self,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
        mut f: impl FnMut([f64; D], usize) -> f32,
    ) {
        let (width, _) = self.shape();
        for (r, out_row) in rows.zip(out.chunks_exact_mut(width.max(1))) {
            for (i0, v) in indexed(out_row.iter_mut()) {
                *v = f(
                    self.point(self.index(i0, r)),
                    r.wrapping_mul(width).wrapping_add(i0),
                );
            }
        }
    }

    /// The output rows `rows`, each once, in an order that keeps the coefficient rows they
    /// share in the row cache: a volume's rows in blocks of `Y_WAYS × Z_WAYS` (axis 1
    /// fastest, then axis 2), so that a block needs each of its coefficient rows computed
    /// once when its steps are at most about half a lattice unit; other grids' rows in order.
    pub(super) fn blocked_rows(&self, rows: core::ops::Range<usize>, mut f: impl FnMut(usize)) {
        let plane = if G == 3 { self.dims[1] } else { 0 };
        if plane <= Y_WAYS || rows.is_empty() {
            return rows.for_each(f);
        }
        let (first, last) = (rows.start / plane, (rows.end - 1) / plane);
        for z0 in (first..=last).step_by(Z_WAYS) {
            for y0 in (0..plane).step_by(Y_WAYS) {
                for z in z0..(z0 + Z_WAYS).min(last + 1) {
                    for y in y0..(y0 + Y_WAYS).min(plane) {
                        let r = z * plane + y;
                        if rows.contains(&r) {
                            f(r);
                        }
                    }
                }
            }
        }
    }

    /// Step 0 moves along axis 0 only: along an output row every other coordinate keeps its
    /// value (up to the sign of a zero, which no evaluation distinguishes).
    pub(super) fn rows_along_axis_0(&self) -> bool {
        G > 0 && self.steps[0][1..].iter().all(|&s| s == 0.0)
    }

    /// No step but the first moves along axis 0: every output row has the same axis-0
    /// coordinates (again up to the sign of a zero).
    pub(super) fn shared_axis_0(&self) -> bool {
        self.steps[1..].iter().all(|s| s[0] == 0.0)
    }
}

impl<const D: usize, const G: usize> Batch<D> for Grid<D, G> {
    fn point_count(&self) -> Option<usize> {
        self.len()
    }

    fn parts(&self) -> (usize, usize) {
        self.shape()
    }

    fn parts_per_block(&self) -> usize {
        if G == 3 {
            self.dims[1].saturating_mul(Z_WAYS)
        } else {
            1
        }
    }

    fn fill_parts<S: AsRef<[f32]>, const N: usize, const K: usize>(
        &self,
        tile: &Tile<S, N, D>,
        eval: &Eval<'_, D, K>,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        // No rows (an empty grid, or an empty part of one): nothing to write. The row kernels
        // walk the width in chunks, which a grid with a huge first dimension and no rows
        // would make endless.
        if self.shape().0 == 0 || rows.is_empty() {
            return;
        }
        let stride = eval.floats_per_point();
        if stride > 1 {
            let (width, _) = self.shape();
            let points = out.chunks_exact_mut(stride);
            let indices = rows.flat_map(|r| (0..width).map(move |i0| (i0, r)));
            for ((i0, r), v) in indices.zip(points) {
                let i = r.wrapping_mul(width).wrapping_add(i0);
                eval.gradient_at(tile, self.point(self.index(i0, r)), i, v);
            }
            return;
        }
        match eval {
            Eval::Plain => return tile.fill_rows(self, rows, out),
            Eval::Multiband { bands, log2_width } => {
                return tile.fill_multiband_rows(self, bands, *log2_width, rows, out)
            }
            Eval::Footprint {
                footprint: PerPoint::All(footprint),
                bands,
                normal: None,
            } if Probes::<D, f64>::of(footprint, bands).is_none() => {
                return tile.fill_multiband_rows(self, bands, footprint.log2_width(), rows, out)
            }
            Eval::Projected {
                normal: PerPoint::All(normal),
            } => {
                let normal = unit_normal::<f64>(*normal);
                return tile.fill_projected_rows::<G, K>(self, normal, None, rows, out);
            }
            Eval::MultibandProjected {
                normal: PerPoint::All(normal),
                bands,
                log2_width,
            } if bands.bands().decorrelation() == Decorrelation::Offsets => {
                let normal = unit_normal::<f64>(*normal);
                let multiband = Some((bands, *log2_width));
                return tile.fill_projected_rows(self, normal, multiband, rows, out);
            }
            _ => {}
        }
        self.per_point_rows(rows, out, |p, i| eval.value(tile, p, i));
    }
}
