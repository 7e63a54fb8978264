//! Bands: extreme band exponents, weights and footprints, and arbitrary bit patterns for all
//! three.

use super::coordinates::any_coordinate;
use super::*;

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
