//! Tiles: coefficients within the bound any seed allows, variances against quadrature, for
//! small, odd and large sizes, scaled and extreme coefficients, and no half-period symmetry.

use super::coordinates::plain_bound;
use super::normals::projected_points;
use super::*;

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
