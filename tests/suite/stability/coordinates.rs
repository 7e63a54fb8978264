//! Coordinates: hard finite points (cell boundaries, seams, huge and tiny values), non-finite
//! input, the exact far-out reduction of `f64` points, and arbitrary bit patterns in `f64` and
//! `f32`, each against the `f64` reference.

use super::*;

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
pub(crate) fn plain_bound(d: usize) -> f64 {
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
pub(crate) fn any_coordinate() -> impl Strategy<Value = f64> {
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

/// Arbitrary `f32` points equal the same points read as `f64`, bit for bit, in the plain entry
/// points (which compute the lattice split of either in its own type, exactly). The band,
/// footprint and projected entry points compute an `f32` point in `f32`: `tests/suite/f32_points.rs`
/// bounds their difference; here they must at least agree on the non-finite inputs.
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
                let banded = [
                    (
                        tile.multiband(p32, &bands, s),
                        tile.multiband(p64, &bands, s),
                    ),
                    (tile.sample_projected(p32, n), tile.sample_projected(p64, n)),
                    (
                        tile.multiband_projected(p32, n, &bands, s),
                        tile.multiband_projected(p64, n, &bands, s),
                    ),
                ];
                let finite = p32.iter().all(|x| x.is_finite());
                for (a, b) in banded {
                    prop_assert!(a.is_finite() && b.is_finite());
                    if !finite {
                        prop_assert_eq!((a.to_bits(), b.to_bits()), (0, 0));
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    report(
        "coordinates: f32 point vs same point as f64, plain entry points [bit differences]",
        0.0,
        0.0,
    );
}
