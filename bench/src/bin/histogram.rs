//! The distribution of normalised multiband noise: renders its histogram against the standard
//! normal density to `docs/histogram.png` and prints the measured moments and Kolmogorov–Smirnov
//! distances.
//!
//! Run with `cargo run --release -p wavelet-noise-bench --bin histogram`.

use std::fs::File;
use std::io::BufWriter;

use wavelet_noise::distribution::to_uniform;
use wavelet_noise::{Bands, Tile};

const WIDTH: usize = 480;
const HEIGHT: usize = 240;
/// The histogram covers [-RANGE, RANGE] in bins of BIN_PIXELS pixels.
const RANGE: f64 = 4.0;
const BIN_PIXELS: usize = 6;

/// Roberts' R_d low-discrepancy sequence in `M` dimensions.
fn kronecker<const M: usize>(i: usize) -> [f64; M] {
    let mut g = 2.0f64;
    for _ in 0..200 {
        g = (1.0 + g).powf(1.0 / (M as f64 + 1.0));
    }
    let mut a = 1.0;
    core::array::from_fn(|_| {
        a /= g;
        (0.5 + a * (i as f64 + 1.0)).fract()
    })
}

fn phi(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

fn density(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

fn ks_distance(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let n = sorted.len() as f64;
    sorted.iter().enumerate().fold(0.0f64, |d, (i, &x)| {
        let f = cdf(x);
        d.max(f - i as f64 / n).max((i + 1) as f64 / n - f)
    })
}

fn report(label: &str, values: &[f32]) {
    let n = values.len() as f64;
    let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let central = |k: i32| {
        values
            .iter()
            .map(|&v| (f64::from(v) - mean).powi(k))
            .sum::<f64>()
            / n
    };
    let var = central(2);
    let mut sorted: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    sorted.sort_by(f64::total_cmp);
    let mut uniform: Vec<f64> = values.iter().map(|&v| f64::from(to_uniform(v))).collect();
    uniform.sort_by(f64::total_cmp);
    println!(
        "{label}: {} points, mean {:+.4}, variance {:.4}, skewness {:+.4}, kurtosis {:.4}, \
         KS to N(0,1) {:.4}, KS of to_uniform to U(0,1) {:.4}",
        values.len(),
        mean,
        var,
        central(3) / var.powf(1.5),
        central(4) / (var * var),
        ks_distance(&sorted, phi),
        ks_distance(&uniform, |u| u)
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    const N: usize = 32;
    let tile = Tile::<_, N, 3>::generate(vec![0.0f32; N * N * N], 2005)?;
    let weights: [f32; 5] = core::array::from_fn(|b| 2f32.powf(-0.5 * b as f32));
    let bands = Bands::new(-1, weights)?;
    // The lowest band repeats every N / 2^(first_band + 1) units: spread over 5 periods.
    let period = N as f64 / 2f64.powi(bands.first_band() + 1);
    let point = |u: [f64; 3]| u.map(|x| x * 5.0 * period - 2.0 * period);

    let plain: Vec<f32> = (0..1 << 18)
        .map(|i| tile.multiband(point(kronecker::<3>(i)), &bands, f32::NEG_INFINITY))
        .collect();
    let projected: Vec<f32> = (0..1 << 16)
        .map(|i| {
            let u = kronecker::<5>(i);
            let z = 2.0 * u[3] - 1.0;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let (s, c) = (std::f64::consts::TAU * u[4]).sin_cos();
            let normal = [(r * c) as f32, (r * s) as f32, z as f32];
            tile.multiband_projected(point([u[0], u[1], u[2]]), normal, &bands, f32::NEG_INFINITY)
        })
        .collect();
    println!("N = {N}, D = 3, seed 2005, 5 bands from 2^0 with weights 2^(-b/2), nothing culled");
    report("plain multiband", &plain);
    report("projected multiband (uniform normals)", &projected);
    // Projected noise is normalised by its variance averaged over directions; one fixed
    // normal sees a little more (axis-aligned) or less (diagonal) than that.
    for normal in [
        [0.0f32, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 1.0, 1.0],
        [0.3, 0.5, 0.8],
    ] {
        let fixed: Vec<f32> = (0..1 << 15)
            .map(|i| {
                tile.multiband_projected(
                    point(kronecker::<3>(i)),
                    normal,
                    &bands,
                    f32::NEG_INFINITY,
                )
            })
            .collect();
        report(&format!("projected multiband, normal {normal:?}"), &fixed);
    }

    // The histogram of the plain noise as a density, bars in grey, N(0, 1) in red.
    let bins = WIDTH / BIN_PIXELS;
    let bin_width = 2.0 * RANGE / bins as f64;
    let mut counts = vec![0usize; bins];
    for &v in &plain {
        let b = ((f64::from(v) + RANGE) / bin_width).floor();
        if (0.0..bins as f64).contains(&b) {
            counts[b as usize] += 1;
        }
    }
    let top = 0.45; // density at the top edge of the picture
    let to_row = |d: f64| (HEIGHT - 1) as f64 * (1.0 - d / top);
    let mut rgb = vec![255u8; WIDTH * HEIGHT * 3];
    let mut put = |x: usize, y: usize, c: [u8; 3]| {
        if x < WIDTH && y < HEIGHT {
            rgb[(y * WIDTH + x) * 3..][..3].copy_from_slice(&c);
        }
    };
    for (b, &count) in counts.iter().enumerate() {
        let d = count as f64 / (plain.len() as f64 * bin_width);
        let y0 = to_row(d).round().max(0.0) as usize;
        for x in b * BIN_PIXELS..(b + 1) * BIN_PIXELS - 1 {
            for y in y0..HEIGHT {
                put(x, y, [170, 170, 170]);
            }
        }
    }
    // Unit ticks along the bottom edge.
    for k in -3i32..=3 {
        let x = ((f64::from(k) + RANGE) / (2.0 * RANGE) * WIDTH as f64) as usize;
        for y in HEIGHT - 8..HEIGHT {
            put(x, y, [0, 0, 0]);
        }
    }
    // The density, drawn as a polyline two pixels thick.
    for x in 0..WIDTH * 4 {
        let v = (x as f64 / (WIDTH * 4) as f64) * 2.0 * RANGE - RANGE;
        let y = to_row(density(v));
        for dy in [-1.0, 0.0] {
            put(x / 4, (y + dy).round() as usize, [200, 30, 30]);
        }
    }

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/histogram.png");
    std::fs::create_dir_all(concat!(env!("CARGO_MANIFEST_DIR"), "/docs"))?;
    let mut encoder = png::Encoder::new(
        BufWriter::new(File::create(path)?),
        WIDTH as u32,
        HEIGHT as u32,
    );
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&rgb)?;
    println!("wrote {path}");
    Ok(())
}
