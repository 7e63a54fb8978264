//! Normals and projected noise: projected values against the `f64` reference for unit,
//! unnormalised, degenerate and arbitrary normals, and continuity through the axes.

use super::coordinates::any_coordinate;
use super::*;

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
pub(crate) fn projected_points(n: usize) -> Vec<[f64; 3]> {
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
