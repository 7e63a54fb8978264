//! Plain transcriptions the fast code is checked against: the paper's downsample and upsample
//! formulas, the documented Gaussian stream, the canonical loop of projected noise, and the
//! golden tiles recomputed.

use crate::golden::{self, fnv1a, GoldenTile};
use wavelet_noise::{GenerateOptions, Tile};

pub const A: [f32; 32] = wavelet_noise::filter::ANALYSIS_COEFFS;

/// Naive transcription of the paper's downsample formula, `to[i] = Σ_k a[k - 2i] from[k]` with
/// `k` ascending over `[2i-16, 2i+16)` (the half-open range: the published `<=` would read a
/// 33rd tap).
pub fn naive_downsample(from: &[f32], to: &mut [f32], n: usize, stride: usize) {
    for i in 0..n / 2 {
        let mut acc = 0.0f32;
        for k in (2 * i as i64 - 16)..(2 * i as i64 + 16) {
            let a = A[(k - 2 * i as i64 + 16) as usize];
            acc += a * from[k.rem_euclid(n as i64) as usize * stride];
        }
        to[i * stride] = acc;
    }
}

/// Naive transcription of the upsample formula: k in {i/2, i/2 + 1}.
pub fn naive_upsample(from: &[f32], to: &mut [f32], n: usize, stride: usize) {
    let p = |j: i64| [0.25f32, 0.75, 0.75, 0.25][(j + 2) as usize];
    for i in 0..n {
        let mut acc = 0.0f32;
        for k in (i / 2) as i64..=(i / 2 + 1) as i64 {
            acc += p(i as i64 - 2 * k) * from[k.rem_euclid((n / 2) as i64) as usize * stride];
        }
        to[i * stride] = acc;
    }
}

/// [`golden::TILE_HASHES`] recomputed: each entry's `(n, d, seed)` generated (with `options`,
/// or by `Tile::generate` for `None`) and hashed. The sizes come from the type parameters here,
/// so an entry whose `n` or `d` disagrees with them fails the comparison too.
pub fn golden_tiles(options: Option<&GenerateOptions>) -> [GoldenTile; 4] {
    let t = &golden::TILE_HASHES;
    [
        golden_tile::<16, 3>(t[0].seed, options),
        golden_tile::<8, 2>(t[1].seed, options),
        golden_tile::<32, 1>(t[2].seed, options),
        golden_tile::<4, 4>(t[3].seed, options),
    ]
}

fn golden_tile<const N: usize, const D: usize>(
    seed: u64,
    options: Option<&GenerateOptions>,
) -> GoldenTile {
    let buffer = vec![0.0f32; wavelet_noise::tile_len(N, D).expect("supported size")];
    let tile = match options {
        Some(options) => Tile::<_, N, D>::generate_with(buffer, seed, options),
        None => Tile::<_, N, D>::generate(buffer, seed),
    };
    GoldenTile {
        n: N,
        d: D,
        seed,
        hash: fnv1a(tile.expect("tile").coefficients()),
    }
}

/// The documented Gaussian stream: Box–Muller in f64 through libm on PCG32 words.
pub struct Gaussians<R> {
    pub rng: R,
    spare: Option<f32>,
}

impl<R: rand_core::Rng> Gaussians<R> {
    pub fn new(rng: R) -> Self {
        Gaussians { rng, spare: None }
    }
    /// The next value of the stream.
    pub fn next_value(&mut self) -> f32 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let u1 = ((self.rng.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64;
        let u2 = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let r = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(std::f64::consts::TAU * u2);
        self.spare = Some((r * s) as f32);
        (r * c) as f32
    }
}

/// The canonical loop of projected noise, transcribed without any of the fast path's devices:
/// every coefficient of the box in `k2`, `k1`, `k0` order, the `f32` weight as documented in
/// the core's `src/projected.rs`, terms of zero weight skipped. At a reduced point `r` and a
/// unit normal `nrm`; `basis` is the quadratic B-spline (`bspline::basis`), passed in so that
/// the core's unit tests can use this function (only plain types cross). Shared by the unit
/// tests of `src/projected.rs` and `tests/suite/canonical.rs`.
pub fn projected_reduced(
    c: &[f32],
    n: usize,
    r: [f64; 3],
    nrm: [f32; 3],
    basis: fn(f32) -> f32,
) -> f32 {
    let cell = r.map(libm::floor);
    let frac = [0, 1, 2].map(|i| (r[i] - cell[i]) as f32);
    let mut lo = [0i64; 3];
    let mut hi = [0i64; 3];
    for i in 0..3 {
        let ni = nrm[i];
        let support = 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5);
        lo[i] = libm::ceilf(frac[i] - support) as i64;
        hi[i] = libm::floorf(frac[i] + support) as i64;
    }
    let wrap = |axis: usize, k: i64| (cell[axis] as i64 + k).rem_euclid(n as i64) as usize;
    let mut sum = 0.0f32;
    for k2 in lo[2]..=hi[2] {
        for k1 in lo[1]..=hi[1] {
            for k0 in lo[0]..=hi[0] {
                let d = [
                    frac[0] - k0 as f32,
                    frac[1] - k1 as f32,
                    frac[2] - k2 as f32,
                ];
                let dot = nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2];
                let half = dot * 0.5;
                let w = [0, 1, 2].map(|i| basis(1.5 - d[i] + nrm[i] * half));
                if w.iter().all(|&x| x != 0.0) {
                    let idx = wrap(0, k0) + n * (wrap(1, k1) + n * wrap(2, k2));
                    sum += w[0] * w[1] * w[2] * c[idx];
                }
            }
        }
    }
    sum
}
