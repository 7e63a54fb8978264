//! Evaluation: every evaluation mode of fixed tiles at fuzzed points, bands and footprints.

use super::tiles::has_direction;
use super::*;

/// The fixed tiles of the evaluate target, generated once per process.
pub(super) struct Fixed {
    pub(super) d1: Tile<Vec<f32>, 8, 1>,
    pub(super) d1_small: Tile<Vec<f32>, 2, 1>,
    pub(super) d2: Tile<Vec<f32>, 8, 2>,
    pub(super) d3: Tile<Vec<f32>, 8, 3>,
    pub(super) d3_small: Tile<Vec<f32>, 2, 3>,
    pub(super) d4: Tile<Vec<f32>, 4, 4>,
    /// A 3D tile at the limits of `from_coefficients`: a checkerboard of `±MAX_COEFFICIENT`.
    pub(super) d3_huge: Tile<Vec<f32>, 4, 3>,
    /// A 3D tile of subnormal coefficients, whose variance is tiny: the normalisation of
    /// multiband noise must not blow up.
    pub(super) d3_tiny: Tile<Vec<f32>, 4, 3>,
}

pub(super) fn fixed() -> &'static Fixed {
    static FIXED: OnceLock<Fixed> = OnceLock::new();
    FIXED.get_or_init(|| Fixed {
        d1: Tile::generate(vec![0.0; 8], 1).expect("N^D"),
        // N = 2 in 1D has no band to generate; wrap the only non-trivial 2-periodic row.
        d1_small: Tile::from_coefficients(vec![1.0, -1.0]).expect("N^D"),
        d2: Tile::generate(vec![0.0; 64], 3).expect("N^D"),
        d3: Tile::generate(vec![0.0; 512], 4).expect("N^D"),
        d3_small: Tile::generate(vec![0.0; 8], 5).expect("N^D"),
        d4: Tile::generate(vec![0.0; 256], 6).expect("N^D"),
        d3_huge: Tile::from_coefficients(
            (0..64)
                .map(|i: usize| match (i ^ (i >> 2) ^ (i >> 4)) & 1 {
                    0 => MAX_COEFFICIENT,
                    _ => -MAX_COEFFICIENT,
                })
                .collect(),
        )
        .expect("valid coefficients"),
        d3_tiny: Tile::from_coefficients(
            (0..64u32)
                .map(|i| f32::from_bits(i.wrapping_mul(2_654_435_761) % 7))
                .collect(),
        )
        .expect("valid coefficients"),
    })
}

/// `a + b` if the sum is exact in `f64` (its rounding error, by TwoSum, is zero).
fn exact_sum64(a: f64, b: f64) -> Option<f64> {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

/// `a + b` if the sum is exact in `f32`.
fn exact_sum32(a: f32, b: f32) -> Option<f32> {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

/// The bands of an evaluate case, or `None` when `Bands::new` rightly refused them (the
/// refusal itself is checked here).
pub(super) fn fuzzed_bands<const K: usize>(first_band: i32, weights: [f32; K]) -> Option<Bands<K>> {
    let bad_weight = weights.iter().position(|w| !w.is_finite());
    let lowest = i64::from(first_band) + 1;
    let highest = lowest + K as i64 - 1;
    let out_of_range = K > 0 && (lowest < i64::from(MIN_BAND) || highest > i64::from(MAX_BAND));
    match Bands::new(first_band, weights) {
        Ok(bands) => {
            assert_eq!(bad_weight, None, "Bands accepted weight {weights:?}");
            assert!(
                !out_of_range,
                "Bands accepted first_band {first_band} with {K} bands"
            );
            let u = bands.unit_weights();
            assert!(u.iter().all(|w| w.is_finite() && w.abs() <= 1.0 + 1e-6));
            Some(bands)
        }
        Err(Error::NonFiniteWeight { index }) => {
            assert_eq!(Some(index), bad_weight, "NonFiniteWeight index");
            None
        }
        Err(Error::BandOutOfRange {
            first_band: f,
            count,
        }) => {
            assert_eq!(bad_weight, None, "weights are checked first");
            assert!(out_of_range, "BandOutOfRange for {first_band}, {K}");
            assert_eq!((f, count), (first_band, K));
            None
        }
        Err(e) => panic!("Bands::new: unexpected {e:?}"),
    }
}

/// The checks of one fuzzed point against one fixed tile (any D).
fn check_point<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    p32: [f32; D],
    p64: [f64; D],
    bands: Option<&Bands<K>>,
    s: f32,
) {
    let nf = N as f64;
    // f64 points
    let finite = p64.iter().all(|x| x.is_finite());
    let v = tile.sample(p64);
    let (g, grad) = tile.sample_with_gradient(p64);
    if finite {
        assert!(v.is_finite(), "sample({p64:?}) = {v}");
        assert_eq!(v.to_bits(), g.to_bits(), "gradient's value at {p64:?}");
        assert!(
            grad.iter().all(|d| d.is_finite()),
            "gradient {grad:?} at {p64:?}"
        );
        // Periodicity on every axis, and on all at once, wherever p + k N is exact.
        for k in [1.0, -1.0, 3.0] {
            let mut all = p64;
            let mut all_exact = true;
            for axis in 0..D {
                let Some(q) = exact_sum64(p64[axis], k * nf) else {
                    all_exact = false;
                    continue;
                };
                all[axis] = q;
                let mut shifted = p64;
                shifted[axis] = q;
                assert_eq!(
                    tile.sample(shifted).to_bits(),
                    v.to_bits(),
                    "sample not periodic: {p64:?} vs {shifted:?}"
                );
            }
            if all_exact {
                assert_eq!(
                    tile.sample_with_gradient(all),
                    (v, grad),
                    "{p64:?} vs {all:?}"
                );
            }
        }
    } else {
        assert_eq!(
            (v, g, grad),
            (0.0, 0.0, [0.0; D]),
            "non-finite point {p64:?}"
        );
    }

    // f32 points: the same value as the same point in f64, and periodic too.
    let w = tile.sample(p32);
    assert_eq!(
        w.to_bits(),
        tile.sample(p32.map(f64::from)).to_bits(),
        "f32 and f64 disagree at {p32:?}"
    );
    if p32.iter().all(|x| x.is_finite()) {
        assert!(w.is_finite(), "sample({p32:?}) = {w}");
        for axis in 0..D {
            if let Some(q) = exact_sum32(p32[axis], N as f32) {
                let mut shifted = p32;
                shifted[axis] = q;
                assert_eq!(
                    tile.sample(shifted).to_bits(),
                    w.to_bits(),
                    "{p32:?} vs {shifted:?}"
                );
            }
        }
    }

    let Some(bands) = bands else { return };
    let m = tile.multiband(p64, bands, s);
    if !finite {
        assert_eq!(m, 0.0, "multiband at non-finite {p64:?}");
        return;
    }
    assert!(m.is_finite(), "multiband({p64:?}, {bands:?}, {s}) = {m}");
    assert_eq!(
        tile.multiband(p64, bands, f32::INFINITY),
        0.0,
        "s = +inf culls every band"
    );
    if s.is_nan() {
        let all = tile.multiband(p64, bands, f32::NEG_INFINITY);
        assert_eq!(m.to_bits(), all.to_bits(), "NaN s must keep every band");
    }
    let m32 = tile.multiband(p32, bands, s);
    if p32.iter().all(|x| x.is_finite()) {
        assert!(
            m32.is_finite(),
            "multiband({p32:?}, {bands:?}, {s}) = {m32}"
        );
    }
    // An f32 point is computed in f32: within the documented bound of the same point as f64
    // (docs/numerical-guarantees.md), with every band shown (a fading band's weight rounds in
    // the point's precision too).
    if p32.iter().all(|x| x.is_finite()) {
        if let Some(bound) = f32_point_bound(tile, bands) {
            let m32 = tile.multiband(p32, bands, f32::NEG_INFINITY);
            let m64 = tile.multiband(p32.map(f64::from), bands, f32::NEG_INFINITY);
            let diff = (f64::from(m32) - f64::from(m64)).abs();
            assert!(
                diff <= bound,
                "multiband at {p32:?}: f32 {m32} vs f64 {m64}, |d| = {diff:e} > {bound:e}"
            );
        }
    }
    // Every band is periodic in p with period N * 2^-exponent, so the sum is periodic with
    // the largest of them (N for bands at exponents >= 0). Not so for rotated bands in 2D and
    // 3D (only the structured bands rotate here): a rotation's lattice repeats only every
    // m N 2^-exponent, with an m of up to 61 per band that the API does not expose. Nor for
    // aperiodic bands (structured only), which are built not to repeat.
    let lowest = bands.exponent(0).min(0);
    let rotated = bands.decorrelation() == Decorrelation::Rotations && (D == 2 || D == 3);
    let aperiodic = bands.decorrelation() == Decorrelation::Aperiodic;
    if K > 0 && lowest > -40 && !rotated && !aperiodic {
        let period = nf * (1u64 << -lowest) as f64;
        for axis in 0..D {
            if let Some(q) = exact_sum64(p64[axis], period) {
                let mut shifted = p64;
                shifted[axis] = q;
                assert_eq!(
                    tile.multiband(shifted, bands, s).to_bits(),
                    m.to_bits(),
                    "multiband not periodic with period {period}: {p64:?} vs {shifted:?}"
                );
            }
        }
    }
}

/// The documented bound on `|multiband(p) - multiband(p as f64)|` for an `f32` point `p` with
/// every band shown, `k u inv_std Σ|w_b| max|c|` (docs/numerical-guarantees.md), or `None` on
/// a tile it does not cover: subnormal coefficients (their products round at a fixed absolute
/// spacing, which no relative bound covers) and coefficients whose `f32` variance is infinite;
/// or for aperiodic bands, which it does not cover either.
fn f32_point_bound<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    bands: &Bands<K>,
) -> Option<f64> {
    let largest = tile
        .coefficients()
        .iter()
        .fold(0.0f32, |m, c| m.max(c.abs()));
    let variance = tile.variance();
    if largest < f32::MIN_POSITIVE * 2f32.powi(40) || !variance.is_finite() || variance <= 0.0 {
        return None;
    }
    // Aperiodic bands blend in the point's precision, outside this derivation.
    if bands.decorrelation() == Decorrelation::Aperiodic {
        return None;
    }
    let inv_std = 1.0 / f64::from(variance).sqrt();
    let weights: f64 = bands
        .unit_weights()
        .iter()
        .map(|w| f64::from(w.abs()))
        .sum();
    let u = f64::from(f32::EPSILON) / 2.0;
    let rotated = bands.decorrelation() == Decorrelation::Rotations && (D == 2 || D == 3);
    // Per axis, how far a band point may move in units of `u`: two roundings of the
    // reduction (at the ulp of N and of 2N), or the rotation's `(3 m + 5) N` with m <= 61.
    let moved = if rotated { (3 * 61 + 5) * N } else { 3 * N };
    let k = (D * (2 * moved + 16) + K + 5) as f64;
    Some(k * u * inv_std * (1.0 + 8.0 * u) * weights * f64::from(largest))
}

/// Projected checks for a fixed 3D tile.
fn check_projected<const N: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    p32: [f32; 3],
    p64: [f64; 3],
    normal: [f32; 3],
    bands: Option<&Bands<K>>,
    s: f32,
) {
    let finite = p64.iter().all(|x| x.is_finite());
    let directed = has_direction(normal);
    let v = tile.sample_projected(p64, normal);
    if !(finite && directed) {
        assert_eq!(v, 0.0, "sample_projected({p64:?}, {normal:?})");
        if let Some(bands) = bands {
            assert_eq!(tile.multiband_projected(p64, normal, bands, s), 0.0);
        }
        return;
    }
    assert!(v.is_finite(), "sample_projected({p64:?}, {normal:?}) = {v}");
    // Only the line of the normal counts: the weights depend on n_i (n . d), which is even in
    // n, and the support on |n_i|, so the opposite normal gives the same bits; and so does an
    // exact power-of-two rescaling, as the normal is divided by its largest component first.
    let opposite = tile.sample_projected(p64, normal.map(|c| -c));
    assert_eq!(
        opposite.to_bits(),
        v.to_bits(),
        "normal {normal:?} against its opposite"
    );
    const TWO_POW_64: f32 = 18_446_744_073_709_551_616.0;
    for scale in [1.0 / TWO_POW_64, TWO_POW_64] {
        let scaled = normal.map(|c| c * scale);
        let exact = scaled
            .iter()
            .zip(&normal)
            .all(|(s, c)| s.is_finite() && (s / scale).to_bits() == c.to_bits());
        if exact {
            assert_eq!(
                tile.sample_projected(p64, scaled).to_bits(),
                v.to_bits(),
                "normal {normal:?} scaled by {scale}"
            );
        }
    }
    // An f32 point is computed in f32 (its normal made a unit vector in f32): finite wherever
    // the point is, and again even in the normal.
    if p32.iter().all(|x| x.is_finite()) {
        let w = tile.sample_projected(p32, normal);
        assert!(w.is_finite(), "sample_projected({p32:?}, {normal:?}) = {w}");
        assert_eq!(
            tile.sample_projected(p32, normal.map(|c| -c)).to_bits(),
            w.to_bits(),
            "f32 point {p32:?}: normal {normal:?} against its opposite"
        );
    }
    for axis in 0..3 {
        if let Some(q) = exact_sum64(p64[axis], N as f64) {
            let mut shifted = p64;
            shifted[axis] = q;
            assert_eq!(
                tile.sample_projected(shifted, normal).to_bits(),
                v.to_bits(),
                "sample_projected not periodic: {p64:?} vs {shifted:?}"
            );
        }
    }
    if let Some(bands) = bands {
        let m = tile.multiband_projected(p64, normal, bands, s);
        assert!(
            m.is_finite(),
            "multiband_projected({p64:?}, {normal:?}, {bands:?}, {s}) = {m}"
        );
        assert_eq!(
            tile.multiband_projected(p64, normal, bands, f32::INFINITY),
            0.0
        );
        if s.is_nan() {
            let all = tile.multiband_projected(p64, normal, bands, f32::NEG_INFINITY);
            assert_eq!(m.to_bits(), all.to_bits(), "NaN s must keep every band");
        }
    }
}

/// One evaluate case with `K` bands: raw band parameters (their refusal checked), or with
/// `structured` a valid band set of any shape from the crate's `Arbitrary` impl (any first
/// band in range, any finite weights, offsets, rotations or aperiodic bands).
fn check_evaluate_k<const K: usize>(input: &mut Bytes<'_>, which: u8, structured: bool) {
    let f = fixed();
    let (bands, s) = if structured {
        let bands: Bands<K> = input.structured();
        (Some(bands), input.f32_edgy())
    } else {
        // Band parameters: first_band mostly small, sometimes at or beyond the range limits.
        let first_band = match input.u8() {
            0..=199 => i32::from(input.u8() as i8) / 4,
            200..=219 => MAX_BAND - i32::from(input.u8() % 8),
            220..=239 => MIN_BAND - 2 + i32::from(input.u8() % 8),
            _ => input.u32() as i32,
        };
        let weights: [f32; K] = core::array::from_fn(|_| input.f32_edgy());
        let s = input.f32_edgy();
        (fuzzed_bands(first_band, weights), s)
    };
    let bands = bands.as_ref();

    let mut p64 = [0.0f64; 4];
    for x in p64.iter_mut() {
        *x = input.f64_edgy();
    }
    let mut p32 = [0.0f32; 4];
    for x in p32.iter_mut() {
        *x = input.f32_edgy();
    }
    let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    match which % 8 {
        0 => check_point(&f.d1, [p32[0]], [p64[0]], bands, s),
        1 => check_point(&f.d1_small, [p32[0]], [p64[0]], bands, s),
        2 => check_point(&f.d2, [p32[0], p32[1]], [p64[0], p64[1]], bands, s),
        3 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            check_point(&f.d3, q32, q64, bands, s);
            check_projected(&f.d3, q32, q64, normal, bands, s);
        }
        4 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            check_point(&f.d3_small, q32, q64, bands, s);
            check_projected(&f.d3_small, q32, q64, normal, bands, s);
        }
        5 | 6 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            let tile = if which % 8 == 5 {
                &f.d3_huge
            } else {
                &f.d3_tiny
            };
            check_point(tile, q32, q64, bands, s);
            check_projected(tile, q32, q64, normal, bands, s);
        }
        _ => check_point(&f.d4, p32, p64, bands, s),
    }
}

/// Fuzz evaluation of fixed tiles in D = 1..4 with arbitrary points, normals and bands. The
/// first byte picks the tile (bits 0 to 2), the band count (bits 4 to 7) and, with bit 3, band
/// sets decoded by the crate's `Arbitrary` impl instead of raw parameters.
pub fn check_evaluate(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    let structured = tag & 0x08 != 0;
    match tag >> 4 {
        0 => check_evaluate_k::<0>(&mut input, tag, structured),
        1..=3 => check_evaluate_k::<1>(&mut input, tag, structured),
        4..=11 => check_evaluate_k::<3>(&mut input, tag, structured),
        _ => check_evaluate_k::<6>(&mut input, tag, structured),
    }
}
