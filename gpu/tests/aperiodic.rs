//! The aperiodic multiband functions of wgsl/wavelet_noise.wgsl
//! (`wavelet_noise_multiband_aperiodic_2d`, `_3d`) run through wgpu on a Vulkan implementation
//! (Mesa's lavapipe in CI) against the crate's `Tile::multiband` of `f32` points with
//! `Decorrelation::Aperiodic` bands, with a bound per point from a rounding analysis
//! (docs/gpu.md, "How exact it is"), as gpu/tests/gpu.rs checks the periodic functions: points
//! across a few periods, lattice points and their neighbouring floats, magnitudes from 2^-30 to
//! 2^40, points around ±1e6 and from 2^20 to 2^36 units of either sign, where the cells'
//! coordinates need more than 32 bits for the finer bands (or, negative, wrap modulo 2^46) and
//! the hash takes both halves of them, and powers of two from 2^-149 to 2^127 with their
//! neighbouring floats.
//!
//! Without an adapter the test prints a line starting with `SKIP` and passes; .ci/gpu.sh fails
//! on that line, so CI cannot skip it silently.

mod common;

use common::{
    band_sets, largest, plain_bound, points_drawn, start, sum_and_fade_bound, Agreement, Rng, N2,
    N3, ULP,
};
use wavelet_noise::{BandSet, Decorrelation, FootprintBands};
use wavelet_noise_gpu::aperiodic_bands_uniform;

/// Points per band set and dimension.
const POINTS: usize = 40_000;

/// The entry points (on the harness's `BINDINGS`).
const HARNESS: &str = r#"
@compute @workgroup_size(64)
fn aperiodic_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    let v = wavelet_noise_multiband_aperiodic_2d(tile2, a[i].xy, bands, a[i].w);
    out[i] = vec4<f32>(v, 0.0, 0.0, 0.0);
}

@compute @workgroup_size(64)
fn aperiodic_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    let v = wavelet_noise_multiband_aperiodic_3d(tile3, a[i].xyz, bands, a[i].w);
    out[i] = vec4<f32>(v, 0.0, 0.0, 0.0);
}
"#;

/// The bound on one aperiodic band, `B = Σ_j w_j v_j / S` with `S = sqrt(Σ_j w_j²)` over the
/// `D + 1` vertices of the simplex of `p` (band exponent `exponent`, a tile of `n` lattice
/// points), per unit of the largest coefficient magnitude `C`: a running rounding analysis at
/// the point. The GPU and the CPU make the same `f32` operations, and each result is within the
/// sum of its operations' errors, at most one ulp each (`u |x|`; three for a GPU's division
/// and `sqrt`), of the exact value of the same inputs; the bound is twice that (one for each
/// side), from the exact (`f64`) fractions and kernel weights of the point:
/// - the lookups: a lookup point is the band point (the exact remainder, rounded for a negative
///   coordinate near zero, plus the band offset) plus the vertex offset, three roundings of
///   values below `2N` per axis, and the value moves by at most 2 per axis and unit of the
///   point (the derivative weights); the value itself is within [`plain_bound`]; the blend
///   moves by the normalised weight `w_j / S` times its lookup's difference;
/// - the kernels `k = 1/2 - (|d|² - (Σd)² / (D + 1))`: the offsets `d` carry the rounding of
///   a negative coordinate's fraction and of `d - 1`, which move `k` by
///   `2 |d_i - Σd / (D + 1)|` each; then each operation's own rounding, propagated (the sum's
///   error enters the square twice); `w = k²` moves by `2 k` times the error of `k`, plus its
///   own rounding; a vertex whose `k` is within its error of zero counts on either side;
/// - a weight's error moves the blend by at most `(1 + Σ_i w_i / S · w_j / S) / S` times it
///   (`∂B/∂w_j = v_j / S - B w_j / S²`, `|B| <= Σ_i w_i / S`);
/// - the blend's own arithmetic: `2 (D + 1)` roundings of the weighted sum (its partial sums at
///   most `Σ w_j C`), `2 (D + 1)` of `Σ w²` (half of that in `S`), the `sqrt` and the division,
///   relative to `|B|`.
fn blend_bound<const D: usize>(p: [f32; D], exponent: i32, n: usize) -> f64 {
    let u = ULP;
    let dims = (D + 1) as f64;
    // The crate's cell side: the largest power of two at most n / 2.
    let cell_log2 = (n / 2).max(1).ilog2() as i32;
    let scale = 2f64.powi(exponent - cell_log2);
    let mut frac = [0.0f64; D];
    let mut input = [0.0f64; D];
    for a in 0..D {
        // Exact: an f32 times a power of two, and its floor, in f64.
        let v = f64::from(p[a]) * scale;
        frac[a] = v - v.floor();
        // A negative coordinate's fraction, ceil - |v|, rounds once.
        if v < 0.0 && frac[a] != 0.0 {
            input[a] = u;
        }
    }
    let mut order: Vec<usize> = (0..D).collect();
    // Stable: ties by axis, as in the crate.
    order.sort_by(|&a, &b| frac[b].partial_cmp(&frac[a]).unwrap());
    let mut d = frac;
    let mut weights = Vec::new();
    for j in 0..=D {
        if j > 0 {
            let a = order[j - 1];
            d[a] -= 1.0;
            input[a] += u * d[a].abs();
        }
        let mut len_sq = 0.0f64;
        let mut sum = 0.0f64;
        let (mut len_err, mut sum_err) = (0.0f64, 0.0f64);
        for &x in &d {
            len_sq += x * x;
            sum += x;
            len_err += u * x * x + u * len_sq;
            sum_err += u * sum.abs();
        }
        let square = sum * sum;
        let square_err = 2.0 * sum.abs() * sum_err + u * square;
        let quotient = square / dims;
        let quotient_err = square_err / dims + 3.0 * u * quotient;
        let y_sq = len_sq - quotient;
        let k = 0.5 - y_sq;
        let mut k_err = len_err + quotient_err + u * y_sq.abs() + u * k.abs();
        for a in 0..D {
            k_err += 2.0 * (d[a] - sum / dims).abs() * input[a];
        }
        if k + k_err <= 0.0 {
            continue;
        }
        let k = k.max(0.0);
        let w = k * k;
        let w_err = 2.0 * (k + k_err) * k_err + u * (k + k_err) * (k + k_err);
        weights.push((w, w_err));
    }
    let norm = weights.iter().map(|(w, _)| w * w).sum::<f64>().sqrt();
    let total = weights.iter().map(|(w, _)| w).sum::<f64>() / norm;
    // Below 2N, an ulp is at most N u (N a power of two).
    let ulp_2n = n.next_power_of_two() as f64 * u;
    let lookup = plain_bound(D) + 2.0 * 2.0 * D as f64 * 3.0 * ulp_2n;
    let mut bound = 0.0;
    for &(w, w_err) in &weights {
        let normalised = w / norm;
        bound += normalised * lookup;
        bound += 2.0 * w_err * (1.0 + total * normalised) / norm;
    }
    let arithmetic = (2.0 * dims + dims + 3.0 + 3.0) * u * total;
    bound + 2.0 * arithmetic
}

/// The bound on aperiodic multiband noise at `p` per unit of `scale · C` at footprint `s`:
/// each shown band's [`blend_bound`] times its faded weight, plus the periodic multiband
/// functions' [`sum_and_fade_bound`] (a culled band's fade included), relative to a band's
/// value, at most `sqrt(D + 1) C`, times `Σ_b |w_b|`.
fn aperiodic_bound<const D: usize, const K: usize>(
    p: [f32; D],
    n: usize,
    bands: &FootprintBands<K>,
    s: f32,
) -> f64 {
    let weights = bands.bands().unit_weights();
    let mut blends = 0.0;
    for (b, &w) in weights.iter().enumerate() {
        let fade = bands.fade(b, s);
        if w != 0.0 && fade != 0.0 {
            let e = bands.bands().exponent(b);
            blends += f64::from((w * fade).abs()) * blend_bound(p, e, n);
        }
    }
    let first_band = bands.bands().first_band();
    let width = bands.window().end() - bands.window().start();
    let sum_w = weights.iter().map(|w| f64::from(w.abs())).sum::<f64>();
    blends + ((D + 1) as f64).sqrt() * sum_w * sum_and_fade_bound(K, s, first_band, width)
}

/// A coordinate: about half of them as gpu.rs draws them (a few periods, lattice points and
/// their neighbours, magnitudes from 2^-30 to 2^40), a quarter within 1000 units of ±1e6, a
/// quarter of magnitudes from 2^20 to 2^36 with either sign, and some edges of the cell split:
/// powers of two from 2^-149 to 2^127 (subnormals included) and their neighbouring floats,
/// with either sign.
fn coordinate(rng: &mut Rng, n: f64) -> f32 {
    match rng.next() % 16 {
        0..=3 => (rng.sign() * (1.0e6 + rng.range(-1000.0, 1000.0))) as f32,
        4..=7 => (rng.sign() * rng.range(20.0, 36.0).exp2()) as f32,
        8 => {
            let e = (rng.next() % 277) as i32 - 149;
            let x = (rng.sign() * 2f64.powi(e)) as f32;
            let bits = i64::from(x.to_bits()) + (rng.next() % 3) as i64 - 1;
            f32::from_bits(bits.max(1) as u32)
        }
        _ => rng.coordinate(n),
    }
}

fn finite<const D: usize>(p: &[f32; D]) -> bool {
    p.iter().all(|x| x.is_finite())
}

fn points(rng: &mut Rng, n: f64, count: usize) -> Vec<[f32; 4]> {
    points_drawn(rng, count, true, |rng| coordinate(rng, n))
}

#[test]
fn aperiodic_multiband_matches_the_crate_on_a_gpu() {
    let Some((t2, t3, gpu)) = start(HARNESS, "the GPU functions") else {
        return;
    };
    let (c2, c3) = (largest(t2.coefficients()), largest(t3.coefficients()));
    let mut rng = Rng(0x5eed_a9e1);
    let zeros = vec![[0.0f32; 4]; POINTS];
    let aperiodic = Decorrelation::Aperiodic;

    // The band sets of the periodic checks, made aperiodic (the finest cells of `wide`, at
    // exponent 8, are 2^3 per unit in 2D).
    let (paper, wide, centred) = band_sets(aperiodic);
    let scale = |v: f32| 1.0 / f64::from(v).sqrt();

    let mut ap2 = Agreement::new("wavelet_noise_multiband_aperiodic_2d");
    let mut ap3 = Agreement::new("wavelet_noise_multiband_aperiodic_3d");
    macro_rules! runs {
        ($bands:expr, $k:expr) => {{
            let fb = BandSet::<$k>::footprint_bands(&$bands);
            let pts2 = points(&mut rng, N2 as f64, POINTS);
            let uniform2 = aperiodic_bands_uniform(&$bands, t2.variance()).expect("aperiodic");
            for (i, (p, g)) in pts2
                .iter()
                .zip(gpu.run("aperiodic_2d", &uniform2, &pts2, &zeros))
                .enumerate()
            {
                let q = [p[0], p[1]];
                let cpu = t2.multiband(q, &$bands, p[3]);
                let b = finite(&q).then(|| aperiodic_bound(q, N2, &fb, p[3]));
                ap2.check(
                    i,
                    p,
                    g[0],
                    cpu,
                    b.unwrap_or(0.0) * scale(t2.variance()) * c2,
                );
            }
            let pts3 = points(&mut rng, N3 as f64, POINTS);
            let uniform3 = aperiodic_bands_uniform(&$bands, t3.variance()).expect("aperiodic");
            for (i, (p, g)) in pts3
                .iter()
                .zip(gpu.run("aperiodic_3d", &uniform3, &pts3, &zeros))
                .enumerate()
            {
                let q = [p[0], p[1], p[2]];
                let cpu = t3.multiband(q, &$bands, p[3]);
                let b = finite(&q).then(|| aperiodic_bound(q, N3, &fb, p[3]));
                ap3.check(
                    i,
                    p,
                    g[0],
                    cpu,
                    b.unwrap_or(0.0) * scale(t3.variance()) * c3,
                );
            }
        }};
    }
    runs!(paper, 5);
    runs!(wide, 16);
    runs!(centred, 3);

    for r in [&ap2, &ap3] {
        r.report();
        assert!(
            r.points >= 3 * POINTS,
            "{}: only {} points",
            r.name,
            r.points
        );
    }
}
