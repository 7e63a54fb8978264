//! The multiband gradients of wgsl/wavelet_noise.wgsl (`wavelet_noise_multiband_gradient_2d`,
//! `_3d` and `wavelet_noise_multiband_projected_gradient`), run through wgpu on a Vulkan
//! implementation (Mesa's lavapipe in CI) against the crate's `multiband_with_gradient` and
//! `multiband_projected_with_gradient`, with the band sets, points and footprints of
//! gpu/tests/gpu.rs's multiband checks and bounds derived from its multiband bounds
//! (docs/gpu.md, "How exact it is").
//!
//! Without an adapter the test prints a line starting with `SKIP` and passes; .ci/gpu.sh fails
//! on that line, so CI cannot skip it silently.

mod common;

use common::*;
use wavelet_noise::{Bands, Decorrelation};
use wavelet_noise_gpu::bands_uniform;

/// Points per function and band set: fewer than the value functions' (each point evaluates a
/// value and two or three derivatives per band, on the GPU and on the CPU).
const GRADIENT_POINTS: usize = POINTS / 4;

/// The entry points (on the harness's `BINDINGS`).
const HARNESS: &str = r#"
@compute @workgroup_size(64)
fn multiband_gradient_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = vec4<f32>(wavelet_noise_multiband_gradient_2d(tile2, a[i].xy, bands, a[i].w), 0.0);
}

@compute @workgroup_size(64)
fn multiband_gradient_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = wavelet_noise_multiband_gradient_3d(tile3, a[i].xyz, bands, a[i].w);
}

@compute @workgroup_size(64)
fn multiband_projected_gradient(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&a)) { return; }
    out[i] = wavelet_noise_multiband_projected_gradient(tile3, a[i].xyz, b[i].xyz, bands, a[i].w);
}
"#;

/// The size of the gradient sum per unit of `scale · max|c|` at footprint `s`: `Σ_b |w_b| 2^e_b`
/// over the bands that the GPU or the CPU may show there, those whose `j = s + first_band + b`
/// is below the window's end by more than the rounding of `j` (the fade's term of
/// [`multiband_bound`]); every band for `s` NaN or `-inf`, none for `+inf`.
fn gradient_weight(weights: &[f32], first_band: i32, fade_end: f32, s: f32) -> f64 {
    let k = weights.len();
    let j_rounding = if s.is_finite() {
        (f64::from(s.abs()) + f64::from(first_band.unsigned_abs()) + k as f64) * ULP
    } else {
        0.0
    };
    weights
        .iter()
        .enumerate()
        .filter(|&(b, _)| {
            let j = f64::from(s) + f64::from(first_band) + b as f64;
            s.is_nan() || j - j_rounding < f64::from(fade_end)
        })
        .map(|(b, w)| f64::from(w.abs()) * 2f64.powi(first_band + b as i32 + 1))
        .sum()
}

/// The bound on a multiband gradient component per unit of `scale · gradient_weight · max|c|`:
/// twice the value's [`multiband_bound`] with the single-band value's bound `value`, as the
/// single-band gradients are checked at twice the plain bound. Every term of that bound scales
/// with the size of a band's contribution, and derivative weights sum to at most 2 in
/// magnitude where the weights sum to 1: a band's gradient is at most `2 C` per axis (the band
/// term, the band sum, the fade) and changes by at most `4 C` per axis and unit of the point
/// (the rounded band point); the chain-rule factor `2^e` is exact on both sides.
fn multiband_gradient_bound(
    d: usize,
    n: usize,
    k: usize,
    value: f64,
    s: f32,
    first_band: i32,
    width: f32,
) -> f64 {
    2.0 * multiband_bound(d, n, k, value, s, first_band, width)
}

/// The in-plane gradient of projected noise is `g = n (n·h) - h`, with `h_i` the terms of the
/// projected value with `B'(t_i)` for `B(t_i)`: `h` is within twice the projected value's bound
/// (as the plain gradient: `|B'| ≤ 1` sums to at most 2 along an axis where `B` sums to 1, and
/// a shift of `t` moves `B'(t_i) Π B` by at most `(|B''| + 2 |B'|) ≤ 4` times it where `Π B`
/// moves by at most 3 times it), the projection multiplies an error of `h` by at most
/// `1 + |n_i| |n|_1 ≤ 1 + √3`, and the GPU's unit normal (within `4 u` per component) moves
/// `n (n·h)` by at most `2 · 4 u · |h|_1 ≤ 48 u`, in units of `C`: 16 u of the value's bound
/// once multiplied by `2 (1 + √3)`.
fn projected_gradient_factor() -> f64 {
    2.0 * (1.0 + 3f64.sqrt())
}

fn projected_gradient_value_bound() -> f64 {
    projected_bound() + 16.0 * ULP
}

#[test]
fn the_multiband_gradients_match_the_crate_on_a_gpu() {
    let Some((t2, t3, gpu)) = start(HARNESS, "the GPU gradients") else {
        return;
    };
    let (c2, c3) = (largest(t2.coefficients()), largest(t3.coefficients()));
    let mut rng = Rng(0x5eed_0017);
    let scale = |v: f32| 1.0 / f64::from(v).sqrt();
    let sum_w = |w: &[f32]| w.iter().map(|x| f64::from(x.abs())).sum::<f64>();

    // The band sets of the value functions' check: the paper's window (`Bands`), the default
    // `FootprintBands` window with all 16 weights (one of them zero), and a centred window.
    let (paper, wide, centred) = band_sets(Decorrelation::Offsets);

    // Separate agreements for the value part (against the value bound) and the gradient.
    // (value, gradient) of the 2D, 3D and projected functions.
    let names = [
        "multiband_gradient_2d value",
        "multiband_gradient_2d gradient",
        "multiband_gradient_3d value",
        "multiband_gradient_3d gradient",
        "multiband_projected_gradient value",
        "multiband_projected_gradient gradient",
    ];
    let mut near = names.map(Agreement::new);
    let mut far = names.map(|n| Agreement::new(&format!("{n}, far bands")));
    // How many gradient components are not trivially zero (bands shown at a finite point).
    let mut nonzero = 0usize;
    // How many components the crate saturates to ±f32::MAX, per function.
    let mut saturated = [0usize; 3];
    macro_rules! gradient_runs {
        ($bands:expr, $k:expr, $count:expr, $s:expr, $ag:ident) => {{
            let fb = wavelet_noise::BandSet::<$k>::footprint_bands(&$bands);
            let (start, end) = (fb.window().start(), fb.window().end());
            let width = end - start;
            let first = fb.bands().first_band();
            let unit = fb.bands().unit_weights();
            let w = sum_w(unit);
            let with_s = |mut v: Vec<[f32; 4]>| {
                let s: Option<f32> = $s;
                if let Some(s) = s {
                    for p in &mut v {
                        p[3] = s;
                    }
                }
                v
            };
            let pts2 = with_s(points(&mut rng, N2 as f64, $count, true));
            let pts3 = with_s(points(&mut rng, N3 as f64, $count, true));
            let none = vec![[0.0f32; 4]; $count];

            let uniform2 = bands_uniform(&$bands, t2.variance()).expect("offsets");
            let out = gpu.run("multiband_gradient_2d", &uniform2, &pts2, &none);
            for (i, (p, g)) in pts2.iter().zip(out).enumerate() {
                let (v, dv) = t2.multiband_with_gradient([p[0], p[1]], &$bands, p[3]);
                let unit_bound = scale(t2.variance()) * c2;
                let b = multiband_bound(2, N2, $k, plain_bound(2), p[3], first, width);
                $ag[0].check(i, p, g[0], v, b * w * unit_bound);
                let gb = multiband_gradient_bound(2, N2, $k, plain_bound(2), p[3], first, width);
                let gw = gradient_weight(unit, first, end, p[3]);
                for a in 0..2 {
                    $ag[1].check(i, p, g[1 + a], dv[a], gb * gw * unit_bound);
                    nonzero += usize::from(dv[a] != 0.0);
                    saturated[0] += usize::from(dv[a].abs() == f32::MAX);
                }
            }

            let uniform3 = bands_uniform(&$bands, t3.variance()).expect("offsets");
            let out = gpu.run("multiband_gradient_3d", &uniform3, &pts3, &none);
            for (i, (p, g)) in pts3.iter().zip(out).enumerate() {
                let (v, dv) = t3.multiband_with_gradient([p[0], p[1], p[2]], &$bands, p[3]);
                let unit_bound = scale(t3.variance()) * c3;
                let b = multiband_bound(3, N3, $k, plain_bound(3), p[3], first, width);
                $ag[2].check(i, p, g[0], v, b * w * unit_bound);
                let gb = multiband_gradient_bound(3, N3, $k, plain_bound(3), p[3], first, width);
                let gw = gradient_weight(unit, first, end, p[3]);
                for a in 0..3 {
                    $ag[3].check(i, p, g[1 + a], dv[a], gb * gw * unit_bound);
                    nonzero += usize::from(dv[a] != 0.0);
                    saturated[1] += usize::from(dv[a].abs() == f32::MAX);
                }
            }

            let uniformp = bands_uniform(&$bands, t3.projected_variance()).expect("offsets");
            let nrm = normals(&mut rng, $count);
            let out = gpu.run("multiband_projected_gradient", &uniformp, &pts3, &nrm);
            for (i, ((p, n), g)) in pts3.iter().zip(&nrm).zip(out).enumerate() {
                let (v, dv) = t3.multiband_projected_with_gradient(
                    [p[0], p[1], p[2]],
                    [n[0], n[1], n[2]],
                    &$bands,
                    p[3],
                );
                let unit_bound = scale(t3.projected_variance()) * c3;
                let b = multiband_bound(3, N3, $k, projected_bound(), p[3], first, width);
                $ag[4].check(i, p, g[0], v, b * w * unit_bound);
                let gb = projected_gradient_factor()
                    * multiband_bound(
                        3,
                        N3,
                        $k,
                        projected_gradient_value_bound(),
                        p[3],
                        first,
                        width,
                    );
                let gw = gradient_weight(unit, first, end, p[3]);
                for a in 0..3 {
                    $ag[5].check(i, p, g[1 + a], dv[a], gb * gw * unit_bound);
                    nonzero += usize::from(dv[a] != 0.0);
                    saturated[2] += usize::from(dv[a].abs() == f32::MAX);
                }
            }
        }};
    }
    gradient_runs!(paper, 5, GRADIENT_POINTS, None, near);
    gradient_runs!(wide, 16, GRADIENT_POINTS, None, near);
    gradient_runs!(centred, 3, GRADIENT_POINTS, None, near);

    // Bands at exponents 127 and 128 (the largest `ldexp` defines; the weight times 2^128 is
    // still finite), both shown: the gradient leaves the f32 range at some points, where the
    // crate saturates to ±f32::MAX and so must the shader (an infinity fails the check).
    assert_eq!(saturated, [0; 3], "the band sets above stay in range");
    let far_bands = Bands::new(126, [0.3, 1.0]).unwrap();
    gradient_runs!(far_bands, 2, 2_000, Some(f32::NEG_INFINITY), far);
    println!("gpu: far bands: {saturated:?} components saturated (2D, 3D, projected)");
    assert!(saturated.iter().all(|&s| s > 0), "{saturated:?}");

    let components: usize = [&near, &far]
        .iter()
        .flat_map(|a| a.iter().skip(1).step_by(2))
        .map(|r| r.points)
        .sum();
    for (r, least) in near
        .iter()
        .map(|r| (r, 3 * GRADIENT_POINTS))
        .chain(far.iter().map(|r| (r, 2_000)))
    {
        r.report();
        assert!(r.points >= least, "{}: only {} values", r.name, r.points);
    }
    // The bounds are not met by zeros: most components have bands to differentiate.
    println!("gpu: {nonzero} of {components} gradient components non-zero");
    assert!(nonzero > components / 2, "{nonzero} of {components}");
}
