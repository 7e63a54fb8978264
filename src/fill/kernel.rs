//! The row kernel of the grid fills: the axis-0 stencils of a chunk of an output row, the
//! axis 1.. stencil of the row, and their values, from the row cache or straight.

use super::cache::{three_tap_sums, RowCache};
use super::grid::Grid;
use crate::bands::band_coordinate;
use crate::bspline;
use crate::coord::wrapped_neighbours;
use crate::coord::{lattice, reduce};
use crate::indexed;
use crate::sample::tile_sum;

/// Points per chunk of an output row: the unit of reuse of the axis-0 work.
pub(super) const CHUNK: usize = 64;
/// Coefficient rows along axes 1 and 2 that the row cache maps to distinct slots (see
/// [`RowCache`]).
pub(super) const Y_WAYS: usize = 8;
pub(super) const Z_WAYS: usize = 4;
/// Directly mapped slots of the row cache.
pub(super) const MAPPED: usize = Y_WAYS * Z_WAYS;
/// All the slots: the mapped ones and one spare for each row of a lookup.
pub(super) const SLOTS: usize = MAPPED + 9;
/// Output rows whose multiband sums are accumulated together (in `f64`, `BLOCK × CHUNK`).
pub(super) const BLOCK: usize = 32;

/// How a grid coordinate becomes a reduced tile coordinate: the plain reduction, or the
/// band transform of `multiband` (scale by `2^exponent`, reduce, add the band offset).
///
/// The row kernel needs the transform to act on each axis alone (that is what lets a row share
/// its axis 1.. stencil and a plane its axis-0 stencils); a band transform that mixes axes
/// (a rotation) has to take the per-point path of the fills.
#[derive(Clone, Copy)]
pub(super) enum Transform {
    Plain,
    Band(i32),
}

impl Transform {
    #[inline]
    pub(super) fn apply<const N: usize>(self, x: f64, axis: usize) -> f64 {
        match self {
            Transform::Plain => reduce(x, N as f64),
            Transform::Band(e) => band_coordinate::<N, f64>(x, e, axis),
        }
    }
}

/// The axis-0 part of the stencils of up to [`CHUNK`] points.
pub(super) struct AxisStencils {
    pub(super) len: usize,
    pub(super) offsets: [[usize; 3]; CHUNK],
    pub(super) weights: [[f32; 3]; CHUNK],
    /// Points whose coordinate is not finite (their value is 0).
    pub(super) invalid: [bool; CHUNK],
    pub(super) any_invalid: bool,
}

impl AxisStencils {
    pub(super) fn new() -> Self {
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
    pub(super) fn compute<const N: usize>(
        &mut self,
        len: usize,
        t: Transform,
        x: impl Fn(usize) -> f64,
    ) {
        self.len = len.min(CHUNK);
        self.any_invalid = false;
        let stencils = self.offsets.iter_mut().zip(&mut self.weights);
        for (l, (invalid, (offsets, weights))) in indexed(self.invalid.iter_mut().zip(stencils)) {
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
pub(super) struct RowStencil<const D: usize> {
    pub(super) offsets: [[usize; 3]; D],
    pub(super) weights: [[f32; 3]; D],
}

impl<const D: usize> RowStencil<D> {
    /// The stencil of a point's coordinates on axes `1..D`, or `None` if one is not finite.
    #[inline]
    pub(super) fn at<const N: usize>(p: [f64; D], t: Transform) -> Option<Self> {
        let mut offsets = [[0usize; 3]; D];
        let mut weights = [[0.0f32; 3]; D];
        let mut stride = N;
        for axis in 1..D {
            if !p[axis].is_finite() {
                return None;
            }
            let (mid, ta) = lattice(t.apply::<N>(p[axis], axis));
            // Below `N^D` (the tile's length) for every axis of a tile: wrapping only drops
            // the overflow path (a wrapped offset would read zeros through `get`).
            offsets[axis] = wrapped_neighbours(mid, N).map(|i| i.wrapping_mul(stride));
            weights[axis] = bspline::weights(ta);
            stride = stride.wrapping_mul(N);
        }
        Some(RowStencil { offsets, weights })
    }

    /// The start of every coefficient row the stencil touches, axis 1 fastest.
    #[inline]
    pub(super) fn row_bases(&self) -> ([usize; 9], usize) {
        let mut bases = [0usize; 9];
        match D {
            2 => {
                bases[..3].copy_from_slice(&self.offsets[1]);
                (bases, 3)
            }
            _ => {
                for kz in 0..3 {
                    for ky in 0..3 {
                        bases[ky + 3 * kz] = self.offsets[1][ky].wrapping_add(self.offsets[2][kz]);
                    }
                }
                (bases, 9)
            }
        }
    }
}

/// The values of one output row chunk from its cached three-tap rows, in the canonical
/// order: `(wy0·r0 + wy1·r1) + wy2·r2` per coefficient plane, then the same over the planes.
#[inline]
pub(super) fn combine<const D: usize>(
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
pub(super) struct RowKernel<'a> {
    pub(super) axis: AxisStencils,
    pub(super) cache: RowCache<'a>,
    /// Whether output rows share the axis-0 stencils, so that cached three-tap rows pay off;
    /// otherwise each point goes straight through the canonical sum with the row's shared
    /// axis 1.. stencil (no cache traffic).
    pub(super) reuse: bool,
}

impl<'a> RowKernel<'a> {
    pub(super) fn new(reuse: bool, rows: &'a mut [[f32; CHUNK]; SLOTS]) -> Self {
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
    pub(super) fn chunk<const N: usize, const D: usize, const G: usize>(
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
            self.axis.compute::<N>(len, t, |l| {
                grid.coordinate(grid.index(start.wrapping_add(l), row), 0)
            });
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
                        *v = tile_sum::<N, D>(coeffs, &offsets, &weights);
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
