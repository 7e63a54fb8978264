//! Filtered multiband gradients: the value part is the value-only call's, bit for bit; the
//! gradient is the derivative of the value (against central differences, within a bound derived
//! from the B-spline's second derivative and the `f32` rounding of the values); fills write the
//! per-point bits.

use wavelet_noise::{Bands, Decorrelation, Eval, Footprint, FootprintBands, Grid, PerPoint, Tile};
use wavelet_noise_testkit::rng::Points;

fn tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    Tile::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap()
}

fn bands(decorrelation: Decorrelation) -> FootprintBands<4> {
    FootprintBands::new(
        Bands::new(-3, [1.0, 0.6, 0.36, 0.2])
            .unwrap()
            .with_decorrelation(decorrelation),
    )
}

fn random_point<const D: usize>(u: &mut Points, scale: f64) -> [f64; D] {
    core::array::from_fn(|_| (u.unit() * 2.0 - 1.0) * scale)
}

fn footprints<const D: usize>(u: &mut Points) -> [Footprint<D>; 4] {
    let mut dx = [0.0f32; D];
    let mut dy = [0.0f32; D];
    dx[0] = (0.002 + 0.05 * u.unit()) as f32;
    dy[D - 1] = (0.05 + 0.8 * u.unit()) as f32;
    if D > 1 {
        dx[1] = (0.01 * u.unit()) as f32;
    }
    [
        Footprint::Width((0.5 + 1.5 * u.unit()) as f32),
        Footprint::Differentials { dx, dy },
        Footprint::Differentials { dx: dy, dy: dx },
        Footprint::Differentials {
            dx: [0.0; D],
            dy: [0.0; D],
        },
    ]
}

fn value_parts_are_the_value_calls<const N: usize, const D: usize>(seed: u64) {
    let t = tile::<N, D>(seed);
    let mut u = Points(seed);
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        let iso = bands(decorrelation);
        let aniso = iso.with_max_anisotropy(16);
        for _ in 0..200 {
            let p = random_point::<D>(&mut u, 40.0);
            let q = p.map(|x| x as f32);
            for s in [f32::NEG_INFINITY, -3.5, -1.25, 0.5, 3.0] {
                let (v, _) = t.multiband_with_gradient(p, &iso, s);
                assert_eq!(v.to_bits(), t.multiband(p, &iso, s).to_bits(), "{p:?} {s}");
                let (v, _) = t.multiband_with_gradient(q, &iso, s);
                assert_eq!(v.to_bits(), t.multiband(q, &iso, s).to_bits(), "{q:?} {s}");
            }
            for f in footprints::<D>(&mut u) {
                for b in [&iso, &aniso] {
                    let (v, g) = t.multiband_footprint_with_gradient(p, &f, b);
                    assert_eq!(v.to_bits(), t.multiband_footprint(p, &f, b).to_bits());
                    assert!(g.iter().all(|c| c.is_finite()));
                    let (v, _) = t.multiband_footprint_with_gradient(q, &f, b);
                    assert_eq!(v.to_bits(), t.multiband_footprint(q, &f, b).to_bits());
                }
            }
        }
    }
    // Non-finite points give zero, as the values do.
    let nan = [f64::NAN; D];
    assert_eq!(
        t.multiband_with_gradient(nan, &bands(Decorrelation::Offsets), -2.0),
        (0.0, [0.0; D])
    );
}

#[test]
fn the_value_part_is_the_value_only_call() {
    value_parts_are_the_value_calls::<64, 1>(1);
    value_parts_are_the_value_calls::<16, 2>(2);
    value_parts_are_the_value_calls::<16, 3>(3);
    value_parts_are_the_value_calls::<8, 4>(4);
}

#[test]
fn projected_value_parts_are_the_value_only_calls() {
    let t = tile::<16, 3>(7);
    let mut u = Points(70);
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        let iso = bands(decorrelation);
        let aniso = iso.with_max_anisotropy(16);
        for _ in 0..60 {
            let p = random_point::<3>(&mut u, 30.0);
            let n = random_point::<3>(&mut u, 1.0).map(|x| x as f32);
            for s in [f32::NEG_INFINITY, -2.0, 0.5] {
                let (v, g) = t.multiband_projected_with_gradient(p, n, &iso, s);
                assert_eq!(v.to_bits(), t.multiband_projected(p, n, &iso, s).to_bits());
                // In the plane.
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let along = (n[0] * g[0] + n[1] * g[1] + n[2] * g[2]) / len;
                let size = g[0].abs() + g[1].abs() + g[2].abs();
                assert!(along.abs() <= 1e-5 * size + 1e-30, "{along} vs {size}");
            }
            for f in footprints::<3>(&mut u) {
                for b in [&iso, &aniso] {
                    let mut value = [0.0f32; 1];
                    let mut both = [0.0f32; 4];
                    let points = [p];
                    t.fill(
                        &points[..],
                        &Eval::footprint_on_surface(f, n, b),
                        &mut value,
                    )
                    .unwrap();
                    let eval = Eval::footprint_on_surface_with_gradient(f, n, b);
                    t.fill(&points[..], &eval, &mut both).unwrap();
                    assert_eq!(both[0].to_bits(), value[0].to_bits());
                }
            }
        }
    }
}

/// The largest coefficient magnitude and `1 / std` of a tile.
fn scales<const N: usize, const D: usize>(t: &Tile<Vec<f32>, N, D>) -> (f64, f64) {
    let cmax = t
        .coefficients()
        .iter()
        .fold(0.0f64, |m, &c| m.max(f64::from(c.abs())));
    // The f32 variance is within 2^-24 of the one the tile divides by.
    (cmax, 1.0 / f64::from(t.variance()).sqrt() * (1.0 + 1e-6))
}

/// `Σ_b |w_b| · fade_b · 2^(k e_b)` for the bands shown at `s`.
/// `log2` of the shorter semi-axis of a footprint's ellipse (in `f64`).
fn shorter_log2<const D: usize>(footprint: &Footprint<D>) -> f32 {
    let Footprint::Differentials { dx, dy } = *footprint else {
        return footprint.log2_width();
    };
    let dot = |x: &[f32; D], y: &[f32; D]| -> f64 {
        x.iter()
            .zip(y)
            .map(|(a, b)| f64::from(*a) * f64::from(*b))
            .sum()
    };
    let (a, b, c) = (dot(&dx, &dx), dot(&dy, &dy), dot(&dx, &dy));
    let largest = 0.5 * (a + b) + (0.25 * (a - b).powi(2) + c * c).sqrt();
    let smallest = ((a * b - c * c) / largest).max(0.0);
    (0.5 * smallest.log2()) as f32
}

fn weighted<const K: usize>(b: &FootprintBands<K>, s: f32, k: i32) -> f64 {
    (0..K)
        .map(|i| {
            let w = f64::from(b.bands().unit_weights()[i]) * f64::from(b.fade(i, s));
            w.abs() * 2f64.powi(k * b.bands().exponent(i))
        })
        .sum()
}

/// Central differences of the value against the gradient, along every axis, at random points:
/// returns the RMS of the gradient and the largest error over its bound.
///
/// The bound: along an axis the value `f` is `C¹` with a Lipschitz derivative (quadratic
/// B-splines), `|f''| ≤ L`, so the central difference over `[p - h, p + h]` is within `L h / 2`
/// of `f'(p)`. Per band, a second derivative of the tensor spline in band coordinates is at
/// most `4 · max|c|` (the second-derivative weights `1, -2, 1`, or two derivative weights whose
/// magnitudes sum to at most 2, times a partition of unity), and a directional one along a
/// rotated axis at most `D` times that (`|u|₁² ≤ D`, mixed partials being bounded alike); the
/// scaling `2^e` enters squared. Each
/// value is within `δ` of the exact one (its `f32` stencil, `2D + 2` roundings of terms summing
/// to at most `max|c|` in magnitude, its `t`s rounded to `f32`, which moves it by up to `2 max|c|
/// 2^-24` per axis, and the weight and final roundings), so the quotient adds `δ / h`; and the
/// gradient itself carries `f32` rounding, `δ_g`.
fn against_differences<const N: usize, const D: usize, const K: usize>(
    t: &Tile<Vec<f32>, N, D>,
    b: &FootprintBands<K>,
    footprint: Footprint<D>,
    seed: u64,
) -> (f64, f64) {
    let (cmax, inv_std) = scales(t);
    let u32 = 2f64.powi(-24);
    let d = D as f64;
    // The fades of the bound: one lookup culls at the footprint's log2_width; anisotropic
    // probes cull each band at least at the width across (a multiple, above 1, of the shorter
    // semi-axis), so the fades at the shorter semi-axis itself are at least theirs.
    let s = if b.lookups(&footprint).iter().all(|&n| n <= 1) {
        footprint.log2_width()
    } else {
        shorter_log2(&footprint)
    };
    // A rotated axis mixes all the band's axes (rotations are 2D and 3D only).
    let rotated = b.bands().decorrelation() == Decorrelation::Rotations && (D == 2 || D == 3);
    let mixing = if rotated { d } else { 1.0 };
    let lipschitz = inv_std * weighted(b, s, 2) * 4.0 * mixing * cmax;
    let delta = inv_std * weighted(b, s, 0) * cmax * (4.0 * d + 6.0) * u32;
    let delta_g = inv_std * weighted(b, s, 1) * cmax * (8.0 * d + 10.0) * u32;
    let h = (2.0 * delta / lipschitz).sqrt();
    let mut u = Points(seed);
    let (mut g2, mut worst, mut count) = (0.0f64, 0.0f64, 0usize);
    for _ in 0..300 {
        let p = random_point::<D>(&mut u, 50.0);
        let (_, g) = t.multiband_footprint_with_gradient(p, &footprint, b);
        for a in 0..D {
            let (mut hi, mut lo) = (p, p);
            hi[a] += h;
            lo[a] -= h;
            let step = hi[a] - lo[a];
            let f = |q: [f64; D]| f64::from(t.multiband_footprint(q, &footprint, b));
            let cd = (f(hi) - f(lo)) / step;
            let bound = lipschitz * step / 4.0 + 2.0 * delta / step + delta_g;
            worst = worst.max((f64::from(g[a]) - cd).abs() / bound);
            g2 += f64::from(g[a]).powi(2);
            count += 1;
        }
    }
    let rms = (g2 / count as f64).sqrt();
    // The bound must be able to catch a wrong gradient: an error of a fifth of the gradient's
    // size (a band's chain-rule factor 2^e off by one octave moves it by more) exceeds it.
    let typical_bound = lipschitz * h / 2.0 + delta / h + delta_g;
    assert!(
        typical_bound < 0.2 * rms,
        "the bound {typical_bound:.3e} does not resolve gradients of RMS {rms:.3e}"
    );
    (rms, worst)
}

fn differences<const N: usize, const D: usize>(seed: u64) {
    let t = tile::<N, D>(seed);
    let mut u = Points(seed * 17);
    for decorrelation in [Decorrelation::Offsets, Decorrelation::Rotations] {
        let iso = bands(decorrelation);
        let aniso = iso.with_max_anisotropy(16);
        let [width, grazing, ..] = footprints::<D>(&mut u);
        for (name, b, f) in [
            ("all bands", &iso, Footprint::Width(0.0)),
            ("culled", &iso, Footprint::Width(0.8)),
            ("culled", &iso, width),
            ("anisotropic", &aniso, grazing),
        ] {
            let (rms, worst) = against_differences(&t, b, f, seed);
            println!(
                "D={D} {decorrelation:?} {name}: |g| RMS {rms:.3}, worst error / bound {worst:.3}"
            );
            assert!(
                worst <= 1.0,
                "D={D} {decorrelation:?} {name} {f:?}: {worst}"
            );
        }
    }
}

#[test]
fn gradients_are_the_derivatives_of_the_values() {
    differences::<64, 1>(11);
    differences::<16, 2>(12);
    differences::<16, 3>(13);
    differences::<8, 4>(14);
}

fn fills_give_per_point_bits<const N: usize, const D: usize>(
    seed: u64,
    iso: Decorrelation,
    aniso: Decorrelation,
) {
    let t = tile::<N, D>(seed);
    let mut u = Points(seed);
    let iso = bands(iso);
    let aniso = bands(aniso).with_max_anisotropy(8);
    let fps = footprints::<D>(&mut u);
    let slice: Vec<[f64; D]> = (0..37).map(|_| random_point::<D>(&mut u, 20.0)).collect();
    let slice32: Vec<[f32; D]> = slice.iter().map(|p| p.map(|x| x as f32)).collect();
    let per_point: Vec<Footprint<D>> = (0..37).map(|i| fps[i % 4]).collect();
    let mut steps = [[0.0f64; D]; 2];
    steps[0][0] = 0.37;
    steps[1][D - 1] = 0.53;
    let grid = Grid::plane(slice[0], steps, 9, 5);
    let evals = [
        Eval::multiband_with_gradient(&iso, -1.5),
        Eval::footprint_with_gradient(&per_point[..], &aniso),
        Eval::footprint_with_gradient(fps[1], &aniso),
    ];
    let stride = D + 1;
    for (k, eval) in evals.iter().enumerate() {
        assert_eq!(eval.floats_per_point(), stride);
        let want = |p: [f64; D], i: usize| -> Vec<u32> {
            let (v, g) = match k {
                0 => t.multiband_with_gradient(p, &iso, -1.5),
                1 => t.multiband_footprint_with_gradient(p, &per_point[i], &aniso),
                _ => t.multiband_footprint_with_gradient(p, &fps[1], &aniso),
            };
            std::iter::once(v).chain(g).map(f32::to_bits).collect()
        };
        let mut out = vec![0.0f32; slice.len() * stride];
        t.fill(&slice[..], eval, &mut out).unwrap();
        for (i, p) in slice.iter().enumerate() {
            let got: Vec<u32> = out[i * stride..][..stride]
                .iter()
                .map(|x| x.to_bits())
                .collect();
            assert_eq!(got, want(*p, i), "slice {k} point {i}");
        }
        // f32 points compute in f32: the per-point f32 call's bits.
        t.fill(&slice32[..], eval, &mut out).unwrap();
        for (i, p) in slice32.iter().enumerate() {
            let (v, g) = match k {
                0 => t.multiband_with_gradient(*p, &iso, -1.5),
                1 => t.multiband_footprint_with_gradient(*p, &per_point[i], &aniso),
                _ => t.multiband_footprint_with_gradient(*p, &fps[1], &aniso),
            };
            let want: Vec<u32> = std::iter::once(v).chain(g).map(f32::to_bits).collect();
            let got: Vec<u32> = out[i * stride..][..stride]
                .iter()
                .map(|x| x.to_bits())
                .collect();
            assert_eq!(got, want, "f32 slice {k} point {i}");
        }
        if k == 1 {
            continue; // per-point footprints for a slice only
        }
        let mut out = vec![0.0f32; 45 * stride];
        t.fill(&grid, eval, &mut out).unwrap();
        for j in 0..5 {
            for i in 0..9 {
                let at = (j * 9 + i) * stride;
                let got: Vec<u32> = out[at..at + stride].iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want(grid.point([i, j]), j * 9 + i), "grid {k} {i} {j}");
            }
        }
        // The output holds D + 1 floats per point.
        assert!(t.fill(&grid, eval, &mut out[..45]).is_err());
        #[cfg(feature = "rayon")]
        {
            let mut par = vec![0.0f32; 45 * stride];
            t.par_fill(&grid, eval, &mut par).unwrap();
            assert_eq!(
                par.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                out.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
            let mut par = vec![0.0f32; slice.len() * stride];
            let mut serial = par.clone();
            t.par_fill(&slice[..], eval, &mut par).unwrap();
            t.fill(&slice[..], eval, &mut serial).unwrap();
            assert_eq!(par, serial);
        }
    }
    // Plain noise with its gradient: `sample_with_gradient`.
    let mut out = vec![0.0f32; slice.len() * stride];
    t.fill(&slice[..], &Eval::plain_with_gradient(), &mut out)
        .unwrap();
    let (v, g) = t.sample_with_gradient(slice[3]);
    assert_eq!(out[3 * stride], v);
    assert_eq!(out[3 * stride + 1..4 * stride], g);
}

#[test]
fn fills_write_the_per_point_gradients() {
    for (iso, aniso) in [
        (Decorrelation::Rotations, Decorrelation::Offsets),
        (Decorrelation::Aperiodic, Decorrelation::Aperiodic),
    ] {
        fills_give_per_point_bits::<64, 1>(21, iso, aniso);
        fills_give_per_point_bits::<16, 2>(22, iso, aniso);
        fills_give_per_point_bits::<16, 3>(23, iso, aniso);
        fills_give_per_point_bits::<8, 4>(24, iso, aniso);
    }
}

#[test]
fn projected_fills_write_the_per_point_gradients() {
    let t = tile::<16, 3>(31);
    let mut u = Points(31);
    for decorrelation in [Decorrelation::Offsets, Decorrelation::Aperiodic] {
        let b = bands(decorrelation);
        let slice: Vec<[f64; 3]> = (0..21).map(|_| random_point::<3>(&mut u, 20.0)).collect();
        let normals: Vec<[f32; 3]> = (0..21)
            .map(|_| random_point::<3>(&mut u, 1.0).map(|x| x as f32))
            .collect();
        let mut out = vec![0.0f32; 21 * 4];
        let eval = Eval::multiband_projected_with_gradient(PerPoint::Each(&normals), &b, -1.0);
        t.fill(&slice[..], &eval, &mut out).unwrap();
        for i in 0..21 {
            let (v, g) = t.multiband_projected_with_gradient(slice[i], normals[i], &b, -1.0);
            let got: Vec<u32> = out[i * 4..i * 4 + 4].iter().map(|x| x.to_bits()).collect();
            let want: Vec<u32> = [v, g[0], g[1], g[2]].iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want, "{decorrelation:?} {i}");
        }
    }
}

/// Aperiodic bands: the gradient against central differences of the `f32` value, as the RMS of
/// the error over the RMS of the gradient. The derived bound of [`against_differences`] does not
/// carry over (the blend's second derivative has no such simple bound), so this is the
/// tile-level check, and the blend's own gradient is checked for `O(h²)` convergence in
/// `bands::aperiodic`'s unit tests. With `h = 1e-3` the value's rounding (`~1e-7`) adds about
/// `1e-4` of the gradient per difference, and the limit, `2e-3`, is twenty times that; the
/// weights' gradients are of order `1 / C` per lattice unit (`C` the cell side, 32 on the 1D
/// tile, its largest), so a gradient without them is off by a few percent of the gradient in 1D
/// and by more in higher dimensions, beyond the limit.
fn aperiodic_differences<const N: usize, const D: usize>(seed: u64) {
    let t = tile::<N, D>(seed);
    let mut u = Points(seed * 29);
    let iso = bands(Decorrelation::Aperiodic);
    let aniso = iso.with_max_anisotropy(16);
    let [width, grazing, ..] = footprints::<D>(&mut u);
    let h = 1e-3;
    for (name, b, f) in [
        ("all bands", &iso, Footprint::Width(0.0)),
        ("culled", &iso, width),
        ("anisotropic", &aniso, grazing),
    ] {
        let (mut err2, mut g2) = (0.0f64, 0.0f64);
        for _ in 0..200 {
            let p = random_point::<D>(&mut u, 50.0);
            let (_, g) = t.multiband_footprint_with_gradient(p, &f, b);
            for a in 0..D {
                let (mut hi, mut lo) = (p, p);
                hi[a] += h;
                lo[a] -= h;
                let v = |q: [f64; D]| f64::from(t.multiband_footprint(q, &f, b));
                let cd = (v(hi) - v(lo)) / (hi[a] - lo[a]);
                err2 += (f64::from(g[a]) - cd).powi(2);
                g2 += f64::from(g[a]).powi(2);
            }
        }
        let ratio = (err2 / g2).sqrt();
        println!("D={D} Aperiodic {name}: |g - differences| / |g| = {ratio:.2e}");
        assert!(g2 > 0.0, "D={D} {name}: no gradient to check");
        assert!(ratio < 2e-3, "D={D} Aperiodic {name}: {ratio}");
    }
}

/// Projected noise with aperiodic bands: the in-plane gradient against central differences of
/// the value along two tangents of the plane, as [`aperiodic_differences`] (the same limit).
#[test]
fn aperiodic_projected_gradients_are_the_derivatives_of_the_values() {
    let t = tile::<16, 3>(45);
    let mut u = Points(45 * 29);
    let b = bands(Decorrelation::Aperiodic);
    let h = 1e-3;
    let (mut err2, mut g2) = (0.0f64, 0.0f64);
    for _ in 0..150 {
        let p = random_point::<3>(&mut u, 50.0);
        let n = random_point::<3>(&mut u, 1.0);
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len < 0.1 {
            continue;
        }
        let n = n.map(|x| x / len);
        let normal = n.map(|x| x as f32);
        // Two unit tangents.
        let a = if n[0].abs() < 0.6 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let along = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
        let t1 = [0, 1, 2].map(|i| a[i] - along * n[i]);
        let l1 = (t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]).sqrt();
        let t1 = t1.map(|x| x / l1);
        let t2 = [
            n[1] * t1[2] - n[2] * t1[1],
            n[2] * t1[0] - n[0] * t1[2],
            n[0] * t1[1] - n[1] * t1[0],
        ];
        let (_, g) = t.multiband_projected_with_gradient(p, normal, &b, -2.0);
        let v = |q: [f64; 3]| f64::from(t.multiband_projected(q, normal, &b, -2.0));
        for dir in [t1, t2] {
            let hi = [0, 1, 2].map(|i| p[i] + h * dir[i]);
            let lo = [0, 1, 2].map(|i| p[i] - h * dir[i]);
            let cd = (v(hi) - v(lo)) / (2.0 * h);
            let got = (0..3).map(|i| f64::from(g[i]) * dir[i]).sum::<f64>();
            err2 += (got - cd).powi(2);
            g2 += got * got;
        }
    }
    let ratio = (err2 / g2).sqrt();
    println!("projected Aperiodic: |g - differences| / |g| = {ratio:.2e}");
    assert!(g2 > 0.0, "no gradient to check");
    assert!(ratio < 2e-3, "projected Aperiodic: {ratio}");
}

#[test]
fn aperiodic_gradients_are_the_derivatives_of_the_values() {
    aperiodic_differences::<64, 1>(41);
    aperiodic_differences::<16, 2>(42);
    aperiodic_differences::<16, 3>(43);
    aperiodic_differences::<8, 4>(44);
}
