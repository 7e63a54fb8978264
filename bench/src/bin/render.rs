//! Renders a 2D tile, an axis-aligned slice of a 3D tile and the projected noise on the same
//! plane, writes them as PNGs and prints each image's band energies, measured by a DFT of the
//! image itself, plus generation and evaluation times; a wide terrain-like view of the same
//! multiband noise with periodic (`Decorrelation::Offsets`) and aperiodic bands; and a seamless
//! multiband texture of a size that is not a power of two, tiled 2x2.
//!
//! `cargo run --release -p wavelet-noise-bench --bin render [output-dir]` (default `out/`).

use wavelet_noise_testkit::{image, spectrum};

use std::f32::consts::FRAC_1_SQRT_2;
use std::path::PathBuf;
use std::time::Instant;
use wavelet_noise::{Bands, Decorrelation, Seamless, Tile};

/// Image samples per unit of the noise's input.
const SAMPLES_PER_UNIT: usize = 4;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out".into()));

    let start = Instant::now();
    let tile2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 2005)?;
    let gen2 = start.elapsed();
    let start = Instant::now();
    let tile3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 2005)?;
    let gen3 = start.elapsed();

    // One full period of each tile, so the image DFT sees a periodic signal.
    let side2 = 64 * SAMPLES_PER_UNIT;
    let side3 = 32 * SAMPLES_PER_UNIT;
    let at = |i: usize| (i as f64 + 0.5) / SAMPLES_PER_UNIT as f64;

    let start = Instant::now();
    let plain: Vec<f32> = (0..side2 * side2)
        .map(|i| tile2.sample([at(i % side2), at(i / side2)]))
        .collect();
    let plain_ns = start.elapsed().as_nanos() as f64 / plain.len() as f64;

    let z = 5.3;
    let start = Instant::now();
    let slice: Vec<f32> = (0..side3 * side3)
        .map(|i| tile3.sample([at(i % side3), at(i / side3), z]))
        .collect();
    let slice_ns = start.elapsed().as_nanos() as f64 / slice.len() as f64;
    let start = Instant::now();
    let projected: Vec<f32> = (0..side3 * side3)
        .map(|i| tile3.sample_projected([at(i % side3), at(i / side3), z], [0.0, 0.0, 1.0]))
        .collect();
    let projected_ns = start.elapsed().as_nanos() as f64 / projected.len() as f64;

    // Exponents 0..=4: every band repeats within the 64-unit image, so its std is the
    // normalised one.
    let bands = Bands::new(-1, [1.0, FRAC_1_SQRT_2, 0.5, 0.3536, 0.25])?;
    let side_mb = 256;
    let start = Instant::now();
    let multiband: Vec<f32> = (0..side_mb * side_mb)
        .map(|i| {
            tile2.multiband(
                [at(i % side_mb), at(i / side_mb)],
                &bands,
                f32::NEG_INFINITY,
            )
        })
        .collect();
    let multiband_ns = start.elapsed().as_nanos() as f64 / multiband.len() as f64;

    image::write_grey(
        &dir.join("tile2d.png"),
        &plain,
        side2,
        side2,
        3.0 * spectrum::std_dev(&plain),
    )?;
    image::write_grey(
        &dir.join("slice.png"),
        &slice,
        side3,
        side3,
        3.0 * spectrum::std_dev(&slice),
    )?;
    image::write_grey(
        &dir.join("projected.png"),
        &projected,
        side3,
        side3,
        3.0 * spectrum::std_dev(&projected),
    )?;
    image::write_grey(
        &dir.join("multiband.png"),
        &multiband,
        side_mb,
        side_mb,
        3.0,
    )?;

    // The tile's band: N/4 <= |k| < N/2 cycles per tile period (the image spans one period).
    let e2 = spectrum::band_energy(&plain, side2, side2, 64 / 4, 64 / 2);
    let es = spectrum::band_energy(&slice, side3, side3, 32 / 4, 32 / 2);
    let ep = spectrum::band_energy(&projected, side3, side3, 32 / 4, 32 / 2);

    println!("wavelet-noise render: images in {}", dir.display());
    println!();
    println!("| image | size | below band | in band | above band | ns/sample |");
    println!("|---|---|---|---|---|---|");
    let row = |name: &str, side: usize, e: spectrum::BandEnergy, ns: f64| {
        println!(
            "| {name} | {side}x{side} | {:.1}% | {:.1}% | {:.1}% | {ns:.1} |",
            100.0 * e.below,
            100.0 * e.inside,
            100.0 * e.above
        );
    };
    row("2D tile N=64 (tile2d.png)", side2, e2, plain_ns);
    row("3D N=32 slice z=5.3 (slice.png)", side3, es, slice_ns);
    row(
        "3D N=32 projected, n=z (projected.png)",
        side3,
        ep,
        projected_ns,
    );
    println!();
    println!(
        "multiband.png: 5 bands, {multiband_ns:.1} ns/sample, std {:.3} (normalised to 1)",
        spectrum::std_dev(&multiband)
    );
    println!(
        "generation: 2D N=64 {:.2} ms, 3D N=32 {:.2} ms; single-band variance 2D {:.3}, 3D {:.3}, projected {:.3}",
        gen2.as_secs_f64() * 1e3,
        gen3.as_secs_f64() * 1e3,
        tile2.variance(),
        tile3.variance(),
        tile3.projected_variance()
    );
    terrain(&dir)?;
    seamless_texture(&dir)?;
    Ok(())
}

/// `seamless.png`: a 300 x 200 texture of six bands of a 2D tile, N = 16, over their period (16
/// units: 16 cells of the coarsest band), culled at the texel's width, shown 2 x 2 (600 x 400)
/// with ticks in a margin at the seams; prints the mean square step across each seam against
/// the interior steps'.
fn seamless_texture(dir: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 16 * 16], 2005)?;
    let tile = &tile;
    let (w, h) = (300usize, 200usize);
    let bands = Bands::new(-1, [1.0, FRAC_1_SQRT_2, 0.5, 0.3536, 0.25, 0.1768])?;
    let texture = Seamless::multiband(tile, &bands, [0.0, 0.0], [w, h])?;
    let mut values = vec![0.0f32; w * h];
    tile.fill(texture.grid(), &texture.eval(), &mut values)?;

    // Mean square steps from each column (row) to the next; the last one is the seam.
    let steps = |axis: usize| -> Vec<f64> {
        let (n, m) = if axis == 0 { (w, h) } else { (h, w) };
        (0..n)
            .map(|c| {
                let at = |c: usize, r: usize| {
                    if axis == 0 {
                        values[r * w + c % n]
                    } else {
                        values[(c % n) * w + r]
                    }
                };
                (0..m)
                    .map(|r| (f64::from(at(c + 1, r)) - f64::from(at(c, r))).powi(2))
                    .sum::<f64>()
                    / m as f64
            })
            .collect()
    };

    // 2 x 2 copies below and right of an 8-pixel margin whose black ticks mark the seams.
    let margin = 8;
    let range = 3.0 * spectrum::std_dev(&values);
    let (iw, ih) = (margin + 2 * w, margin + 2 * h);
    let mut img = vec![range; iw * ih];
    for y in 0..2 * h {
        for x in 0..2 * w {
            img[(margin + y) * iw + margin + x] = values[(y % h) * w + x % w];
        }
    }
    for t in [margin, margin + w, margin + 2 * w - 1] {
        for y in 0..margin - 2 {
            img[y * iw + t - 1] = -range;
            img[y * iw + t] = -range;
        }
    }
    for t in [margin, margin + h, margin + 2 * h - 1] {
        for x in 0..margin - 2 {
            img[(t - 1) * iw + x] = -range;
            img[t * iw + x] = -range;
        }
    }
    image::write_grey(&dir.join("seamless.png"), &img, iw, ih, range)?;

    println!();
    println!(
        "seamless.png: {w}x{h} texels over the period {} (log2_width {:.3}: bands 0..{} of 6 shown), tiled 2x2; std {:.3}",
        texture.period(),
        texture.log2_width(),
        (0..6).filter(|&b| bands.fade(b, texture.log2_width()) > 0.0).count(),
        spectrum::std_dev(&values)
    );
    for (axis, name) in [(0, "columns"), (1, "rows")] {
        let s = steps(axis);
        let (seam, interior) = s.split_last().expect("a texture has texels");
        let n = interior.len() as f64;
        let mean = interior.iter().sum::<f64>() / n;
        let sd = (interior.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let (lo, hi) = interior
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, u), &v| (l.min(v), u.max(v)));
        println!(
            "  mean square step between {name}: across the seam {seam:.4}, interior mean {mean:.4} (sd {sd:.4}, range {lo:.4}..{hi:.4})"
        );
    }
    Ok(())
}

/// Terrain pixels per panel and the units a pixel spans.
const TERRAIN_WIDTH: usize = 768;
const TERRAIN_HEIGHT: usize = 192;
const TERRAIN_PIXEL: f64 = 4.0;

/// `terrain.png`: six bands of a 2D tile of 32 (exponents -5..0, 1/f weights, culled by the
/// pixel's footprint) as shaded relief over 3072 x 768 units, periodic bands above and
/// aperiodic ones below. The coarsest band repeats every 1024 units: three times across the
/// view. The shading is quantised (8 levels of light, 4 of depth), which keeps the PNG small.
fn terrain(dir: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let tile = Tile::<_, 32, 2>::generate(vec![0.0f32; 32 * 32], 2005)?;
    let periodic = Bands::new(-6, [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125])?;
    let aperiodic = periodic.with_decorrelation(Decorrelation::Aperiodic);
    let log2_width = TERRAIN_PIXEL.log2() as f32;
    let gap = 8;
    let (w, h) = (TERRAIN_WIDTH, 2 * TERRAIN_HEIGHT + gap);
    let mut rgb = vec![255u8; w * h * 3];
    for (panel, bands) in [periodic, aperiodic].iter().enumerate() {
        // One extra row and column for the slopes.
        let (pw, ph) = (TERRAIN_WIDTH + 1, TERRAIN_HEIGHT + 1);
        let start = Instant::now();
        let height: Vec<f32> = (0..pw * ph)
            .map(|i| {
                let p = [
                    (i % pw) as f64 * TERRAIN_PIXEL,
                    (i / pw) as f64 * TERRAIN_PIXEL,
                ];
                tile.multiband(p, bands, log2_width)
            })
            .collect();
        let ns = start.elapsed().as_nanos() as f64 / height.len() as f64;
        for y in 0..TERRAIN_HEIGHT {
            for x in 0..TERRAIN_WIDTH {
                let z = height[y * pw + x];
                let (dx, dy) = (height[y * pw + x + 1] - z, height[(y + 1) * pw + x] - z);
                let rgb_px = relief(z, dx, dy);
                let o = ((panel * (TERRAIN_HEIGHT + gap) + y) * w + x) * 3;
                rgb[o..o + 3].copy_from_slice(&rgb_px);
            }
        }
        println!(
            "terrain.png, {}: {:.1} ns/sample, std {:.3}",
            if panel == 0 {
                "periodic (top)"
            } else {
                "aperiodic (bottom)"
            },
            ns,
            spectrum::std_dev(&height)
        );
    }
    image::write_png(&dir.join("terrain.png"), &rgb, w, h, png::ColorType::Rgb)?;
    Ok(())
}

/// A height (variance 1) and its slopes per pixel as a colour: water, grass, rock and snow by
/// height, lit from the north-west.
fn relief(z: f32, dx: f32, dy: f32) -> [u8; 3] {
    let relief = 24.0;
    let n = [-dx * relief, -dy * relief, 1.0];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let light = [-0.5f32, -0.5, FRAC_1_SQRT_2];
    let shade = ((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len).clamp(0.0, 1.0);
    let (base, lit) = if z < -0.4 {
        let depth = (((-0.4 - z) / 2.0).clamp(0.0, 1.0) * 4.0).round() / 4.0;
        (
            [
                40.0 - 20.0 * depth,
                90.0 - 40.0 * depth,
                160.0 - 50.0 * depth,
            ],
            false,
        )
    } else if z < 0.5 {
        ([70.0, 130.0, 60.0], true)
    } else if z < 1.4 {
        ([130.0, 110.0, 85.0], true)
    } else {
        ([240.0, 240.0, 245.0], true)
    };
    let shade = (shade * 8.0).round() / 8.0;
    let k = if lit { 0.35 + 0.65 * shade } else { 1.0 };
    base.map(|c: f32| (c * k).clamp(0.0, 255.0) as u8)
}
