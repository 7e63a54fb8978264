//! The noise tile: Cook & DeRose 2005, section 3.2 and appendix 1 (`GenerateNoiseTile`),
//! built in the caller's buffer with O(N) stack and nothing else.
//!
//! The pipeline has four steps: Gaussian values `R`; their coarse part (downsample and
//! upsample along every axis, in place); `R - coarse`, with `R` replayed from a copy of the
//! generator; and the odd-offset copy. [`run`] is that sequence, written once; a [`Steps`]
//! implementation says how each step runs: one after the other on the caller's thread, or
//! (feature `rayon`, `src/parallel.rs`) spread over a thread pool with the same bits.

use rand_core::Rng;
use rand_pcg::Pcg32;

use crate::filter::{downsample_lanes, upsample_lanes, AnalysisFilter};
use crate::float::LANES;
use crate::gaussian::{Gaussians, SEED_STREAM};
use crate::tile::Tile;
use crate::{variance, Error};

/// How [`Tile::generate_with`] builds a tile.
///
/// The default is the paper's construction, and gives the same bits as [`Tile::generate`].
///
/// # Examples
/// ```
/// use wavelet_noise::filter::{AnalysisFilter, Truncation};
/// use wavelet_noise::{GenerateOptions, Tile};
///
/// // Radius 4 does a quarter of the published filter's work and leaves about twice as much
/// // of the tile's energy below its band (docs/tradeoffs.md has the measurements).
/// let fast = GenerateOptions::new().with_filter(AnalysisFilter::exact(4, Truncation::Drop)?);
/// let tile = Tile::<_, 32, 2>::generate_with(vec![0.0f32; 32 * 32], 7, &fast)?;
/// assert!(tile.sample([3.5f32, 1.25]).is_finite());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct GenerateOptions {
    /// The analysis filter of the downsample step; [`AnalysisFilter::PUBLISHED`] by default.
    pub filter: AnalysisFilter,
    /// Whether a 3D tile computes its projected variance (the normalisation of
    /// [`Tile::multiband_projected`]); on by default. It costs up to 12 M multiply-adds (about
    /// 10 ms for N >= 32). Off skips it: the tile's
    /// [`projected_variance`](Tile::projected_variance) is then 0 and `multiband_projected`
    /// returns 0, as for tiles of other dimensions. Ignored unless `D = 3`.
    pub projected_variance: bool,
}

impl GenerateOptions {
    /// The default options: the published construction.
    pub const fn new() -> Self {
        GenerateOptions {
            filter: AnalysisFilter::PUBLISHED,
            projected_variance: true,
        }
    }

    /// These options with the analysis filter `filter`.
    pub const fn with_filter(mut self, filter: AnalysisFilter) -> Self {
        self.filter = filter;
        self
    }

    /// These options with the projected variance computed (`true`, the default) or skipped.
    pub const fn with_projected_variance(mut self, compute: bool) -> Self {
        self.projected_variance = compute;
        self
    }
}

impl Default for GenerateOptions {
    /// [`GenerateOptions::new`].
    fn default() -> Self {
        Self::new()
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for u64 {}
    impl<R: rand_core::Rng + Clone> Sealed for &mut R {}
}

/// Where the Gaussian values of a tile come from, for [`Tile::generate_with`]: a seed
/// (`u64`, the stream of [`Tile::generate`]) or a caller's generator (`&mut R`, the stream of
/// [`Tile::generate_with_rng`]).
pub trait RandomSource: sealed::Sealed {
    #[doc(hidden)]
    fn run_serial<const N: usize, const D: usize>(
        self,
        coeffs: &mut [f32],
        options: &GenerateOptions,
    ) -> (f64, f64);
}

impl RandomSource for u64 {
    fn run_serial<const N: usize, const D: usize>(
        self,
        coeffs: &mut [f32],
        options: &GenerateOptions,
    ) -> (f64, f64) {
        (&mut Pcg32::new(self, SEED_STREAM)).run_serial::<N, D>(coeffs, options)
    }
}

impl<R: Rng + Clone> RandomSource for &mut R {
    fn run_serial<const N: usize, const D: usize>(
        self,
        coeffs: &mut [f32],
        options: &GenerateOptions,
    ) -> (f64, f64) {
        let mut steps = Serial {
            rng: self,
            replay: None,
        };
        run::<_, N, D>(&mut steps, coeffs, options)
    }
}

/// How the steps of [`run`] are carried out. Every implementation gives the same bits.
pub(crate) trait Steps {
    /// `coeffs[i] = f(coeffs[i], g_i)` with `g` the tile's Gaussian stream from its start.
    /// The pipeline calls it twice: to draw `R`, and to replay it.
    fn gaussians(&mut self, coeffs: &mut [f32], f: impl Fn(f32, f32) -> f32 + Sync);

    /// Replace every row along `axis` by its coarse part, `upsample(downsample(row))`
    /// ([`project_to_coarse_along`]).
    fn coarse_along<const N: usize, const D: usize>(
        &mut self,
        coeffs: &mut [f32],
        axis: usize,
        taps: &[f32],
    );

    /// Add the copy shifted by the odd offset ([`add_odd_offset_copy`]).
    fn odd_offset_copy<const N: usize, const D: usize>(&mut self, coeffs: &mut [f32]) {
        add_odd_offset_copy::<N, D>(coeffs);
    }

    /// The plain and (for `D = 3`, if asked) the projected single-band variance.
    fn variances<const N: usize, const D: usize>(
        &mut self,
        coeffs: &[f32],
        projected: bool,
    ) -> (f64, f64);
}

/// The pipeline: the tile for `steps`' Gaussian stream in `coeffs` (exactly `N^D` values),
/// and its plain and projected variances.
pub(crate) fn run<P: Steps, const N: usize, const D: usize>(
    steps: &mut P,
    coeffs: &mut [f32],
    options: &GenerateOptions,
) -> (f64, f64) {
    // Step 1: the random values.
    steps.gaussians(coeffs, |_, g| g);
    // Steps 2 and 3: the coarse part, in place, axis by axis.
    for axis in 0..D {
        steps.coarse_along::<N, D>(coeffs, axis, options.filter.taps());
    }
    // Step 4: noise = R - coarse, with R replayed.
    steps.gaussians(coeffs, |coarse, g| g - coarse);
    steps.odd_offset_copy::<N, D>(coeffs);
    steps.variances::<N, D>(coeffs, options.projected_variance)
}

/// The steps one after the other on the caller's thread. The generator is cloned before the
/// first draw: the copy replays the same values after the coarse part has been computed in
/// place, which is what lets the tile be built in the caller's buffer alone (the published
/// code needs three buffers).
struct Serial<'a, R> {
    rng: &'a mut R,
    replay: Option<R>,
}

impl<R: Rng + Clone> Steps for Serial<'_, R> {
    fn gaussians(&mut self, coeffs: &mut [f32], f: impl Fn(f32, f32) -> f32 + Sync) {
        let rng = match &mut self.replay {
            Some(replay) => replay,
            None => {
                self.replay = Some(self.rng.clone());
                &mut *self.rng
            }
        };
        let mut gauss = Gaussians::new(rng);
        for c in coeffs.iter_mut() {
            *c = f(*c, gauss.next_value());
        }
    }

    fn coarse_along<const N: usize, const D: usize>(
        &mut self,
        coeffs: &mut [f32],
        axis: usize,
        taps: &[f32],
    ) {
        project_to_coarse_along::<N>(coeffs, axis, taps);
    }

    fn variances<const N: usize, const D: usize>(
        &mut self,
        coeffs: &[f32],
        projected: bool,
    ) -> (f64, f64) {
        variances::<N, D>(coeffs, projected)
    }
}

/// The plain and projected variances of a tile, one after the other.
pub(crate) fn variances<const N: usize, const D: usize>(
    coeffs: &[f32],
    projected: bool,
) -> (f64, f64) {
    let plain = variance::plain_variance::<N, D>(coeffs);
    let projected = if D == 3 && projected {
        variance::projected_variance(coeffs, N, plain)
    } else {
        0.0
    };
    (plain, projected)
}

impl<S: AsRef<[f32]> + AsMut<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Fill `buffer` with the tile for `seed`.
    ///
    /// The tile is the paper's: `N^D` standard normal values `R`, minus what the
    /// half-resolution grid represents of them (downsample and upsample along every axis), plus
    /// a copy of itself shifted by an odd offset on every axis: `N/2 + 1` if `N/2` is even (the
    /// paper's rule), `N/2 + 2` if `N/2` is odd and `N > 2` (a shift by exactly half the period
    /// would make the tile invariant under it). The same
    /// `(N, D, seed)` gives the same bits on every platform and build, whatever `buffer` held.
    ///
    /// The random stream is PCG32 with state `seed` and stream [`SEED_STREAM`]; this is
    /// [`generate_with_rng`](Self::generate_with_rng) with that generator.
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values.
    ///
    /// `N = 2` in 1D does not compile (there is no band to build):
    /// ```compile_fail
    /// let tile = wavelet_noise::Tile::<_, 2, 1>::generate([0.0f32; 2], 1);
    /// ```
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let mut storage = vec![0.0f32; 32 * 32 * 32];
    /// let tile = Tile::<_, 32, 3>::generate(&mut storage[..], 1)?;
    /// assert!((tile.variance() - 0.19).abs() < 0.02);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn generate(buffer: S, seed: u64) -> Result<Self, Error> {
        Self::generate_with(buffer, seed, &GenerateOptions::new())
    }

    /// Fill `buffer` with a tile whose Gaussian values come from `rng`.
    ///
    /// The generator is cloned once: the copy replays the same values after the coarse part
    /// has been computed in place, which is what lets the tile be built in the caller's buffer
    /// alone (the published code needs three buffers). `rng` advances past the `N^D` normal
    /// values it supplied (`N^D` 64-bit words).
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values; `rng` is untouched
    /// then.
    pub fn generate_with_rng<R: Rng + Clone>(buffer: S, rng: &mut R) -> Result<Self, Error> {
        Self::generate_with(buffer, rng, &GenerateOptions::new())
    }

    /// [`generate`](Self::generate) (for a `u64` seed) or
    /// [`generate_with_rng`](Self::generate_with_rng) (for a `&mut` generator) with the
    /// construction `options` asks for. The default options give the same bits as those two.
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values; a generator is
    /// untouched then.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::filter::{AnalysisFilter, Truncation};
    /// use wavelet_noise::{GenerateOptions, Tile};
    /// let a = Tile::<_, 16, 2>::generate_with([0.0f32; 256], 9, &GenerateOptions::new())?;
    /// let b = Tile::<_, 16, 2>::generate([0.0f32; 256], 9)?;
    /// assert_eq!(a.coefficients(), b.coefficients());
    /// let short = GenerateOptions::new().with_filter(AnalysisFilter::exact(8, Truncation::Rescale)?);
    /// let c = Tile::<_, 16, 2>::generate_with([0.0f32; 256], 9, &short)?;
    /// assert_ne!(a.coefficients(), c.coefficients());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn generate_with(
        mut buffer: S,
        source: impl RandomSource,
        options: &GenerateOptions,
    ) -> Result<Self, Error> {
        let () = Self::HAS_BAND;
        Self::check_len(buffer.as_ref().len())?;
        let (plain, projected) = source.run_serial::<N, D>(buffer.as_mut(), options);
        Ok(Self::with_variances(buffer, plain, projected))
    }
}

/// Replace every row along `axis` by its coarse part, `upsample(downsample(row))`.
///
/// Rows are independent, so [`LANES`] of them are filtered side by side: along axis 0 that
/// many consecutive rows (gathered across), along the strided axes that many neighbouring
/// columns, which turns the cache-hostile stride-`N^axis` walk into reads of whole lines.
/// Every row gets exactly the arithmetic of the one-row filters (`64 N` bytes of stack).
pub(crate) fn project_to_coarse_along<const N: usize>(
    coeffs: &mut [f32],
    axis: usize,
    taps: &[f32],
) {
    // At most N^D, the length of the tile's coefficients: wrapping only drops the
    // overflow paths.
    let stride = N.wrapping_pow(axis as u32);
    let span = stride.wrapping_mul(N);
    let mut rows = [[0.0f32; LANES]; N];
    let mut half = [[0.0f32; LANES]; N];
    let mut filter =
        |rows: &mut [[f32; LANES]; N]| coarse_part_of_lanes::<N>(rows, &mut half, taps);
    if axis == 0 {
        // Up to LANES consecutive rows at a time, gathered lane-wise (row l into lane l).
        for block in coeffs.chunks_mut(N * LANES) {
            for (l, row) in block.chunks_exact(N).enumerate() {
                for (lane_values, &v) in rows.iter_mut().zip(row) {
                    if let Some(slot) = lane_values.get_mut(l) {
                        *slot = v;
                    }
                }
            }
            filter(&mut rows);
            for (l, row) in block.chunks_exact_mut(N).enumerate() {
                for (v, lane_values) in row.iter_mut().zip(rows.iter()) {
                    if let Some(&x) = lane_values.get(l) {
                        *v = x;
                    }
                }
            }
        }
        return;
    }
    if span == 0 {
        return;
    }
    // Rows along a strided axis never leave a slab of `span` values; `get` keeps every access
    // within it without a panic path (the ranges always fit).
    for slab in coeffs.chunks_mut(span) {
        for inner in (0..stride).step_by(LANES) {
            let lanes = LANES.min(stride.saturating_sub(inner));
            for (j, lane_values) in crate::indexed(rows.iter_mut()) {
                // Within the slab (a wrapped index would be out of it too).
                let at = inner.wrapping_add(j.wrapping_mul(stride));
                if let (Some(dst), Some(src)) = (
                    lane_values.get_mut(..lanes),
                    slab.get(at..at.wrapping_add(lanes)),
                ) {
                    dst.copy_from_slice(src);
                }
            }
            filter(&mut rows);
            for (j, lane_values) in crate::indexed(rows.iter()) {
                let at = inner.wrapping_add(j.wrapping_mul(stride));
                if let (Some(dst), Some(src)) = (
                    slab.get_mut(at..at.wrapping_add(lanes)),
                    lane_values.get(..lanes),
                ) {
                    dst.copy_from_slice(src);
                }
            }
        }
    }
}

/// `upsample(downsample(row))` of the [`LANES`] rows held lane-wise in `rows`, in place.
#[inline]
pub(crate) fn coarse_part_of_lanes<const N: usize>(
    rows: &mut [[f32; LANES]; N],
    half: &mut [[f32; LANES]; N],
    taps: &[f32],
) {
    downsample_lanes(taps, &rows[..], &mut half[..N / 2]);
    upsample_lanes(&half[..N / 2], &mut rows[..]);
}

/// The odd offset: `N/2 + 1` if `N/2` is even (the paper's rule), `N/2 + 2` if it is odd.
///
/// The paper keeps an odd `N/2` as it is, but a copy shifted by exactly half the period makes
/// the sum invariant under that shift (`x` and `x + N/2` get the same two terms), so a tile of
/// size `N = 2 (mod 4)` would repeat itself along the diagonal. `N = 2` has no other odd
/// offset.
pub(crate) const fn odd_offset(n: usize) -> usize {
    let o = n / 2;
    if o.is_multiple_of(2) {
        o + 1
    } else if n > 2 {
        o + 2
    } else {
        o
    }
}

pub(crate) const fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// The index of the row that row `r` (of rows along axis 0, over `axes` further axes) moves to
/// when each of those axes' coordinates gains `o` modulo N.
pub(crate) fn shifted_row<const N: usize>(r: usize, axes: usize, o: usize) -> usize {
    let (mut r, mut out, mut stride) = (r, 0, 1);
    for _ in 0..axes {
        out += ((r % N + o) % N) * stride;
        r /= N;
        stride *= N;
    }
    out
}

/// `noise[x] += noise[(x + o) mod N]` on every axis at once, in place.
///
/// Adding a copy shifted by an odd amount evens out the variance difference between even and
/// odd coefficient positions that the downsample/upsample pair leaves. The shift permutes the
/// rows along axis 0 (each row moves by `o` on axes 1.. and rotates by `o` within itself), so
/// the add walks the cycles of that permutation and keeps one row of the cycle on the stack:
/// no second buffer is needed.
///
/// The coordinates are shifted in the same order on both sides: the point `(x, y, z)` gets
/// `(x + o, y + o, z + o)`. The published loop fills its copy with the first axis outermost
/// and so adds the transposed point `(z + o, y + o, x + o)` (docs/design.md).
pub(crate) fn add_odd_offset_copy<const N: usize, const D: usize>(coeffs: &mut [f32]) {
    let o = odd_offset(N);
    let rows = coeffs.len() / N;
    // Every cycle of the row shift passes exactly once through a row whose axis-1 coordinate
    // is below gcd(o, N) (for D = 1 the single row is its own cycle).
    let cycle_starts = if D == 1 { 1 } else { gcd(o, N) };
    let shift_row = |r: usize| shifted_row::<N>(r, D - 1, o);
    let mut first = [0.0f32; N];
    for start in 0..rows {
        if D > 1 && start % N >= cycle_starts {
            continue;
        }
        first.copy_from_slice(&coeffs[start * N..start * N + N]);
        let mut cur = start;
        loop {
            let next = shift_row(cur);
            for x in 0..N {
                let src = if next == start {
                    first[(x + o) % N]
                } else {
                    coeffs[next * N + (x + o) % N]
                };
                coeffs[cur * N + x] += src;
            }
            if next == start {
                break;
            }
            cur = next;
        }
    }
}
