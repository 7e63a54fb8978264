//! The scene's bump-mapped surface: the plane's normals from the gradient of a height field of
//! multiband noise, at full band, culled by the footprint and with anisotropic probes, each
//! against a supersampled truth of the shaded normal.
//!
//! Only the plane is bump-mapped: the sphere's pixels compute no gradient, and the value
//! renderings of the other tables none either.

use std::time::{Duration, Instant};

use wavelet_noise::{Bands, FadeWindow, Footprint, FootprintBands};
use wavelet_noise_testkit::scene::{self, PixelInfo, Scene, Surface, Textures};

/// The height field's weights: halving per octave, so that every octave adds the same slope
/// (a band's gradient is its weight times its frequency).
fn bump_bands() -> Bands<{ scene::BANDS }> {
    let mut w = [0.0f32; scene::BANDS];
    for (b, x) in w.iter_mut().enumerate() {
        *x = 0.5f32.powi(b as i32);
    }
    Bands::new(scene::FIRST_BAND, w).expect("finite weights in range")
}

/// How a normal is looked up.
#[derive(Clone, Copy)]
enum Normals {
    FullBand,
    Culled,
    Probed,
}

impl Normals {
    fn bands(self, bands: &Bands<{ scene::BANDS }>) -> FootprintBands<{ scene::BANDS }> {
        match self {
            Normals::FullBand => FootprintBands::with_window(*bands, FadeWindow::PAPER),
            Normals::Culled => FootprintBands::new(*bands),
            Normals::Probed => FootprintBands::new(*bands).with_max_anisotropy(scene::PROBES),
        }
    }
}

/// The unit normal of the height field `amplitude · h` with gradient `g` (in the plane's `x`,
/// `z`): `(-a g0, 1, -a g1)`, normalised.
fn normal(amplitude: f64, g: [f32; 2]) -> [f64; 3] {
    let n = [
        -amplitude * f64::from(g[0]),
        1.0,
        -amplitude * f64::from(g[1]),
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|c| c / len)
}

/// The gradient of the plane's height at a hit, with the footprint `lookup` uses (a zero width
/// for the full band).
fn gradient(
    tex: &Textures,
    fb: &FootprintBands<{ scene::BANDS }>,
    hit: &scene::Hit,
    lookup: Normals,
) -> [f32; 2] {
    let (p, fp) = Scene::plane_lookup(hit);
    let fp = match lookup {
        Normals::FullBand => Footprint::Width(0.0),
        _ => fp,
    };
    tex.plane.multiband_footprint_with_gradient(p, &fp, fb).1
}

/// One row of normals: the bump-mapped plane's pixels (`None` elsewhere, which costs nothing).
fn normal_row(
    view: &Scene,
    tex: &Textures,
    fb: &FootprintBands<{ scene::BANDS }>,
    amplitude: f64,
    lookup: Normals,
    y: usize,
) -> Vec<Option<[f64; 3]>> {
    (0..view.width)
        .map(|x| {
            let hit = view.hit_pixel(x, y)?;
            (hit.surface == Surface::Plane)
                .then(|| normal(amplitude, gradient(tex, fb, &hit, lookup)))
        })
        .collect()
}

/// The supersampled truth: per pixel the mean of the full-band normals at `per_axis²` jittered
/// samples (a stratified grid, as the value truth), normalised; `None` unless every sample saw
/// the plane.
fn truth(
    view: &Scene,
    tex: &Textures,
    bands: &Bands<{ scene::BANDS }>,
    amplitude: f64,
    per_axis: usize,
    threads: usize,
) -> Vec<Option<[f64; 3]>> {
    let fb = Normals::FullBand.bands(bands);
    let rows: Vec<Vec<Option<[f64; 3]>>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|t| {
                let fb = &fb;
                s.spawn(move || {
                    let mut rows = Vec::new();
                    for y in (t..view.height).step_by(threads.max(1)) {
                        let row: Vec<Option<[f64; 3]>> = (0..view.width)
                            .map(|x| {
                                let (cx, cy) = view.corner(x, y);
                                let mut z = (cy as u64 * 1_000_003 + cx as u64)
                                    .wrapping_mul(0x9e37_79b9_7f4a_7c15);
                                let mut unit = || {
                                    z ^= z << 13;
                                    z ^= z >> 7;
                                    z ^= z << 17;
                                    (z >> 11) as f64 / (1u64 << 53) as f64
                                };
                                let mut sum = [0.0f64; 3];
                                for j in 0..per_axis {
                                    for i in 0..per_axis {
                                        let sx = cx + (i as f64 + unit()) / per_axis as f64;
                                        let sy = cy + (j as f64 + unit()) / per_axis as f64;
                                        let hit = view.hit(sx, sy)?;
                                        if hit.surface != Surface::Plane {
                                            return None;
                                        }
                                        let n = normal(
                                            amplitude,
                                            gradient(tex, fb, &hit, Normals::FullBand),
                                        );
                                        (0..3).for_each(|k| sum[k] += n[k]);
                                    }
                                }
                                let len =
                                    (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
                                Some(sum.map(|c| c / len))
                            })
                            .collect();
                        rows.push((y, row));
                    }
                    rows
                })
            })
            .collect();
        let mut all: Vec<(usize, Vec<Option<[f64; 3]>>)> = workers
            .into_iter()
            .flat_map(|w| w.join().expect("no panic"))
            .collect();
        all.sort_by_key(|r| r.0);
        all.into_iter().map(|r| r.1).collect()
    });
    rows.into_iter().flatten().collect()
}

/// The angle between two unit vectors, in degrees.
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
    d.acos().to_degrees()
}

/// The normals table: RMS angle error against the truth over the plane's interior pixels (and
/// its anisotropic and distant parts), band evaluations and time per frame of each lookup.
pub fn normals_table(
    view: &Scene,
    tex: &Textures,
    info: &[PixelInfo],
    per_axis: usize,
    threads: usize,
) {
    let bands = bump_bands();
    // The bump amplitude: a full-band RMS slope of 1/2 (measured at 4096 points of the plane).
    let fb = Normals::FullBand.bands(&bands);
    let mut z = 0x2545_f491_4f6c_dd1du64;
    let mut unit = || {
        z ^= z << 13;
        z ^= z >> 7;
        z ^= z << 17;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    let slope2: f64 = (0..4096)
        .map(|_| {
            let p = [unit() * 64.0, unit() * 64.0];
            let g = tex
                .plane
                .multiband_with_gradient(p, &fb, f32::NEG_INFINITY)
                .1;
            f64::from(g[0]).powi(2) + f64::from(g[1]).powi(2)
        })
        .sum::<f64>()
        / 4096.0;
    let amplitude = 0.5 / slope2.sqrt();

    let start = Instant::now();
    let truth = truth(view, tex, &bands, amplitude, per_axis, threads);
    let truth_time = start.elapsed();

    // Interleaved rows, five frames, as the value renderings are timed; the plane's value
    // lookup (3) alongside, for the price of the gradient.
    let lookups = [Normals::FullBand, Normals::Culled, Normals::Probed];
    let fbs = lookups.map(|l| l.bands(&bands));
    let frames = 5;
    let mut times = [Duration::ZERO; 4];
    let mut images: [Vec<Option<[f64; 3]>>; 3] = Default::default();
    for _ in 0..frames {
        images.iter_mut().for_each(Vec::clear);
        for y in 0..view.height {
            for (k, &l) in lookups.iter().enumerate() {
                let t = Instant::now();
                let row = normal_row(view, tex, &fbs[k], amplitude, l, y);
                times[k] += t.elapsed();
                images[k].extend(row);
            }
            let t = Instant::now();
            let values: f32 = (0..view.width)
                .filter_map(|x| view.hit_pixel(x, y))
                .filter(|h| h.surface == Surface::Plane)
                .map(|h| {
                    let (p, fp) = Scene::plane_lookup(&h);
                    tex.plane.multiband_footprint(p, &fp, &fbs[1])
                })
                .sum();
            times[3] += t.elapsed();
            std::hint::black_box(values);
        }
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3 / f64::from(frames);

    let mut evaluations = [0u64; 3];
    for y in 0..view.height {
        for x in 0..view.width {
            let Some(hit) = view.hit_pixel(x, y) else {
                continue;
            };
            if hit.surface != Surface::Plane {
                continue;
            }
            let (_, fp) = Scene::plane_lookup(&hit);
            for k in 0..3 {
                evaluations[k] += match lookups[k] {
                    Normals::FullBand => scene::BANDS as u64,
                    _ => fbs[k].lookups(&fp).iter().map(|&n| u64::from(n)).sum(),
                };
            }
        }
    }

    let rms = |k: usize, mask: &dyn Fn(usize) -> bool| {
        let (mut sum, mut count) = (0.0f64, 0usize);
        for (i, t) in truth.iter().enumerate() {
            if let (Some(t), Some(n)) = (t, images[k][i]) {
                if mask(i) {
                    sum += angle(*t, n).powi(2);
                    count += 1;
                }
            }
        }
        ((sum / count.max(1) as f64).sqrt(), count)
    };
    let all = |_: usize| true;
    let thin = |i: usize| info[i].anisotropy >= 8.0;
    let (e_full, pixels) = rms(0, &all);

    println!("### Normals: a bump-mapped plane (normals from the gradient of the height field)");
    println!();
    println!(
        "Height: multiband noise of {} octaves whose weights halve per octave (the same slope per octave), scaled to a full-band RMS slope of 1/2; normal = normalise(-a ∂h/∂x, 1, -a ∂h/∂z). Truth: the mean of the full-band normals at {per_axis}x{per_axis} jittered samples per pixel, normalised ({:.0} ms, {threads} threads). RMS angle error over the {pixels} plane pixels whose samples all see the plane; only the plane's pixels compute a gradient (the sphere is not bump-mapped).",
        scene::BANDS,
        ms(truth_time) * f64::from(frames)
    );
    println!();
    println!("| normals | RMS angle error (°) | vs (N2) | anisotropy >= 8 (°) | band evaluations | time per frame, 1 thread (ms) |");
    println!("|---|---|---|---|---|---|");
    let names = [
        "(N2) full band, 1 spp (`multiband_footprint_with_gradient` at width 0)",
        "(N3) footprint-culled, 1 spp",
        &format!("(N5) anisotropic: up to {} probes", scene::PROBES),
    ];
    for k in 0..3 {
        let (e, _) = rms(k, &all);
        let (e_thin, _) = rms(k, &thin);
        println!(
            "| {} | {e:.2} | {:.2} | {e_thin:.2} | {} | {:.1} |",
            names[k],
            e / e_full,
            evaluations[k],
            ms(times[k])
        );
    }
    println!(
        "| value only, footprint-culled (the (3) lookup), plane pixels | | | | {} | {:.1} ((N3) {:.2}x this) |",
        evaluations[1],
        ms(times[3]),
        times[1].as_secs_f64() / times[3].as_secs_f64()
    );
    println!();
    let (lo, hi) = (-9, 3);
    println!("| s (distance) | pixels | (N2) full (°) | (N3) culled (°) | (N5) anisotropic (°) |");
    println!("|---|---|---|---|---|");
    for bin in lo..=hi {
        let in_bin = |i: usize| scene::distance_bin(info[i].s, lo, hi) == bin;
        let (a, count) = rms(0, &in_bin);
        if count == 0 {
            continue;
        }
        let (b, _) = rms(1, &in_bin);
        let (c, _) = rms(2, &in_bin);
        let label = if bin == lo {
            format!("< {}", lo + 1)
        } else if bin == hi {
            format!(">= {hi}")
        } else {
            format!("{bin}..{}", bin + 1)
        };
        println!("| {label} | {count} | {a:.2} | {b:.2} | {c:.2} |");
    }
    println!();
}
