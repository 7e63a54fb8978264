//! The distribution of normalised multiband noise and the distribution-control API
//! (`to_uniform`, `threshold_for_coverage`, `inverse_normal_cdf`, `Quantiles`), seen from
//! outside the crate.
//!
//! The noise statistics are measured over one tile realisation at a time (a fixed seed per
//! configuration), at points of a Kronecker low-discrepancy sequence that spreads them over
//! several periods of the lowest band. Run with `--nocapture` to see the measured figures.

use proptest::prelude::*;
use wavelet_noise::distribution::{
    inverse_normal_cdf, normal_cdf, retained_std_dev, threshold_for_coverage, to_uniform, Quantiles,
};
use wavelet_noise::{Bands, Error, Tile};

/// The standard normal CDF, written here independently of the crate's `normal_cdf`.
fn phi(x: f64) -> f64 {
    0.5 * libm::erfc(-x / core::f64::consts::SQRT_2)
}

/// The standard normal density.
fn density(x: f64) -> f64 {
    libm::exp(-0.5 * x * x) / libm::sqrt(2.0 * core::f64::consts::PI)
}

/// The additive recurrence `frac(0.5 + i·α)` with `α_k = g^-k`, `g` the real root of
/// `x^(d+1) = x + 1` (Roberts' R_d sequence): well spread in any dimension `d`.
struct Kronecker<const M: usize> {
    alpha: [f64; M],
}

impl<const M: usize> Kronecker<M> {
    fn new() -> Self {
        let mut g = 2.0f64;
        for _ in 0..200 {
            g = libm::pow(1.0 + g, 1.0 / (M as f64 + 1.0));
        }
        let mut alpha = [0.0; M];
        let mut a = 1.0;
        for x in alpha.iter_mut() {
            a /= g;
            *x = a;
        }
        Kronecker { alpha }
    }

    fn point(&self, i: usize) -> [f64; M] {
        self.alpha.map(|a| {
            let v = 0.5 + a * (i as f64 + 1.0);
            v - libm::floor(v)
        })
    }
}

/// A unit vector from two uniform values, uniformly distributed on the sphere.
fn sphere(u: f64, v: f64) -> [f32; 3] {
    let z = 2.0 * u - 1.0;
    let r = libm::sqrt((1.0 - z * z).max(0.0));
    let (s, c) = libm::sincos(core::f64::consts::TAU * v);
    [(r * c) as f32, (r * s) as f32, z as f32]
}

/// Moments and Kolmogorov–Smirnov distances of a sample of noise values.
#[derive(Debug)]
struct Summary {
    mean: f64,
    variance: f64,
    skewness: f64,
    kurtosis: f64,
    /// sup |F_n - Φ|.
    ks_normal: f64,
    /// sup |G_n - id| for the values mapped by `to_uniform`.
    ks_uniform: f64,
}

fn ks_distance(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let n = sorted.len() as f64;
    let mut d = 0.0f64;
    for (i, &x) in sorted.iter().enumerate() {
        let f = cdf(x);
        d = d.max(f - i as f64 / n).max((i + 1) as f64 / n - f);
    }
    d
}

fn summarise(values: &[f32]) -> Summary {
    let n = values.len() as f64;
    let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let central = |k: i32| {
        values
            .iter()
            .map(|&v| libm::pow(f64::from(v) - mean, f64::from(k)))
            .sum::<f64>()
            / n
    };
    let variance = central(2);
    let skewness = central(3) / libm::pow(variance, 1.5);
    let kurtosis = central(4) / (variance * variance);
    let mut sorted: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    sorted.sort_by(f64::total_cmp);
    let ks_normal = ks_distance(&sorted, phi);
    let mut uniform: Vec<f64> = values.iter().map(|&v| f64::from(to_uniform(v))).collect();
    uniform.sort_by(f64::total_cmp);
    let ks_uniform = ks_distance(&uniform, |u| u.clamp(0.0, 1.0));
    Summary {
        mean,
        variance,
        skewness,
        kurtosis,
        ks_normal,
        ks_uniform,
    }
}

/// The coverages the thresholds are checked at.
const COVERAGES: [f32; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// Every bound of the issue on one sample of normalised, unculled multiband noise.
fn check_standard_normal(label: &str, values: &[f32]) {
    let s = summarise(values);
    println!(
        "{label}: n = {}, mean {:+.4}, variance {:.4}, skewness {:+.4}, kurtosis {:.4}, \
         KS to N(0,1) {:.4}, KS of to_uniform to U(0,1) {:.4}",
        values.len(),
        s.mean,
        s.variance,
        s.skewness,
        s.kurtosis,
        s.ks_normal,
        s.ks_uniform
    );
    assert!(s.mean.abs() <= 0.03, "{label}: mean {}", s.mean);
    assert!(
        (s.variance - 1.0).abs() <= 0.03,
        "{label}: variance {}",
        s.variance
    );
    assert!(s.skewness.abs() <= 0.1, "{label}: skewness {}", s.skewness);
    assert!(
        (s.kurtosis - 3.0).abs() <= 0.2,
        "{label}: kurtosis {}",
        s.kurtosis
    );
    assert!(s.ks_normal < 0.02, "{label}: KS to N(0,1) {}", s.ks_normal);
    assert!(
        s.ks_uniform < 0.02,
        "{label}: KS to U(0,1) {}",
        s.ks_uniform
    );
    check_coverage(label, values, 1.0);
}

/// The mask `noise > sigma · threshold_for_coverage(c)` covers `c` to within 0.01.
fn check_coverage(label: &str, values: &[f32], sigma: f32) {
    for c in COVERAGES {
        let t = sigma * threshold_for_coverage(c);
        let covered = values.iter().filter(|&&v| v > t).count() as f64 / values.len() as f64;
        println!("{label}: coverage {c}: threshold {t:+.5} covers {covered:.4}");
        assert!(
            (covered - f64::from(c)).abs() <= 0.01,
            "{label}: threshold for {c} covers {covered}"
        );
    }
}

/// Points per configuration: enough that the estimates' own scatter (about 1/sqrt(n) for a
/// low-discrepancy set, less than the bounds by an order of magnitude) does not matter.
const PLAIN_POINTS: usize = 1 << 16;
const PROJECTED_POINTS: usize = 1 << 15;

/// Plain multiband noise at `count` points spread over `periods` periods of the lowest band
/// along every axis (the lowest band repeats every `N / 2^(first_band + 1)` units).
fn plain_values<const N: usize, const D: usize, const K: usize>(
    seed: u64,
    bands: &Bands<K>,
    s: f32,
    count: usize,
) -> Vec<f32> {
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
    let period = N as f64 / libm::exp2(f64::from(bands.first_band() + 1));
    let span = 5.0 * period;
    let seq = Kronecker::<D>::new();
    (0..count)
        .map(|i| {
            let p = seq.point(i).map(|u| u * span - 2.0 * period + 0.3);
            tile.multiband(p, bands, s)
        })
        .collect()
}

/// Projected multiband noise at `count` points and normals spread uniformly over the sphere
/// (the projected variance the output is normalised by is an average over directions).
fn projected_values<const N: usize, const K: usize>(
    seed: u64,
    bands: &Bands<K>,
    s: f32,
    count: usize,
) -> Vec<f32> {
    let tile = Tile::<_, N, 3>::generate(vec![0.0f32; N * N * N], seed).unwrap();
    let period = N as f64 / libm::exp2(f64::from(bands.first_band() + 1));
    let span = 5.0 * period;
    let seq = Kronecker::<5>::new();
    (0..count)
        .map(|i| {
            let u = seq.point(i);
            let p = [u[0], u[1], u[2]].map(|x| x * span - 2.0 * period + 0.3);
            tile.multiband_projected(p, sphere(u[3], u[4]), bands, s)
        })
        .collect()
}

/// Weights falling by `2^(-1/2)` per octave (between white and 1/f spectra).
fn half_octave<const K: usize>() -> [f32; K] {
    core::array::from_fn(|b| libm::exp2f(-0.5 * b as f32))
}

/// Weights falling by half per octave (a 1/f spectrum: the lowest band dominates).
fn pink<const K: usize>() -> [f32; K] {
    core::array::from_fn(|b| libm::exp2f(-(b as f32)))
}

const ALL: f32 = f32::NEG_INFINITY;

#[test]
fn plain_1d_multiband_is_standard_normal() {
    let bands = Bands::new(-1, half_octave::<6>()).unwrap();
    let v = plain_values::<4096, 1, 6>(1, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("plain N=4096 D=1, 6 bands", &v);
}

#[test]
fn plain_2d_multiband_is_standard_normal() {
    let bands = Bands::new(-2, pink::<5>()).unwrap();
    let v = plain_values::<64, 2, 5>(2, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("plain N=64 D=2, 5 bands 1/f", &v);
    let bands = Bands::new(0, [1.0; 4]).unwrap();
    let v = plain_values::<128, 2, 4>(3, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("plain N=128 D=2, 4 equal bands", &v);
}

#[test]
fn plain_3d_multiband_is_standard_normal() {
    let bands = Bands::new(-1, half_octave::<5>()).unwrap();
    let v = plain_values::<32, 3, 5>(1, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("plain N=32 D=3, 5 bands", &v);
}

#[test]
fn plain_4d_multiband_is_standard_normal() {
    let bands = Bands::new(-1, half_octave::<4>()).unwrap();
    let v = plain_values::<16, 4, 4>(2, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("plain N=16 D=4, 4 bands", &v);
}

#[test]
fn projected_multiband_is_standard_normal() {
    let bands = Bands::new(-1, half_octave::<5>()).unwrap();
    let v = projected_values::<32, 5>(3, &bands, ALL, PROJECTED_POINTS);
    check_standard_normal("projected N=32, 5 bands", &v);
    let bands = Bands::new(-2, pink::<6>()).unwrap();
    let v = projected_values::<16, 6>(1, &bands, ALL, PROJECTED_POINTS);
    check_standard_normal("projected N=16, 6 bands 1/f", &v);
}

/// Aperiodic bands (`Decorrelation::Aperiodic`): the blend of several lookups keeps the
/// distribution, and every bound above holds, coverages included.
#[test]
fn aperiodic_multiband_is_standard_normal() {
    use wavelet_noise::Decorrelation;
    let bands = Bands::new(-2, pink::<5>())
        .unwrap()
        .with_decorrelation(Decorrelation::Aperiodic);
    let v = plain_values::<64, 2, 5>(2, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("aperiodic N=64 D=2, 5 bands 1/f", &v);
    let bands = Bands::new(-1, half_octave::<5>())
        .unwrap()
        .with_decorrelation(Decorrelation::Aperiodic);
    let v = plain_values::<32, 3, 5>(1, &bands, ALL, PLAIN_POINTS);
    check_standard_normal("aperiodic N=32 D=3, 5 bands", &v);
}

/// Culled bands lower the variance to `retained_std_dev²` (the distribution fades towards the
/// mean), and dividing by it restores the coverage of the thresholds.
#[test]
fn culled_noise_keeps_the_retained_variance() {
    let bands = Bands::new(-1, half_octave::<5>()).unwrap();
    // s = -3.5 halves the top band, -2.25 keeps a quarter of band 3, -1 keeps bands 0 and 1,
    // -0.6 keeps band 0 and 60% of band 1.
    for s in [-3.5f32, -2.25, -1.0, -0.6] {
        let sigma = retained_std_dev(&bands, s);
        assert!(sigma > 0.0 && sigma < 1.0);
        let v = plain_values::<32, 3, 5>(1, &bands, s, PLAIN_POINTS);
        let stats = summarise(&v);
        let ratio = stats.variance / f64::from(sigma * sigma);
        println!(
            "culled s = {s}: retained std {sigma:.4}, measured variance {:.4} (ratio {ratio:.4})",
            stats.variance
        );
        assert!(
            (ratio - 1.0).abs() <= 0.03,
            "s = {s}: variance ratio {ratio}"
        );
        // Uncompensated, a threshold covers less than asked for c < 0.5.
        let t = threshold_for_coverage(0.05);
        let covered = v.iter().filter(|&&x| x > t).count() as f64 / v.len() as f64;
        assert!(covered < 0.05, "s = {s}: uncompensated coverage {covered}");
        check_coverage(&format!("culled s = {s}, compensated"), &v, sigma);
    }
    let p = [1.0f32, 2.0, 3.0];
    let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 1).unwrap();
    assert_eq!(retained_std_dev(&bands, 10.0), 0.0);
    assert_eq!(tile.multiband(p, &bands, 10.0), 0.0);
}

#[test]
fn inverse_normal_cdf_matches_high_precision_reference() {
    let mut worst = 0.0f64;
    for (p, x) in INVERSE_REFERENCE {
        let got = inverse_normal_cdf(p);
        let err = if x == 0.0 {
            got.abs()
        } else {
            ((got - x) / x).abs()
        };
        worst = worst.max(err);
        // AS241 promises about 1e-16 relative; allow a few ulps of rounding.
        assert!(
            err <= 1e-15,
            "p = {p:e}: got {got}, reference {x}, rel err {err:e}"
        );
    }
    println!(
        "inverse_normal_cdf: worst relative error {worst:e} over {} points",
        INVERSE_REFERENCE.len()
    );
}

/// Dense check of `Φ(Φ⁻¹(p)) = p` over 60 decades and the centre: with `x = Φ⁻¹(p)` exact to
/// a relative `δ` (1e-15, as against the reference table), `Φ(x)` is off by `φ(x)·|x|·δ`,
/// plus the error of `erfc` itself.
#[test]
fn inverse_normal_cdf_round_trips_through_erfc() {
    let mut probabilities: Vec<f64> = (0..=2400)
        .map(|k| libm::exp10(-f64::from(k) / 40.0))
        .collect();
    probabilities.extend((1..10_000).map(|k| f64::from(k) / 10_000.0));
    probabilities.extend((1..=600).map(|k| 1.0 - libm::exp10(-f64::from(k) / 40.0)));
    for p in probabilities {
        if !(p > 0.0 && p < 1.0) {
            continue;
        }
        let x = inverse_normal_cdf(p);
        // Compare in the smaller tail so that the tail's relative precision counts.
        let (back, target) = if x < 0.0 {
            (phi(x), p)
        } else {
            (phi(-x), 1.0 - p)
        };
        let tolerance = density(x) * x.abs() * 1e-15 + target * 1e-14 + 1e-300;
        assert!(
            (back - target).abs() <= tolerance,
            "p = {p:e}: x = {x}, tail back {back:e}, expected {target:e}"
        );
    }
}

#[test]
fn threshold_for_coverage_matches_reference() {
    for (c, t) in THRESHOLD_REFERENCE {
        let got = f64::from(threshold_for_coverage(c));
        let err = (got - t).abs();
        // Rounding to f32 costs at most half an ulp of t, the f64 inverse 1e-15 relative.
        assert!(
            err <= t.abs() * (f64::from(f32::EPSILON) * 0.5 + 1e-15),
            "c = {c:e}: got {got}, reference {t}"
        );
        if c > 1e-6 && c < 1.0 - 1e-6 {
            assert!(err <= 1e-6, "c = {c:e}: got {got}, reference {t}");
        }
    }
}

#[test]
fn threshold_for_coverage_outside_the_unit_interval() {
    for c in [0.0f32, -0.0, -1.0, f32::NEG_INFINITY, f32::NAN] {
        assert_eq!(threshold_for_coverage(c), f32::MAX, "c = {c}");
    }
    for c in [1.0f32, 1.5, f32::INFINITY] {
        assert_eq!(threshold_for_coverage(c), -f32::MAX, "c = {c}");
    }
    assert!(threshold_for_coverage(f32::from_bits(1)) < 14.2);
    assert_eq!(inverse_normal_cdf(0.0), -f64::MAX);
    assert_eq!(inverse_normal_cdf(-3.0), -f64::MAX);
    assert_eq!(inverse_normal_cdf(1.0), f64::MAX);
    assert_eq!(inverse_normal_cdf(f64::INFINITY), f64::MAX);
    assert_eq!(inverse_normal_cdf(f64::NAN), 0.0);
}

#[test]
fn to_uniform_edges() {
    assert_eq!(to_uniform(f32::NAN), 0.5);
    assert_eq!(to_uniform(f32::NEG_INFINITY), 0.0);
    assert_eq!(to_uniform(f32::INFINITY), 1.0);
    assert_eq!(to_uniform(-0.0), 0.5);
    assert_eq!(to_uniform(f32::MAX), 1.0);
    assert_eq!(to_uniform(-f32::MAX), 0.0);
    // The lower tail keeps its relative precision: Φ(-10) = 7.619853024160526e-24 (mpmath).
    assert!((f64::from(to_uniform(-10.0)) / 7.619_853_024_160_526e-24 - 1.0).abs() < 1e-7);
    assert_eq!(normal_cdf(f64::NAN), 0.5);
}

/// A sweep over the f32 values in [-16, 16] (every 997th bit pattern): `to_uniform` never
/// decreases and stays in [0, 1].
#[test]
fn to_uniform_is_monotone_on_a_sweep() {
    let mut previous = 0.0f32;
    let mut x = -16.0f32;
    while x <= 16.0 {
        let u = to_uniform(x);
        assert!((0.0..=1.0).contains(&u), "to_uniform({x}) = {u}");
        assert!(u >= previous, "to_uniform({x}) = {u} < {previous}");
        previous = u;
        // Step 997 ulps towards +inf.
        let bits = x.to_bits();
        x = if x < 0.0 {
            let b = bits.saturating_sub(997);
            if b <= 0x8000_0000 {
                0.0
            } else {
                f32::from_bits(b)
            }
        } else {
            f32::from_bits(bits + 997)
        };
    }
}

proptest! {
    // No regression files: the properties are cheap enough to run in full every time.
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn to_uniform_is_monotone_and_in_unit_interval(a in any::<u32>(), b in any::<u32>()) {
        let (a, b) = (f32::from_bits(a), f32::from_bits(b));
        let (ua, ub) = (to_uniform(a), to_uniform(b));
        prop_assert!((0.0..=1.0).contains(&ua));
        prop_assert!((0.0..=1.0).contains(&ub));
        if a <= b {
            prop_assert!(ua <= ub, "to_uniform({a}) = {ua} > to_uniform({b}) = {ub}");
        }
    }

    #[test]
    fn to_uniform_is_monotone_on_nearby_values(x in -40.0f32..40.0, k in 1u32..1000) {
        let y = if x < 0.0 { f32::from_bits(x.to_bits().saturating_sub(k).max(0x8000_0000)) } else { f32::from_bits(x.to_bits() + k) };
        prop_assert!(to_uniform(x) <= to_uniform(y));
    }

    /// `P(Z > threshold_for_coverage(c)) = c` up to the rounding of the threshold to f32.
    #[test]
    fn threshold_round_trips(bits in 1u32..0x3f80_0000) {
        let c = f32::from_bits(bits);
        let t = f64::from(threshold_for_coverage(c));
        let back = phi(-t);
        let rounding = density(t) * t.abs() * f64::from(f32::EPSILON) * 0.5;
        let tolerance = rounding * (1.0 + 1e-6) + f64::from(c) * 1e-13 + 1e-300;
        prop_assert!((back - f64::from(c)).abs() <= tolerance,
            "c = {c:e}: t = {t}, P(Z > t) = {back:e}");
        // And through the crate's own f32 CDF, to f32 precision.
        let u = f64::from(to_uniform(t as f32));
        prop_assert!((1.0 - u - f64::from(c)).abs() <= 2.0 * f64::from(f32::EPSILON) + rounding * 1.01);
    }

    #[test]
    fn threshold_decreases_with_coverage(a in 0.0f32..=1.0, b in 0.0f32..=1.0) {
        if a <= b {
            prop_assert!(threshold_for_coverage(a) >= threshold_for_coverage(b));
        }
    }

    #[test]
    fn quantile_apply_is_monotone_and_bounded(
        mut table in proptest::array::uniform8(-1e6f32..1e6),
        a in any::<u32>(),
        b in any::<u32>(),
    ) {
        table.sort_by(f32::total_cmp);
        let q = Quantiles::from_values(table).unwrap();
        let (a, b) = (f32::from_bits(a), f32::from_bits(b));
        let (qa, qb) = (q.apply(a), q.apply(b));
        prop_assert!(qa >= table[0] && qa <= table[7]);
        if a <= b {
            prop_assert!(qa <= qb);
        }
    }
}

/// The exponential distribution of mean 1: through a quantile table from its inverse CDF,
/// remapped noise follows it (KS distance under 0.02 over the kept range).
#[test]
fn remapped_noise_follows_the_target_distribution() {
    let tail = 1e-4;
    let q = Quantiles::<256>::from_inverse_cdf(|p| -libm::log(1.0 - p.min(1.0 - tail))).unwrap();
    let bands = Bands::new(-1, half_octave::<5>()).unwrap();
    let v = plain_values::<32, 3, 5>(2, &bands, ALL, PLAIN_POINTS);
    let mut remapped: Vec<f64> = v.iter().map(|&x| f64::from(q.remap(x))).collect();
    remapped.sort_by(f64::total_cmp);
    let d = ks_distance(&remapped, |x| 1.0 - libm::exp(-x));
    println!("remap to Exp(1): KS distance {d:.4}");
    assert!(d < 0.02, "KS distance to Exp(1): {d}");
    let mean = remapped.iter().sum::<f64>() / remapped.len() as f64;
    assert!((mean - 1.0).abs() < 0.03, "mean {mean}");
    assert!(remapped[0] >= 0.0 && remapped[remapped.len() - 1] <= -libm::log(tail) + 1e-4);
}

/// An artist's histogram (a triangle on [0, 4] in four bins) and samples drawn from it.
#[test]
fn quantiles_from_histogram_and_samples() {
    let edges = [0.0f32, 1.0, 2.0, 3.0, 4.0];
    let weights = [1.0f32, 3.0, 3.0, 1.0];
    let q = Quantiles::<9>::from_histogram(&edges, &weights).unwrap();
    // CDF at the edges: 0, 1/8, 1/2, 7/8, 1; nodes at p = i/8 invert it piecewise linearly.
    let expected = [
        0.0,
        1.0,
        4.0 / 3.0,
        5.0 / 3.0,
        2.0,
        7.0 / 3.0,
        8.0 / 3.0,
        3.0,
        4.0,
    ];
    for (got, want) in q.values().iter().zip(expected) {
        assert!((got - want).abs() < 1e-6, "{:?}", q.values());
    }
    // Remapped noise has the histogram's CDF at the edges.
    let bands = Bands::new(-1, half_octave::<5>()).unwrap();
    let v = plain_values::<64, 2, 5>(3, &bands, ALL, PLAIN_POINTS);
    for (edge, cdf) in [(1.0f32, 0.125), (2.0, 0.5), (3.0, 0.875)] {
        let below = v.iter().filter(|&&x| q.remap(x) <= edge).count() as f64 / v.len() as f64;
        assert!(
            (below - cdf).abs() < 0.01,
            "P(remap <= {edge}) = {below}, want {cdf}"
        );
    }
    // Empty bins are skipped; zero-width bins are atoms.
    let gap = Quantiles::<5>::from_histogram(&[0.0, 1.0, 5.0, 6.0], &[1.0, 0.0, 1.0]).unwrap();
    assert_eq!(gap.values(), &[0.0, 0.5, 1.0, 5.5, 6.0]);
    let atom = Quantiles::<3>::from_histogram(&[0.0, 2.0, 2.0, 4.0], &[1.0, 2.0, 1.0]).unwrap();
    assert_eq!(atom.values(), &[0.0, 2.0, 4.0]);
    let outer = Quantiles::<3>::from_histogram(&[-9.0, -1.0, 1.0, 9.0], &[0.0, 5.0, 0.0]).unwrap();
    assert_eq!(outer.values(), &[-1.0, 0.0, 1.0]);

    // Hyndman–Fan type 7 by hand: positions i·(n-1)/(K-1) = 0, 1.5, 3, 4.5, 6 of 7 samples.
    let samples = [1.0f32, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
    let q = Quantiles::<5>::from_sorted_samples(&samples).unwrap();
    assert_eq!(q.values(), &[1.0, 3.0, 8.0, 24.0, 64.0]);
    let mut shuffled = [16.0f32, 1.0, 64.0, 4.0, 2.0, 32.0, 8.0];
    assert_eq!(Quantiles::<5>::from_samples(&mut shuffled).unwrap(), q);
    assert_eq!(shuffled, samples);
    let single = Quantiles::<4>::from_sorted_samples(&[2.5]).unwrap();
    assert_eq!(single.values(), &[2.5; 4]);
    assert_eq!(single.remap(3.0), 2.5);
}

#[test]
fn quantile_apply_interpolates() {
    let q = Quantiles::from_values([0.0f32, 1.0, 4.0, 4.0, 10.0]).unwrap();
    assert_eq!(q.apply(0.0), 0.0);
    assert_eq!(q.apply(0.125), 0.5);
    assert_eq!(q.apply(0.5), 4.0);
    assert_eq!(q.apply(0.625), 4.0);
    assert_eq!(q.apply(0.875), 7.0);
    assert_eq!(q.apply(1.0), 10.0);
    assert_eq!(q.apply(-3.0), 0.0);
    assert_eq!(q.apply(f32::INFINITY), 10.0);
    assert_eq!(q.apply(f32::NAN), 4.0);
    assert_eq!(q.remap(0.0), 4.0);
    assert_eq!(q.remap(f32::NAN), 4.0);
}

/// Nodes far apart in magnitude make `hi - lo` inexact in f64; the end of the table must still
/// be reached (`apply(1)` is the last node's value for the nodes -3e38 and 1).
#[test]
fn quantile_ends_are_exact_for_nodes_far_apart() {
    for (lo, hi) in [
        (-3.0e38f32, 1.0f32),
        (-f32::MAX, f32::MIN_POSITIVE),
        (-1.0, f32::MAX),
    ] {
        let q = Quantiles::from_values([lo, hi]).unwrap();
        assert_eq!(q.apply(1.0), hi, "{lo}..{hi}");
        assert_eq!(q.apply(0.0), lo, "{lo}..{hi}");
        let h = Quantiles::<3>::from_histogram(&[lo, hi], &[1.0]).unwrap();
        assert_eq!(h.values()[2], hi, "histogram {lo}..{hi}");
        let mut samples = [hi, lo, hi];
        let s = Quantiles::<5>::from_samples(&mut samples).unwrap();
        assert_eq!(
            (s.values()[0], s.values()[4]),
            (lo, hi),
            "samples {lo}..{hi}"
        );
    }
}

#[test]
fn quantile_constructors_reject_bad_input() {
    assert_eq!(
        Quantiles::from_values([0.0f32, f32::NAN]),
        Err(Error::NonFiniteValue {
            which: "values",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::from_values([0.0f32, 2.0, 1.0]),
        Err(Error::Unsorted {
            which: "values",
            index: 2
        })
    );
    assert_eq!(
        Quantiles::<4>::from_inverse_cdf(|p| -libm::log(1.0 - p)),
        Err(Error::NonFiniteValue {
            which: "inverse_cdf",
            index: 3
        })
    );
    assert_eq!(
        Quantiles::<4>::from_inverse_cdf(|p| 1e300 * p),
        Err(Error::NonFiniteValue {
            which: "inverse_cdf",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::<4>::from_inverse_cdf(|p| (p - 0.5) * (p - 0.5)),
        Err(Error::Unsorted {
            which: "values",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::<4>::from_sorted_samples(&[]),
        Err(Error::EmptyDistribution)
    );
    assert_eq!(
        Quantiles::<4>::from_sorted_samples(&[1.0, 0.0]),
        Err(Error::Unsorted {
            which: "samples",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::<4>::from_samples(&mut [1.0, f32::INFINITY]),
        Err(Error::NonFiniteValue {
            which: "samples",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::<4>::from_samples(&mut []),
        Err(Error::EmptyDistribution)
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, 1.0], &[1.0, 1.0]),
        Err(Error::HistogramShape {
            edges: 2,
            weights: 2
        })
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[], &[]),
        Err(Error::HistogramShape {
            edges: 0,
            weights: 0
        })
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0], &[]),
        Err(Error::EmptyDistribution)
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, 1.0, 2.0], &[0.0, 0.0]),
        Err(Error::EmptyDistribution)
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, 1.0, 2.0], &[1.0, -1.0]),
        Err(Error::NegativeWeight { index: 1 })
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, 2.0, 1.0], &[1.0, 1.0]),
        Err(Error::Unsorted {
            which: "edges",
            index: 2
        })
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, f32::NAN, 1.0], &[1.0, 1.0]),
        Err(Error::NonFiniteValue {
            which: "edges",
            index: 1
        })
    );
    assert_eq!(
        Quantiles::<4>::from_histogram(&[0.0, 1.0, 2.0], &[1.0, f32::NAN]),
        Err(Error::NonFiniteValue {
            which: "weights",
            index: 1
        })
    );
    // Every new variant says what was wrong.
    let text = Error::HistogramShape {
        edges: 2,
        weights: 2,
    }
    .to_string();
    assert!(text.contains("3 edges") && text.contains("got 2"), "{text}");
    assert!(Error::Unsorted {
        which: "edges",
        index: 2
    }
    .to_string()
    .contains("`edges`"));
    assert!(Error::NonFiniteValue {
        which: "samples",
        index: 4
    }
    .to_string()
    .contains("value 4"));
    assert!(Error::NegativeWeight { index: 1 }
        .to_string()
        .contains("weight 1"));
    assert!(!Error::EmptyDistribution.to_string().is_empty());
}

// (p, Φ⁻¹(p)): p exactly as written (a round-tripping f64 literal), Φ⁻¹ evaluated at that
// exact binary value with python3's mpmath 1.3 at `mp.dps = 60`, independently of the crate:
//     x = sqrt(2) * erfinv(2 * mpf(p) - 1)                    for 1e-10 <= p <= 1 - 1e-10,
//     x = findroot(lambda x: log(ncdf(x)) - log(p), -sqrt(-2 * log(p)))   below (and the
//         mirror image with ncdf(-x) and 1 - p above), tol = 1e-50,
// printed with mp.nstr(x, 21).
#[allow(clippy::excessive_precision)] // mpmath's digits, as printed
const INVERSE_REFERENCE: [(f64, f64); 68] = [
    (5e-324, -3.84674056171443462508e+1),
    (1e-323, -3.84493944808759868578e+1),
    (1e-310, -3.76630603319495237319e+1),
    (2.2250738585072014e-308, -3.75193793471444998207e+1),
    (1e-300, -3.70470962993611992365e+1),
    (1e-250, -3.37995861726948374696e+1),
    (1e-200, -3.02055941795796430631e+1),
    (1e-150, -2.61229611905939835092e+1),
    (1e-100, -2.12734535609653242942e+1),
    (1e-75, -1.83772083196079261023e+1),
    (1e-50, -1.49333375347884889807e+1),
    (1e-40, -1.33109213714251708953e+1),
    (1e-30, -1.14640246884436157198e+1),
    (1e-25, -1.04204522008030976174e+1),
    (1e-20, -9.26234008979840757957),
    (1e-16, -8.22208221613043561518),
    (1e-15, -7.94134532617099677133),
    (1e-12, -7.03448382530113193261),
    (1e-11, -6.7060231554951362961),
    (1.3887943864964e-11, -6.65790464350110380605),
    (1.3887943864964021e-11, -6.65790464350110358372),
    (1.4e-11, -6.6567230915181836356),
    (1e-10, -6.3613409024040561991),
    (3e-09, -5.81675774012582817009),
    (1e-08, -5.61200124417478872793),
    (1e-07, -5.19933758219281694),
    (1e-06, -4.75342430882289895734),
    (1e-05, -4.26489079392282461023),
    (0.0001, -3.71901648545568055229),
    (0.001, -3.09023230616781353536),
    (0.01, -2.32634787404084109308),
    (0.02425, -1.9729610513118848376),
    (0.05, -1.64485362695147268795),
    (0.0749, -1.44023826752796366311),
    (0.075, -1.43953147093845593495),
    (0.0751, -1.43882539275253998244),
    (0.1, -1.28155156554460043533),
    (0.15, -1.03643338949378960352),
    (0.2, -8.41621233572914165522e-1),
    (0.25, -6.74489750196081743202e-1),
    (0.3, -5.24400512708040815969e-1),
    (0.35, -3.85320466407567683758e-1),
    (0.4, -2.53347103135799741325e-1),
    (0.45, -1.2566134685507400616e-1),
    (0.49, -2.50689082587110580327e-2),
    (0.4999999, -2.5066282747031065135e-7),
    (0.5, 0.0),
    (0.5000001, 2.50662827331164830116e-7),
    (0.51, 2.50689082587110580327e-2),
    (0.6, 2.53347103135799741325e-1),
    (0.7, 5.24400512708040656314e-1),
    (0.8, 8.41621233572914363804e-1),
    (0.9, 1.28155156554460059349),
    (0.9249, 1.43882539275254037419),
    (0.925, 1.43953147093845622906),
    (0.9251, 1.44023826752796385939),
    (0.95, 1.64485362695147228428),
    (0.975, 1.9599639845400538556),
    (0.99, 2.32634787404084076764),
    (0.999, 3.09023230616781327776),
    (0.9999, 3.71901648545570838672),
    (0.999999, 4.75342430881708776569),
    (0.99999999, 5.6120012433055049826),
    (0.9999999999, 6.36134088969742186416),
    (0.999999999999, 7.03448691004783520569),
    (0.99999999999999, 7.65073090515564295626),
    (0.9999999999999998, 8.12589066470190685851),
    (0.9999999999999999, 8.20953615160138685563),
];
// (c, t = -Φ⁻¹(c)) with Φ⁻¹ evaluated the same way at the exact f32 value of c (c rounded
// with struct.pack('f', c); the literal is the shortest that rounds to it).
#[allow(clippy::excessive_precision)] // mpmath's digits, as printed
const THRESHOLD_REFERENCE: [(f32, f64); 21] = [
    (1e-45, 1.41214266133504985387e+1),
    (1e-30, 1.14640246881690630126e+1),
    (1e-12, 7.0344838258583176159),
    (1e-09, 5.99780701960163742642),
    (1.1e-06, 4.73412695841614304535),
    (1e-05, 4.26489079956328706432),
    (0.001, 3.09023229206143409132),
    (0.01, 2.32634788242731219134),
    (0.05, 1.64485361972741270463),
    (0.1, 1.28155155705382967234),
    (0.25, 6.74489750196081743202e-1),
    (0.3, 5.2440047842221370273e-1),
    (0.5, 0.0),
    (0.7, -5.2440047842221370273e-1),
    (0.75, -6.74489750196081743202e-1),
    (0.9, -1.28155142969227883992),
    (0.95, -1.64485351136652285189),
    (0.99, -2.32634823186375306616),
    (0.999, -3.09023612984910526882),
    (0.9999989, -4.73918765148582706012),
    (0.99999994, -5.29470408485459805741),
];
