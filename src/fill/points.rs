//! Slices of arbitrary points: the batched lookups of [`Tile::fill`] over `[[T; D]]`.

use super::Batch;
use crate::coord::Coord;
use crate::coord::{as_3d, finite};
use crate::eval::{Eval, PerPoint};
use crate::float::Real;
use crate::indexed;
use crate::lanes;
use crate::projected::{unit_normal, Projection};
use crate::tile::Tile;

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
        let stride = eval.floats_per_point();
        if stride > 1 {
            // The lanes of the value modes, with the gradient sums beside the value's.
            if lanes::VECTOR_UNITS
                && lanes::gradient_points::<S, T, N, D, K>(tile, eval, points, out)
            {
                return;
            }
            for (k, (p, v)) in indexed(points.iter().zip(out.chunks_exact_mut(stride))) {
                eval.gradient_at(tile, *p, first.wrapping_add(k), v);
            }
            return;
        }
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
                        Some(r) => projection.value(c, N, as_3d(r)),
                        None => 0.0,
                    };
                }
                return;
            }
            // The shown bands once for the batch, the bands of 8 points at a time.
            Eval::Multiband { bands, log2_width }
                if lanes::VECTOR_UNITS
                    && lanes::multiband_points::<T, N, D, K>(
                        tile.coefficients_exact(),
                        bands,
                        *log2_width,
                        points,
                        out,
                        |sum| tile.normalised_in(sum).to_f32(),
                        |p| tile.multiband(p, bands, *log2_width),
                    ) =>
            {
                return
            }
            // One footprint for every point: its probes and bands once, 8 points at a time.
            Eval::Footprint {
                footprint: PerPoint::All(footprint),
                bands,
                normal: None,
            } if lanes::VECTOR_UNITS
                && super::footprint::footprint_points::<T, N, D, K>(
                    tile.coefficients_exact(),
                    footprint,
                    bands,
                    points,
                    out,
                    |sum| tile.normalised_in(sum).to_f32(),
                    |p| tile.multiband_footprint(p, footprint, bands),
                ) =>
            {
                return
            }
            _ => {}
        }
        for (k, (p, v)) in indexed(points.iter().zip(out.iter_mut())) {
            *v = eval.value(tile, *p, first.wrapping_add(k));
        }
    }
}
