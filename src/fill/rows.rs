//! The grid fills of each mode over a range of output rows: the row kernel for plain and
//! multiband noise, the per-normal constants once for projected noise.

use super::grid::Grid;
use super::kernel::{RowKernel, Transform, BLOCK, CHUNK, SLOTS};
use crate::bands::{band_sum, Decorrelation, FootprintBands};
use crate::coord::{as_3d, finite, reduced};
use crate::indexed;
use crate::projected::Projection;
use crate::tile::Tile;

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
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
            // `start < width` (the range's step): the same difference, no overflow path.
            let len = CHUNK.min(width.saturating_sub(start));
            let mut fresh = true;
            grid.blocked_rows(rows.clone(), |r| {
                // `out` holds exactly the rows `rows` (the fills check it), so no index wraps;
                // one that did would be out of range.
                let at = r
                    .wrapping_sub(rows.start)
                    .wrapping_mul(width)
                    .wrapping_add(start);
                let Some(out) = out.get_mut(at..at.wrapping_add(len)) else {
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
        // Rotated bands mix the axes, and aperiodic ones blend lookups per cell, so no axis can
        // be shared between points: per point.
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
            // `start < width` (the range's step): the same difference, no overflow path.
            let len = CHUNK.min(width.saturating_sub(start));
            for block in rows.clone().step_by(BLOCK) {
                let block_rows = BLOCK.min(rows.end.saturating_sub(block));
                for (b, (row_acc, ok)) in indexed(acc.iter_mut().zip(&mut finite)) {
                    if b == block_rows {
                        break;
                    }
                    row_acc.fill(0.0);
                    // The per-point call gives 0 for a point with any non-finite coordinate.
                    let p = grid.point(grid.index(start, block.wrapping_add(b)));
                    *ok = p[1..].iter().all(|x| x.is_finite());
                }
                for band in bands.shown::<f64>(log2_width) {
                    let weight = band.weight;
                    let t = Transform::Band(band.exponent);
                    for (k, row_acc) in indexed(acc.iter_mut()).take(block_rows) {
                        kernel.chunk::<N, D, G>(
                            c,
                            grid,
                            t,
                            block.wrapping_add(k),
                            (start, len),
                            !shared || k == 0,
                            &mut values,
                        );
                        for (a, &v) in row_acc.iter_mut().zip(&values).take(len) {
                            *a += f64::from(weight) * f64::from(v);
                        }
                    }
                }
                for (k, (row_acc, &ok)) in indexed(acc.iter().zip(&finite)).take(block_rows) {
                    let r = block.wrapping_add(k);
                    let at = r
                        .wrapping_sub(first_row)
                        .wrapping_mul(width)
                        .wrapping_add(start);
                    let Some(dst) = out.get_mut(at..at.wrapping_add(len)) else {
                        continue;
                    };
                    let mut index = grid.index(start, r);
                    for (l, (v, &a)) in indexed(dst.iter_mut().zip(row_acc)) {
                        index[0] = start.wrapping_add(l);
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
    /// `rows` (3D tiles: [`Eval::check`](crate::Eval) ensures it), single-band, or multiband
    /// with `multiband`'s bands (decorrelated by offsets, so that no band turns the normal) and
    /// `log2_width`: the per-normal constants are computed once.
    pub(super) fn fill_projected_rows<const G: usize, const K: usize>(
        &self,
        grid: &Grid<D, G>,
        normal: Option<[f32; 3]>,
        multiband: Option<(&FootprintBands<K>, f32)>,
        rows: core::ops::Range<usize>,
        out: &mut [f32],
    ) {
        let Some(projection) = normal.map(Projection::new) else {
            out.fill(0.0);
            return;
        };
        let c = self.coefficients();
        match multiband {
            None => grid.per_point_rows(rows, out, |p, _| match reduced::<f64, N, D>(p) {
                Some(r) => projection.value(c, N, as_3d(r)),
                None => 0.0,
            }),
            Some((bands, log2_width)) => grid.per_point_rows(rows, out, |p, _| {
                let Some(p) = finite(p) else { return 0.0 };
                let sum = band_sum::<N, 3, K, f64>(as_3d(p), log2_width, bands, |band| {
                    projection.value(c, N, band.point)
                });
                (sum * self.inv_std_projected()) as f32
            }),
        }
    }
}
