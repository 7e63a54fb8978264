//! Parallel generation and fills on the rayon thread pool (feature `rayon`), with the bits of
//! the serial calls.
//!
//! Only work that is independent in the serial definition runs in parallel: blocks of the
//! Gaussian stream (PCG32 jumps ahead exactly), rows of the coarse projection, slabs of the
//! odd-offset copy, rows of a fill.
//! The projected variance (a fixed-size autocorrelation sum) stays serial. Every sum keeps its
//! serial order: where the
//! serial code adds values one after the other (the variances), the values are computed in
//! parallel and added in order afterwards.

use std::vec::Vec;

use rand_pcg::Pcg32;
use rayon::prelude::*;

use crate::eval::Eval;
use crate::fill::Batch;
use crate::float::LANES;
use crate::gaussian::{Gaussians, SEED_STREAM};
use crate::generate::{
    self, coarse_part_of_lanes, gcd, odd_offset, project_to_coarse_along, shifted_row, Steps,
};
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

/// [`add_odd_offset_copy`](generate::add_odd_offset_copy) with the slabs along the outermost
/// axis spread over the pool.
///
/// The shift takes slab `z` (the values with outermost coordinate `z`) to slab `z - o`, so slab
/// `z` gains the old values of slab `z + o`. The slabs are walked along the cycles
/// `z, z + o, z + 2o, …` (modulo N): a task takes a stretch of a cycle in that order, reading
/// each slab before its own turn comes, and the slab after its stretch, which another task
/// changes, is copied beforehand. Every value gains the same old value as in the serial walk.
fn par_add_odd_offset_copy<const N: usize, const D: usize>(coeffs: &mut [f32]) {
    if D == 1 {
        return generate::add_odd_offset_copy::<N, D>(coeffs);
    }
    let o = odd_offset(N);
    let slab = N.pow(D as u32 - 1);
    let cycles = gcd(o, N);
    let length = N / cycles;
    let tasks_per_cycle = (4 * rayon::current_num_threads())
        .div_ceil(cycles)
        .clamp(1, length);
    let stretch = length.div_ceil(tasks_per_cycle);
    // The stretches, each with a copy of the slab that follows it.
    let mut stretches: Vec<(Vec<usize>, Vec<f32>)> = Vec::new();
    for first in 0..cycles {
        let order: Vec<usize> = (0..length).map(|k| (first + k * o) % N).collect();
        for part in order.chunks(stretch) {
            let after = part.last().map_or(0, |&z| (z + o) % N);
            let copy = coeffs[after * slab..(after + 1) * slab].to_vec();
            stretches.push((part.to_vec(), copy));
        }
    }
    let mut slabs: Vec<Option<&mut [f32]>> = coeffs.chunks_mut(slab).map(Some).collect();
    let mut tasks: Vec<(Vec<&mut [f32]>, Vec<f32>)> = stretches
        .into_iter()
        .map(|(part, copy)| {
            let mine = part.iter().filter_map(|&z| slabs[z].take()).collect();
            (mine, copy)
        })
        .collect();
    tasks.par_iter_mut().for_each(|(mine, after)| {
        for i in 0..mine.len() {
            let (head, tail) = mine.split_at_mut(i + 1);
            let src: &[f32] = tail.first().map_or(after.as_slice(), |s| &s[..]);
            add_shifted_slab::<N, D>(head[i], src, o);
        }
    });
}

/// `dst[x, y, …] += src[x + o, y + o, …]` (modulo N) over one slab of `N^(D-1)` values.
fn add_shifted_slab<const N: usize, const D: usize>(dst: &mut [f32], src: &[f32], o: usize) {
    for (r, row) in dst.chunks_exact_mut(N).enumerate() {
        let from = shifted_row::<N>(r, D - 2, o);
        let src = &src[from * N..from * N + N];
        for (x, v) in row.iter_mut().enumerate() {
            *v += src[(x + o) % N];
        }
    }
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

    fn odd_offset_copy<const N: usize, const D: usize>(&mut self, coeffs: &mut [f32]) {
        par_add_odd_offset_copy::<N, D>(coeffs);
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
    /// coarse projection filters rows and the odd-offset copy adds slabs in parallel; the
    /// projected variance and the ordered sums of the variances stay serial. Needs a little
    /// heap for the task lists and a few copied slabs (the tile still lives in `buffer`).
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
        // The floats of a part: its points times the mode's floats per point.
        let part_len = width * eval.floats_per_point();
        out.par_chunks_mut(part_len * per_task)
            .enumerate()
            .for_each(|(task, part)| {
                let first = task * per_task;
                batch.fill_parts(self, eval, first..first + part.len() / part_len, part);
            });
        Ok(())
    }
}
