//! Hard cases stay numerically stable: every case below asserts a numerical bound.
//!
//! The reference for plain and projected noise is an independent `f64` evaluation of the
//! paper's formulas at the exactly reduced point (computed here with integer arithmetic), so a
//! bound `|kernel - reference| <= k * u * Σ|w·c|` (`u = 2^-24`, the `f32` unit roundoff, and
//! `Σ|w·c|` the sum of the magnitudes of the terms) measures the error the kernel adds itself.
//! Each test prints its worst measured error next to the asserted bound:
//! `cargo test --test stability -- --nocapture --test-threads 1 | grep stability:`.
//!
//! `tests/core.rs` covers the basic properties (filters against naive sums, spectrum, lattice
//! weights, periodicity, gradient against differences, storage, golden values); this file
//! covers what happens at the edges.

mod determinism;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rand_core::{Infallible, TryRng};
use std::sync::atomic::{AtomicU64, Ordering};
use wavelet_noise::{Bands, Error, Tile, MAX_BAND, MIN_BAND};

// ------------------------------------------------------------------------------------------
// Helpers: bounds, exact reduction, f64 reference evaluation.
// ------------------------------------------------------------------------------------------

/// The unit roundoff of `f32`, `2^-24`.
const U: f64 = f32::EPSILON as f64 / 2.0;

/// Print a class's worst error next to its bound and assert the bound.
fn report(class: &str, worst: f64, bound: f64) {
    println!("stability: {class:<58} worst {worst:<10.3e} bound {bound:.3e}");
    assert!(
        worst <= bound,
        "{class}: worst error {worst:e} exceeds the bound {bound:e}"
    );
}

/// A running maximum of non-negative `f64` that property closures can update.
struct Worst(AtomicU64);

impl Worst {
    const fn new() -> Self {
        Worst(AtomicU64::new(0))
    }
    fn see(&self, x: f64) {
        assert!(
            x >= 0.0 && !x.is_nan(),
            "error measure {x} is not a number >= 0"
        );
        // For non-negative floats the bit patterns order like the values.
        self.0.fetch_max(x.to_bits(), Ordering::Relaxed);
    }
    fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    })
}

fn generate<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    let len = wavelet_noise::tile_len(N, D).unwrap();
    Tile::generate(vec![0.0f32; len], seed).unwrap()
}

fn max_abs(c: &[f32]) -> f64 {
    c.iter().fold(0.0f64, |m, &x| m.max(f64::from(x).abs()))
}

fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

fn next_up32(x: f32) -> f32 {
    if x.is_nan() || x == f32::INFINITY {
        x
    } else if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    }
}

fn next_down32(x: f32) -> f32 {
    -next_up32(-x)
}

fn pow_mod(mut base: u128, mut exp: u32, m: u128) -> u128 {
    let mut acc = 1 % m;
    base %= m;
    while exp > 0 {
        if exp & 1 == 1 {
            acc = acc * base % m;
        }
        base = base * base % m;
        exp >>= 1;
    }
    acc
}

/// `x mod period` in `[0, period)` computed with integer arithmetic, or `None` if that exact
/// remainder is not representable as `f64` (a tiny negative `x` whose remainder rounds).
/// `period` is an integer below 2^40.
fn exact_rem(x: f64, period: u64) -> Option<f64> {
    assert!(x.is_finite());
    let a = x.abs();
    let p = period as f64;
    let r_abs = if a < p {
        a
    } else {
        // a >= 2 is normal: a = m * 2^e with a 53-bit integer m.
        let bits = a.to_bits();
        let m = u128::from((bits & ((1u64 << 52) - 1)) | (1u64 << 52));
        let e = ((bits >> 52) & 0x7ff) as i32 - 1075;
        if e >= 0 {
            let r = m % u128::from(period) * pow_mod(2, e as u32, u128::from(period))
                % u128::from(period);
            r as f64
        } else {
            let s = (-e) as u32;
            let r = m % (u128::from(period) << s);
            // r < 2^53: exact, and so is the power-of-two division.
            r as f64 / (1u64 << s) as f64
        }
    };
    if x > 0.0 || r_abs == 0.0 {
        return Some(r_abs);
    }
    // period - r_abs, kept only if the subtraction is exact (TwoSum error zero).
    let s = p - r_abs;
    let bv = s - p;
    let av = s - bv;
    let err = (p - av) + (-r_abs - bv);
    (err == 0.0 && s < p).then_some(s)
}

/// The quadratic B-spline weights of the paper in `f64`: `t = mid - (r - 0.5)`.
fn weights64(r: f64) -> (i64, [f64; 3], [f64; 3]) {
    let mid = (r - 0.5).ceil();
    let t = mid - (r - 0.5);
    let w = [
        t * t / 2.0,
        1.0 - t * t / 2.0 - (1.0 - t) * (1.0 - t) / 2.0,
        (1.0 - t) * (1.0 - t) / 2.0,
    ];
    let dw = [-t, 2.0 * t - 1.0, 1.0 - t];
    (mid as i64, w, dw)
}

/// Reference plain value and gradient at a point `r` (any real point; the lattice is wrapped
/// with integer arithmetic).
fn reference_plain<const D: usize>(c: &[f32], n: usize, r: [f64; D]) -> (f64, [f64; D]) {
    reference_plain_impl(c, n, r, true)
}

/// [`reference_plain`] without the gradient.
fn reference_value<const D: usize>(c: &[f32], n: usize, r: [f64; D]) -> f64 {
    reference_plain_impl(c, n, r, false).0
}

fn reference_plain_impl<const D: usize>(
    c: &[f32],
    n: usize,
    r: [f64; D],
    with_gradient: bool,
) -> (f64, [f64; D]) {
    let axes: [(i64, [f64; 3], [f64; 3]); D] = core::array::from_fn(|a| weights64(r[a]));
    let (mut value, mut grad) = (0.0, [0.0; D]);
    for combo in 0..3usize.pow(D as u32) {
        let (mut index, mut stride, mut w) = (0usize, 1usize, 1.0f64);
        let mut j = [0usize; D];
        let mut rest = combo;
        for a in 0..D {
            j[a] = rest % 3;
            rest /= 3;
            let i = (axes[a].0 - 1 + j[a] as i64).rem_euclid(n as i64) as usize;
            index += i * stride;
            stride *= n;
            w *= axes[a].1[j[a]];
        }
        let cv = f64::from(c[index]);
        value += w * cv;
        if !with_gradient {
            continue;
        }
        for (g, ga) in grad.iter_mut().enumerate() {
            let mut dw = 1.0;
            for a in 0..D {
                dw *= if a == g {
                    axes[a].2[j[a]]
                } else {
                    axes[a].1[j[a]]
                };
            }
            *ga += dw * cv;
        }
    }
    (value, grad)
}

/// The quadratic B-spline `B(t)` on `(0, 3)` in `f64`.
fn basis64(t: f64) -> f64 {
    if t > 0.0 && t < 1.0 {
        t * t / 2.0
    } else if (1.0..2.0).contains(&t) {
        1.0 - ((t - 1.0) * (t - 1.0) + (2.0 - t) * (2.0 - t)) / 2.0
    } else if (2.0..3.0).contains(&t) {
        (3.0 - t) * (3.0 - t) / 2.0
    } else {
        0.0
    }
}

/// `n / |n|` in `f64`.
fn unit64(n: [f64; 3]) -> [f64; 3] {
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / len)
}

/// Reference projected value and weight sum `Σ w`: every coefficient of a box of radius 5 (wider than
/// any support, which is at most 3.5), weighted by the paper's formula in `f64`.
fn reference_projected(c: &[f32], n: usize, r: [f64; 3], normal: [f64; 3]) -> (f64, f64) {
    let base = r.map(|x| x.floor() as i64);
    let (mut value, mut abs) = (0.0, 0.0);
    for k2 in -5..=5i64 {
        for k1 in -5..=5i64 {
            for k0 in -5..=5i64 {
                let k = [k0, k1, k2];
                let cpos: [f64; 3] = core::array::from_fn(|i| (base[i] + k[i]) as f64);
                let d: [f64; 3] = core::array::from_fn(|i| r[i] - cpos[i]);
                let dot = normal[0] * d[0] + normal[1] * d[1] + normal[2] * d[2];
                let mut w = 1.0;
                for i in 0..3 {
                    w *= basis64(1.5 - d[i] + normal[i] * dot / 2.0);
                }
                if w == 0.0 {
                    continue;
                }
                let idx: [usize; 3] =
                    core::array::from_fn(|i| (base[i] + k[i]).rem_euclid(n as i64) as usize);
                let cv = f64::from(c[idx[0] + n * (idx[1] + n * idx[2])]);
                value += w * cv;
                abs += w;
            }
        }
    }
    (value, abs)
}

/// An R_d low-discrepancy sequence (Roberts) in `[0, 1)^K`, started at 0.2.
struct Rd<const K: usize>([f64; K]);

impl<const K: usize> Rd<K> {
    fn new() -> Self {
        // phi_K: the positive root of x^(K+1) = x + 1; the steps are its inverse powers.
        let mut phi = 2.0f64;
        for _ in 0..64 {
            phi = (1.0 + phi).powf(1.0 / (K as f64 + 1.0));
        }
        let mut g = 1.0;
        Rd(core::array::from_fn(|_| {
            g /= phi;
            g
        }))
    }

    fn point(&self, i: u64) -> [f64; K] {
        self.0.map(|a| {
            let v = 0.2 + a * (i as f64 + 1.0);
            v - v.floor()
        })
    }
}

/// A uniformly distributed unit vector from two uniforms.
fn sphere(u: f64, v: f64) -> [f64; 3] {
    let z = 2.0 * u - 1.0;
    let rho = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (std::f64::consts::TAU * v).sin_cos();
    [rho * c, rho * s, z]
}

/// A pseudo-random generator for tables of test points (not the crate's stream).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

// ------------------------------------------------------------------------------------------
// Coordinates.
// ------------------------------------------------------------------------------------------

/// The hard finite coordinates, as `f64` (those that are `f32` values are also tried as `f32`).
fn hard_coordinates(n: usize) -> Vec<f64> {
    let nf = n as f64;
    let mut xs = vec![
        0.0,
        -0.0,
        f64::from(1e-40f32),
        -f64::from(1e-40f32),
        f64::from(f32::from_bits(1)),
        f64::from_bits(1),
        -f64::from_bits(1),
        f64::MIN_POSITIVE,
        f64::from(f32::MIN_POSITIVE),
        8_388_608.0,             // 2^23: the last f32 binade with a fraction bit
        8_388_608.5,             // 2^23 + 1/2
        8_388_609.0,             // 2^23 + 1
        16_777_215.0,            // 2^24 - 1
        16_777_215.5,            // 2^24 - 1/2 (f64 only)
        16_777_216.0,            // 2^24: f32 has no fraction left
        16_777_218.0,            // 2^24 + 2
        33_554_436.0,            // 2^25 + 4
        2_147_483_648.0,         // 2^31
        4_294_967_297.0,         // 2^32 + 1
        4_503_599_627_370_496.5, // 2^52 + 1/2
        9_007_199_254_740_992.0, // 2^53
        9_007_199_254_740_994.0, // 2^53 + 2
        1e15,
        1e15 + 0.375,
        -1e15 - 0.625,
        1e30,
        -1e30,
        1e300,
        -1e300,
        f64::from(f32::MAX),
        -f64::from(f32::MAX),
        f64::MAX,
        -f64::MAX,
    ];
    // Cell boundaries (half-integers, where ceil(p - 0.5) switches), lattice points (integers)
    // and tile seams (multiples of N, also far out), with their f64 and f32 neighbours.
    let mut centres: Vec<f64> = (-6..=2 * n as i64 + 2).map(|k| k as f64 * 0.5).collect();
    centres.extend([1e6 * nf, -1e6 * nf, 1e12 * nf, -1e12 * nf, 1e6 * nf + 0.5]);
    for c in centres {
        xs.extend([c, next_up(c), next_down(c)]);
        let c32 = c as f32;
        if f64::from(c32) == c {
            xs.extend([f64::from(next_up32(c32)), f64::from(next_down32(c32))]);
        }
    }
    xs
}

/// Per-axis check of every hard coordinate on a tile: the kernel equals itself at the exactly
/// reduced point (bit for bit), equals its `f32` twin (bit for bit), and stays within
/// `K·u·max|c|` of the `f64` reference; the gradient within `2K·u·max|c|`. Returns the worst
/// value and gradient errors in units of `u·max|c|`.
fn check_coordinates<const N: usize, const D: usize>(tile: &Tile<Vec<f32>, N, D>) -> (f64, f64) {
    let c = tile.coefficients();
    let m = max_abs(c);
    let base = [2.375, 5.625, 1.0625, 0.8125];
    let (mut worst_v, mut worst_g) = (0.0f64, 0.0f64);
    for axis in 0..D {
        for x in hard_coordinates(N) {
            let mut p: [f64; D] = core::array::from_fn(|i| base[i]);
            p[axis] = x;
            let (v, g) = tile.sample_with_gradient(p);
            assert!(v.is_finite() && g.iter().all(|g| g.is_finite()), "{p:?}");
            assert!(
                f64::from(v).abs() <= m * (1.0 + 1e-6),
                "{p:?}: |{v}| > max|c| = {m}"
            );
            assert_eq!(v, tile.sample(p));
            // The point reduced with integer arithmetic.
            let exact = exact_rem(x, N as u64);
            let mut r = p;
            r[axis] = exact.unwrap_or_else(|| {
                // Not representable: the nearest double (the kernel may land on either side).
                N as f64 - exact_rem(-x, N as u64).unwrap()
            });
            if exact.is_some() {
                assert_eq!(
                    v.to_bits(),
                    tile.sample(r).to_bits(),
                    "{p:?} vs reduced {r:?}"
                );
                assert_eq!(g, tile.sample_with_gradient(r).1, "{p:?}");
            }
            // The f32 twin, when the coordinate is an f32 value.
            if f64::from(x as f32) == x || x.is_nan() {
                let p32 = p.map(|v| v as f32);
                if p32.iter().zip(&p).all(|(a, b)| f64::from(*a) == *b) {
                    assert_eq!(v.to_bits(), tile.sample(p32).to_bits(), "{p:?} as f32");
                    assert_eq!(g, tile.sample_with_gradient(p32).1, "{p:?} as f32");
                }
            }
            let (rv, rg) = reference_plain::<D>(c, N, r);
            worst_v = worst_v.max((f64::from(v) - rv).abs() / (U * m));
            for a in 0..D {
                worst_g = worst_g.max((f64::from(g[a]) - rg[a]).abs() / (U * m));
            }
        }
    }
    (worst_v, worst_g)
}

/// Bound on the plain value error, in units of `u·max|c|`: the `f32` rounding of `t` (at most
/// `u` per axis, times a slope of at most 2), the weights (a few roundings each) and the
/// nested three-term sums (two roundings per level) add up to about `6D + 2`; the bound leaves
/// a factor two.
fn plain_bound(d: usize) -> f64 {
    12.0 * d as f64 + 4.0
}

#[test]
fn coordinates_plain_and_gradient() {
    let cases: Vec<(&str, (f64, f64), usize)> = vec![
        ("N=8 D=1", check_coordinates(&generate::<8, 1>(11)), 1),
        ("N=6 D=2", check_coordinates(&generate::<6, 2>(12)), 2),
        ("N=8 D=3", check_coordinates(&generate::<8, 3>(13)), 3),
        ("N=10 D=3", check_coordinates(&generate::<10, 3>(14)), 3),
        ("N=4 D=4", check_coordinates(&generate::<4, 4>(15)), 4),
        ("N=48 D=2", check_coordinates(&generate::<48, 2>(16)), 2),
    ];
    for (name, (v, g), d) in cases {
        report(
            &format!("coordinates: value vs f64 reference, {name} [u·max|c|]"),
            v,
            plain_bound(d),
        );
        report(
            &format!("coordinates: gradient vs f64 reference, {name} [u·max|c|]"),
            g,
            2.0 * plain_bound(d),
        );
    }
}

/// Non-finite coordinates give the documented results: `0.0` (and a zero gradient) from every
/// entry point, whatever the other coordinates are.
#[test]
fn coordinates_non_finite() {
    let t3 = generate::<8, 3>(21);
    let t2 = generate::<6, 2>(22);
    let bands = Bands::new(-3, [1.0, 0.5, 0.25]).unwrap();
    let bad = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001),
    ];
    let mut worst = 0.0f64;
    for &x in &bad {
        for axis in 0..3 {
            let mut p = [1.25, -2.5, 7.75];
            p[axis] = x;
            let p32 = p.map(|v| v as f32);
            let values = [
                t3.sample(p),
                t3.sample(p32),
                t3.multiband(p, &bands, f32::NEG_INFINITY),
                t3.multiband(p32, &bands, -1.0),
                t3.sample_projected(p, [0.0, 0.0, 1.0]),
                t3.sample_projected(p32, [0.3, 0.4, 0.5]),
                t3.multiband_projected(p, [0.0, 1.0, 0.0], &bands, f32::NEG_INFINITY),
            ];
            let (v, g) = t3.sample_with_gradient(p);
            for got in values.iter().chain([&v]).chain(g.iter()) {
                assert_eq!(got.to_bits(), 0, "{p:?}: got {got}, documented +0.0");
                worst = worst.max(f64::from(got.abs()));
            }
        }
        for axis in 0..2 {
            let mut p = [0.5, 3.0];
            p[axis] = x;
            assert_eq!(t2.sample(p).to_bits(), 0);
            assert_eq!(t2.sample_with_gradient(p), (0.0, [0.0; 2]));
            assert_eq!(t2.multiband(p, &bands, 0.0).to_bits(), 0);
        }
    }
    report(
        "coordinates: non-finite point gives +0.0 [|value|]",
        worst,
        0.0,
    );
}

/// `p` and `p + k·N` (for `|k|` up to 1e12 and beyond, whenever `p + k·N` is exactly
/// representable) give the same value: the reduction adds no error at all, so the asserted
/// 1e-5 holds with margin (the measured difference is zero).
#[test]
fn coordinates_f64_reduction_is_exact_far_out() {
    fn run<const N: usize, const D: usize>(seed: u64) -> (f64, usize) {
        let tile = generate::<N, D>(seed);
        let mut rng = SplitMix(seed);
        let ks: [f64; 12] = [
            1.0,
            -1.0,
            7.0,
            1e3,
            -1e6,
            1e9,
            123_456_789_012.0,
            1e12,
            -1e12,
            2f64.powi(40),
            3e12,
            -9.99e11,
        ];
        let (mut worst, mut tried) = (0.0f64, 0usize);
        for _ in 0..64 {
            // p with a short binary fraction (1/256), so p + kN stays exact for k up to ~2^40.
            let p: [f64; D] =
                core::array::from_fn(|_| (rng.next() % (N as u64 * 256)) as f64 / 256.0);
            for axis in 0..D {
                for &k in &ks {
                    let mut q = p;
                    q[axis] = p[axis] + k * N as f64;
                    if q[axis] - k * N as f64 != p[axis] {
                        continue; // not exactly representable: not this property
                    }
                    tried += 1;
                    let (a, b) = (tile.sample(p), tile.sample(q));
                    worst = worst.max(f64::from((a - b).abs()));
                    assert_eq!(a.to_bits(), b.to_bits(), "p = {p:?}, p + kN = {q:?}");
                    assert_eq!(tile.sample_with_gradient(p), tile.sample_with_gradient(q));
                }
            }
        }
        (worst, tried)
    }
    let mut worst = 0.0f64;
    for (w, tried) in [
        run::<8, 3>(1),
        run::<6, 2>(2),
        run::<10, 1>(3),
        run::<48, 2>(4),
        run::<16, 4>(5),
    ] {
        assert!(tried > 500, "too few representable cases ({tried})");
        worst = worst.max(w);
    }
    report(
        "coordinates: |v(p) - v(p + k·N)|, |k| <= 3e12, exact points",
        worst,
        1e-5,
    );
}

/// A strategy for `f64` coordinates: arbitrary bit patterns, mixed with values near the
/// lattice, huge values and the special values.
fn any_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => any::<u64>().prop_map(f64::from_bits),
        2 => any::<u32>().prop_map(|b| f64::from(f32::from_bits(b))),
        2 => (-64i32..64, -40i32..0).prop_map(|(k, e)| f64::from(k) * 0.5 + 2f64.powi(e)),
        1 => (any::<i64>(), 0u32..24).prop_map(|(m, e)| m as f64 / f64::from(1u32 << e)),
        1 => prop::sample::select(vec![0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MAX, -f64::MAX, f64::from(f32::MAX)]),
    ]
}

/// Arbitrary `f64` points: the value is finite and a convex combination of coefficients, it
/// equals the value at the exactly reduced point bit for bit, and lies within the plain bound
/// of the `f64` reference; non-finite points give `0.0`.
#[test]
fn prop_coordinates_arbitrary_f64_bits() {
    let tile = generate::<6, 3>(31);
    let c = tile.coefficients();
    let m = max_abs(c);
    let (worst, worst_g) = (Worst::new(), Worst::new());
    runner(3000)
        .run(
            &[any_coordinate(), any_coordinate(), any_coordinate()],
            |p| {
                let v = tile.sample(p);
                let (vg, g) = tile.sample_with_gradient(p);
                prop_assert_eq!(v.to_bits(), vg.to_bits());
                if p.iter().any(|x| !x.is_finite()) {
                    prop_assert_eq!(v.to_bits(), 0);
                    prop_assert_eq!(g.map(f32::to_bits), [0; 3]);
                    return Ok(());
                }
                prop_assert!(v.is_finite() && f64::from(v).abs() <= m * (1.0 + 1e-6));
                let exact = p.map(|x| exact_rem(x, 6));
                let r: [f64; 3] = core::array::from_fn(|i| {
                    exact[i].unwrap_or_else(|| 6.0 - exact_rem(-p[i], 6).unwrap())
                });
                if exact.iter().all(Option::is_some) {
                    prop_assert_eq!(v.to_bits(), tile.sample(r).to_bits(), "{:?} -> {:?}", p, r);
                }
                let (rv, rg) = reference_plain::<3>(c, 6, r);
                let err = (f64::from(v) - rv).abs() / (U * m);
                worst.see(err);
                prop_assert!(err <= plain_bound(3), "{:?}: error {} u·max|c|", p, err);
                for a in 0..3 {
                    // |g| <= max adjacent difference <= 2·max|c|, and close to the reference.
                    prop_assert!(f64::from(g[a]).abs() <= 2.0 * m * (1.0 + 1e-6));
                    let eg = (f64::from(g[a]) - rg[a]).abs() / (U * m);
                    worst_g.see(eg);
                    prop_assert!(eg <= 2.0 * plain_bound(3), "{:?}: gradient error {}", p, eg);
                }
                Ok(())
            },
        )
        .unwrap();
    report(
        "coordinates: arbitrary f64 bits vs f64 reference [u·max|c|]",
        worst.get(),
        plain_bound(3),
    );
    report(
        "coordinates: arbitrary f64 bits, gradient vs reference [u·max|c|]",
        worst_g.get(),
        2.0 * plain_bound(3),
    );
}

/// Arbitrary `f32` points equal the same points read as `f64`, bit for bit, in every entry
/// point: the kernel adds nothing of its own for `f32`.
#[test]
fn prop_coordinates_f32_equals_f64() {
    let tile = generate::<8, 3>(41);
    let bands = Bands::new(-4, [1.0, -0.5, 0.25, 2.0]).unwrap();
    let normal_strategy =
        [any::<u32>(), any::<u32>(), any::<u32>()].prop_map(|b| b.map(f32::from_bits));
    runner(2000)
        .run(
            &(
                [any::<u32>(), any::<u32>(), any::<u32>()],
                normal_strategy,
                any::<u32>(),
            ),
            |(bits, n, s)| {
                let p32 = bits.map(f32::from_bits);
                let p64 = p32.map(f64::from);
                let s = f32::from_bits(s);
                prop_assert_eq!(tile.sample(p32).to_bits(), tile.sample(p64).to_bits());
                let (g32, g64) = (
                    tile.sample_with_gradient(p32),
                    tile.sample_with_gradient(p64),
                );
                prop_assert_eq!(g32.0.to_bits(), g64.0.to_bits());
                prop_assert_eq!(g32.1.map(f32::to_bits), g64.1.map(f32::to_bits));
                prop_assert_eq!(
                    tile.multiband(p32, &bands, s).to_bits(),
                    tile.multiband(p64, &bands, s).to_bits()
                );
                prop_assert_eq!(
                    tile.sample_projected(p32, n).to_bits(),
                    tile.sample_projected(p64, n).to_bits()
                );
                prop_assert_eq!(
                    tile.multiband_projected(p32, n, &bands, s).to_bits(),
                    tile.multiband_projected(p64, n, &bands, s).to_bits()
                );
                Ok(())
            },
        )
        .unwrap();
    report(
        "coordinates: f32 point vs same point as f64 [bit differences]",
        0.0,
        0.0,
    );
}

// ------------------------------------------------------------------------------------------
// Continuity.
// ------------------------------------------------------------------------------------------

/// Across every cell boundary (half-integers), lattice point and tile seam (near and far), in
/// `f64` and `f32`, the change of value and gradient between neighbouring points equals the
/// change of the exact (C1) reference to within twice the rounding bound: the kernel adds no
/// jump of its own. Returns the worst discrepancies, in units of `u·max|c|`, for value and
/// gradient.
fn check_continuity<const N: usize, const D: usize>(tile: &Tile<Vec<f32>, N, D>) -> (f64, f64) {
    let c = tile.coefficients();
    let m = max_abs(c);
    let base = [0.625, 3.3, 1.9, 2.2];
    let nf = N as f64;
    let mut centres: Vec<f64> = (-3..=2 * N as i64 + 2).map(|k| k as f64 * 0.5).collect();
    centres.extend([
        1e6 * nf,
        -1e6 * nf,
        1e12 * nf,
        -1e12 * nf,
        1e12 * nf + 0.5,
        1e9 * nf - 0.5,
    ]);
    let (mut worst_v, mut worst_g) = (0.0f64, 0.0f64);
    let mut compare =
        |pa: [f64; D], pb: [f64; D], (va, ga): (f32, [f32; D]), (vb, gb): (f32, [f32; D])| {
            let reduce = |p: [f64; D]| {
                p.map(|x| {
                    exact_rem(x, N as u64).unwrap_or_else(|| nf - exact_rem(-x, N as u64).unwrap())
                })
            };
            let ((ra, rga), (rb, rgb)) = (
                reference_plain::<D>(c, N, reduce(pa)),
                reference_plain::<D>(c, N, reduce(pb)),
            );
            let dv = f64::from(va) - f64::from(vb) - (ra - rb);
            worst_v = worst_v.max(dv.abs() / (U * m));
            for j in 0..D {
                let dg = f64::from(ga[j]) - f64::from(gb[j]) - (rga[j] - rgb[j]);
                worst_g = worst_g.max(dg.abs() / (U * m));
            }
            // The reference itself is C1: its gradient moves by at most 4·max|c|·|Δx|.
            let dx = (0..D).map(|i| (pa[i] - pb[i]).abs()).fold(0.0, f64::max);
            for j in 0..D {
                assert!((rga[j] - rgb[j]).abs() <= 4.0 * m * dx + 1e-9 * m);
            }
        };
    for axis in 0..D {
        for &ctr in &centres {
            let mut pairs = vec![
                (next_down(ctr), ctr),
                (ctr, next_up(ctr)),
                (next_down(ctr), next_up(ctr)),
            ];
            for h in [2f64.powi(-30), 2f64.powi(-20), 2f64.powi(-10)] {
                if (ctr + h) - ctr == h {
                    pairs.push((ctr - h, ctr + h));
                }
            }
            for (a, b) in pairs {
                let (mut pa, mut pb): ([f64; D], [f64; D]) = (
                    core::array::from_fn(|i| base[i]),
                    core::array::from_fn(|i| base[i]),
                );
                pa[axis] = a;
                pb[axis] = b;
                compare(
                    pa,
                    pb,
                    tile.sample_with_gradient(pa),
                    tile.sample_with_gradient(pb),
                );
            }
            // The f32 neighbours of f32 centres.
            let c32 = ctr as f32;
            if f64::from(c32) == ctr {
                for (a, b) in [(next_down32(c32), c32), (c32, next_up32(c32))] {
                    let (mut pa, mut pb): ([f32; D], [f32; D]) = (
                        core::array::from_fn(|i| base[i] as f32),
                        core::array::from_fn(|i| base[i] as f32),
                    );
                    pa[axis] = a;
                    pb[axis] = b;
                    compare(
                        pa.map(f64::from),
                        pb.map(f64::from),
                        tile.sample_with_gradient(pa),
                        tile.sample_with_gradient(pb),
                    );
                }
            }
        }
    }
    (worst_v, worst_g)
}

#[test]
fn continuity_cells_and_seams() {
    let cases: Vec<(&str, (f64, f64), usize)> = vec![
        ("N=8 D=1", check_continuity(&generate::<8, 1>(51)), 1),
        ("N=6 D=2", check_continuity(&generate::<6, 2>(52)), 2),
        ("N=8 D=3", check_continuity(&generate::<8, 3>(53)), 3),
        ("N=4 D=4", check_continuity(&generate::<4, 4>(54)), 4),
    ];
    for (name, (v, g), d) in cases {
        report(
            &format!("continuity: value step vs exact step, {name} [u·max|c|]"),
            v,
            2.0 * plain_bound(d),
        );
        report(
            &format!("continuity: gradient step vs exact step, {name} [u·max|c|]"),
            g,
            4.0 * plain_bound(d),
        );
    }
}

/// Multiband noise is continuous in `s`: at integer `s` (where the paper culls a band) the fade
/// reproduces the paper's rule exactly, and at every `s` (integers, their `f32` neighbours,
/// ±1e-3, halves) the value equals `Σ u_b·clamp(-(s + first + b), 0, 1)·n_b`, a continuous
/// function of `s` with slope at most `Σ|u_b·n_b|`, to within rounding. `n_b` is band `b`
/// alone, read through a one-band `Bands` with the same exponent.
#[test]
fn continuity_multiband_in_s() {
    let tile = generate::<16, 2>(61);
    const K: usize = 6;
    let first = -5;
    let bands = Bands::new(first, [1.0, -0.7, 0.5, 0.35, -0.25, 0.18]).unwrap();
    let unit = bands.unit_weights();
    let mut rng = SplitMix(62);
    let mut worst = 0.0f64;
    for _ in 0..40 {
        let p = [rng.unit() * 100.0 - 50.0, rng.unit() * 100.0 - 50.0];
        let single: [f64; K] = core::array::from_fn(|b| {
            let one = Bands::new(first + b as i32, [1.0]).unwrap();
            f64::from(tile.multiband(p, &one, f32::NEG_INFINITY))
        });
        let scale: f64 = (0..K)
            .map(|b| f64::from(unit[b]).abs() * single[b].abs())
            .sum();
        for k in -2..=8 {
            let s = k as f32;
            for b in 0..K {
                let keep = (k + first + b as i32) < 0;
                assert_eq!(
                    bands.fade(b, s),
                    if keep { 1.0 } else { 0.0 },
                    "b={b} s={s}"
                );
            }
            for s in [
                s,
                next_up32(s),
                next_down32(s),
                s + 1e-3,
                s - 1e-3,
                s + 2f32.powi(-12),
                s - 0.5,
                s + 0.5,
            ] {
                let exact: f64 = (0..K)
                    .map(|b| {
                        let fade = (-(f64::from(s) + f64::from(first) + b as f64)).clamp(0.0, 1.0);
                        f64::from(unit[b]) * fade * single[b]
                    })
                    .sum();
                let v = f64::from(tile.multiband(p, &bands, s));
                worst = worst.max((v - exact).abs() / (U * scale));
            }
        }
    }
    report(
        "continuity: multiband(s) vs Σ u_b·fade_b(s)·n_b [u·Σ|u_b·n_b|]",
        worst,
        K as f64 + 3.0,
    );
}

// ------------------------------------------------------------------------------------------
// Normals and projected noise.
// ------------------------------------------------------------------------------------------

/// The direction the documentation promises for a normal: `n / |n|`, with infinite components
/// dominating (as ±1, the finite ones dropped); `None` for zero and NaN.
fn documented_direction(n: [f32; 3]) -> Option<[f64; 3]> {
    if n.iter().any(|c| c.is_nan()) {
        return None;
    }
    let v: [f64; 3] = if n.iter().any(|c| c.is_infinite()) {
        n.map(|c| {
            if c.is_infinite() {
                f64::from(c.signum())
            } else {
                0.0
            }
        })
    } else {
        n.map(f64::from)
    };
    if v.iter().all(|&c| c == 0.0) {
        return None;
    }
    // Scale by a power of two first so that subnormal and huge vectors square safely.
    let largest = v.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let e = largest.log2().floor() as i32;
    Some(unit64(v.map(|c| c * 2f64.powi(-e))))
}

/// Unit normals through and near every axis, diagonal ones and random ones.
fn unit_normals() -> Vec<[f32; 3]> {
    let mut ns = vec![];
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = [0.0f32; 3];
            n[axis] = sign;
            ns.push(n);
            for off in [1e-7f32, -1e-7, 1e-6, 1e-3] {
                let mut m = n;
                m[(axis + 1) % 3] = off;
                ns.push(m);
                m[(axis + 2) % 3] = -off;
                ns.push(m);
            }
        }
    }
    ns.extend([
        [1.0, 1.0, 1.0],
        [-1.0, 1.0, -1.0],
        [0.6, 0.8, 0.0],
        [3.0, -4.0, 12.0],
        [
            0.0,
            core::f32::consts::FRAC_1_SQRT_2,
            core::f32::consts::FRAC_1_SQRT_2,
        ],
    ]);
    let mut rng = SplitMix(7);
    for _ in 0..12 {
        ns.push(sphere(rng.unit(), rng.unit()).map(|c| c as f32));
    }
    ns
}

/// Points for projected noise: lattice points, cell boundaries and their neighbours, seams,
/// huge f64 and f32, random.
fn projected_points(n: usize) -> Vec<[f64; 3]> {
    let nf = n as f64;
    let mut ps = vec![
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5],
        [next_down(0.5), next_up(1.5), 2.0],
        [nf, -nf, next_down(nf)],
        [1e15 + 0.375, -3e12 * nf + 0.25, 1e30],
    ];
    ps.push([f64::from(f32::MAX), 16_777_218.0, -8_388_609.5]);
    ps.push([f64::from(1e-40f32), -f64::from(1e-40f32), -0.0]);
    let mut rng = SplitMix(99);
    for _ in 0..24 {
        ps.push([
            rng.unit() * 3.0 * nf - nf,
            rng.unit() * 3.0 * nf - nf,
            rng.unit() * 3.0 * nf - nf,
        ]);
    }
    ps
}

/// The projected kernel against the `f64` reference over every point and normal: returns the
/// worst error in units of `u·max|c|·Σw`.
fn check_projected<const N: usize>(tile: &Tile<Vec<f32>, N, 3>, normals: &[[f32; 3]]) -> f64 {
    let c = tile.coefficients();
    let m = max_abs(c);
    let mut worst = 0.0f64;
    for p in projected_points(N) {
        let r = p.map(|x| {
            exact_rem(x, N as u64).unwrap_or_else(|| N as f64 - exact_rem(-x, N as u64).unwrap())
        });
        for &n in normals {
            let v = tile.sample_projected(p, n);
            match documented_direction(n) {
                None => assert_eq!(v.to_bits(), 0, "{n:?} has no direction: documented 0.0"),
                Some(dir) => {
                    assert_eq!(v.to_bits(), tile.sample_projected(r, n).to_bits(), "{p:?}");
                    let (rv, wsum) = reference_projected(c, N, r, dir);
                    worst = worst.max((f64::from(v) - rv).abs() / (U * m * wsum));
                }
            }
        }
    }
    worst
}

/// Bound on the projected error in units of `u·max|c|·Σw`: the offsets `d = frac - k` are
/// rounded to `f32` (absolute error up to `8u` for `|k| <= 7`) and enter each weight through a
/// B-spline slope of at most 1.5 per axis; with the three-factor product and the summation,
/// aligned worst cases stay below about 16.
const PROJECTED_BOUND: f64 = 16.0;

#[test]
fn normals_projected_vs_reference() {
    let normals = unit_normals();
    let w8 = check_projected(&generate::<8, 3>(71), &normals);
    let w6 = check_projected(&generate::<6, 3>(72), &normals);
    let w2 = check_projected(&generate::<2, 3>(73), &normals);
    report(
        "normals: projected vs f64 reference, N=8 [u·max|c|·Σw]",
        w8,
        PROJECTED_BOUND,
    );
    report(
        "normals: projected vs f64 reference, N=6 [u·max|c|·Σw]",
        w6,
        PROJECTED_BOUND,
    );
    report(
        "normals: projected vs f64 reference, N=2 [u·max|c|·Σw]",
        w2,
        PROJECTED_BOUND,
    );
}

/// The value depends on the normal's direction only: power-of-two multiples (down to
/// subnormal, up to near overflow) give the same bits, and ×1e-20, ×10, ×1e20 (rounded
/// component-wise in `f32`) stay within the projected bound of the reference for the rounded
/// direction. Degenerate normals give the documented values.
#[test]
fn normals_length_and_degenerate() {
    let tile = generate::<8, 3>(81);
    let c = tile.coefficients();
    let m = max_abs(c);
    let points = projected_points(8);
    let (mut worst_scaled, mut worst_step) = (0.0f64, 0.0f64);
    for &n in &unit_normals() {
        for &p in points.iter().take(12) {
            let v = tile.sample_projected(p, n);
            for k in [-140, -126, -100, -64, -1, 1, 30, 100, 126] {
                let scaled: [f32; 3] = n.map(|x| (f64::from(x) * 2f64.powi(k)) as f32);
                if n.iter()
                    .zip(&scaled)
                    .all(|(&a, &b)| f64::from(b) == f64::from(a) * 2f64.powi(k))
                {
                    assert_eq!(
                        v.to_bits(),
                        tile.sample_projected(p, scaled).to_bits(),
                        "{n:?}·2^{k}"
                    );
                }
            }
            let r = p.map(|x| exact_rem(x, 8).unwrap_or_else(|| 8.0 - exact_rem(-x, 8).unwrap()));
            let dir = documented_direction(n).unwrap();
            let (rv, wsum) = reference_projected(c, 8, r, dir);
            for scale in [1e-20f32, 10.0, 1e20, 3.0e-30, 7.0e25] {
                let scaled = n.map(|x| x * scale);
                let vs = tile.sample_projected(p, scaled);
                let (rs, _) = reference_projected(c, 8, r, documented_direction(scaled).unwrap());
                worst_scaled = worst_scaled.max((f64::from(vs) - rs).abs() / (U * m * wsum));
                // The step itself is the exact step of the reference plus rounding.
                worst_step = worst_step
                    .max(((f64::from(vs) - f64::from(v)) - (rs - rv)).abs() / (U * m * wsum));
            }
        }
    }
    report(
        "normals: ×1e-20, ×10, ×1e20, ×3e-30, ×7e25 vs reference [u·max|c|·Σw]",
        worst_scaled,
        PROJECTED_BOUND,
    );
    report(
        "normals: v(s·n) - v(n) vs the exact change [u·max|c|·Σw]",
        worst_step,
        2.0 * PROJECTED_BOUND,
    );

    // Degenerate normals: the documented results, bit for bit.
    let tiny = f32::from_bits(1);
    let p = [1.3f64, 2.7, -0.4];
    let same = |a: [f32; 3], b: [f32; 3]| {
        assert_eq!(
            tile.sample_projected(p, a).to_bits(),
            tile.sample_projected(p, b).to_bits(),
            "{a:?} vs {b:?}"
        );
    };
    same([tiny, 0.0, 0.0], [1.0, 0.0, 0.0]);
    same([tiny, tiny, 0.0], [1.0, 1.0, 0.0]);
    same([f32::from_bits(3), f32::from_bits(4), 0.0], [3.0, 4.0, 0.0]);
    same([0.0, -tiny, f32::from_bits(2)], [0.0, -1.0, 2.0]);
    same([f32::MAX, f32::MAX, 0.0], [1.0, 1.0, 0.0]);
    same([f32::MAX, -f32::MAX, f32::MAX], [1.0, -1.0, 1.0]);
    same([f32::INFINITY, 1.0, 0.0], [1.0, 0.0, 0.0]);
    same([f32::INFINITY, f32::NEG_INFINITY, 0.0], [1.0, -1.0, 0.0]);
    same([f32::NEG_INFINITY, 5.0, 1e30], [-1.0, 0.0, 0.0]);
    same([f32::INFINITY; 3], [1.0; 3]);
    let bands = Bands::new(-2, [1.0, 0.5]).unwrap();
    for zero in [
        [0.0f32; 3],
        [-0.0, 0.0, -0.0],
        [f32::NAN, 1.0, 0.0],
        [0.0, 0.0, -f32::NAN],
        [f32::NAN, f32::INFINITY, 0.0],
    ] {
        assert_eq!(
            tile.sample_projected(p, zero).to_bits(),
            0,
            "{zero:?}: documented +0.0"
        );
        assert_eq!(
            tile.multiband_projected(p, zero, &bands, f32::NEG_INFINITY)
                .to_bits(),
            0
        );
    }
    report(
        "normals: degenerate normals vs documented results [bit differences]",
        0.0,
        0.0,
    );
}

/// Projected noise is continuous as the normal turns through each axis-aligned direction (and
/// through the diagonal): along `n(θ) = cos θ·a + sin θ·b` the kernel's change from `θ = 0`
/// equals the exact change to within twice the projected bound, for `|θ|` from 1e-9 to 1e-2.
#[test]
fn continuity_projected_through_axes() {
    let tile = generate::<8, 3>(91);
    let c = tile.coefficients();
    let m = max_abs(c);
    let axes = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        unit64([1.0, 1.0, 1.0]),
    ];
    let perps = [
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        unit64([1.0, -1.0, 0.0]),
        unit64([0.0, 1.0, -1.0]),
    ];
    let mut worst = 0.0f64;
    for p in projected_points(8).into_iter().take(16) {
        let r = p.map(|x| exact_rem(x, 8).unwrap_or_else(|| 8.0 - exact_rem(-x, 8).unwrap()));
        for (a, b) in axes.iter().zip(perps.iter().cycle().skip(1)) {
            let at = |theta: f64| -> (f64, f64, f64) {
                let n64: [f64; 3] =
                    core::array::from_fn(|i| theta.cos() * a[i] + theta.sin() * b[i]);
                let n32 = n64.map(|x| x as f32);
                let (rv, wsum) = reference_projected(c, 8, r, documented_direction(n32).unwrap());
                (f64::from(tile.sample_projected(p, n32)), rv, wsum)
            };
            let (v0, r0, w0) = at(0.0);
            for theta in [
                1e-9, -1e-9, 1e-7, -1e-7, 1e-5, -1e-5, 1e-3, -1e-3, 1e-2, -1e-2,
            ] {
                let (v, rv, _) = at(theta);
                worst = worst.max(((v - v0) - (rv - r0)).abs() / (U * m * w0));
            }
        }
    }
    report(
        "continuity: projected change through axes vs exact [u·max|c|·Σw]",
        worst,
        2.0 * PROJECTED_BOUND,
    );
}

/// A strategy for `f32` normal components: arbitrary bits, mixed with small integers, zeros,
/// tiny and huge values and the special values.
fn any_normal_component() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => any::<u32>().prop_map(f32::from_bits),
        2 => (-4i32..=4).prop_map(|k| k as f32),
        1 => -1e-6f32..1e-6,
        1 => prop::sample::select(vec![0.0, -0.0, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, f32::MAX, f32::from_bits(1), f32::MIN_POSITIVE]),
    ]
}

/// Arbitrary point and normal bits: projected noise is finite, `+0.0` where documented, and
/// bounded by `max|c|·Σw` (Σw read from an all-ones tile at the same point and normal).
#[test]
fn prop_normals_arbitrary_bits() {
    let tile = generate::<8, 3>(95);
    let ones = Tile::<_, 8, 3>::from_coefficients(vec![1.0f32; 512]).unwrap();
    let m = max_abs(tile.coefficients());
    let worst = Worst::new();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let mut tally = |w: f64| {
        lo = lo.min(w);
        hi = hi.max(w);
    };
    runner(2000)
        .run(
            &(
                [any_coordinate(), any_coordinate(), any_coordinate()],
                [
                    any_normal_component(),
                    any_normal_component(),
                    any_normal_component(),
                ],
            ),
            |(p, n)| {
                let v = tile.sample_projected(p, n);
                if p.iter().any(|x| !x.is_finite()) || documented_direction(n).is_none() {
                    prop_assert_eq!(v.to_bits(), 0);
                    return Ok(());
                }
                let wsum = f64::from(ones.sample_projected(p, n));
                prop_assert!(v.is_finite());
                let excess = (f64::from(v).abs() / (m * wsum) - 1.0).max(0.0) / U;
                worst.see(excess);
                prop_assert!(
                    excess <= PROJECTED_BOUND,
                    "{:?} {:?}: |v| = {} > max|c|·Σw = {}",
                    p,
                    n,
                    v,
                    m * wsum
                );
                Ok(())
            },
        )
        .unwrap();
    // The weight sum itself, over a spread of points and normals.
    let rd = Rd::<5>::new();
    for i in 0..4000 {
        let u = rd.point(i);
        let n = sphere(u[3], u[4]).map(|x| x as f32);
        tally(f64::from(
            ones.sample_projected([u[0] * 8.0, u[1] * 8.0, u[2] * 8.0], n),
        ));
    }
    println!("stability: normals: projected weight sum Σw ranges over [{lo:.4}, {hi:.4}]");
    report(
        "normals: arbitrary bits, |v| beyond max|c|·Σw [u]",
        worst.get(),
        PROJECTED_BOUND,
    );
}

// ------------------------------------------------------------------------------------------
// Tiles.
// ------------------------------------------------------------------------------------------

/// `sqrt(-2 ln 2^-53)`: the largest magnitude the Box–Muller stream can produce.
const GAUSS_MAX: f64 = 8.572_749_7;

/// The largest tile coefficient any seed can give: `|R| <= GAUSS_MAX`, the coarse part is
/// bounded by `(Σ|a_k|)^D · GAUSS_MAX` (the upsample taps are a convex pair), and the
/// odd-offset copy doubles the sum.
fn coefficient_bound(d: usize) -> f64 {
    let a: f64 = wavelet_noise::filter::ANALYSIS_COEFFS
        .iter()
        .map(|&a| f64::from(a).abs())
        .sum();
    2.0 * GAUSS_MAX * (1.0 + a.powi(d as i32)) * (1.0 + 1e-5)
}

/// The exact mean of the squared plain noise over the tile: the square of a quadratic spline is
/// a quartic on each cell between half-integers, which 3-point Gauss–Legendre integrates
/// exactly (per axis, tensor product).
fn quadrature_variance<const N: usize, const D: usize>(tile: &Tile<Vec<f32>, N, D>) -> f64 {
    let c = tile.coefficients();
    let nodes = [-(0.6f64).sqrt() / 2.0, 0.0, (0.6f64).sqrt() / 2.0];
    let weights = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];
    let mut sum = 0.0;
    let cells = N.pow(D as u32);
    for cell in 0..cells {
        for q in 0..3usize.pow(D as u32) {
            let (mut p, mut w, mut rest, mut rc) = ([0.0f64; D], 1.0, q, cell);
            for pa in p.iter_mut() {
                // Cell k spans [k - 0.5, k + 0.5]: one polynomial piece.
                *pa = (rc % N) as f64 + nodes[rest % 3];
                w *= weights[rest % 3];
                rest /= 3;
                rc /= N;
            }
            let v = reference_value::<D>(c, N, p.map(|x| x.rem_euclid(N as f64)));
            sum += w * v * v;
        }
    }
    sum / cells as f64
}

/// A generator that always returns the same word (the extremes of the Box–Muller input).
#[derive(Clone)]
struct Constant(u64);

impl TryRng for Constant {
    type Error = Infallible;
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(self.0 as u32)
    }
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(self.0)
    }
    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        dst.fill(self.0 as u8);
        Ok(())
    }
}

/// One tile size: buffers that held NaN, infinities, `f32::MAX` or random bits give the bits
/// of a zeroed buffer; coefficients are finite and within [`coefficient_bound`]; the stored
/// variance is the exact quadrature; extreme generators give finite, bounded tiles. Returns
/// `(max|c| / bound, relative variance error)`.
fn check_tile<const N: usize, const D: usize>(seed: u64) -> (f64, f64) {
    let len = wavelet_noise::tile_len(N, D).unwrap();
    let clean = generate::<N, D>(seed);
    let mut rng = SplitMix(seed ^ 0xdead);
    let mut garbage: Vec<Vec<f32>> = vec![
        vec![f32::NAN; len],
        (0..len)
            .map(|_| f32::from_bits(rng.next() as u32))
            .collect(),
    ];
    let mut words = vec![0u64, u64::MAX];
    // 3D tiles also compute the projected variance (an autocorrelation sum): fewer variants.
    if D != 3 {
        garbage.push(
            (0..len)
                .map(|i| {
                    if i % 2 == 0 {
                        f32::INFINITY
                    } else {
                        f32::NEG_INFINITY
                    }
                })
                .collect(),
        );
        garbage.push(vec![f32::MAX; len]);
        words.extend([0x8000_0000_0000_0000, 0x5555_5555_5555_5555]);
    }
    for buffer in garbage {
        let tile = Tile::<_, N, D>::generate(buffer, seed).unwrap();
        assert!(
            tile.coefficients()
                .iter()
                .zip(clean.coefficients())
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "N={N} D={D}: a garbage buffer changed the tile"
        );
        assert_eq!(tile.variance().to_bits(), clean.variance().to_bits());
        assert_eq!(
            tile.projected_variance().to_bits(),
            clean.projected_variance().to_bits()
        );
    }
    let bound = coefficient_bound(D);
    let mut worst = max_abs(clean.coefficients()) / bound;
    assert!(clean.coefficients().iter().all(|c| c.is_finite()));
    for word in words {
        let tile =
            Tile::<_, N, D>::generate_with_rng(vec![0.0f32; len], &mut Constant(word)).unwrap();
        assert!(tile.coefficients().iter().all(|c| c.is_finite()));
        assert!(tile.variance().is_finite() && tile.variance() >= 0.0);
        worst = worst.max(max_abs(tile.coefficients()) / bound);
    }
    // The quadrature costs (3N)^D reference evaluations: skipped for the largest 4D tile.
    if (3 * N).pow(D as u32) > 40_000 {
        return (worst, 0.0);
    }
    let q = quadrature_variance(&clean);
    let var_err = if q > 0.0 {
        (f64::from(clean.variance()) - q).abs() / q
    } else {
        f64::from(clean.variance())
    };
    (worst, var_err)
}

/// The stored variance is computed in `f32` stencil sums with the rounded three-tap factor of
/// the B-spline autocorrelation, then rounded to `f32`: a few `u` per axis.
fn variance_bound(d: usize) -> f64 {
    4.0 * d as f64 + 4.0
}

#[test]
fn tiles_small_odd_and_large_sizes() {
    let cases: Vec<(&str, (f64, f64), usize)> = vec![
        ("N=2 D=2", check_tile::<2, 2>(1), 2),
        ("N=2 D=3", check_tile::<2, 3>(1), 3),
        ("N=2 D=4", check_tile::<2, 4>(1), 4),
        ("N=4 D=1", check_tile::<4, 1>(2), 1),
        ("N=4 D=2", check_tile::<4, 2>(2), 2),
        ("N=4 D=3", check_tile::<4, 3>(2), 3),
        ("N=4 D=4", check_tile::<4, 4>(2), 4),
        ("N=6 D=1", check_tile::<6, 1>(3), 1),
        ("N=6 D=2", check_tile::<6, 2>(3), 2),
        ("N=6 D=3", check_tile::<6, 3>(3), 3),
        ("N=6 D=4", check_tile::<6, 4>(3), 4),
        ("N=10 D=1", check_tile::<10, 1>(4), 1),
        ("N=10 D=2", check_tile::<10, 2>(4), 2),
        ("N=10 D=3", check_tile::<10, 3>(4), 3),
        ("N=48 D=1", check_tile::<48, 1>(5), 1),
        ("N=48 D=2", check_tile::<48, 2>(5), 2),
        ("N=4096 D=1 (MAX_N)", check_tile::<4096, 1>(6), 1),
    ];
    for (name, (c, v), d) in cases {
        report(&format!("tiles: max|c| / analytic bound, {name}"), c, 1.0);
        report(
            &format!("tiles: |variance() - exact quadrature| / exact, {name} [u]"),
            v / U,
            variance_bound(d),
        );
    }
}

/// `max_x |c[x] - c[x + shift·(1, …, 1)]| / max|c|`: how far a tile is from being invariant under
/// a diagonal shift.
fn diagonal_shift_distance<const N: usize, const D: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    shift: usize,
) -> f64 {
    let c = tile.coefficients();
    let mut worst = 0.0f64;
    for (i, &v) in c.iter().enumerate() {
        let (mut j, mut rest, mut stride) = (0, i, 1);
        for _ in 0..D {
            j += ((rest % N + shift) % N) * stride;
            rest /= N;
            stride *= N;
        }
        worst = worst.max(f64::from((v - c[j]).abs()));
    }
    worst / max_abs(c)
}

/// Regression (found by this suite): for `N = 2 (mod 4)` the paper's offset `N/2` is already
/// odd, and adding a copy shifted by exactly half the period made every tile invariant under
/// the diagonal shift by `N/2` (distance exactly 0: half of each tile was a copy of the other
/// half). With the offset `N/2 + 2` the distance is of the order of the coefficients. `N = 2`
/// has no other odd offset and stays invariant (documented).
#[test]
fn tiles_not_invariant_under_half_period_shift() {
    let mut worst = f64::INFINITY;
    for seed in 0..4 {
        for d in [
            diagonal_shift_distance(&generate::<6, 1>(seed), 3),
            diagonal_shift_distance(&generate::<6, 2>(seed), 3),
            diagonal_shift_distance(&generate::<6, 3>(seed), 3),
            diagonal_shift_distance(&generate::<6, 4>(seed), 3),
            diagonal_shift_distance(&generate::<10, 1>(seed), 5),
            diagonal_shift_distance(&generate::<10, 2>(seed), 5),
            diagonal_shift_distance(&generate::<14, 2>(seed), 7),
            diagonal_shift_distance(&generate::<8, 2>(seed), 4),
            diagonal_shift_distance(&generate::<48, 2>(seed), 24),
        ] {
            worst = worst.min(d);
        }
    }
    // Reported as the smallest distance: it must stay well away from zero.
    println!("stability: tiles: min distance from half-period shift invariance, N in 6,8,10,14,48: {worst:.3e} (must be >= 0.1)");
    assert!(
        worst >= 0.1,
        "a tile repeats itself under the half-period diagonal shift"
    );
    assert_eq!(
        diagonal_shift_distance(&generate::<2, 2>(1), 1),
        0.0,
        "N = 2: the documented invariance"
    );
}

/// Coefficients scaled by a power of two give exactly scaled samples and the same normalised
/// (multiband) noise, bit for bit, as long as nothing under- or overflows `f32`; at the extreme
/// magnitude [`MAX_COEFFICIENT`](wavelet_noise::MAX_COEFFICIENT) everything stays finite and
/// bounded; invalid coefficients are rejected with their index.
#[test]
fn tiles_scaled_and_extreme_coefficients() {
    let base = generate::<8, 3>(101);
    let c = base.coefficients().to_vec();
    let bands = Bands::new(-3, [1.0, -0.6, 0.3, 0.2]).unwrap();
    let points = projected_points(8);
    let normal = [0.3f32, -0.5, 0.8];
    for k in [-100i32, -1, 90] {
        let scale = 2f32.powi(k);
        let scaled =
            Tile::<_, 8, 3>::from_coefficients(c.iter().map(|&v| v * scale).collect::<Vec<_>>())
                .unwrap();
        let fresh = Tile::<_, 8, 3>::from_coefficients(c.clone()).unwrap();
        assert_eq!(
            scaled.variance().to_bits(),
            (fresh.variance() * scale * scale).to_bits(),
            "2^{k}"
        );
        for &p in &points {
            assert_eq!(
                scaled.sample(p).to_bits(),
                (fresh.sample(p) * scale).to_bits(),
                "2^{k} {p:?}"
            );
            assert_eq!(
                scaled.multiband(p, &bands, -1.5).to_bits(),
                fresh.multiband(p, &bands, -1.5).to_bits()
            );
            assert_eq!(
                scaled
                    .multiband_projected(p, normal, &bands, -1.5)
                    .to_bits(),
                fresh.multiband_projected(p, normal, &bands, -1.5).to_bits()
            );
        }
    }
    // Subnormal coefficients lose relative precision (documented): each of the 3^D products
    // can be off by the subnormal spacing 2^-149, which the plain bound does not cover; the
    // error stays within plain bound + 3^D·2^-149.
    let mut worst_sub = 0.0f64;
    let c2 = generate::<16, 2>(102).coefficients().to_vec();
    for k in [-130, -140, -149] {
        let scaled: Vec<f32> = c2
            .iter()
            .map(|&v| (f64::from(v) * 2f64.powi(k)) as f32)
            .collect();
        let m = max_abs(&scaled);
        let tiny = Tile::<_, 16, 2>::from_coefficients(scaled).unwrap();
        for &p in &points {
            let p = [p[0], p[1]];
            let r =
                p.map(|x| exact_rem(x, 16).unwrap_or_else(|| 16.0 - exact_rem(-x, 16).unwrap()));
            let exact = reference_value::<2>(tiny.coefficients(), 16, r);
            let allowed = plain_bound(2) * U * m + 9.0 * 2f64.powi(-149);
            worst_sub = worst_sub.max((f64::from(tiny.sample(p)) - exact).abs() / allowed);
        }
    }
    report(
        "tiles: subnormal coefficients, error / (plain bound + 3^D·2^-149)",
        worst_sub,
        1.0,
    );

    // The largest accepted magnitude: constant and alternating tiles stay finite and bounded.
    let big = wavelet_noise::MAX_COEFFICIENT;
    let mut worst = 0.0f64;
    for tile in [
        Tile::<_, 8, 3>::from_coefficients(vec![big; 512]).unwrap(),
        Tile::<_, 8, 3>::from_coefficients(
            (0..512)
                .map(|i| {
                    if (i ^ (i >> 3) ^ (i >> 6)) & 1 == 0 {
                        big
                    } else {
                        -big
                    }
                })
                .collect::<Vec<_>>(),
        )
        .unwrap(),
    ] {
        for &p in &points {
            let (v, g) = tile.sample_with_gradient(p);
            let pr = tile.sample_projected(p, normal);
            let mb = tile.multiband(p, &bands, f32::NEG_INFINITY);
            let mp = tile.multiband_projected(p, normal, &bands, f32::NEG_INFINITY);
            assert!(
                v.is_finite()
                    && g.iter().all(|x| x.is_finite())
                    && pr.is_finite()
                    && mb.is_finite()
                    && mp.is_finite()
            );
            worst = worst.max(f64::from(v.abs()) / f64::from(big) - 1.0);
            assert!(g
                .iter()
                .all(|x| f64::from(x.abs()) <= 2.0 * f64::from(big) * (1.0 + 1e-6)));
            assert!(f64::from(pr.abs()) <= 2.1 * f64::from(big));
        }
    }
    report(
        "tiles: |sample| / MAX_COEFFICIENT - 1 at the largest magnitude",
        worst.max(0.0),
        16.0 * 3.0 * U,
    );

    // Rejected coefficients and lengths.
    for (i, bad) in [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        big * 1.000_001,
        -f32::MAX,
    ]
    .into_iter()
    .enumerate()
    {
        let mut v = vec![0.5f32; 64];
        v[7 + i] = bad;
        assert_eq!(
            Tile::<_, 4, 3>::from_coefficients(v).unwrap_err(),
            Error::InvalidCoefficient { index: 7 + i }
        );
    }
    assert_eq!(
        Tile::<_, 4, 3>::from_coefficients(vec![0.0f32; 63]).unwrap_err(),
        Error::BufferLength {
            expected: 64,
            actual: 63
        }
    );
    assert_eq!(
        Tile::<_, 4, 3>::generate(vec![0.0f32; 65], 1).unwrap_err(),
        Error::BufferLength {
            expected: 64,
            actual: 65
        }
    );
    // N = 2 in 1D cannot be generated (compile-time error, see the doctest of `generate`), but
    // wrapped coefficients work like any other tile.
    let two = Tile::<_, 2, 1>::from_coefficients([1.0f32, -1.0]).unwrap();
    assert_eq!(two.sample([0.0f32]), 0.75 - 0.25);
}

// ------------------------------------------------------------------------------------------
// Bands.
// ------------------------------------------------------------------------------------------

/// `(p·2^e mod N)·2^-e`, exactly: the point below `N·2^-e` that band `e` sees as `p` does.
/// `None` when `p·2^e` is not exactly representable.
fn band_twin(p: f64, e: i32, n: u64) -> Option<f64> {
    let scaled = p * 2f64.powi(e);
    if !scaled.is_finite() || scaled * 2f64.powi(-e) != p {
        return None;
    }
    let r = exact_rem(scaled, n)?;
    let twin = r * 2f64.powi(-e);
    (twin * 2f64.powi(e) == r).then_some(twin)
}

/// Band exponents far outside `f32` (2^±200 over- and underflow it) and at the ends of the
/// supported range `MIN_BAND..=MAX_BAND`: the band is evaluated at exactly `p·2^e mod N`, so a
/// point and its exact twin below `N·2^-e` agree bit for bit; points whose scaled value is
/// below half an ulp of the band's offset see the band at its offset; the range ends give
/// errors, not wrong values.
#[test]
fn bands_extreme_exponents() {
    let tile = generate::<6, 2>(111);
    let mut rng = SplitMix(112);
    let mut checked = 0;
    for first in [200, 199, -200, -201, MAX_BAND - 1, MIN_BAND - 1, 40, -40] {
        let band = Bands::new(first, [1.0]).unwrap();
        let e = first + 1;
        for _ in 0..200 {
            let p = [
                f64::from(f32::from_bits(rng.next() as u32 & 0x7fff_ffff))
                    * if rng.next().is_multiple_of(2) {
                        1.0
                    } else {
                        -1.0
                    },
                f64::from_bits(rng.next()),
            ];
            let v = tile.multiband(p, &band, f32::NEG_INFINITY);
            if p.iter().any(|x| !x.is_finite()) {
                assert_eq!(v.to_bits(), 0);
                continue;
            }
            assert!(
                v.is_finite()
                    && f64::from(v.abs())
                        <= max_abs(tile.coefficients()) / f64::from(tile.variance()).sqrt()
                            * (1.0 + 1e-6)
            );
            if let (Some(a), Some(b)) = (band_twin(p[0], e, 6), band_twin(p[1], e, 6)) {
                assert_eq!(
                    v.to_bits(),
                    tile.multiband([a, b], &band, f32::NEG_INFINITY).to_bits(),
                    "e={e} p={p:?}"
                );
                checked += 1;
            }
        }
        // f32 points in a band of exponent <= -199: p·2^e < 2^-70 rounds away against the offset.
        if e <= -199 {
            let at_offset = tile.multiband([0.0f32, 0.0], &band, f32::NEG_INFINITY);
            for p in [
                [f32::MAX, -f32::MAX],
                [1.0, -3.5],
                [f32::MIN_POSITIVE, 1e30],
            ] {
                assert_eq!(
                    tile.multiband(p, &band, f32::NEG_INFINITY).to_bits(),
                    at_offset.to_bits(),
                    "e={e} {p:?}"
                );
            }
        }
    }
    assert!(checked > 300, "too few exact twins ({checked})");
    // The ends of the range.
    let out = |first: i32, k: usize| Error::BandOutOfRange {
        first_band: first,
        count: k,
    };
    assert_eq!(Bands::new(MAX_BAND, [1.0]).unwrap_err(), out(MAX_BAND, 1));
    assert_eq!(
        Bands::new(MIN_BAND - 2, [1.0]).unwrap_err(),
        out(MIN_BAND - 2, 1)
    );
    assert_eq!(Bands::new(i32::MAX, [1.0]).unwrap_err(), out(i32::MAX, 1));
    assert_eq!(Bands::new(i32::MIN, [1.0]).unwrap_err(), out(i32::MIN, 1));
    assert!(Bands::new(MAX_BAND - 24, [1.0; 24]).is_ok());
    assert_eq!(
        Bands::new(MAX_BAND - 23, [1.0; 24]).unwrap_err(),
        out(MAX_BAND - 23, 24)
    );
    let huge = [f64::MAX, -f64::MAX];
    let lowest = Bands::new(MIN_BAND - 1, [1.0]).unwrap();
    let highest = Bands::new(MAX_BAND - 1, [1.0]).unwrap();
    assert!(tile
        .multiband(huge, &highest, f32::NEG_INFINITY)
        .is_finite());
    assert!(tile.multiband(huge, &lowest, f32::NEG_INFINITY).is_finite());
    assert!(tile
        .multiband([f64::from_bits(1), 1e-300], &highest, f32::NEG_INFINITY)
        .is_finite());
    report(
        "bands: first_band ±200 and range ends, exact twins [bit differences]",
        0.0,
        0.0,
    );
}

/// Weights from 1e-20 to 1e20 with mixed signs: the unit weights have Euclidean norm 1 within
/// `2u·K` and keep every ratio `w_i / w_max` within `2u` (relative) where that ratio is a normal
/// `f32`, within the subnormal spacing where it is not; power-of-two multiples of the weights
/// give the same bits; one band has unit weight ±1 exactly; all-zero weights give `+0.0`
/// everywhere; NaN or infinite weights are rejected with their index.
#[test]
fn bands_weights() {
    let cases: [[f32; 6]; 5] = [
        [1e-20, -1e20, 3.0, -1e-5, 1e10, -2e19],
        [1e20, 1e20, -1e20, 1e20, -1e20, 1e20],
        [1e-20, -1e-20, 2e-20, 1e-20, -3e-20, 1e-20],
        [f32::MAX, -f32::MAX, f32::MAX, 1.0, -1.0, f32::MIN_POSITIVE],
        [
            f32::from_bits(1),
            0.0,
            -f32::from_bits(3),
            0.0,
            0.0,
            f32::from_bits(2),
        ],
    ];
    let (mut worst_norm, mut worst_ratio) = (0.0f64, 0.0f64);
    for w in cases {
        let bands = Bands::new(-3, w).unwrap();
        let u = bands.unit_weights();
        let norm = u
            .iter()
            .map(|&x| f64::from(x) * f64::from(x))
            .sum::<f64>()
            .sqrt();
        worst_norm = worst_norm.max((norm - 1.0).abs() / (U * 6.0));
        let largest = w.iter().fold(0.0f64, |m, &x| m.max(f64::from(x).abs()));
        let exact_norm = w
            .iter()
            .map(|&x| (f64::from(x) / largest).powi(2))
            .sum::<f64>()
            .sqrt();
        for (&ui, &wi) in u.iter().zip(&w) {
            let exact = f64::from(wi) / largest / exact_norm;
            let err = (f64::from(ui) - exact).abs();
            let unit = if exact.abs() >= f64::from(f32::MIN_POSITIVE) {
                U * exact.abs()
            } else {
                2f64.powi(-149)
            };
            worst_ratio = worst_ratio.max(err / unit);
            assert!(ui == 0.0 || ui.signum() == wi.signum(), "sign of {wi} lost");
        }
        for k in [-60, -1, 1, 30] {
            let scaled = w.map(|x| (f64::from(x) * 2f64.powi(k)) as f32);
            if scaled
                .iter()
                .zip(&w)
                .all(|(&a, &b)| f64::from(a) == f64::from(b) * 2f64.powi(k))
            {
                assert_eq!(
                    Bands::new(-3, scaled).unwrap().unit_weights(),
                    u,
                    "{w:?}·2^{k}"
                );
            }
        }
    }
    report("bands: |Σu_b² - 1| of unit weights [2u·K]", worst_norm, 2.0);
    report(
        "bands: unit weight error [u relative, or 2^-149 when subnormal]",
        worst_ratio,
        2.0,
    );

    let tile = generate::<8, 2>(121);
    for w in [-3.5f32, 1e-30, 7e25, -f32::from_bits(1)] {
        let one = Bands::new(2, [w]).unwrap();
        assert_eq!(one.unit_weights()[0], w.signum());
    }
    let zero = Bands::new(-4, [0.0f32, -0.0, 0.0]).unwrap();
    assert_eq!(zero.unit_weights(), &[0.0; 3]);
    let empty = Bands::<0>::new(7, []).unwrap();
    let t3 = generate::<4, 3>(122);
    for p in [[0.3, -7.0], [1e15, 2.5]] {
        for s in [f32::NEG_INFINITY, -10.0, 0.0, f32::NAN] {
            assert_eq!(tile.multiband(p, &zero, s).to_bits(), 0);
            assert_eq!(tile.multiband(p, &empty, s).to_bits(), 0);
            assert_eq!(
                t3.multiband_projected([p[0], p[1], 0.5], [0.0, 0.0, 1.0], &zero, s)
                    .to_bits(),
                0
            );
        }
    }
    for (i, bad) in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        let mut w = [1.0f32; 5];
        w[i + 1] = bad;
        assert_eq!(
            Bands::new(0, w).unwrap_err(),
            Error::NonFiniteWeight { index: i + 1 }
        );
    }
}

/// `s` at the extremes: `-inf`, NaN and `-1e9` keep every band (the same bits), `+inf` and
/// `1e9` cull every band (`+0.0`); the fade is always in `[0, 1]`.
#[test]
fn bands_extreme_footprints() {
    let tile = generate::<16, 2>(131);
    let t3 = generate::<8, 3>(132);
    let bands = Bands::new(-6, [1.0, 0.7, -0.5, 0.35]).unwrap();
    for b in 0..4 {
        assert_eq!(bands.fade(b, f32::NEG_INFINITY), 1.0);
        assert_eq!(bands.fade(b, f32::NAN), 1.0);
        assert_eq!(bands.fade(b, -1e9), 1.0);
        assert_eq!(bands.fade(b, f32::INFINITY), 0.0);
        assert_eq!(bands.fade(b, 1e9), 0.0);
        assert_eq!(bands.fade(b, f32::MAX), 0.0);
        assert_eq!(bands.fade(b, -f32::MAX), 1.0);
    }
    let mut rng = SplitMix(133);
    for _ in 0..50 {
        let p = [rng.unit() * 1e6 - 5e5, rng.unit() * 64.0];
        let all = tile.multiband(p, &bands, f32::NEG_INFINITY);
        for s in [f32::NAN, -1e9, -f32::MAX] {
            assert_eq!(tile.multiband(p, &bands, s).to_bits(), all.to_bits());
        }
        for s in [f32::INFINITY, 1e9, f32::MAX] {
            assert_eq!(tile.multiband(p, &bands, s).to_bits(), 0);
        }
        let q = [p[0], p[1], rng.unit() * 10.0];
        let n = [0.1f32, 0.2, -0.9];
        let allp = t3.multiband_projected(q, n, &bands, f32::NEG_INFINITY);
        assert_eq!(
            t3.multiband_projected(q, n, &bands, f32::NAN).to_bits(),
            allp.to_bits()
        );
        assert_eq!(t3.multiband_projected(q, n, &bands, 1e9).to_bits(), 0);
    }
    report(
        "bands: s = ±inf, NaN, ±1e9, ±f32::MAX vs documented [bit differences]",
        0.0,
        0.0,
    );
}

/// Arbitrary weight, exponent, footprint and point bits: `Bands::new` fails exactly when a
/// weight is not finite or an exponent leaves the range; otherwise the unit weights have norm 1
/// (or are all zero), the fade lies in `[0, 1]`, and multiband noise is finite and bounded by
/// `Σ|u_b|·max|c| / σ`.
#[test]
fn prop_bands_arbitrary_bits() {
    let tile = generate::<8, 2>(141);
    let limit = max_abs(tile.coefficients()) / f64::from(tile.variance()).sqrt();
    let worst = Worst::new();
    let weight = prop_oneof![3 => any::<u32>().prop_map(f32::from_bits), 1 => -2.0f32..2.0, 1 => Just(0.0f32)];
    let first = prop_oneof![2 => any::<i32>(), 3 => -1010i32..1010];
    runner(2000)
        .run(
            &(
                [weight.clone(), weight.clone(), weight.clone(), weight],
                first,
                any::<u32>(),
                [any_coordinate(), any_coordinate()],
            ),
            |(w, first, s, p)| {
                let s = f32::from_bits(s);
                let result = Bands::new(first, w);
                if let Some(i) = w.iter().position(|x| !x.is_finite()) {
                    prop_assert_eq!(result, Err(Error::NonFiniteWeight { index: i }));
                    return Ok(());
                }
                let (lo, hi) = (i64::from(first) + 1, i64::from(first) + 4);
                if lo < i64::from(MIN_BAND) || hi > i64::from(MAX_BAND) {
                    prop_assert_eq!(
                        result,
                        Err(Error::BandOutOfRange {
                            first_band: first,
                            count: 4
                        })
                    );
                    return Ok(());
                }
                let bands = result.unwrap();
                let u = bands.unit_weights();
                let norm = u.iter().map(|&x| f64::from(x) * f64::from(x)).sum::<f64>();
                if w.iter().all(|&x| x == 0.0) {
                    prop_assert!(norm == 0.0);
                } else {
                    // Weights below 2^-149 of the largest flush to zero; the rest carry the norm.
                    prop_assert!((norm.sqrt() - 1.0).abs() <= 8.0 * U, "norm {}", norm.sqrt());
                }
                for b in 0..4 {
                    let f = bands.fade(b, s);
                    prop_assert!((0.0..=1.0).contains(&f));
                }
                let v = tile.multiband(p, &bands, s);
                prop_assert!(v.is_finite());
                let sum_u: f64 = u.iter().map(|&x| f64::from(x).abs()).sum();
                let excess =
                    (f64::from(v.abs()) / (sum_u * limit).max(f64::MIN_POSITIVE) - 1.0).max(0.0);
                worst.see(excess / U);
                prop_assert!(
                    excess <= 16.0 * U,
                    "|{}| > Σ|u|·max|c|/σ = {}",
                    v,
                    sum_u * limit
                );
                Ok(())
            },
        )
        .unwrap();
    report(
        "bands: arbitrary bits, |M| beyond Σ|u_b|·max|c|/σ [u]",
        worst.get(),
        16.0,
    );
}

// ------------------------------------------------------------------------------------------
// Accumulation.
// ------------------------------------------------------------------------------------------

/// 24 bands keep `f32` precision in the sum: (a) 24 bands of which 23 have weight zero equal the
/// one band alone, bit for bit; (b) the sum equals the `f64` recomputation `Σ u_b·n_b` from the
/// 24 one-band values within `u·(Σ|u_b·n_b| + |M|)` (each one-band value is rounded once, the
/// sum once more), also with cancelling weights and at coordinates up to 1e15 and 3e12·N; (c)
/// the weights apply after the reduction, so `p` and `p + k·N·2^12` (the period of the lowest
/// band, exponent -12) give the same bits.
#[test]
fn accumulation_many_bands() {
    const K: usize = 24;
    let first = -13; // exponents -12 ..= 11
    let tile = generate::<8, 2>(151);
    let tile3 = generate::<8, 3>(152);
    let weight_sets: [[f32; K]; 3] = [
        core::array::from_fn(|b| 0.8f32.powi(b as i32)),
        core::array::from_fn(|b| if b % 2 == 0 { 1e4 } else { -1e4 } * (1.0 + b as f32 * 1e-3)),
        core::array::from_fn(|b| {
            if b == 11 {
                1e6
            } else {
                1e-3 * (b as f32 - 12.0)
            }
        }),
    ];
    let mut rng = SplitMix(153);
    let mut points: Vec<[f64; 3]> = (0..30)
        .map(|_| {
            [
                rng.unit() * 200.0 - 100.0,
                rng.unit() * 1e4,
                rng.unit() * 8.0,
            ]
        })
        .collect();
    points.extend([
        [1e15 + 0.375, -1e15 - 0.625, 2.5],
        [3e12 * 8.0 + 0.25, 7.0, -3e12 * 8.0],
        [f64::from(f32::MAX), 1e-40, -0.0],
    ]);
    let (mut worst_sum, mut worst_sum3) = (0.0f64, 0.0f64);
    for w in weight_sets {
        let bands = Bands::new(first, w).unwrap();
        let u = bands.unit_weights();
        for p in &points {
            let p2 = [p[0], p[1]];
            let single: [f64; K] = core::array::from_fn(|b| {
                f64::from(tile.multiband(
                    p2,
                    &Bands::new(first + b as i32, [1.0]).unwrap(),
                    f32::NEG_INFINITY,
                ))
            });
            let exact: f64 = (0..K).map(|b| f64::from(u[b]) * single[b]).sum();
            let scale: f64 = (0..K)
                .map(|b| (f64::from(u[b]) * single[b]).abs())
                .sum::<f64>()
                + exact.abs();
            let m = f64::from(tile.multiband(p2, &bands, f32::NEG_INFINITY));
            worst_sum = worst_sum.max((m - exact).abs() / (U * scale));
            // Projected, 3D.
            let n = [0.48f32, -0.6, 0.64];
            let single3: [f64; K] = core::array::from_fn(|b| {
                f64::from(tile3.multiband_projected(
                    *p,
                    n,
                    &Bands::new(first + b as i32, [1.0]).unwrap(),
                    f32::NEG_INFINITY,
                ))
            });
            let exact3: f64 = (0..K).map(|b| f64::from(u[b]) * single3[b]).sum();
            let scale3: f64 = (0..K)
                .map(|b| (f64::from(u[b]) * single3[b]).abs())
                .sum::<f64>()
                + exact3.abs();
            let m3 = f64::from(tile3.multiband_projected(*p, n, &bands, f32::NEG_INFINITY));
            worst_sum3 = worst_sum3.max((m3 - exact3).abs() / (U * scale3));
        }
    }
    report(
        "accumulation: 24 bands vs f64 sum of one-band values [u·(Σ|u_b·n_b| + |M|)]",
        worst_sum,
        1.0 + 1e-6,
    );
    report(
        "accumulation: 24 projected bands vs f64 sum [u·(Σ|u_b·n_b| + |M|)]",
        worst_sum3,
        1.0 + 1e-6,
    );

    // (a) One nonzero weight among 24.
    for j in [0, 5, 11, 23] {
        let mut w = [0.0f32; K];
        w[j] = -2.5;
        let many = Bands::new(first, w).unwrap();
        let one = Bands::new(first + j as i32, [-2.5f32]).unwrap();
        for p in &points {
            let p2 = [p[0], p[1]];
            assert_eq!(
                tile.multiband(p2, &many, -3.3).to_bits(),
                tile.multiband(p2, &one, -3.3 + j as f32 - j as f32)
                    .to_bits()
            );
            assert_eq!(
                tile.multiband(p2, &many, f32::NEG_INFINITY).to_bits(),
                tile.multiband(p2, &one, f32::NEG_INFINITY).to_bits(),
                "j={j} p={p2:?}"
            );
            assert_eq!(
                tile3
                    .multiband_projected(*p, [0.0, 0.6, 0.8], &many, f32::NEG_INFINITY)
                    .to_bits(),
                tile3
                    .multiband_projected(*p, [0.0, 0.6, 0.8], &one, f32::NEG_INFINITY)
                    .to_bits()
            );
        }
    }

    // (c) Reduction before weighting: the lowest band's period is N·2^12.
    let bands = Bands::new(first, weight_sets[0]).unwrap();
    let period = 8.0 * 4096.0;
    let mut tried = 0;
    for p in points.iter().take(30) {
        let p2 = [
            (p[0] * 256.0).round() / 256.0,
            (p[1] * 256.0).round() / 256.0,
        ];
        let at = tile.multiband(p2, &bands, -1.25);
        for k in [1.0, -1.0, 1e6, -3e7, 1e9] {
            let q = [p2[0] + k * period, p2[1] - k * period];
            if q[0] - k * period == p2[0] && q[1] + k * period == p2[1] {
                tried += 1;
                assert_eq!(
                    tile.multiband(q, &bands, -1.25).to_bits(),
                    at.to_bits(),
                    "{p2:?} + {k}·{period}"
                );
            }
        }
    }
    assert!(tried > 100);
    report(
        "accumulation: p vs p + k·N·2^12 with 24 bands [bit differences]",
        0.0,
        0.0,
    );
}

// ------------------------------------------------------------------------------------------
// Normalised variance.
// ------------------------------------------------------------------------------------------

/// The mean of `M²` over `count` well-spread points (an R_d sequence covering `[0, period)^D`
/// with `period` the period of the lowest band) for plain multiband noise, and the standard
/// error that many independent points would have (the quasi-random points do much better:
/// the single-band error, exactly known, comes out below 0.7% where this says 0.8%).
fn plain_power<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    bands: &Bands<K>,
    count: u64,
) -> (f64, f64) {
    let period = N as f64 * 2f64.powi(-bands.exponent(0).min(0));
    let rd = Rd::<D>::new();
    mean_and_error((0..count).map(|i| {
        let v =
            f64::from(tile.multiband(rd.point(i).map(|x| x * period), bands, f32::NEG_INFINITY));
        v * v
    }))
}

/// The same for projected multiband noise, at independent uniform points and normals.
fn projected_power<const N: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    bands: &Bands<K>,
    count: u64,
    seed: u64,
) -> (f64, f64) {
    let period = N as f64 * 2f64.powi(-bands.exponent(0).min(0));
    let mut rng = SplitMix(seed);
    mean_and_error((0..count).map(|_| {
        let p = [
            rng.unit() * period,
            rng.unit() * period,
            rng.unit() * period,
        ];
        let n = sphere(rng.unit(), rng.unit()).map(|x| x as f32);
        let v = f64::from(tile.multiband_projected(p, n, bands, f32::NEG_INFINITY));
        v * v
    }))
}

fn mean_and_error(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut n, mut sum, mut sum_sq) = (0.0, 0.0, 0.0);
    for v in values {
        n += 1.0;
        sum += v;
        sum_sq += v * v;
    }
    let mean = sum / n;
    (mean, ((sum_sq / n - mean * mean).max(0.0) / n).sqrt())
}

/// `|E[M²] - 1|` beyond three standard errors of its own measurement: what the bounds for
/// projected noise are asserted on, since its points are independent and a measurement cannot
/// prove more than it resolves.
fn excess((mean, error): (f64, f64)) -> f64 {
    ((mean - 1.0).abs() - 3.0 * error).max(0.0)
}

/// Normalised variance of plain noise: `E[M²]` for one band (exponent 0) and for four bands
/// (exponents -2..=1, weights 1, 0.7, 0.5, 0.35). Returns the two `|E[M²] - 1|` (no allowance
/// for the quasi-random integration error).
fn plain_variance_error<const N: usize, const D: usize>(seed: u64, count: u64) -> (f64, f64) {
    let tile = generate::<N, D>(seed);
    let a = plain_power(&tile, &Bands::new(-1, [1.0]).unwrap(), count);
    let b = plain_power(
        &tile,
        &Bands::new(-3, [1.0, 0.7, 0.5, 0.35]).unwrap(),
        count,
    );
    println!(
        "stability: variance: plain N={N} D={D}: one band {:.4} ± {:.4}, four bands {:.4} ± {:.4} ({count} points)",
        a.0, a.1, b.0, b.1
    );
    ((a.0 - 1.0).abs(), (b.0 - 1.0).abs())
}

/// The same for projected noise (3D), one band and three bands (exponents -1..=1), at
/// independent points: returns the two [`excess`]es.
fn projected_variance_error<const N: usize>(seed: u64, count: u64) -> (f64, f64) {
    let tile = generate::<N, 3>(seed);
    let a = projected_power(&tile, &Bands::new(-1, [1.0]).unwrap(), count, seed);
    let b = projected_power(
        &tile,
        &Bands::new(-2, [1.0, 0.7, 0.5]).unwrap(),
        count / 2,
        seed + 1,
    );
    println!(
        "stability: variance: projected N={N}: one band {:.4} ± {:.4}, three bands {:.4} ± {:.4} ({count} points)",
        a.0, a.1, b.0, b.1
    );
    (excess(a), excess(b))
}

/// Checks a table of `(N^D, (single, multi))` deviations: single-band normalisation within 3% for
/// every size; several bands within 3% once the tile has at least 4096 coefficients, within 8%
/// below that (a small tile's bands are measurably correlated with each other: the paper's
/// normalisation assumes orthogonal bands).
fn report_variance(what: &str, rows: &[(usize, (f64, f64))]) {
    let single = rows.iter().fold(0.0f64, |m, r| m.max(r.1 .0));
    let large = rows
        .iter()
        .filter(|r| r.0 >= 4096)
        .fold(0.0f64, |m, r| m.max(r.1 .1));
    let small = rows
        .iter()
        .filter(|r| r.0 < 4096)
        .fold(0.0f64, |m, r| m.max(r.1 .1));
    report(&format!("variance: {what}, one band"), single, 0.03);
    report(
        &format!("variance: {what}, several bands, N^D >= 4096"),
        large,
        0.03,
    );
    report(
        &format!("variance: {what}, several bands, N^D < 4096"),
        small,
        0.08,
    );
}

#[test]
fn variance_plain_1d_2d() {
    let rows = [
        (8, plain_variance_error::<8, 1>(161, 1 << 14)),
        (16, plain_variance_error::<16, 1>(162, 1 << 14)),
        (32, plain_variance_error::<32, 1>(163, 1 << 14)),
        (64, plain_variance_error::<64, 1>(164, 1 << 14)),
        (128, plain_variance_error::<128, 1>(165, 1 << 14)),
        (64, plain_variance_error::<8, 2>(166, 1 << 15)),
        (256, plain_variance_error::<16, 2>(167, 1 << 15)),
        (1024, plain_variance_error::<32, 2>(168, 1 << 15)),
        (4096, plain_variance_error::<64, 2>(169, 1 << 15)),
        (16384, plain_variance_error::<128, 2>(170, 1 << 15)),
    ];
    report_variance("plain |E[M²] - 1|, N = 8..128, D = 1, 2", &rows);
}

#[test]
fn variance_plain_3d_4d() {
    let rows = [
        (512, plain_variance_error::<8, 3>(171, 1 << 15)),
        (4096, plain_variance_error::<16, 3>(172, 1 << 15)),
        (32768, plain_variance_error::<32, 3>(173, 1 << 15)),
        (262144, plain_variance_error::<64, 3>(174, 1 << 15)),
        (2097152, plain_variance_error::<128, 3>(175, 1 << 15)),
        (4096, plain_variance_error::<8, 4>(176, 1 << 15)),
        (65536, plain_variance_error::<16, 4>(177, 1 << 15)),
        (1048576, plain_variance_error::<32, 4>(178, 1 << 15)),
    ];
    report_variance("plain |E[M²] - 1|, N = 8..128 in 3D, 8..32 in 4D", &rows);
}

/// 4D tiles of 64^4 (64 MiB, about 20 s to generate in debug):
/// `cargo test --release --test stability -- --ignored`. (128^4 would take 1 GiB.)
#[test]
#[ignore]
fn variance_plain_4d_64() {
    let rows = [(16777216, plain_variance_error::<64, 4>(179, 1 << 16))];
    report_variance("plain |E[M²] - 1|, N = 64 in 4D", &rows);
}

#[test]
fn variance_projected() {
    let rows = [
        (512, projected_variance_error::<8>(181, 1 << 15)),
        (4096, projected_variance_error::<16>(182, 1 << 15)),
        (32768, projected_variance_error::<32>(183, 1 << 15)),
        (262144, projected_variance_error::<64>(184, 1 << 15)),
        (2097152, projected_variance_error::<128>(185, 1 << 15)),
    ];
    report_variance("projected |E[M²] - 1| - 3σ, N = 8..128", &rows);
}

/// The projected normalisation is computed from the tile (exact for 16^3 up to the kernel's
/// truncation, ~1e-5), so what this measures over 64 tiles of 16^3 (seeds 0..64), each at 2^17
/// independent points and normals, is the measurement's own noise: for Gaussian values the
/// mean of M² over n points has sd sqrt(2 / n) = 0.39% at n = 2^17 (measured: 0.42%), and the
/// mean over 64 tiles has sd 0.05%. The bounds: |mean error| below 0.2% (4 of those sd) and a
/// spread (sd) below 0.6%; an estimated normalisation with a per-tile error of its own, as the
/// former 16384-point estimate had, widens the spread.
/// `cargo test --release --test stability -- --ignored`.
#[test]
#[ignore]
fn variance_projected_statistics() {
    let one = Bands::new(-1, [1.0]).unwrap();
    let errors: Vec<f64> = (0..64)
        .map(|seed| projected_power(&generate::<16, 3>(seed), &one, 1 << 17, 1000 + seed).0 - 1.0)
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let sd =
        (errors.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / errors.len() as f64).sqrt();
    let worst = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let over = errors.iter().filter(|e| e.abs() > 0.03).count();
    println!("stability: variance: projected normalisation over 64 tiles of 16^3: mean error {mean:+.4}, sd {sd:.4}, worst {worst:.4}, {over} beyond 3%");
    report(
        "variance: projected normalisation, |mean error| over 64 tiles",
        mean.abs(),
        0.002,
    );
    report(
        "variance: projected normalisation, sd of the error over 64 tiles",
        sd,
        0.006,
    );
}

// ------------------------------------------------------------------------------------------
// Determinism.
// ------------------------------------------------------------------------------------------

/// The fingerprints of `tests/determinism/mod.rs` (tile bits, variances, plain, gradient,
/// multiband and projected values at hard points), pinned. The same hashes must come out of
/// every build: `.ci/determinism.sh` compares debug, release and release with
/// `-C target-cpu=native`. A change here changes tiles or sampled values: a breaking change.
#[test]
fn determinism_golden_hashes() {
    let pinned: [(&str, u64); 10] = GOLDEN;
    let got = determinism::all();
    assert_eq!(got.len(), pinned.len());
    let mut differ = 0;
    for ((label, hash), (pl, ph)) in got.iter().zip(pinned.iter()) {
        assert_eq!(label, pl);
        if hash != ph {
            println!("stability: determinism: {label}: got {hash:016x}, pinned {ph:016x}");
            differ += 1;
        }
    }
    report(
        "determinism: fingerprints differing from the pinned ones",
        differ as f64,
        0.0,
    );
}

const GOLDEN: [(&str, u64); 10] = [
    ("N=8 D=1 seed=0", 0xcd9b_0637_3c8f_bc1b),
    ("N=4096 D=1 seed=1", 0xd7c0_237f_900f_6ac2),
    ("N=16 D=2 seed=1", 0xbe74_1fd8_24fc_6f6e),
    ("N=10 D=2 seed=42", 0xf853_e65a_8a51_b95c),
    ("N=48 D=2 seed=9", 0x8714_6731_c4ad_2d9b),
    ("N=2 D=3 seed=5", 0x3fe4_4e2a_4e96_f904),
    ("N=6 D=3 seed=2005", 0xc03c_4847_6af6_361a),
    ("N=32 D=3 seed=7", 0xca09_8dd0_18d6_4108),
    ("N=4 D=4 seed=3", 0x863f_d025_625a_1713),
    ("N=8 D=4 seed=u64::MAX", 0x2478_32df_3780_02a2),
];

// ------------------------------------------------------------------------------------------
// Filters at the edges.
// ------------------------------------------------------------------------------------------

/// The downsample and upsample filters on rows so short that the 32 taps wrap around them many
/// times (n = 2, 4, 6), at strides, and at the largest magnitude they can take: every output is
/// within `32u·Σ|a_k·x_k|` (recursive summation of 32 products) of the exact `f64` sum
/// (upsample: `2u·Σ|p_k·x_k|`); rows with `max|x| <= f32::MAX / Σ|a_k|` stay finite whatever
/// their signs; bad shapes give their errors.
#[test]
fn filters_short_rows_strides_and_extremes() {
    use wavelet_noise::filter::{downsample, upsample, ANALYSIS_COEFFS, REFINEMENT_COEFFS};
    let a: Vec<f64> = ANALYSIS_COEFFS.iter().map(|&x| f64::from(x)).collect();
    let abs_sum: f64 = a.iter().map(|x| x.abs()).sum();
    let mut rng = SplitMix(191);
    let (mut worst_down, mut worst_up) = (0.0f64, 0.0f64);
    for n in [2usize, 4, 6, 10, 32, 34, 64] {
        for stride in [1usize, 3] {
            for magnitude in [1.0f64, 1e-38, 1e30, f64::from(f32::MAX) / abs_sum] {
                let row: Vec<f32> = (0..n)
                    .map(|_| ((rng.unit() * 2.0 - 1.0) * magnitude) as f32)
                    .collect();
                let mut from = vec![0.0f32; (n - 1) * stride + 1];
                for (j, &v) in row.iter().enumerate() {
                    from[j * stride] = v;
                }
                let mut to = vec![f32::NAN; (n / 2 - 1) * stride + 1];
                downsample(&from, &mut to, n, stride).unwrap();
                for i in 0..n / 2 {
                    let (mut exact, mut scale) = (0.0f64, 0.0f64);
                    for (j, &aj) in a.iter().enumerate() {
                        let k = (2 * i as i64 - 16 + j as i64).rem_euclid(n as i64) as usize;
                        exact += aj * f64::from(row[k]);
                        scale += (aj * f64::from(row[k])).abs();
                    }
                    let got = to[i * stride];
                    assert!(
                        got.is_finite(),
                        "n={n} stride={stride} |x|<={magnitude:e}: {got}"
                    );
                    // Below 2^-126 the products are subnormal: allow their spacing too.
                    let allowed = 32.0 * U * scale + 32.0 * 2f64.powi(-149);
                    worst_down = worst_down.max((f64::from(got) - exact).abs() / allowed * 32.0);
                }
                // Upsample the half row back.
                let half: Vec<f32> = row[..n / 2].to_vec();
                let mut hfrom = vec![0.0f32; (n / 2 - 1) * stride + 1];
                for (j, &v) in half.iter().enumerate() {
                    hfrom[j * stride] = v;
                }
                let mut up = vec![f32::NAN; (n - 1) * stride + 1];
                upsample(&hfrom, &mut up, n, stride).unwrap();
                for i in 0..n {
                    let (k0, k1) = ((i / 2) % (n / 2), (i / 2 + 1) % (n / 2));
                    let (p0, p1) = if i % 2 == 0 {
                        (REFINEMENT_COEFFS[2], REFINEMENT_COEFFS[0])
                    } else {
                        (REFINEMENT_COEFFS[3], REFINEMENT_COEFFS[1])
                    };
                    let (t0, t1) = (
                        f64::from(p0) * f64::from(half[k0]),
                        f64::from(p1) * f64::from(half[k1]),
                    );
                    let got = up[i * stride];
                    assert!(got.is_finite());
                    let allowed = 2.0 * U * (t0.abs() + t1.abs()) + 2.0 * 2f64.powi(-149);
                    worst_up = worst_up.max((f64::from(got) - (t0 + t1)).abs() / allowed * 2.0);
                }
            }
        }
    }
    report(
        "filters: downsample vs exact, n = 2..64, strides 1, 3 [u·Σ|a·x|]",
        worst_down,
        32.0,
    );
    report("filters: upsample vs exact [u·Σ|p·x|]", worst_up, 2.0);

    // Signs aligned with the taps at the largest safe magnitude: the extreme partial sums.
    let m = (f64::from(f32::MAX) / abs_sum) as f32;
    let aligned: Vec<f32> = ANALYSIS_COEFFS
        .iter()
        .map(|&x| if x >= 0.0 { m } else { -m })
        .collect();
    let mut to = [0.0f32; 16];
    downsample(&aligned, &mut to, 32, 1).unwrap();
    assert!(to.iter().all(|v| v.is_finite()), "{to:?}");

    // Shapes.
    let mut out = [0.0f32; 8];
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 0, 1),
        Err(Error::RowLength { n: 0 })
    );
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 7, 1),
        Err(Error::RowLength { n: 7 })
    );
    assert_eq!(upsample(&[0.0; 8], &mut out, 8, 0), Err(Error::ZeroStride));
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 2, usize::MAX),
        Err(Error::Overflow)
    );
    assert_eq!(
        upsample(&[0.0; 8], &mut out, usize::MAX - 1, 3),
        Err(Error::Overflow)
    );
    assert_eq!(
        downsample(&[0.0; 14], &mut out, 8, 2),
        Err(Error::SliceTooShort {
            which: "from",
            needed: 15,
            actual: 14
        })
    );
    assert_eq!(
        upsample(&[0.0; 4], &mut out[..6], 4, 2),
        Err(Error::SliceTooShort {
            which: "to",
            needed: 7,
            actual: 6
        })
    );
}
