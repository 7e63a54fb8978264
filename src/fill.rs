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

use crate::bands::{band_coordinate, Decorrelation, FootprintBands};
use crate::bspline;
use crate::coord::{lattice, reduce, Coord};
use crate::eval::{Eval, PerPoint};
use crate::lanes;
use crate::projected::{unit_normal, Projection};
use crate::sample::{weighted_sum, wrapped_neighbours};
use crate::tile::{finite, reduced, Tile};
use crate::Error;

/// A regular grid of `G` dimensions (1: row, 2: plane, 3: volume) of points in `D`
/// dimensions: the point of index `[i0, i1, …]` is `origin + i0·steps[0] + i1·steps[1] + …`,
/// evaluated per coordinate in `f64` in that order (see [`point`](Self::point)).
///
/// A fill writes the value of point `[i0, i1, i2]` at `i0 + dims[0]·(i1 + dims[1]·i2)`
/// (index 0 fastest, like the tile itself).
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
    steps: [[f64; D]; G],
    dims: [usize; G],
}

impl<const D: usize> Grid<D, 1> {
    /// `count` points `start + i·step`.
    pub fn row<T: Coord>(start: [T; D], step: [T; D], count: usize) -> Self {
        Grid {
            origin: start.map(Coord::to_f64),
            steps: [step.map(Coord::to_f64)],
            dims: [count],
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
        }
    }
}

impl<const D: usize, const G: usize> Grid<D, G> {
    /// The grid of `G` dimensions with these parts (the constructors above, for any `G`).
    #[cfg(feature = "arbitrary")]
    pub(crate) fn from_parts(origin: [f64; D], steps: [[f64; D]; G], dims: [usize; G]) -> Self {
        Grid {
            origin,
            steps,
            dims,
        }
    }

    /// The number of points, or `None` if it overflows `usize`.
    pub fn len(&self) -> Option<usize> {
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
    pub fn point(&self, index: [usize; G]) -> [f64; D] {
        core::array::from_fn(|a| self.coordinate(index, a))
    }

    /// Coordinate `a` of [`point`](Self::point).
    #[inline]
    fn coordinate(&self, index: [usize; G], a: usize) -> f64 {
        let mut x = self.origin[a];
        for (g, &i) in index.iter().enumerate() {
            x += i as f64 * self.steps[g][a];
        }
        x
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
    fn index(&self, i0: usize, row: usize) -> [usize; G] {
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
    fn per_point_rows(
        &self,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
        mut f: impl FnMut([f64; D], usize) -> f32,
    ) {
        let (width, _) = self.shape();
        for (r, out_row) in rows.zip(out.chunks_exact_mut(width.max(1))) {
            for (i0, v) in out_row.iter_mut().enumerate() {
                *v = f(self.point(self.index(i0, r)), r * width + i0);
            }
        }
    }

    /// The output rows `rows`, each once, in an order that keeps the coefficient rows they
    /// share in the row cache: a volume's rows in blocks of `Y_WAYS × Z_WAYS` (axis 1
    /// fastest, then axis 2), so that a block needs each of its coefficient rows computed
    /// once when its steps are at most about half a lattice unit; other grids' rows in order.
    fn blocked_rows(&self, rows: core::ops::Range<usize>, mut f: impl FnMut(usize)) {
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
    fn rows_along_axis_0(&self) -> bool {
        G > 0 && self.steps[0][1..].iter().all(|&s| s == 0.0)
    }

    /// No step but the first moves along axis 0: every output row has the same axis-0
    /// coordinates (again up to the sign of a zero).
    fn shared_axis_0(&self) -> bool {
        self.steps[1..].iter().all(|s| s[0] == 0.0)
    }
}

/// Points per chunk of an output row: the unit of reuse of the axis-0 work.
const CHUNK: usize = 64;
/// Coefficient rows along axes 1 and 2 that the row cache maps to distinct slots (see
/// [`RowCache`]).
const Y_WAYS: usize = 8;
const Z_WAYS: usize = 4;
/// Directly mapped slots of the row cache.
const MAPPED: usize = Y_WAYS * Z_WAYS;
/// All the slots: the mapped ones and one spare for each row of a lookup.
const SLOTS: usize = MAPPED + 9;
/// Output rows whose multiband sums are accumulated together (in `f64`, `BLOCK × CHUNK`).
const BLOCK: usize = 32;

/// How a grid coordinate becomes a reduced tile coordinate: the plain reduction, or the
/// band transform of `multiband` (scale by `2^exponent`, reduce, add the band offset).
///
/// The row kernel needs the transform to act on each axis alone (that is what lets a row share
/// its axis 1.. stencil and a plane its axis-0 stencils); a band transform that mixes axes
/// (a rotation) has to take the per-point path of the fills.
#[derive(Clone, Copy)]
enum Transform {
    Plain,
    Band(i32),
}

impl Transform {
    #[inline]
    fn apply<const N: usize>(self, x: f64, axis: usize) -> f64 {
        match self {
            Transform::Plain => reduce(x, N as f64),
            Transform::Band(e) => band_coordinate::<N, f64>(x, e, axis),
        }
    }
}

/// The axis-0 part of the stencils of up to [`CHUNK`] points.
struct AxisStencils {
    len: usize,
    offsets: [[usize; 3]; CHUNK],
    weights: [[f32; 3]; CHUNK],
    /// Points whose coordinate is not finite (their value is 0).
    invalid: [bool; CHUNK],
    any_invalid: bool,
}

impl AxisStencils {
    fn new() -> Self {
        AxisStencils {
            len: 0,
            offsets: [[0; 3]; CHUNK],
            weights: [[0.0; 3]; CHUNK],
            invalid: [false; CHUNK],
            any_invalid: false,
        }
    }

    /// The stencils of the coordinates `x(l)` for `l` in `0..len`, as `Stencil::at` builds
    /// them (`wrapped_neighbours` and `bspline::weights` of the lattice position).
    #[inline]
    fn compute<const N: usize>(&mut self, len: usize, t: Transform, x: impl Fn(usize) -> f64) {
        self.len = len.min(CHUNK);
        self.any_invalid = false;
        let stencils = self.offsets.iter_mut().zip(&mut self.weights);
        for (l, (invalid, (offsets, weights))) in self.invalid.iter_mut().zip(stencils).enumerate()
        {
            if l == self.len {
                break;
            }
            let x = x(l);
            let ok = x.is_finite();
            *invalid = !ok;
            self.any_invalid |= !ok;
            let (mid, ta) = lattice(if ok { t.apply::<N>(x, 0) } else { 0.0 });
            *offsets = wrapped_neighbours(mid, N);
            *weights = bspline::weights(ta);
        }
    }
}

/// The per-output-row part: offsets (times the axis stride) and weights of axes `1..D`.
struct RowStencil<const D: usize> {
    offsets: [[usize; 3]; D],
    weights: [[f32; 3]; D],
}

impl<const D: usize> RowStencil<D> {
    /// The stencil of a point's coordinates on axes `1..D`, or `None` if one is not finite.
    #[inline]
    fn at<const N: usize>(p: [f64; D], t: Transform) -> Option<Self> {
        let mut offsets = [[0usize; 3]; D];
        let mut weights = [[0.0f32; 3]; D];
        let mut stride = N;
        for axis in 1..D {
            if !p[axis].is_finite() {
                return None;
            }
            let (mid, ta) = lattice(t.apply::<N>(p[axis], axis));
            offsets[axis] = wrapped_neighbours(mid, N).map(|i| i * stride);
            weights[axis] = bspline::weights(ta);
            stride *= N;
        }
        Some(RowStencil { offsets, weights })
    }

    /// The start of every coefficient row the stencil touches, axis 1 fastest.
    #[inline]
    fn row_bases(&self) -> ([usize; 9], usize) {
        let mut bases = [0usize; 9];
        match D {
            2 => {
                bases[..3].copy_from_slice(&self.offsets[1]);
                (bases, 3)
            }
            _ => {
                for kz in 0..3 {
                    for ky in 0..3 {
                        bases[ky + 3 * kz] = self.offsets[1][ky] + self.offsets[2][kz];
                    }
                }
                (bases, 9)
            }
        }
    }
}

/// Three-tap sums along axis 0 (`(w0·a + w1·b) + w2·c` over one coefficient row) for the
/// points of an [`AxisStencils`], kept per coefficient row and reused until the stencils
/// change.
///
/// Direct-mapped: the row at coefficient position `(y, z)` lives in slot
/// `y mod Y_WAYS + Y_WAYS·(z mod Z_WAYS)` (in 2D, `y mod MAPPED`), so a lookup is one
/// comparison and a block of output rows spanning up to that many coefficient rows on each
/// axis finds every row it needs computed once. Rows of one lookup that map to the same slot
/// (a tile of fewer than three rows, or a wrap round a tile whose size is 2 modulo the ways)
/// go to spare slots.
///
/// The rows live in the caller's array (a local of the fill): built inside the cache they
/// would be built once more in a temporary and copied, doubling the fill's stack.
struct RowCache<'a> {
    tags: [usize; MAPPED],
    rows: &'a mut [[f32; CHUNK]; SLOTS],
}

impl<'a> RowCache<'a> {
    fn new(rows: &'a mut [[f32; CHUNK]; SLOTS]) -> Self {
        RowCache {
            tags: [usize::MAX; MAPPED],
            rows,
        }
    }

    fn clear(&mut self) {
        self.tags = [usize::MAX; MAPPED];
    }

    /// The slots holding the rows that start at `bases[..count]`, computing the missing ones.
    #[inline]
    fn fetch<const N: usize, const D: usize>(
        &mut self,
        coeffs: &[f32],
        bases: &[usize; 9],
        count: usize,
        axis: &AxisStencils,
    ) -> [usize; 9] {
        let mut slot_of = [0usize; 9];
        let mut spare = MAPPED;
        for k in 0..count.min(9) {
            let base = bases[k];
            let row = base / N;
            let slot = if D == 3 {
                row % N % Y_WAYS + Y_WAYS * (row / N % Z_WAYS)
            } else {
                row % MAPPED
            };
            let Some(tag) = self.tags.get_mut(slot) else {
                continue;
            };
            if *tag == base {
                slot_of[k] = slot;
                continue;
            }
            // The slot may hold a row that an earlier lookup of this call returned.
            let mapped = !slot_of[..k].contains(&slot);
            if mapped {
                *tag = base;
            }
            let slot = if mapped { slot } else { spare };
            let row = coeffs.get(base..).and_then(<[f32]>::first_chunk::<N>);
            let (Some(row), Some(out)) = (row, self.rows.get_mut(slot)) else {
                continue;
            };
            three_tap_sums::<N>(row, axis, out);
            spare += usize::from(!mapped);
            slot_of[k] = slot;
        }
        slot_of
    }
}

/// `(w0·row[o0] + w1·row[o1]) + w2·row[o2]` for every point of `axis`: the innermost level of
/// the canonical sum.
#[inline]
fn three_tap_sums<const N: usize>(row: &[f32; N], axis: &AxisStencils, out: &mut [f32; CHUNK]) {
    // Indices are below N already; the mask lets the compiler see it for powers of two.
    let mask = if N.is_power_of_two() {
        N - 1
    } else {
        usize::MAX
    };
    // Offsets are below N (`wrapped_neighbours`): `get` only says so without a panic path.
    let tap = |i: usize| row.get(i & mask).copied().unwrap_or(0.0);
    let points = axis.offsets.iter().zip(&axis.weights).take(axis.len);
    for (v, (o, w)) in out.iter_mut().zip(points) {
        *v = w[0] * tap(o[0]) + w[1] * tap(o[1]) + w[2] * tap(o[2]);
    }
}

/// The values of one output row chunk from its cached three-tap rows, in the canonical
/// order: `(wy0·r0 + wy1·r1) + wy2·r2` per coefficient plane, then the same over the planes.
#[inline]
fn combine<const D: usize>(
    cache: &RowCache,
    slots: &[usize; 9],
    stencil: &RowStencil<D>,
    len: usize,
    out: &mut [f32],
) {
    // Every slot `fetch` returns is in range; a row of zeros says so without a panic path.
    let r = |k: usize| cache.rows.get(slots[k]).unwrap_or(&[0.0; CHUNK]);
    let wy = stencil.weights[1];
    let Some(out) = out.get_mut(..len.min(CHUNK)) else {
        return;
    };
    if D == 2 {
        let (r0, r1, r2) = (r(0), r(1), r(2));
        for (l, v) in out.iter_mut().enumerate() {
            *v = wy[0] * r0[l] + wy[1] * r1[l] + wy[2] * r2[l];
        }
    } else {
        let wz = stencil.weights[2];
        let rows: [&[f32; CHUNK]; 9] = core::array::from_fn(r);
        for (l, v) in out.iter_mut().enumerate() {
            let plane = |kz: usize| {
                wy[0] * rows[3 * kz][l] + wy[1] * rows[3 * kz + 1][l] + wy[2] * rows[3 * kz + 2][l]
            };
            *v = wz[0] * plane(0) + wz[1] * plane(1) + wz[2] * plane(2);
        }
    }
}

/// The reusable state of the row kernel (about 13 KB with its rows, on the stack of the fill).
struct RowKernel<'a> {
    axis: AxisStencils,
    cache: RowCache<'a>,
    /// Whether output rows share the axis-0 stencils, so that cached three-tap rows pay off;
    /// otherwise each point goes straight through the canonical sum with the row's shared
    /// axis 1.. stencil (no cache traffic).
    reuse: bool,
}

impl<'a> RowKernel<'a> {
    fn new(reuse: bool, rows: &'a mut [[f32; CHUNK]; SLOTS]) -> Self {
        RowKernel {
            axis: AxisStencils::new(),
            cache: RowCache::new(rows),
            reuse,
        }
    }

    /// The values of the chunk `i0 in start..start + len` of output row `row` under transform
    /// `t`, into `out[..len]`. `fresh_axis` recomputes the axis-0 stencils (and drops the
    /// cached rows); otherwise those of the previous call are reused.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn chunk<const N: usize, const D: usize, const G: usize>(
        &mut self,
        coeffs: &[f32],
        grid: &Grid<D, G>,
        t: Transform,
        row: usize,
        (start, len): (usize, usize),
        fresh_axis: bool,
        out: &mut [f32],
    ) {
        if fresh_axis {
            self.axis
                .compute::<N>(len, t, |l| grid.coordinate(grid.index(start + l, row), 0));
            self.cache.clear();
        }
        let Some(out) = out.get_mut(..len) else {
            return;
        };
        if D == 1 {
            let mut sums = [0.0f32; CHUNK];
            if let Some(row) = coeffs.first_chunk::<N>() {
                three_tap_sums::<N>(row, &self.axis, &mut sums);
            }
            for (v, &sum) in out.iter_mut().zip(&sums) {
                *v = sum;
            }
        } else {
            match RowStencil::<D>::at::<N>(grid.point(grid.index(start, row)), t) {
                Some(stencil) if !self.reuse => {
                    let (mut offsets, mut weights) = (stencil.offsets, stencil.weights);
                    let axis = self.axis.offsets.iter().zip(&self.axis.weights);
                    for (v, (o, w)) in out.iter_mut().zip(axis) {
                        (offsets[0], weights[0]) = (*o, *w);
                        *v = weighted_sum(coeffs, N, &offsets, &weights);
                    }
                }
                Some(stencil) => {
                    let (bases, count) = stencil.row_bases();
                    let slots = self.cache.fetch::<N, D>(coeffs, &bases, count, &self.axis);
                    combine(&self.cache, &slots, &stencil, len, out);
                }
                None => {
                    out.fill(0.0);
                    return;
                }
            }
        }
        if self.axis.any_invalid {
            for (v, &bad) in out.iter_mut().zip(&self.axis.invalid) {
                if bad {
                    *v = 0.0;
                }
            }
        }
    }
}

mod sealed {
    pub trait Sealed {}
    impl<const D: usize, const G: usize> Sealed for super::Grid<D, G> {}
    impl<T: super::Coord, const D: usize> Sealed for [[T; D]] {}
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
        if self.shape().0 == 0 {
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
            } if bands.lookups(footprint).0 == 1 => {
                return tile.fill_multiband_rows(self, bands, footprint.log2_width(), rows, out)
            }
            Eval::Projected {
                normal: PerPoint::All(normal),
            } => return tile.fill_projected_rows(self, unit_normal::<f64>(*normal), rows, out),
            Eval::MultibandProjected {
                normal: PerPoint::All(normal),
                bands,
                log2_width,
            } if bands.bands().decorrelation() == Decorrelation::Offsets => {
                return tile.fill_multiband_projected_rows(
                    self,
                    unit_normal::<f64>(*normal),
                    bands,
                    *log2_width,
                    rows,
                    out,
                )
            }
            _ => {}
        }
        self.per_point_rows(rows, out, |p, i| eval.value(tile, p, i));
    }
}

impl<T: Coord, const D: usize> Batch<D> for [[T; D]] {
    fn point_count(&self) -> Option<usize> {
        Some(self.len())
    }

    fn parts(&self) -> (usize, usize) {
        (1, self.len())
    }

    fn fill_parts<S: AsRef<[f32]>, const N: usize, const K: usize>(
        &self,
        tile: &Tile<S, N, D>,
        eval: &Eval<'_, D, K>,
        parts: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let first = parts.start;
        let Some(points) = self.get(parts) else {
            return;
        };
        match eval {
            Eval::Plain => {
                return lanes::sample_points::<T, N, D>(tile.coefficients_exact(), points, out)
            }
            // One normal for every point: its constants once, as a grid fill has them.
            Eval::Projected {
                normal: PerPoint::All(normal),
            } => {
                let Some(projection) = unit_normal::<T::Float>(*normal).map(Projection::new) else {
                    return out.fill(0.0);
                };
                let c = tile.coefficients();
                for (p, v) in points.iter().zip(out.iter_mut()) {
                    *v = match finite::<T, D>(*p) {
                        Some(r) => projection.value(c, N, core::array::from_fn(|a| r[a])),
                        None => 0.0,
                    };
                }
                return;
            }
            _ => {}
        }
        for (k, (p, v)) in points.iter().zip(out.iter_mut()).enumerate() {
            *v = eval.value(tile, *p, first + k);
        }
    }
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Evaluate `eval` at every point of `batch` (a [`Grid`] or a slice of points) into
    /// `out`, in the batch's order, with the bits of the per-point calls.
    ///
    /// Grids whose first step runs along axis 0 share the axis-0 work of each point between
    /// all the output rows (and, when no other step moves along axis 0, between all of them):
    /// in 3D about three taps per point instead of 27, for plain and multiband noise; projected
    /// noise shares its per-normal constants when the normal is the same for every point.
    ///
    /// # Errors
    /// Nothing is written on an error:
    /// - [`Error::FillLength`] unless `out.len()` is the number of points, [`Error::Overflow`]
    ///   if that number overflows `usize`;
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
        let expected = batch.point_count().ok_or(Error::Overflow)?;
        if out.len() != expected {
            return Err(Error::FillLength {
                expected,
                actual: out.len(),
            });
        }
        eval.check(expected)?;
        Ok(batch.parts())
    }

    /// Plain noise over the output rows `rows` only; `out` holds exactly those rows.
    // Out of line: each mode's row kernel keeps its stack to itself (see docs/checks.md).
    #[inline(never)]
    pub(crate) fn fill_rows<const G: usize>(
        &self,
        grid: &Grid<D, G>,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let (width, _) = grid.shape();
        if width == 0 {
            return;
        }
        if D > 3 || !grid.rows_along_axis_0() {
            grid.per_point_rows(rows, out, |p, _| self.sample(p));
            return;
        }
        let c = self.coefficients_exact();
        let shared = grid.shared_axis_0();
        let mut cached = [[0.0f32; CHUNK]; SLOTS];
        let mut kernel = RowKernel::new(shared && rows.len() > 1, &mut cached);
        for start in (0..width).step_by(CHUNK) {
            let len = CHUNK.min(width - start);
            let mut fresh = true;
            grid.blocked_rows(rows.clone(), |r| {
                let at = (r - rows.start) * width + start;
                // `out` holds exactly the rows `rows` (the fills check it).
                let Some(out) = out.get_mut(at..at + len) else {
                    return;
                };
                kernel.chunk::<N, D, G>(
                    c,
                    grid,
                    Transform::Plain,
                    r,
                    (start, len),
                    !shared || fresh,
                    out,
                );
                fresh = false;
            });
        }
    }

    /// Multiband noise over the output rows `rows` only.
    // Out of line: each mode's row kernel keeps its stack to itself (see docs/checks.md).
    #[inline(never)]
    pub(crate) fn fill_multiband_rows<const G: usize, const K: usize>(
        &self,
        grid: &Grid<D, G>,
        bands: &FootprintBands<K>,
        log2_width: f32,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let (width, _) = grid.shape();
        if width == 0 {
            return;
        }
        // Rotated bands mix the axes, so no axis can be shared between points: per point.
        let rotated = bands.bands().decorrelation() != Decorrelation::Offsets;
        if D > 3 || !grid.rows_along_axis_0() || rotated {
            grid.per_point_rows(rows, out, |p, _| self.multiband(p, bands, log2_width));
            return;
        }
        let c = self.coefficients_exact();
        let shared = grid.shared_axis_0();
        let mut cached = [[0.0f32; CHUNK]; SLOTS];
        let mut kernel = RowKernel::new(shared && rows.len() > 1, &mut cached);
        let mut acc = [[0.0f64; CHUNK]; BLOCK];
        let mut values = [0.0f32; CHUNK];
        let mut finite = [true; BLOCK];
        let first_row = rows.start;
        for start in (0..width).step_by(CHUNK) {
            let len = CHUNK.min(width - start);
            for block in rows.clone().step_by(BLOCK) {
                let block_rows = BLOCK.min(rows.end - block);
                for (b, (row_acc, ok)) in acc.iter_mut().zip(&mut finite).enumerate() {
                    if b == block_rows {
                        break;
                    }
                    row_acc.fill(0.0);
                    // The per-point call gives 0 for a point with any non-finite coordinate.
                    let p = grid.point(grid.index(start, block + b));
                    *ok = p[1..].iter().all(|x| x.is_finite());
                }
                for band in bands.shown::<f64>(log2_width) {
                    let weight = band.weight;
                    let t = Transform::Band(band.exponent);
                    for (k, row_acc) in acc.iter_mut().enumerate().take(block_rows) {
                        kernel.chunk::<N, D, G>(
                            c,
                            grid,
                            t,
                            block + k,
                            (start, len),
                            !shared || k == 0,
                            &mut values,
                        );
                        for (a, &v) in row_acc.iter_mut().zip(&values).take(len) {
                            *a += f64::from(weight) * f64::from(v);
                        }
                    }
                }
                for (k, (row_acc, &ok)) in acc.iter().zip(&finite).enumerate().take(block_rows) {
                    let r = block + k;
                    let at = (r - first_row) * width + start;
                    let Some(dst) = out.get_mut(at..at + len) else {
                        continue;
                    };
                    let mut index = grid.index(start, r);
                    for (l, (v, &a)) in dst.iter_mut().zip(row_acc).enumerate() {
                        index[0] = start + l;
                        let x = grid.coordinate(index, 0);
                        *v = if ok && x.is_finite() {
                            (a * self.inv_std()) as f32
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
    }

    /// Projected noise with one unit normal (`None`: no direction, 0) over the output rows
    /// `rows` (3D tiles: [`Eval::check`] ensures it).
    fn fill_projected_rows<const G: usize>(
        &self,
        grid: &Grid<D, G>,
        normal: Option<[f32; 3]>,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let Some(projection) = normal.map(Projection::new) else {
            out.fill(0.0);
            return;
        };
        let c = self.coefficients();
        grid.per_point_rows(rows, out, |p, _| match reduced::<f64, N, D>(p) {
            Some(r) => projection.value(c, N, core::array::from_fn(|a| r[a])),
            None => 0.0,
        });
    }

    /// Multiband projected noise with one unit normal and bands decorrelated by offsets over
    /// the output rows `rows` (3D tiles): the per-normal constants are computed once.
    fn fill_multiband_projected_rows<const G: usize, const K: usize>(
        &self,
        grid: &Grid<D, G>,
        normal: Option<[f32; 3]>,
        bands: &FootprintBands<K>,
        log2_width: f32,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let Some(projection) = normal.map(Projection::new) else {
            out.fill(0.0);
            return;
        };
        let c = self.coefficients();
        grid.per_point_rows(rows, out, |p, _| {
            if !p.iter().all(|x| x.is_finite()) {
                return 0.0;
            }
            let mut sum = 0.0f64;
            for band in bands.shown::<f64>(log2_width) {
                let e = band.exponent;
                let q = core::array::from_fn(|a| band_coordinate::<N, f64>(p[a], e, a));
                sum += f64::from(band.weight) * f64::from(projection.value(c, N, q));
            }
            (sum * self.inv_std_projected()) as f32
        });
    }
}
