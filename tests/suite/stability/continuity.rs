//! Continuity: across cell boundaries, lattice points and tile seams the kernel adds no jump of
//! its own, in value and gradient, and multiband noise is continuous in `s`.

use super::coordinates::plain_bound;
use super::*;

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
