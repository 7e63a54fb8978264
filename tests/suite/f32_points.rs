//! `f32` points compute in `f32` end to end: their pinned values, and how far they may lie
//! from the `f32` point evaluated as `f64` (docs/numerical-guarantees.md).

use wavelet_noise::distribution::{retained_std_dev, threshold_for_coverage, to_uniform};
use wavelet_noise::{Bands, Decorrelation, Eval, Footprint, FootprintBands, Tile};
use wavelet_noise_testkit::golden::{
    fnv1a, FILL_F32_NAMES, FILL_POINTS_F32, SAMPLED_F32, SAMPLED_F32_NAMES,
};
use wavelet_noise_testkit::rng::Points;

type T3 = Tile<Vec<f32>, 16, 3>;

fn golden_tile() -> T3 {
    let g = SAMPLED_F32;
    assert_eq!((g.tile.n, g.tile.d), (16, 3));
    Tile::generate(vec![0.0; 4096], g.tile.seed).unwrap()
}

/// The values of [`SAMPLED_F32_NAMES`] at the golden point.
fn f32_values(tile: &T3) -> [u32; 13] {
    let g = SAMPLED_F32;
    let bands = Bands::new(g.first_band, g.weights).unwrap();
    let rotated = bands.with_decorrelation(Decorrelation::Rotations);
    let footprint_bands = FootprintBands::new(bands).with_max_anisotropy(g.max_anisotropy);
    let [dx, dy] = g.differentials;
    let anisotropic = Footprint::Differentials { dx, dy };
    let p = g.point;
    let curl = tile.curl(p);
    [
        tile.multiband(p, &bands, g.s),
        tile.multiband(p, &rotated, g.s),
        tile.multiband_footprint(p, &Footprint::Width(g.width), &footprint_bands),
        tile.multiband_footprint(p, &anisotropic, &footprint_bands),
        curl[0],
        curl[1],
        curl[2],
        tile.curl_footprint(p, &anisotropic, &footprint_bands)[0],
        tile.sample_projected(p, g.normal),
        tile.multiband_projected(p, g.normal, &bands, g.s),
        to_uniform(0.3),
        threshold_for_coverage(0.3),
        retained_std_dev(&bands, g.s),
    ]
    .map(f32::to_bits)
}

/// The fills of [`FILL_F32_NAMES`] over [`FILL_POINTS_F32`], hashed, and checked against the
/// per-point calls on the way.
fn f32_fills(tile: &T3) -> [u64; 6] {
    let g = SAMPLED_F32;
    let bands = Bands::new(g.first_band, g.weights).unwrap();
    let footprint_bands = FootprintBands::new(bands).with_max_anisotropy(g.max_anisotropy);
    let [dx, dy] = g.differentials;
    let anisotropic = Footprint::Differentials { dx, dy };
    let points = &FILL_POINTS_F32[..];
    // `Eval::plain` and `Eval::projected` have no bands: their fills go first, on their own.
    let mut outs = [[0.0f32; FILL_POINTS_F32.len()]; 6];
    tile.fill(points, &Eval::plain(), &mut outs[0]).unwrap();
    tile.fill(points, &Eval::projected(g.normal), &mut outs[1])
        .unwrap();
    let evals: [Eval<'_, 3, 4>; 4] = [
        Eval::multiband(&bands, g.s),
        Eval::multiband_projected(g.normal, &bands, g.s),
        Eval::footprint(anisotropic, &footprint_bands),
        Eval::footprint_on_surface(anisotropic, g.normal, &footprint_bands),
    ];
    // The per-point calls of the first five (the sixth has none: its probes run in the plane).
    let per_point: [&dyn Fn([f32; 3]) -> f32; 5] = [
        &|p| tile.sample(p),
        &|p| tile.sample_projected(p, g.normal),
        &|p| tile.multiband(p, &bands, g.s),
        &|p| tile.multiband_projected(p, g.normal, &bands, g.s),
        &|p| tile.multiband_footprint(p, &anisotropic, &footprint_bands),
    ];
    let mut hashes = [0u64; 6];
    for (k, eval) in evals.iter().enumerate() {
        tile.fill(points, eval, &mut outs[k + 2]).unwrap();
    }
    for (k, out) in outs.iter().enumerate() {
        if let Some(single) = per_point.get(k) {
            for (&p, &v) in points.iter().zip(out) {
                assert_eq!(
                    v.to_bits(),
                    single(p).to_bits(),
                    "{} at {p:?}",
                    FILL_F32_NAMES[k]
                );
            }
        }
        hashes[k] = fnv1a(out);
    }
    hashes
}

#[test]
fn f32_point_values_are_pinned() {
    let tile = golden_tile();
    let got = f32_values(&tile);
    let fills = f32_fills(&tile);
    for (name, bits) in SAMPLED_F32_NAMES.iter().zip(&got) {
        println!("{name}: {:#010x} ({})", bits, f32::from_bits(*bits));
    }
    println!("bits: {got:#010x?}");
    println!("fills: {fills:#018x?}");
    assert_eq!(got, SAMPLED_F32.bits);
    assert_eq!(fills, SAMPLED_F32.fills);
}

/// The multiband noise of an `f32` point, computed in `f32`, and of the same point as `f64`
/// differ by at most `k u inv_std Σ_b |w_b| max|c|` with `u = 2^-24` and
/// `k = D (6 N + 16) + K + 5` (docs/numerical-guarantees.md derives it): per axis, a band point
/// rounds at most twice in `f32`, once in the reduction of a negative coordinate (`x + N`, at
/// the ulp of `N`) and once when the offset is added (at the ulp of `2N`), `3 N u` in all,
/// which moves a band's value by at most `2 max|c|` per unit (the quadratic B-spline's
/// derivative weights sum to at most 2), and `t` rounds to `f32` in both paths (`2 u`); each
/// path evaluates the kernel in `f32`, whose weights are within `3 u` per axis and whose
/// nested sums add `3 u` per axis (`2 · 6 D u` between the two); the `K` products and sums of
/// the band sum round once each, the normalisation three times (the tile's `f32` variance and
/// the two factors of the `f32` normalisation) and the result once more. The test also keeps
/// the bound meaningful (far below the noise's unit variance) and reports how much of it the
/// measured differences use.
fn check_f32_against_f64<const N: usize, const D: usize, const K: usize>(
    seed: u64,
    first_band: i32,
    weights: [f32; K],
) -> f64 {
    let len = N.pow(D as u32);
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; len], seed).unwrap();
    let largest = tile
        .coefficients()
        .iter()
        .fold(0.0f32, |m, c| m.max(c.abs()));
    let inv_std = 1.0 / f64::from(tile.variance()).sqrt();
    let bands = Bands::new(first_band, weights).unwrap();
    let weight_sum: f64 = bands
        .unit_weights()
        .iter()
        .map(|w| f64::from(w.abs()))
        .sum();
    let u = f64::from(f32::EPSILON) / 2.0;
    let k = (D * (6 * N + 16) + K + 5) as f64;
    // The second-order terms of the roundings above.
    let bound = k * u * inv_std * (1.0 + 8.0 * u) * weight_sum * f64::from(largest);
    assert!(
        bound < 1e-2,
        "N={N} D={D}: the bound {bound:e} says nothing"
    );
    let mut rng = Points(seed ^ 0x5eed);
    let mut used = 0.0f64;
    for i in 0..20_000 {
        let scale = [1.0, 64.0, 1e4, 3e6][i % 4];
        let p: [f32; D] = core::array::from_fn(|_| ((rng.unit() - 0.5) * scale) as f32);
        let wide = p.map(f64::from);
        let a = tile.multiband(p, &bands, f32::NEG_INFINITY);
        let b = tile.multiband(wide, &bands, f32::NEG_INFINITY);
        let diff = (f64::from(a) - f64::from(b)).abs();
        assert!(
            diff <= bound,
            "N={N} D={D} p={p:?}: f32 {a} vs f64 {b}, |d| = {diff:e} > {bound:e}"
        );
        used = used.max(diff / bound);
    }
    println!("f32 vs f64 points, N={N} D={D} K={K}: largest difference {used:.3} of the bound {bound:.3e}");
    used
}

#[test]
fn f32_points_stay_within_the_stated_bound_of_f64_points() {
    let used = [
        check_f32_against_f64::<16, 3, 4>(0, -3, [1.0, 0.5, 0.25, 0.125]),
        check_f32_against_f64::<32, 2, 3>(5, -2, [1.0, -0.7, 0.5]),
        check_f32_against_f64::<6, 3, 3>(2005, 0, [1.0, 0.7, 0.5]),
        check_f32_against_f64::<64, 1, 5>(7, -6, [1.0, 0.7, 0.5, 0.35, 0.25]),
    ];
    // The two precisions do differ (the f32 path is not the f64 one rounded at the end).
    assert!(used.iter().any(|&u| u > 0.0), "{used:?}");
}

/// A tile of subnormal coefficients has `1 / std` beyond `f32::MAX`: the normalisation of an
/// `f32` point still gives finite values, bounded as every value is by
/// `inv_std · Σ_b |w_b| · max|c|` (the B-spline weights of a point sum to 1 per axis).
#[test]
fn f32_points_on_a_subnormal_tile_stay_finite() {
    let normal = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 7).unwrap();
    let scale = 2f32.powi(-140);
    let tiny: Vec<f32> = normal.coefficients().iter().map(|c| c * scale).collect();
    let largest = tiny.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    assert!(
        largest < f32::MIN_POSITIVE,
        "the coefficients are subnormal"
    );
    let tile = Tile::<_, 16, 3>::from_coefficients(tiny).unwrap();
    let inv_std = 1.0 / f64::from(tile.variance()).sqrt();
    assert!(inv_std > f64::from(f32::MAX), "1/std is beyond f32");
    let bands = Bands::new(-1, [1.0, 0.5, 0.25]).unwrap();
    let weights: f64 = bands
        .unit_weights()
        .iter()
        .map(|w| f64::from(w.abs()))
        .sum();
    let bound = inv_std * weights * f64::from(largest);
    let mut rng = Points(11);
    for _ in 0..2000 {
        let p: [f32; 3] = core::array::from_fn(|_| ((rng.unit() - 0.5) * 64.0) as f32);
        for v in [
            tile.multiband(p, &bands, f32::NEG_INFINITY),
            tile.multiband(p, &bands, -0.5),
            tile.sample_projected(p, [0.3, -0.4, 0.5]),
            tile.multiband_projected(p, [0.3, -0.4, 0.5], &bands, f32::NEG_INFINITY),
        ] {
            assert!(v.is_finite(), "{p:?}: {v}");
        }
        let v = tile.multiband(p, &bands, f32::NEG_INFINITY);
        assert!(f64::from(v.abs()) <= bound, "{p:?}: |{v}| > {bound}");
    }
}
