//! Parallel generation and fills on the rayon thread pool (feature `rayon`), with the bits of
//! the serial calls.
//!
//! Only work that is independent in the serial definition runs in parallel: blocks of the
//! Gaussian stream (PCG32 jumps ahead exactly), rows of the coarse projection, rows of a fill.
//! The projected variance (a fixed-size autocorrelation sum) stays serial. Every sum keeps its
//! serial order: where the
//! serial code adds values one after the other (the variances), the values are computed in
//! parallel and added in order afterwards.

use std::vec::Vec;

use rand_pcg::Pcg32;
use rayon::prelude::*;

use crate::eval::Eval;
use crate::fill::Batch;
use crate::filter::LANES;
use crate::gaussian::{Gaussians, SEED_STREAM};
use crate::generate::{self, coarse_part_of_lanes, project_to_coarse_along, Steps};
use crate::tile::Tile;
use crate::{variance, Error, GenerateOptions};

/// Values of the Gaussian stream per parallel task (even: a task starts on a fresh pair).
const GAUSSIAN_BLOCK: usize = 1 << 14;

/// Fill `coeffs` with `f(previous, gaussian)` where `gaussian` is the stream of
/// [`Tile::generate`] for `seed`. Each pair of values takes four PCG32 steps (two 64-bit
/// words, each two 32-bit outputs), so the task starting at value `i` jumps `2 i` steps.
fn par_gaussians(coeffs: &mut [f32], seed: u64, f: impl Fn(f32, f32) -> f32 + Sync) {
    coeffs
        .par_chunks_mut(GAUSSIAN_BLOCK)
        .enumerate()
        .for_each(|(block, values)| {
            let mut rng = Pcg32::new(seed, SEED_STREAM);
            rng.advance(2 * (block * GAUSSIAN_BLOCK) as u64);
            let mut gauss = Gaussians::new(&mut rng);
            for v in values {
                *v = f(*v, gauss.next_value());
            }
        });
}

/// [`project_to_coarse_along`] with its independent rows spread over the pool.
fn par_project_to_coarse_along<const N: usize, const D: usize>(
    coeffs: &mut [f32],
    axis: usize,
    taps: &[f32],
) {
    let stride = N.pow(axis as u32);
    if axis + 1 < D {
        // Rows along this axis never leave a slab of N^(axis+1) values.
        let span = stride * N;
        let slabs = (coeffs.len() / span / (4 * rayon::current_num_threads())).max(1);
        coeffs
            .par_chunks_mut(span * slabs)
            .for_each(|slab| project_to_coarse_along::<N>(slab, axis, taps));
        return;
    }
    // The outermost axis: every row spans the tile. Cut each of the N planes into the same
    // column segments and give every task its segment of every plane.
    let tasks = (4 * rayon::current_num_threads())
        .min(stride.div_ceil(LANES))
        .max(1);
    let segment = stride.div_ceil(tasks).div_ceil(LANES) * LANES;
    let mut columns: Vec<Vec<&mut [f32]>> = Vec::new();
    for plane in coeffs.chunks_mut(stride) {
        for (t, piece) in plane.chunks_mut(segment).enumerate() {
            if columns.len() <= t {
                columns.push(Vec::with_capacity(N));
            }
            columns[t].push(piece);
        }
    }
    columns.par_iter_mut().for_each(|planes| {
        let mut rows = [[0.0f32; LANES]; N];
        let mut half = [[0.0f32; LANES]; N];
        let width = planes[0].len();
        for inner in (0..width).step_by(LANES) {
            let lanes = LANES.min(width - inner);
            for (j, lane_values) in rows.iter_mut().enumerate() {
                lane_values[..lanes].copy_from_slice(&planes[j][inner..inner + lanes]);
            }
            coarse_part_of_lanes::<N>(&mut rows, &mut half, taps);
            for (j, lane_values) in rows.iter().enumerate() {
                planes[j][inner..inner + lanes].copy_from_slice(&lane_values[..lanes]);
            }
        }
    });
}

/// Parts (output rows, points) per parallel fill task: about 16 tasks per thread, or whole
/// blocks of `block` parts (work the serial fill shares within a block) when there are enough
/// blocks for every thread to get a few.
fn parts_per_task(parts: usize, block: usize) -> usize {
    let threads = rayon::current_num_threads();
    let even = (parts / (16 * threads)).max(1);
    if block > 1 && parts / block >= 4 * threads {
        even.div_ceil(block) * block
    } else {
        even
    }
}

/// The steps of [`generate::run`] on the pool.
struct Parallel {
    seed: u64,
}

impl Steps for Parallel {
    fn gaussians(&mut self, coeffs: &mut [f32], f: impl Fn(f32, f32) -> f32 + Sync) {
        par_gaussians(coeffs, self.seed, f);
    }

    fn coarse_along<const N: usize, const D: usize>(
        &mut self,
        coeffs: &mut [f32],
        axis: usize,
        taps: &[f32],
    ) {
        par_project_to_coarse_along::<N, D>(coeffs, axis, taps);
    }

    fn variances<const N: usize, const D: usize>(
        &mut self,
        coeffs: &[f32],
        projected: bool,
    ) -> (f64, f64) {
        par_variances::<N, D>(coeffs, projected)
    }
}

impl<S: AsRef<[f32]> + AsMut<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`generate_with`](Self::generate_with) for a seed on the rayon thread pool: the same
    /// tile, bit for bit, for any `options`.
    ///
    /// The Gaussian stream is produced in blocks (PCG32 jumps to each block's start) and the
    /// coarse projection filters rows in parallel; the odd-offset copy, the projected variance
    /// and the ordered sums of the variances stay serial. Needs a little heap for the task
    /// lists (the tile still lives in `buffer` alone).
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{GenerateOptions, Tile};
    /// let options = GenerateOptions::new();
    /// let serial = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9)?;
    /// let parallel = Tile::<_, 16, 3>::par_generate(vec![0.0f32; 4096], 9, &options)?;
    /// assert_eq!(serial.coefficients(), parallel.coefficients());
    /// assert_eq!(serial.variance().to_bits(), parallel.variance().to_bits());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn par_generate(
        mut buffer: S,
        seed: u64,
        options: &GenerateOptions,
    ) -> Result<Self, Error> {
        let () = Self::HAS_BAND;
        Self::check_len(buffer.as_ref().len())?;
        let (plain, projected) =
            generate::run::<_, N, D>(&mut Parallel { seed }, buffer.as_mut(), options);
        Ok(Self::with_variances(buffer, plain, projected))
    }
}

/// The two single-band variances of a tile, as `Tile::from_coefficients` computes them.
fn par_variances<const N: usize, const D: usize>(coeffs: &[f32], projected: bool) -> (f64, f64) {
    let plain = if variance::uses_rows::<N, D>() {
        // The stencil values of a few planes at a time in parallel (one buffer per thread,
        // N^2 values each), their squares added in point order.
        let planes = if D == 3 { N } else { 1 };
        let threads = rayon::current_num_threads();
        let mut values: Vec<Vec<f32>> = (0..threads).map(|_| Vec::with_capacity(N * N)).collect();
        let mut sum = 0.0f64;
        for first in (0..planes).step_by(threads) {
            let batch = threads.min(planes - first);
            values[..batch]
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, v)| {
                    v.clear();
                    let z = first + k;
                    variance::stencil_values_by_rows::<N, D>(coeffs, z..z + 1, |x| v.push(x));
                });
            for v in values[..batch].iter().flatten() {
                let v = f64::from(*v);
                sum += v * v;
            }
        }
        sum / coeffs.len() as f64
    } else {
        variance::plain_variance::<N, D>(coeffs)
    };
    let projected = if D == 3 && projected {
        variance::projected_variance(coeffs, N, plain)
    } else {
        0.0
    };
    (plain, projected)
}

impl<S: AsRef<[f32]> + Sync, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`fill`](Self::fill) with the batch's parts (a grid's output rows, a slice's points)
    /// spread over the rayon thread pool: the same values, bit for bit.
    ///
    /// # Errors
    /// As [`fill`](Self::fill).
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Eval, Grid, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9)?;
    /// let grid = Grid::volume([0.1f32; 3], [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]], [32, 32, 8]);
    /// let (mut a, mut b) = (vec![0.0f32; 8192], vec![0.0f32; 8192]);
    /// tile.fill(&grid, &Eval::plain(), &mut a)?;
    /// tile.par_fill(&grid, &Eval::plain(), &mut b)?;
    /// assert_eq!(a, b);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn par_fill<B: Batch<D> + Sync + ?Sized, const K: usize>(
        &self,
        batch: &B,
        eval: &Eval<'_, D, K>,
        out: &mut [f32],
    ) -> Result<(), Error> {
        let (width, parts) = self.check_batch(batch, eval, out)?;
        if width == 0 || parts == 0 {
            return Ok(());
        }
        let per_task = parts_per_task(parts, batch.parts_per_block());
        out.par_chunks_mut(width * per_task)
            .enumerate()
            .for_each(|(task, part)| {
                let first = task * per_task;
                batch.fill_parts(self, eval, first..first + part.len() / width, part);
            });
        Ok(())
    }
}
