//! The published C code of Cook & DeRose 2005, appendix 1 (`GenerateNoiseTile`, `Downsample`,
//! `Upsample`, `WNoise`, `WProjectedNoise`, `WMultibandNoise`), transcribed line for line as the
//! baseline of the peer comparison: `int` indices through `mod()` with a run-time `n`, three
//! tile-sized buffers, the weight product formed per coefficient.
//!
//! Three deliberate departures, the crate's own fixes of the published code (docs/design.md lists
//! every departure), none of which changes the cost: the downsample loop is half-open
//! (`k < 2i + ARAD`; the published `<=` reads one tap past the coefficient array), the
//! projected support uses a float absolute value (the published integer `abs` truncates the
//! normal's component), and the odd-offset copy indexes the tile the same way on both sides.
//! The published copy fills `temp1[i++]` with `ix` outermost, so the value it adds at
//! `(x, y, z)` is the one at `(z + o, y + o, x + o)`: the tile is added to a shifted *and
//! transposed* copy of itself. [`OddOffsetCopy::Published`] keeps that loop as printed, and
//! tests/suite/published.rs shows both that the aligned copy gives the crate's tiles bit for bit and
//! that the published one differs from them by exactly the transposition. The Gaussian values
//! come from the crate's documented stream (PCG32, Box–Muller through libm), so for the sizes
//! the benches use (`N = 0 mod 4`) the transcription's tile has exactly the crate's bits and
//! only the algorithm is compared. (For `N = 2 mod 4` the offsets differ: the paper keeps an
//! odd `N/2`, half the period, where the crate shifts by `N/2 + 2`.)
#![allow(dead_code)]

use rand_core::Rng;
use rand_pcg::Pcg32;

const ARAD: i32 = 16;

const A_COEFFS: [f32; 32] = wavelet_noise::filter::ANALYSIS_COEFFS;

/// `int mod(int x, int n) { int m = x % n; return (m < 0) ? m + n : m; }`
#[inline]
fn modulo(x: i32, n: i32) -> i32 {
    let m = x % n;
    if m < 0 {
        m + n
    } else {
        m
    }
}

/// The Gaussian stream of `wavelet_noise::Tile::generate` (PCG32 with `SEED_STREAM`).
struct Gaussian {
    rng: Pcg32,
    spare: Option<f32>,
}

impl Gaussian {
    fn next(&mut self) -> f32 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let u1 = ((self.rng.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64);
        let u2 = (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let r = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(core::f64::consts::TAU * u2);
        self.spare = Some((r * s) as f32);
        (r * c) as f32
    }
}

fn downsample(from: &[f32], to: &mut [f32], n: i32, stride: i32) {
    let a = |k: i32| A_COEFFS[(k + ARAD) as usize];
    for i in 0..n / 2 {
        to[(i * stride) as usize] = 0.0;
        let mut k = 2 * i - ARAD;
        while k < 2 * i + ARAD {
            to[(i * stride) as usize] += a(k - 2 * i) * from[(modulo(k, n) * stride) as usize];
            k += 1;
        }
    }
}

fn upsample(from: &[f32], to: &mut [f32], n: i32, stride: i32) {
    let p = |k: i32| [0.25f32, 0.75, 0.75, 0.25][(k + 2) as usize];
    for i in 0..n {
        to[(i * stride) as usize] = 0.0;
        for k in i / 2..=i / 2 + 1 {
            to[(i * stride) as usize] += p(i - 2 * k) * from[(modulo(k, n / 2) * stride) as usize];
        }
    }
}

/// A tile made by `GenerateNoiseTile`, with its size (the published globals `noiseTileData`
/// and `noiseTileSize`).
pub struct PublishedTile {
    pub data: Vec<f32>,
    pub n: i32,
}

/// How [`generate_noise_tile_with`] ends: the odd-offset copy that evens out the variance of
/// even and odd coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OddOffsetCopy {
    /// The crate's copy: `(x, y, z)` gets the value at `(x + o, y + o, z + o)`.
    Aligned,
    /// The paper's loop as printed (`ix` outermost filling `temp1[i++]`): `(x, y, z)` gets the
    /// value at `(z + o, y + o, x + o)`.
    Published,
    /// No copy: the tile right after step 4, the values both copies read.
    Skipped,
}

/// `GenerateNoiseTile(n, olap)` for a 3D tile, with the crate's odd-offset copy.
pub fn generate_noise_tile(n: i32, seed: u64) -> PublishedTile {
    generate_noise_tile_with(n, seed, OddOffsetCopy::Aligned)
}

/// `GenerateNoiseTile(n, olap)` for a 3D tile, ending with the odd-offset copy `copy`.
pub fn generate_noise_tile_with(n: i32, seed: u64, copy: OddOffsetCopy) -> PublishedTile {
    let mut n = n;
    if n % 2 != 0 {
        n += 1; // tile size must be even
    }
    let sz = (n * n * n) as usize;
    let mut temp1 = vec![0.0f32; sz];
    let mut temp2 = vec![0.0f32; sz];
    let mut noise = vec![0.0f32; sz];
    let mut gauss = Gaussian {
        rng: Pcg32::new(seed, wavelet_noise::SEED_STREAM),
        spare: None,
    };
    // Step 1. Fill the tile with random numbers.
    for v in noise.iter_mut() {
        *v = gauss.next();
    }
    // Steps 2 and 3. Downsample and upsample the tile.
    for iy in 0..n {
        for iz in 0..n {
            // each x row
            let i = (iy * n + iz * n * n) as usize;
            downsample(&noise[i..], &mut temp1[i..], n, 1);
            upsample(&temp1[i..], &mut temp2[i..], n, 1);
        }
    }
    for ix in 0..n {
        for iz in 0..n {
            // each y row
            let i = (ix + iz * n * n) as usize;
            downsample(&temp2[i..], &mut temp1[i..], n, n);
            upsample(&temp1[i..], &mut temp2[i..], n, n);
        }
    }
    for ix in 0..n {
        for iy in 0..n {
            // each z row
            let i = (ix + iy * n) as usize;
            downsample(&temp2[i..], &mut temp1[i..], n, n * n);
            upsample(&temp1[i..], &mut temp2[i..], n, n * n);
        }
    }
    // Step 4. Subtract out the coarse-scale contribution.
    for i in 0..sz {
        noise[i] -= temp2[i];
    }
    // Avoid even/odd variance difference by adding an odd-offset version of noise to itself.
    let mut offset = n / 2;
    if offset % 2 == 0 {
        offset += 1;
    }
    let mut i = 0;
    match copy {
        OddOffsetCopy::Aligned => {
            for iz in 0..n {
                for iy in 0..n {
                    for ix in 0..n {
                        temp1[i] = noise[(modulo(ix + offset, n)
                            + modulo(iy + offset, n) * n
                            + modulo(iz + offset, n) * n * n)
                            as usize];
                        i += 1;
                    }
                }
            }
        }
        OddOffsetCopy::Published => {
            for ix in 0..n {
                for iy in 0..n {
                    for iz in 0..n {
                        temp1[i] = noise[(modulo(ix + offset, n)
                            + modulo(iy + offset, n) * n
                            + modulo(iz + offset, n) * n * n)
                            as usize];
                        i += 1;
                    }
                }
            }
        }
        OddOffsetCopy::Skipped => return PublishedTile { data: noise, n },
    }
    for i in 0..sz {
        noise[i] += temp1[i];
    }
    PublishedTile { data: noise, n }
}

impl PublishedTile {
    /// `WNoise(p)`: non-projected 3D noise.
    pub fn w_noise(&self, p: [f32; 3]) -> f32 {
        let n = self.n;
        let mut mid = [0i32; 3];
        let mut w = [[0.0f32; 3]; 3];
        let mut c = [0i32; 3];
        let mut result = 0.0f32;
        // Evaluate quadratic B-spline basis functions.
        for i in 0..3 {
            mid[i] = (f64::from(p[i]) - 0.5).ceil() as i32;
            let t = (f64::from(mid[i]) - (f64::from(p[i]) - 0.5)) as f32;
            w[i][0] = t * t / 2.0;
            w[i][2] = (1.0 - t) * (1.0 - t) / 2.0;
            w[i][1] = 1.0 - w[i][0] - w[i][2];
        }
        // Evaluate noise by weighting noise coefficients by basis function values.
        for f2 in -1..=1i32 {
            for f1 in -1..=1i32 {
                for f0 in -1..=1i32 {
                    let f = [f0, f1, f2];
                    let mut weight = 1.0f32;
                    for i in 0..3 {
                        c[i] = modulo(mid[i] + f[i], n);
                        weight *= w[i][(f[i] + 1) as usize];
                    }
                    result += weight * self.data[(c[2] * n * n + c[1] * n + c[0]) as usize];
                }
            }
        }
        result
    }

    /// `WProjectedNoise(p, normal)`: 3D noise projected onto the surface with normal `normal`.
    pub fn w_projected_noise(&self, p: [f32; 3], normal: [f32; 3]) -> f32 {
        let n = self.n;
        let mut min = [0i32; 3];
        let mut max = [0i32; 3];
        let mut result = 0.0f32;
        // Bound the support of the basis functions for this projection direction.
        for i in 0..3 {
            let support =
                3.0 * normal[i].abs() + 3.0 * ((1.0 - normal[i] * normal[i]) / 2.0).sqrt();
            min[i] = (p[i] - support).ceil() as i32;
            max[i] = (p[i] + support).floor() as i32;
        }
        // Loop over the noise coefficients within the bound.
        for c2 in min[2]..=max[2] {
            for c1 in min[1]..=max[1] {
                for c0 in min[0]..=max[0] {
                    let c = [c0, c1, c2];
                    let mut dot = 0.0f32;
                    let mut weight = 1.0f32;
                    // Dot the normal with the vector from c to p.
                    for i in 0..3 {
                        dot += normal[i] * (p[i] - c[i] as f32);
                    }
                    // Evaluate the basis function at c moved halfway to p along the normal.
                    for i in 0..3 {
                        let t = (c[i] as f32 + normal[i] * dot / 2.0) - (p[i] - 1.5);
                        let t1 = t - 1.0;
                        let t2 = 2.0 - t;
                        let t3 = 3.0 - t;
                        weight *= if t <= 0.0 || t >= 3.0 {
                            0.0
                        } else if t < 1.0 {
                            t * t / 2.0
                        } else if t < 2.0 {
                            1.0 - (t1 * t1 + t2 * t2) / 2.0
                        } else {
                            t3 * t3 / 2.0
                        };
                    }
                    // Evaluate noise by weighting noise coefficients by basis function values.
                    result += weight
                        * self.data
                            [(modulo(c2, n) * n * n + modulo(c1, n) * n + modulo(c0, n)) as usize];
                }
            }
        }
        result
    }

    /// `WMultibandNoise(p, s, normal, firstBand, nbands, w)`, plain (`normal == None`) or
    /// projected.
    pub fn w_multiband_noise(
        &self,
        p: [f32; 3],
        s: f32,
        normal: Option<[f32; 3]>,
        first_band: i32,
        w: &[f32],
    ) -> f32 {
        let nbands = w.len() as i32;
        let mut q = [0.0f32; 3];
        let mut result = 0.0f32;
        let mut variance = 0.0f32;
        let mut b = 0;
        while b < nbands && s + ((first_band + b) as f32) < 0.0 {
            for i in 0..=2 {
                q[i] = 2.0 * p[i] * 2.0f32.powi(first_band + b);
            }
            result += match normal {
                Some(nrm) => w[b as usize] * self.w_projected_noise(q, nrm),
                None => w[b as usize] * self.w_noise(q),
            };
            b += 1;
        }
        for wb in w {
            variance += wb * wb;
        }
        // Adjust the noise so it has a variance of 1.
        if variance != 0.0 {
            let v = if normal.is_some() { 0.296 } else { 0.210 };
            result /= (variance * v).sqrt();
        }
        result
    }
}
