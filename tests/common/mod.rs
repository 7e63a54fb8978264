//! Helpers shared by the integration tests: naive transcriptions of the paper's formulas, a
//! DFT, the golden values and their hash. Each test binary uses a subset.
#![allow(dead_code)]

pub use wavelet_noise_testkit::golden;

pub use golden::{fnv1a, GoldenTile};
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

/// Fraction of the energy of a periodic D-dimensional grid (side n, axis 0 fastest) at
/// frequencies with every |k_i| < n/4, by a separable DFT in f64.
pub fn energy_below_band(values: &[f32], n: usize, d: usize) -> f64 {
    let mut re: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    let mut im = vec![0.0f64; re.len()];
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|j| {
            let a = -2.0 * std::f64::consts::PI * j as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    let mut stride = 1;
    for _ in 0..d {
        let mut row_re = vec![0.0; n];
        let mut row_im = vec![0.0; n];
        for start in 0..re.len() {
            if (start / stride) % n != 0 {
                continue;
            }
            for k in 0..n {
                let (mut sr, mut si) = (0.0, 0.0);
                for j in 0..n {
                    let idx = start + j * stride;
                    let w = (j * k) % n;
                    sr += re[idx] * cos[w] - im[idx] * sin[w];
                    si += re[idx] * sin[w] + im[idx] * cos[w];
                }
                row_re[k] = sr;
                row_im[k] = si;
            }
            for k in 0..n {
                re[start + k * stride] = row_re[k];
                im[start + k * stride] = row_im[k];
            }
        }
        stride *= n;
    }
    let (mut below, mut total) = (0.0, 0.0);
    for idx in 0..re.len() {
        let e = re[idx] * re[idx] + im[idx] * im[idx];
        total += e;
        let mut rest = idx;
        let mut inside = true;
        for _ in 0..d {
            let k = rest % n;
            rest /= n;
            let signed = if k > n / 2 { n - k } else { k };
            inside &= signed < n / 4;
        }
        if inside {
            below += e;
        }
    }
    below / total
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
    pub fn next(&mut self) -> f32 {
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

/// A small deterministic generator for test points (xorshift64*).
pub struct Points(pub u64);

impl Points {
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}
