//! `Decorrelation::Aperiodic`: noise that does not repeat, measured against the periodic bands
//! (`Decorrelation::Offsets`) on the same tiles. Run with `--nocapture` to see the figures.
//!
//! - correlation between the noise at `p` and at `p + k N e` (one band: `N` is its period) for
//!   `k` up to `2^20`, along the axes and the diagonal: at most 0.05;
//! - the variance within 1% of the periodic noise's;
//! - the energy below the band (the spectrum figure of the tile test: every `|k_i|` below a
//!   quarter cycle per lattice unit) at most 1.5 times the periodic noise's;
//! - continuity, and the same bits from `multiband` and the fills.

use crate::common;
use common::Points;
use wavelet_noise::{Bands, Decorrelation, Tile};
use wavelet_noise_testkit::spectrum::band_energy;

/// One band at frequency exponent 0 (the tile's lattice at unit spacing, period `N`).
fn one_band(decorrelation: Decorrelation) -> Bands<1> {
    Bands::new(-1, [1.0])
        .unwrap()
        .with_decorrelation(decorrelation)
}

fn tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    Tile::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap()
}

/// Pearson's correlation of two samples.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (&x, &y) in a.iter().zip(b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma) * (x - ma);
        bb += (y - mb) * (y - mb);
    }
    ab / libm::sqrt(aa * bb)
}

/// The lag multiples checked: near ones and far ones, up to `2^20`.
const MULTIPLES: [f64; 8] = [1.0, 2.0, 3.0, 5.0, 8.0, 1024.0, 65_537.0, 1_048_576.0];

/// The largest |correlation| between `f(p)` and `f(p + k · period · direction)` over the
/// multiples and the directions (the axes and the main diagonal), at `count` random points in
/// `[0, 4096 · period)^D` (a wide region: the aperiodic noise draws its offsets per cell, and
/// the estimate needs many cells).
fn worst_lag_correlation<const D: usize>(
    period: f64,
    count: usize,
    seed: u64,
    f: impl Fn([f64; D]) -> f32,
) -> f64 {
    let mut rng = Points(seed);
    let points: Vec<[f64; D]> = (0..count)
        .map(|_| core::array::from_fn(|_| rng.unit() * 4096.0 * period))
        .collect();
    let here: Vec<f64> = points.iter().map(|&p| f64::from(f(p))).collect();
    let mut worst = 0.0f64;
    for direction in 0..=D {
        for k in MULTIPLES {
            let there: Vec<f64> = points
                .iter()
                .map(|p| {
                    let mut q = *p;
                    for (axis, x) in q.iter_mut().enumerate() {
                        if direction == D || direction == axis {
                            *x += k * period;
                        }
                    }
                    f64::from(f(q))
                })
                .collect();
            let c = correlation(&here, &there);
            worst = worst.max(c.abs());
        }
    }
    worst
}

fn check_lags<const N: usize, const D: usize>(seed: u64, count: usize) {
    let t = tile::<N, D>(seed);
    let aperiodic = one_band(Decorrelation::Aperiodic);
    let periodic = one_band(Decorrelation::Offsets);
    let t = &t;
    let far = |b: Bands<1>| move |p: [f64; D]| t.multiband(p, &b, f32::NEG_INFINITY);
    let a = worst_lag_correlation::<D>(N as f64, count, seed, far(aperiodic));
    let p = worst_lag_correlation::<D>(N as f64, count / 8, seed, far(periodic));
    println!("N={N} D={D} seed {seed}: worst |correlation| at lags k N: aperiodic {a:.4}, periodic {p:.4}");
    assert!(a <= 0.05, "N={N} D={D}: {a}");
    // The periodic band repeats exactly: the test sees repetition where there is some.
    assert!(p > 0.999, "N={N} D={D}: {p}");
}

#[test]
fn one_band_does_not_repeat_at_multiples_of_the_period() {
    check_lags::<64, 2>(1, 8192);
    check_lags::<16, 2>(7, 8192);
    check_lags::<32, 1>(2, 8192);
    check_lags::<8, 1>(3, 8192);
    check_lags::<16, 3>(4, 8192);
    check_lags::<8, 3>(5, 8192);
    check_lags::<8, 4>(6, 8192);
    check_lags::<6, 2>(8, 8192);
}

/// The measurement: five bands from exponent -3 on a 2D tile of 64 (the coarsest band
/// repeats every 1024 units), at lags `k · 1024` up to `2^20` periods of the coarsest band.
#[test]
fn multiband_noise_does_not_repeat_at_multiples_of_the_period() {
    for seed in [1, 2] {
        let t = tile::<64, 2>(seed);
        let bands = Bands::new(-5, [1.0, 0.7, 0.5, 0.35, 0.25]).unwrap();
        let aperiodic = bands.with_decorrelation(Decorrelation::Aperiodic);
        let a = worst_lag_correlation::<2>(1024.0, 8192, seed, |p| {
            t.multiband(p, &aperiodic, f32::NEG_INFINITY)
        });
        let p = worst_lag_correlation::<2>(1024.0, 1024, seed, |p| {
            t.multiband(p, &bands, f32::NEG_INFINITY)
        });
        println!("multiband N=64 D=2 seed {seed}: worst |correlation| at lags k 1024: aperiodic {a:.4}, offsets {p:.4}");
        assert!(a <= 0.05, "{a}");
        assert!(p > 0.999, "{p}");
    }
}

/// Mean square of `f` at `count` random points over `[-span, span)^D`.
fn mean_square<const D: usize>(
    count: usize,
    span: f64,
    seed: u64,
    f: impl Fn([f64; D]) -> f32,
) -> f64 {
    let mut rng = Points(seed);
    let mut sum = 0.0;
    for _ in 0..count {
        let p: [f64; D] = core::array::from_fn(|_| (rng.unit() * 2.0 - 1.0) * span);
        sum += f64::from(f(p)).powi(2);
    }
    sum / count as f64
}

fn check_variance<const N: usize, const D: usize, const K: usize>(
    seed: u64,
    bands: Bands<K>,
    count: usize,
) {
    let t = tile::<N, D>(seed);
    let aperiodic = bands.with_decorrelation(Decorrelation::Aperiodic);
    let span = 65536.0 * N as f64 * libm::exp2(-f64::from(bands.first_band() + 1));
    let a = mean_square::<D>(count, span, seed, |p| {
        t.multiband(p, &aperiodic, f32::NEG_INFINITY)
    });
    println!("N={N} D={D} K={K} seed {seed}: variance aperiodic {a:.4} (n = {count})");
    // One periodic band has variance 1 exactly: the normalisation divides by the tile's exact
    // mean square over a period (`variance`). Several periodic bands of one tile are not quite
    // uncorrelated with each other (their variance differs from 1 by the tile's cross-band
    // terms, 1.6% in the 4-band case); aperiodic bands draw their offsets per cell and have the
    // variance the normalisation assumes.
    assert!((a - 1.0).abs() <= 0.01, "N={N} D={D}: {a}");
}

#[test]
fn the_variance_is_that_of_the_periodic_noise() {
    check_variance::<64, 2, 1>(1, Bands::new(-1, [1.0]).unwrap(), 1 << 18);
    check_variance::<16, 2, 1>(2, Bands::new(-1, [1.0]).unwrap(), 1 << 18);
    check_variance::<32, 2, 4>(3, Bands::new(-3, [1.0, 0.7, 0.5, 0.35]).unwrap(), 1 << 17);
    check_variance::<32, 1, 1>(4, Bands::new(-1, [1.0]).unwrap(), 1 << 18);
    check_variance::<16, 3, 1>(5, Bands::new(-1, [1.0]).unwrap(), 1 << 17);
    check_variance::<8, 4, 1>(6, Bands::new(-1, [1.0]).unwrap(), 1 << 18);
}

/// The energy of an `S × S` image (2 samples per lattice unit, Hann-windowed, `S = 2 W`) of one
/// band over `[x0, x0 + W)²` below a quarter cycle per lattice unit (every `|k_i| < W / 4`, the
/// tile test's "below the band"), averaged over `regions` windows.
fn energy_below<const N: usize>(
    t: &Tile<Vec<f32>, N, 2>,
    bands: &Bands<1>,
    w: usize,
    regions: usize,
) -> f64 {
    let s = 2 * w;
    let hann: Vec<f32> = (0..s)
        .map(|i| {
            (0.5 - 0.5 * libm::cos(2.0 * core::f64::consts::PI * (i as f64 + 0.5) / s as f64))
                as f32
        })
        .collect();
    let mut total = 0.0;
    for r in 0..regions {
        let x0 = (r as f64 * 1.37e5) - 3.0e5;
        let y0 = (r as f64 * -2.11e5) + 1.0e5;
        let img: Vec<f32> = (0..s * s)
            .map(|i| {
                let (x, y) = (i % s, i / s);
                let p = [x0 + (x as f64 + 0.5) / 2.0, y0 + (y as f64 + 0.5) / 2.0];
                hann[x] * hann[y] * t.multiband(p, bands, f32::NEG_INFINITY)
            })
            .collect();
        total += band_energy(&img, s, s, w / 4, s).below;
    }
    total / regions as f64
}

fn band_limit_ratio<const N: usize>(seed: u64) -> f64 {
    let t = tile::<N, 2>(seed);
    let w = 128;
    let a = energy_below(&t, &one_band(Decorrelation::Aperiodic), w, 4);
    let p = energy_below(&t, &one_band(Decorrelation::Offsets), w, 1);
    println!(
        "N={N} seed {seed}: energy below the band aperiodic {:.4}, periodic {:.4}, ratio {:.3}",
        a,
        p,
        a / p
    );
    a / p
}

/// The target holds from `N = 64` (cells of 32 lattice units); smaller tiles have smaller
/// cells, whose blend widens the band more (docs/design.md gives the figures, which
/// `--nocapture` prints).
#[test]
fn the_band_limits_are_kept() {
    for ratio in [
        band_limit_ratio::<64>(1),
        band_limit_ratio::<64>(4),
        band_limit_ratio::<128>(2),
    ] {
        assert!(ratio <= 1.5, "{ratio}");
    }
    // Cells of 16 and 8 lattice units: printed for docs/design.md.
    band_limit_ratio::<32>(3);
    band_limit_ratio::<16>(2);
}

/// The largest slope (jump over distance) of one band between points about `h` apart along
/// each axis (the representable step: far out it is an ulp), at `count` random
/// points of `[-span, span)^D` and at the same points moved onto cell faces and vertices
/// (multiples of the cell side `N / 2`, within an ulp, on either side).
fn largest_step<const N: usize, const D: usize>(
    centre: f64,
    span: f64,
    h: f64,
    count: usize,
    seed: u64,
) -> f64 {
    let t = tile::<N, D>(seed);
    let band = one_band(Decorrelation::Aperiodic);
    let cell = (N / 2) as f64;
    let mut rng = Points(seed);
    let mut worst = 0.0f64;
    for i in 0..count {
        let mut p: [f64; D] = core::array::from_fn(|_| centre + (rng.unit() * 2.0 - 1.0) * span);
        if i % 2 == 1 {
            // Onto a face (every other axis) or a vertex, just below it.
            for (axis, x) in p.iter_mut().enumerate() {
                if axis % 2 == 0 || i % 4 == 3 {
                    *x = (*x / cell).round() * cell - h / 2.0;
                }
            }
        }
        let here = t.multiband(p, &band, f32::NEG_INFINITY);
        for axis in 0..D {
            let mut q = p;
            q[axis] += h;
            let there = t.multiband(q, &band, f32::NEG_INFINITY);
            worst = worst.max(f64::from((there - here).abs()) / (q[axis] - p[axis]));
        }
    }
    worst
}

/// The blend is continuous: across cell faces and vertices (where the simplex changes), at
/// negative coordinates, near zero, and far out (beyond `2^23` cells, where the cell
/// coordinates take their high bits). A wrong vertex set would jump by about one standard
/// deviation (a slope of 10^4 at these steps); the noise's slope stays below 20 per lattice
/// unit.
#[test]
fn the_blend_is_continuous() {
    for (centre, span) in [
        (0.0f64, 100.0),
        (-3.0e4, 1.0e3),
        (1.0e12, 1.0e3),
        (-7.3e13, 1.0e3),
    ] {
        // Four ulps of the centre at least, so that the step is not lost.
        let h = (centre.abs() * f64::EPSILON * 4.0).max(1e-4);
        let steps = [
            largest_step::<16, 1>(centre, span, h, 2000, 1),
            largest_step::<16, 2>(centre, span, h, 2000, 2),
            largest_step::<8, 3>(centre, span, h, 1000, 3),
            largest_step::<8, 4>(centre, span, h, 500, 4),
        ];
        println!("around {centre:e}: largest slope over steps of {h:e}, D = 1..4: {steps:?}");
        for (d, step) in steps.iter().enumerate() {
            assert!(*step < 20.0, "D={}: {step} around {centre}", d + 1);
        }
    }
}

/// `f32` points are blended in `f32`: close to the `f64` value at the same point, including
/// negative points and points beyond `2^23` cells (`2^26` units for N = 16).
#[test]
fn f32_points_agree_with_f64_points() {
    let t = tile::<16, 2>(9);
    let band = one_band(Decorrelation::Aperiodic);
    let mut rng = Points(9);
    let mut worst = 0.0f32;
    for i in 0..4000 {
        let scale = [100.0, 1.0e5, 1.0e8][i % 3];
        let p32: [f32; 2] = core::array::from_fn(|_| ((rng.unit() * 2.0 - 1.0) * scale) as f32);
        let p64 = p32.map(f64::from);
        let a = t.multiband(p32, &band, f32::NEG_INFINITY);
        let b = t.multiband(p64, &band, f32::NEG_INFINITY);
        worst = worst.max((a - b).abs());
    }
    println!("largest f32 - f64 difference: {worst:e}");
    assert!(worst < 1e-4, "{worst}");
}
