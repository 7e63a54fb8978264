//! The aperiodic multiband functions of wgsl/wavelet_noise.wgsl
//! (`wavelet_noise_multiband_aperiodic_2d`, `_3d`) run through wgpu on a Vulkan implementation
//! (Mesa's lavapipe in CI) against the crate's `Tile::multiband` of `f32` points with
//! `Decorrelation::Aperiodic` bands, with a bound per point from a rounding analysis
//! (docs/gpu.md, "How exact it is"), as gpu/tests/gpu.rs checks the periodic functions: points
//! across a few periods, lattice points and their neighbouring floats, magnitudes from 2^-30 to
//! 2^40, and points around ±1e6 and from 2^20 to 2^36 units, where the cells' coordinates need
//! more than 32 bits for the finer bands and the hash takes both halves of them.
//!
//! Without an adapter the test prints a line starting with `SKIP` and passes; .ci/gpu.sh fails
//! on that line, so CI cannot skip it silently.

mod common;

use common::{largest, plain_bound, Agreement, Gpu, Rng, ULP};
use wavelet_noise::{BandSet, Bands, Decorrelation, FadeWindow, FootprintBands, Tile};
use wavelet_noise_gpu::aperiodic_bands_uniform;

/// Points per band set and dimension.
const POINTS: usize = 40_000;

const HARNESS: &str = r#"
@group(0) @binding(0) var tile2: texture_2d<f32>;
@group(0) @binding(1) var tile3: texture_3d<f32>;
@group(0) @binding(2) var<uniform> bands: WnBands;
@group(0) @binding(3) var<storage, read> a: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> b: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> out: array<vec4<f32>>;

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

/// The bound on one aperiodic band, `Σ_j w_j v_j / sqrt(Σ_j w_j²)` over the `D + 1` vertices
/// of the point's simplex, per unit of the largest coefficient magnitude `C`, on a tile of `n`
/// lattice points. The GPU and the CPU make the same `f32` operations; each result is within a
/// count of roundings (at most one ulp each on the GPU) of the exact value of the same inputs:
/// - the lookups: each lookup point is the band point (the exact remainder, rounded for a
///   negative coordinate near zero, plus the band offset) plus the vertex offset, three
///   roundings of values below `2N` (an ulp at most `N u`) per axis, and the value moves by
///   at most 2 per axis and unit of the point (the derivative weights); the value itself is
///   within [`plain_bound`]; the normalised weights have unit Euclidean length, so the blend
///   moves by at most `sqrt(D + 1)` times the largest lookup difference;
/// - the kernels `k = 1/2 - (|d|² - (Σd)² / (D + 1))`: the offsets `d` in `[-1, 1]` carry two
///   roundings (a negative coordinate's fraction, `d - 1`) and `k` moves by at most 4 per unit
///   of each; the squares, sums, the division (3 ulp on a GPU) and the two subtractions round
///   at magnitudes of at most `D` (`D²` for the squared sum), and an error of the sum enters
///   twice; `w = k²` (`k <= 1/2`) moves by at most the error of `k`, plus its own rounding;
/// - a weight's error moves the blend by at most `(1 + sqrt(D + 1)) / S` times it, `S` the
///   norm of the weights, at least `(1/2 - R²)²` with `R² = D (D + 2) / (12 (D + 1))` (the
///   squared distance from a Kuhn simplex's circumcentre to its vertices in the unskewed
///   metric: `2/9` in 2D, `5/16` in 3D, so every point is that close to some vertex);
/// - the blend's own arithmetic: `2 (D + 1)` roundings of the weighted sum (relative to
///   `Σ w_j |v_j| <= sqrt(D + 1) S C`), `2 (D + 1)` of `Σ w²` (half of it in `S`), and the GPU's
///   `sqrt` and division (3 ulp each), relative to the blend, at most `sqrt(D + 1) C`.
fn blend_bound(d: usize, n: usize) -> f64 {
    let (dd, n) = (d as f64, n as f64);
    let vertices = dd + 1.0;
    let point = 2.0 * 3.0 * n * ULP;
    let lookup = plain_bound(d) + 2.0 * dd * point;
    let inputs = 4.0 * dd * 2.0;
    let squares = dd + (dd - 1.0) * dd;
    let sums = 2.0 * (dd - 1.0) * dd;
    let kernel = (inputs + squares + sums + dd * dd + 3.0 * dd + dd + 1.0) * ULP;
    let weight = kernel + ULP;
    let r_sq = dd * (dd + 2.0) / (12.0 * (dd + 1.0));
    let s_min = (0.5 - r_sq) * (0.5 - r_sq);
    let weights = 2.0 * vertices * weight * (1.0 + vertices.sqrt()) / s_min;
    let arithmetic = 2.0 * vertices.sqrt() * (2.0 * vertices + vertices + 3.0 + 3.0) * ULP;
    vertices.sqrt() * lookup + weights + arithmetic
}

/// The bound on aperiodic multiband noise per unit of `scale · Σ_b |w_b| · C` at footprint `s`:
/// each band as [`blend_bound`], plus the `f32` sum of `K` bands and the scale, plus the fade
/// (`j = s + first_band + b` rounds once in `f32`, which moves a fade by `ulp(|j|)` over the
/// window's width), as gpu.rs's `multiband_bound`; those two terms are relative to a band's
/// value, which is at most `sqrt(D + 1) C` here.
fn aperiodic_bound(d: usize, n: usize, k: usize, s: f32, first_band: i32, width: f32) -> f64 {
    let sum = (k + 4) as f64 * ULP;
    let j = if s.is_finite() {
        (f64::from(s.abs()) + f64::from(first_band.unsigned_abs()) + k as f64) * ULP
    } else {
        0.0
    };
    let fade = j / f64::from(width.max(f32::MIN_POSITIVE));
    blend_bound(d, n) + ((d + 1) as f64).sqrt() * (sum + fade)
}

/// Special points: non-finite coordinates, zero and signed zero.
fn specials() -> Vec<[f32; 4]> {
    let mut v = Vec::new();
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        v.push([x, 1.5, 2.5, f32::NEG_INFINITY]);
        v.push([0.5, x, 2.5, f32::NEG_INFINITY]);
        v.push([0.5, 1.5, x, f32::NEG_INFINITY]);
    }
    v.push([0.0, -0.0, 0.0, f32::NEG_INFINITY]);
    v.push([-0.0, -0.0, -0.0, f32::NEG_INFINITY]);
    v
}

/// A coordinate: half of them as gpu.rs draws them (a few periods, lattice points and their
/// neighbours, magnitudes from 2^-30 to 2^40), a quarter within 1000 units of ±1e6, and a
/// quarter of magnitudes from 2^20 to 2^36 with either sign.
fn coordinate(rng: &mut Rng, n: f64) -> f32 {
    match rng.next() % 4 {
        0 => (rng.sign() * (1.0e6 + rng.range(-1000.0, 1000.0))) as f32,
        1 => (rng.sign() * rng.range(20.0, 36.0).exp2()) as f32,
        _ => rng.coordinate(n),
    }
}

fn points(rng: &mut Rng, n: f64, count: usize) -> Vec<[f32; 4]> {
    let mut v = specials();
    while v.len() < count {
        let p = [0; 3].map(|_| coordinate(rng, n));
        v.push([p[0], p[1], p[2], rng.s()]);
    }
    v
}

#[test]
fn aperiodic_multiband_matches_the_crate_on_a_gpu() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Silences a harmless warning of the Vulkan loader.
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    const N2: usize = 64;
    const N3: usize = 32;
    let t2 = Tile::<_, N2, 2>::generate(vec![0.0f32; N2 * N2], 2005).unwrap();
    let t3 = Tile::<_, N3, 3>::generate(vec![0.0f32; N3 * N3 * N3], 2005).unwrap();
    let harness = Gpu::new(
        HARNESS,
        t2.coefficients(),
        N2 as u32,
        t3.coefficients(),
        N3 as u32,
    );
    let (gpu, adapter) = match harness {
        Ok(g) => g,
        Err(why) => {
            println!("SKIP: no GPU adapter ({why}); the GPU functions were not run");
            return;
        }
    };
    println!("gpu: adapter {adapter}");
    let (c2, c3) = (largest(t2.coefficients()), largest(t3.coefficients()));
    let mut rng = Rng(0x5eed_a9e1);
    let zeros = vec![[0.0f32; 4]; POINTS];
    let aperiodic = Decorrelation::Aperiodic;

    // The paper's window with 5 bands (exponents -2 to 2), the default `FootprintBands` window
    // with all 16 weights (exponents -7 to 8: the finest cells are 2^3 per unit in 2D), and a
    // centred window with 3.
    let paper = Bands::new(-3, [1.0, 0.5, 0.25, 0.125, 0.0625])
        .unwrap()
        .with_decorrelation(aperiodic);
    let mut sixteen = [0.0f32; 16];
    for (b, w) in sixteen.iter_mut().enumerate() {
        *w = 0.8f32.powi(b as i32) * if b == 5 { 0.0 } else { 1.0 };
    }
    let wide = FootprintBands::new(
        Bands::new(-8, sixteen)
            .unwrap()
            .with_decorrelation(aperiodic),
    );
    let centred = FootprintBands::with_window(
        Bands::new(-2, [1.0, -0.7, 0.4])
            .unwrap()
            .with_decorrelation(aperiodic),
        FadeWindow::CENTRED,
    );
    let sum_w = |w: &[f32]| w.iter().map(|x| f64::from(x.abs())).sum::<f64>();
    let scale = |v: f32| 1.0 / f64::from(v).sqrt();

    let mut ap2 = Agreement::new("wavelet_noise_multiband_aperiodic_2d");
    let mut ap3 = Agreement::new("wavelet_noise_multiband_aperiodic_3d");
    macro_rules! runs {
        ($bands:expr, $k:expr) => {{
            let fb = BandSet::<$k>::footprint_bands(&$bands);
            let width = fb.window().end() - fb.window().start();
            let first = fb.bands().first_band();
            let w = sum_w(fb.bands().unit_weights());
            let pts2 = points(&mut rng, N2 as f64, POINTS);
            let uniform2 = aperiodic_bands_uniform(&$bands, t2.variance()).expect("aperiodic");
            for (i, (p, g)) in pts2
                .iter()
                .zip(gpu.run("aperiodic_2d", &uniform2, &pts2, &zeros))
                .enumerate()
            {
                let cpu = t2.multiband([p[0], p[1]], &$bands, p[3]);
                let b = aperiodic_bound(2, N2, $k, p[3], first, width);
                ap2.check(i, p, g[0], cpu, b * scale(t2.variance()) * w * c2);
            }
            let pts3 = points(&mut rng, N3 as f64, POINTS);
            let uniform3 = aperiodic_bands_uniform(&$bands, t3.variance()).expect("aperiodic");
            for (i, (p, g)) in pts3
                .iter()
                .zip(gpu.run("aperiodic_3d", &uniform3, &pts3, &zeros))
                .enumerate()
            {
                let cpu = t3.multiband([p[0], p[1], p[2]], &$bands, p[3]);
                let b = aperiodic_bound(3, N3, $k, p[3], first, width);
                ap3.check(i, p, g[0], cpu, b * scale(t3.variance()) * w * c3);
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
