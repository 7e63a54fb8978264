//! The paper's classic test, rendered: a noise-textured infinite plane receding to the horizon
//! under a perspective camera, and a noise-textured sphere, with each pixel's footprint taken
//! from the camera (ray differentials). Writes five renderings as PNGs and prints, as markdown,
//! their RMS error against the truth (overall, per unit of `log2_width` and per anisotropy class), the
//! band evaluations and render times, the fade-window and anisotropy measurements.
//!
//! 1. truth: full-band noise box-filtered by 16x16 jittered samples per pixel;
//! 2. full band, one sample per pixel;
//! 3. ours: footprint-culled (`Tile::multiband_footprint*`), one sample per pixel;
//! 4. the same culling over white-coefficient tiles (no downsample/upsample step), against the
//!    truth of those tiles;
//! 5. ours with anisotropic footprints: (3) with up to `scene::PROBES` lookups per band
//!    along a pixel's longer axis (`FootprintBands::with_max_anisotropy`).
//!
//! The anisotropy tables are printed for the texture's spectrum (weights halve in energy per
//! octave) and for a second one whose weights fall by 0.8 per octave (more energy in the fine
//! bands), each against its own truth.
//!
//! `cargo run --release --example scene [output-dir] [size] [truth-samples-per-axis] [seed]`
//! (defaults `out/`, 512, 16, 2005; the docs' images are written only for the defaults). `docs/scene-strip.png` gets crops of (2) and (3) side by side,
//! `docs/scene-anisotropic.png` crops of (1), (3) and (5) below the horizon.

#[path = "support/normals.rs"]
mod normals;

use wavelet_noise_testkit::image;
use wavelet_noise_testkit::scene;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use scene::{Anisotropy, Lookup, PixelInfo, Render, Scene, Surface, Textures};
use wavelet_noise::{Bands, FadeWindow, Footprint, FootprintBands, Tile};

/// Grey levels: the noise (unit variance) mapped from `[-RANGE, RANGE]` to black..white.
const RANGE: f32 = 2.5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "out".into()));
    let size: usize = args.next().map_or(Ok(512), |a| a.parse())?;
    let per_axis: usize = args.next().map_or(Ok(16), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(2005), |a| a.parse())?;
    let threads = scene::threads();
    let total = Instant::now();

    let wavelet = Textures::wavelet(seed);
    let white = Textures::white(seed);
    let bands = scene::bands();
    let view = Scene::horizon(size, size);
    let info = scene::pixel_info(&view);

    let start = Instant::now();
    let truth = scene::render_truth(&view, &wavelet, &bands, per_axis, threads);
    let white_truth = scene::render_truth(&view, &white, &bands, per_axis, threads);
    let truth_time = start.elapsed();

    // (2) and (3) timed on this thread with their rows interleaved (a row of (2), the same
    // row of (3), ...), five frames each: whatever else runs on the machine slows both alike,
    // so the ratio of the sums is the ratio of their costs.
    let ours = Lookup::Culled(FadeWindow::default());
    let probed = Lookup::Probed(FadeWindow::default(), scene::PROBES);
    let frames = 5;
    let (mut full_time, mut ours_time, mut probed_time) =
        (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    let (mut full_rows, mut ours_rows, mut probed_rows) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..frames {
        full_rows.clear();
        ours_rows.clear();
        probed_rows.clear();
        for y in 0..size {
            let t = Instant::now();
            full_rows.push(scene::render_row(
                &view,
                &wavelet,
                &bands,
                Lookup::FullBand,
                y,
            ));
            full_time += t.elapsed();
            let t = Instant::now();
            ours_rows.push(scene::render_row(&view, &wavelet, &bands, ours, y));
            ours_time += t.elapsed();
            let t = Instant::now();
            probed_rows.push(scene::render_row(&view, &wavelet, &bands, probed, y));
            probed_time += t.elapsed();
        }
    }
    let (full_time, ours_time, probed_time) =
        (full_time / frames, ours_time / frames, probed_time / frames);
    let full = Render {
        values: full_rows.concat(),
    };
    let culled = Render {
        values: ours_rows.concat(),
    };
    let anisotropic = Render {
        values: probed_rows.concat(),
    };
    let probed_evals = scene::evaluations(&view, &bands, probed);
    let full_evals = scene::evaluations(&view, &bands, Lookup::FullBand);
    let ours_evals = scene::evaluations(&view, &bands, ours);
    let white_culled = scene::render(&view, &white, &bands, ours, threads);
    let white_full = scene::render(&view, &white, &bands, Lookup::FullBand, threads);

    let interior = |i: usize| truth.interior[i];
    let surface_count = info.iter().filter(|p| p.surface.is_some()).count();
    let (e_full, n) = scene::rms(&full.values, &truth.values, interior);
    let (e_ours, _) = scene::rms(&culled.values, &truth.values, interior);
    let (e_probed, _) = scene::rms(&anisotropic.values, &truth.values, interior);
    let (e_white, _) = scene::rms(&white_culled.values, &white_truth.values, interior);
    let (e_white_full, _) = scene::rms(&white_full.values, &white_truth.values, interior);

    println!("## Scene: {size}x{size}, truth {per_axis}x{per_axis} jittered samples per pixel, {threads} threads");
    println!();
    println!(
        "RMS over the {n} interior surface pixels (of {surface_count} surface pixels; edge pixels, whose samples see more than one surface or the sky, are left out). Noise has unit variance."
    );
    println!();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "| rendering | RMS error | vs (2) | band evaluations | time per frame, 1 thread (ms) |"
    );
    println!("|---|---|---|---|---|");
    println!(
        "| (1) truth, wavelet + white ({per_axis}x{per_axis} jittered spp, {threads} threads) | 0 | | | {:.0} (both) |",
        ms(truth_time)
    );
    println!(
        "| (2) full band, 1 spp | {e_full:.4} | 1.00 | {} | {:.1} |",
        full_evals.total(),
        ms(full_time)
    );
    println!(
        "| (3) ours: footprint-culled, 1 spp | {e_ours:.4} | {:.2} | {} ({:.2}x fewer) | {:.1} ({:.2}x faster) |",
        e_ours / e_full,
        ours_evals.total(),
        full_evals.total() as f64 / ours_evals.total() as f64,
        ms(ours_time),
        full_time.as_secs_f64() / ours_time.as_secs_f64()
    );
    println!(
        "| (5) ours, anisotropic: up to {} lookups per band | {e_probed:.4} | {:.2} | {} ({:.2}x (3)) | {:.1} ({:.2}x (3)) |",
        scene::PROBES,
        e_probed / e_full,
        probed_evals.total(),
        probed_evals.total() as f64 / ours_evals.total() as f64,
        ms(probed_time),
        probed_time.as_secs_f64() / ours_time.as_secs_f64()
    );
    println!(
        "| (4) white-coefficient bands, culled, 1 spp (vs its own truth) | {e_white:.4} | {:.2} | {} (as (3)) | |",
        e_white / e_full,
        ours_evals.total()
    );
    println!(
        "| (4') white-coefficient bands, full band, 1 spp (vs its own truth) | {e_white_full:.4} | {:.2} | {} | |",
        e_white_full / e_full,
        full_evals.total()
    );
    println!();
    println!(
        "Band evaluations on the plane {} -> {} ({:.2}x fewer), on the sphere {} -> {} ({:.2}x fewer).",
        full_evals.plane,
        ours_evals.plane,
        full_evals.plane as f64 / ours_evals.plane as f64,
        full_evals.sphere,
        ours_evals.sphere,
        full_evals.sphere as f64 / ours_evals.sphere as f64
    );
    println!(
        "With anisotropic probes (5): on the plane {} ({:.2}x (3)), on the sphere {} ({:.2}x (3)).",
        probed_evals.plane,
        probed_evals.plane as f64 / ours_evals.plane as f64,
        probed_evals.sphere,
        probed_evals.sphere as f64 / ours_evals.sphere as f64
    );
    println!();

    // Per distance band: floor(s) of the pixel centre's footprint.
    let (lo, hi) = (-9, 3);
    println!("### Per distance band (s = log2 of the pixel footprint in noise units)");
    println!();
    println!("| s | pixels | visible bands (of {}) | (2) full | (3) ours | (4) white culled | (4') white full | (3) - (2) | (4) - (4') |", scene::BANDS);
    println!("|---|---|---|---|---|---|---|---|---|");
    let ours_bands = wavelet_noise::FootprintBands::new(bands);
    for bin in lo..=hi {
        let in_bin = |i: usize| interior(i) && scene::distance_bin(info[i].s, lo, hi) == bin;
        let (a, count) = scene::rms(&full.values, &truth.values, in_bin);
        if count == 0 {
            continue;
        }
        let (b, _) = scene::rms(&culled.values, &truth.values, in_bin);
        let (c, _) = scene::rms(&white_culled.values, &white_truth.values, in_bin);
        let (d, _) = scene::rms(&white_full.values, &white_truth.values, in_bin);
        let visible: usize = (0..info.len())
            .filter(|&i| in_bin(i))
            .map(|i| ours_bands.visible(info[i].s).len())
            .sum();
        let label = if bin == lo {
            format!("< {}", lo + 1)
        } else if bin == hi {
            format!(">= {hi}")
        } else {
            format!("{bin}..{}", bin + 1)
        };
        println!(
            "| {label} | {count} | {:.1} | {a:.4} | {b:.4} | {c:.4} | {d:.4} | {:+.4} | {:+.4} |",
            visible as f64 / count as f64,
            b - a,
            c - d
        );
    }
    println!();

    anisotropy_tables(
        &view,
        &bands,
        &info,
        &truth,
        [&culled, &anisotropic],
        [ours_time, probed_time],
        "the scene's texture",
    );
    let flat_bands = scene::bands_with_gain(scene::FLAT_GAIN);
    let flat_truth = scene::render_truth(&view, &wavelet, &flat_bands, per_axis, threads);
    let (flat_culled, flat_probed, flat_times) =
        timed_pair(&view, &wavelet, &flat_bands, [ours, probed], frames);
    anisotropy_tables(
        &view,
        &flat_bands,
        &info,
        &flat_truth,
        [&flat_culled, &flat_probed],
        flat_times,
        "the second texture (weights 0.8 per octave)",
    );

    // Fade windows, with the crate's anisotropy rule.
    println!("### Fade window (j = log2_width + first_band + b; a band fades from 1 at start to 0 at end)");
    println!();
    println!("| window | RMS (3) wavelet | RMS (4) white | band evaluations |");
    println!("|---|---|---|---|");
    let windows = [
        ("paper -1..0", FadeWindow::PAPER),
        (
            "hard cut at 0 (integer culling)",
            FadeWindow::new(0.0, 0.0)?,
        ),
        ("hard cut at -0.5", FadeWindow::new(-0.5, -0.5)?),
        ("-0.5..0.5 (centred)", FadeWindow::CENTRED),
        ("-1..0.5", FadeWindow::new(-1.0, 0.5)?),
        ("-0.75..0.75", FadeWindow::new(-0.75, 0.75)?),
        ("-1..1 (default)", FadeWindow::WIDE),
        ("-0.5..1", FadeWindow::new(-0.5, 1.0)?),
        ("-1.5..1", FadeWindow::new(-1.5, 1.0)?),
        ("-1..1.5", FadeWindow::new(-1.0, 1.5)?),
        ("-1.5..1.5", FadeWindow::new(-1.5, 1.5)?),
        ("-1.5..2", FadeWindow::new(-1.5, 2.0)?),
        ("-2..2", FadeWindow::new(-2.0, 2.0)?),
    ];
    for (name, w) in windows {
        let r = scene::render(&view, &wavelet, &bands, Lookup::Culled(w), threads);
        let rw = scene::render(&view, &white, &bands, Lookup::Culled(w), threads);
        let (e, _) = scene::rms(&r.values, &truth.values, interior);
        let (ew, _) = scene::rms(&rw.values, &white_truth.values, interior);
        let count = scene::evaluations(&view, &bands, Lookup::Culled(w)).total();
        println!("| {name} | {e:.4} | {ew:.4} | {count} |");
    }
    println!();

    println!("### Anisotropic footprint: which width decides s (default window)");
    println!();
    println!("| rule | RMS (3) | RMS (3), pixels with -4 <= s < 0 (where the bands run out) | band evaluations |");
    println!("|---|---|---|---|");
    for (name, rule) in [
        (
            "longer axis (largest singular value; the crate's)",
            Anisotropy::LongerAxis,
        ),
        (
            "longer differential, max(‖dp/dx‖, ‖dp/dy‖)",
            Anisotropy::LongerDifferential,
        ),
        (
            "geometric mean of the axes, sqrt(area)",
            Anisotropy::GeometricMean,
        ),
        ("shorter axis", Anisotropy::ShorterAxis),
    ] {
        let r = scene::render(
            &view,
            &wavelet,
            &bands,
            Lookup::CulledBy(FadeWindow::default(), rule),
            threads,
        );
        let (e, _) = scene::rms(&r.values, &truth.values, interior);
        let (ef, _) = scene::rms(&r.values, &truth.values, |i| {
            interior(i) && (-4.0..0.0).contains(&info[i].s)
        });
        let count =
            scene::evaluations(&view, &bands, Lookup::CulledBy(FadeWindow::default(), rule))
                .total();
        println!("| {name} | {e:.4} | {ef:.4} | {count} |");
    }
    println!();

    let (e_flat_probed, _) = scene::rms(&flat_probed.values, &flat_truth.values, interior);
    probe_rules(
        &view,
        &wavelet,
        [
            (&bands, &truth, e_probed),
            (&flat_bands, &flat_truth, e_flat_probed),
        ],
        &info,
    );

    normals::normals_table(&view, &wavelet, &info, per_axis, threads);

    opt_in_costs(&wavelet, &bands)?;

    let images = [
        ("scene-truth.png", &truth.values),
        ("scene-full-band.png", &full.values),
        ("scene-culled.png", &culled.values),
        ("scene-white-culled.png", &white_culled.values),
        ("scene-anisotropic.png", &anisotropic.values),
    ];
    for (name, values) in images {
        write_image(&dir.join(name), values, &info, size)?;
    }
    let sphere_pixels = info
        .iter()
        .filter(|p| p.surface == Some(Surface::Sphere))
        .count();
    if size == 512 && seed == 2005 {
        write_strip(
            Path::new("docs/scene-strip.png"),
            &[&full.values, &culled.values],
            &info,
            size,
            (64, 228, 256, 160),
        )?;
        write_strip(
            Path::new("docs/scene-anisotropic.png"),
            &[&truth.values, &culled.values, &anisotropic.values],
            &info,
            size,
            (256, 282, 224, 100),
        )?;
    }
    println!(
        "Images: {}/scene-{{truth,full-band,culled,white-culled,anisotropic}}.png{}; sphere pixels {sphere_pixels}; total {:.1} s",
        dir.display(),
        if size == 512 && seed == 2005 { ", docs/scene-strip.png, docs/scene-anisotropic.png" } else { "" },
        total.elapsed().as_secs_f64()
    );
    Ok(())
}

/// (3) and (5) rendered on this thread with their rows interleaved, `frames` times: the
/// renderings and the time per frame of each.
fn timed_pair(
    view: &Scene,
    tex: &Textures,
    bands: &Bands<{ scene::BANDS }>,
    lookups: [Lookup; 2],
    frames: u32,
) -> (Render, Render, [Duration; 2]) {
    let mut times = [Duration::ZERO; 2];
    let mut rows = [Vec::new(), Vec::new()];
    for _ in 0..frames {
        rows.iter_mut().for_each(Vec::clear);
        for y in 0..view.height {
            for k in 0..2 {
                let t = Instant::now();
                rows[k].push(scene::render_row(view, tex, bands, lookups[k], y));
                times[k] += t.elapsed();
            }
        }
    }
    let [a, b] = rows.map(|r| Render { values: r.concat() });
    (a, b, times.map(|t| t / frames))
}

/// A rule for the probes of an anisotropic footprint, emulated through the public per-point
/// call `multiband` (and `multiband_projected` on the sphere) at each probe's point and
/// `log2_width`, one band at a time: every band alike (probes `width` times the shorter axis
/// wide and apart, the former rule), or band by band (culled across at `width` times the
/// shorter axis, probes `spacing` times the band's wavelength apart, no closer than the width
/// across), at most `max` per band.
#[derive(Clone, Copy)]
struct ProbeRule {
    name: &'static str,
    max: u32,
    width: f64,
    /// `None`: every band alike.
    spacing: Option<f64>,
}

/// The lookups of `rule` for a pixel with axes `longer`, `shorter`: for each band `(band,
/// log2_width, count)`; `None` where the rule takes the one isotropic lookup.
fn rule_lookups(
    fb: &FootprintBands<{ scene::BANDS }>,
    longer: f64,
    shorter: f64,
    rule: ProbeRule,
) -> Option<Vec<(usize, f32, u32)>> {
    if rule.max <= 1 || longer <= 2.0 * shorter {
        return None;
    }
    let across = rule.width * shorter;
    let max = f64::from(rule.max);
    let out: Vec<(usize, f32, u32)> = match rule.spacing {
        None => {
            let count = (longer / across).ceil().min(max);
            let s = across.max(longer / count).log2() as f32;
            fb.visible(s).map(|b| (b, s, count as u32)).collect()
        }
        Some(spacing) => fb
            .visible(across.log2() as f32)
            .map(|b| {
                let wavelength = (-f64::from(fb.bands().first_band() + b as i32)).exp2();
                let n = (longer / across.max(spacing * wavelength))
                    .ceil()
                    .clamp(1.0, max);
                let s = if n == 1.0 {
                    longer.log2() as f32
                } else {
                    across.max(longer / n).log2() as f32
                };
                (b, s, n as u32)
            })
            .filter(|&(b, s, _)| fb.fade(b, s) > 0.0)
            .collect(),
    };
    out.iter().any(|l| l.2 > 1).then_some(out)
}

/// The measurement that chose the crate's probe rule: error and band evaluations of several
/// rules on the scene, on both spectra, the crate's among them (its RMS must be that of (5),
/// which confirms the emulation).
fn probe_rules(
    view: &Scene,
    tex: &Textures,
    spectra: [(&Bands<{ scene::BANDS }>, &scene::Truth, f64); 2],
    info: &[PixelInfo],
) {
    let rule = |name, max, width, spacing| ProbeRule {
        name,
        max,
        width,
        spacing,
    };
    let p = scene::PROBES;
    let rules = [
        rule("one lookup (3)", 1, 2.0, None),
        rule(
            "every band alike, probes 2x the shorter axis wide and apart",
            p,
            2.0,
            None,
        ),
        rule(
            "per band: across 1.875x shorter, 1/4 wavelength apart (the crate's)",
            p,
            1.875,
            Some(0.25),
        ),
        rule("per band: across 2x, 1/4 wavelength", p, 2.0, Some(0.25)),
        rule(
            "per band: across 1.75x, 1/4 wavelength",
            p,
            1.75,
            Some(0.25),
        ),
        rule("per band: across 1.5x, 1/4 wavelength", p, 1.5, Some(0.25)),
        rule("per band: across 1x, 1/4 wavelength", p, 1.0, Some(0.25)),
        rule(
            "per band: across 1.875x, 1/2 wavelength",
            p,
            1.875,
            Some(0.5),
        ),
        rule("per band: across 1.875x, 1 wavelength", p, 1.875, Some(1.0)),
        rule(
            "per band: across 1.875x, 1/4 wavelength, at most 64",
            64,
            1.875,
            Some(0.25),
        ),
    ];
    println!("### Anisotropic probes: which rule (lookups along the longer axis, equal weights, at most {p} per band unless said)");
    println!();
    println!("RMS against one lookup (3) on the scene's texture and on the second one (weights 0.8^b), over the image and where the anisotropy is 8 or more; band evaluations against (3) (the same on both).");
    println!();
    println!("| rule | scene: RMS vs (3) | anisotropy >= 8 | second: RMS vs (3) | anisotropy >= 8 | band evaluations vs (3) |");
    println!("|---|---|---|---|---|---|");
    let mut base = [(0.0, 0.0); 2];
    let mut base_evals = 0u64;
    for r in rules {
        let mut row = String::new();
        let mut evaluations = 0u64;
        for (k, (bands, truth, crate_rms)) in spectra.iter().enumerate() {
            let fb = FootprintBands::new(**bands);
            let alone: Vec<(FootprintBands<{ scene::BANDS }>, f64)> = (0..scene::BANDS)
                .map(|b| {
                    let mut w = [0.0f32; scene::BANDS];
                    w[b] = 1.0;
                    let one = Bands::new(bands.first_band(), w).expect("one band");
                    (FootprintBands::new(one), f64::from(bands.unit_weights()[b]))
                })
                .collect();
            let interior = |i: usize| truth.interior[i];
            let thin = |i: usize| interior(i) && info[i].anisotropy >= 8.0;
            let mut out = vec![0.0f32; view.width * view.height];
            evaluations = 0;
            for y in 0..view.height {
                for x in 0..view.width {
                    let Some(hit) = view.hit_pixel(x, y) else {
                        continue;
                    };
                    let (dx, dy) = match (hit.surface, hit.footprint().in_plane(hit.normal)) {
                        (Surface::Plane, _) => match Scene::plane_lookup(&hit).1 {
                            Footprint::Differentials { dx, dy } => (dx.to_vec(), dy.to_vec()),
                            Footprint::Width(_) => continue,
                        },
                        (Surface::Sphere, Footprint::Differentials { dx, dy }) => {
                            (dx.to_vec(), dy.to_vec())
                        }
                        (Surface::Sphere, Footprint::Width(_)) => continue,
                    };
                    let (longer, shorter) = scene::axes(&dx, &dy);
                    let axis = major_axis(&dx, &dy, longer);
                    let value = |q_off: f64, fb: &FootprintBands<{ scene::BANDS }>, s: f32| {
                        f64::from(match hit.surface {
                            Surface::Plane => {
                                let p = Scene::plane_lookup(&hit).0;
                                tex.plane.multiband(
                                    [p[0] + q_off * axis[0], p[1] + q_off * axis[1]],
                                    fb,
                                    s,
                                )
                            }
                            Surface::Sphere => {
                                let p = view.sphere_lookup(&hit).0;
                                let q = [0, 1, 2].map(|a| p[a] + q_off * axis[a]);
                                tex.sphere.multiband_projected(q, hit.normal, fb, s)
                            }
                        })
                    };
                    let v = match rule_lookups(&fb, longer, shorter, r) {
                        // The crate's own lookup, with its own s.
                        None => {
                            let s = view.log2_footprint(&hit);
                            evaluations += fb.visible(s).len() as u64;
                            value(0.0, &fb, s)
                        }
                        Some(lookups) => lookups
                            .iter()
                            .map(|&(b, s, n)| {
                                evaluations += u64::from(n);
                                let (one, factor) = &alone[b];
                                let sum: f64 = (0..n)
                                    .map(|i| {
                                        let t = (f64::from(i) + 0.5) / f64::from(n) - 0.5;
                                        value(t * longer, one, s)
                                    })
                                    .sum();
                                factor * sum / f64::from(n)
                            })
                            .sum(),
                    };
                    out[y * view.width + x] = v as f32;
                }
            }
            let (e, _) = scene::rms(&out, &truth.values, interior);
            let (et, _) = scene::rms(&out, &truth.values, thin);
            if r.max == 1 {
                base[k] = (e, et);
                base_evals = evaluations;
            }
            row.push_str(&format!(" {:.2} | {:.2} |", e / base[k].0, et / base[k].1));
            if r.name.ends_with("(the crate's)") {
                assert!(
                    (e - crate_rms).abs() < 1e-3 * crate_rms,
                    "the emulation is not the crate's rule: {e} vs {crate_rms}"
                );
            }
        }
        println!(
            "| {} |{row} {:.2}x |",
            r.name,
            evaluations as f64 / base_evals as f64
        );
    }
    println!();
}

/// The unit vector of the longer axis of the differentials `dx`, `dy` (`longer` its length):
/// an eigenvector of their Gram matrix, mapped back into `p`'s space.
fn major_axis(dx: &[f32], dy: &[f32], longer: f64) -> Vec<f64> {
    let (a, b, c) = dx
        .iter()
        .zip(dy)
        .fold((0.0, 0.0, 0.0), |(a, b, c), (&x, &y)| {
            let (x, y) = (f64::from(x), f64::from(y));
            (a + x * x, b + y * y, c + x * y)
        });
    let (u, v) = if a >= b {
        (longer * longer - b, c)
    } else {
        (c, longer * longer - a)
    };
    let norm = (u * u + v * v).sqrt();
    let (u, v) = (u / norm, v / norm);
    (0..dx.len())
        .map(|i| (f64::from(dx[i]) * u + f64::from(dy[i]) * v) / longer)
        .collect()
}

/// What each opt-in effect costs per lookup, at a footprint that leaves 4 of the bands
/// visible: the plain 3D lookup, projected (normal given), time-varying (4D tile), curl.
fn opt_in_costs(
    tex: &Textures,
    bands: &Bands<{ scene::BANDS }>,
) -> Result<(), Box<dyn std::error::Error>> {
    let fb = FootprintBands::new(*bands);
    // visible = ceil(1 - s - first_band) = 4 for s in [-6, -5).
    let fp = Footprint::Width((-5.5f32).exp2());
    let visible = fb.visible(fp.log2_width()).len();
    let tile4 = Tile::<_, 16, 4>::generate(vec![0.0f32; 16 * 16 * 16 * 16], 2005)?;
    let points: Vec<[f64; 4]> = (0..20_000)
        .map(|i| {
            let u =
                |k: u64| ((i as u64 * 0x9e37_79b9 + k * 0x85eb_ca6b) % 1_000_003) as f64 / 31.25;
            [u(1), u(2), u(3), u(4)]
        })
        .collect();
    let normal = [0.36f32, 0.48, 0.8];
    let mut sink = 0.0f64;
    // Best of three passes over the points.
    let mut time = |f: &mut dyn FnMut(&[f64; 4]) -> f64| {
        let mut best = Duration::MAX;
        for _ in 0..3 {
            let t = Instant::now();
            sink += points.iter().map(&mut *f).sum::<f64>();
            best = best.min(t.elapsed());
        }
        best.as_secs_f64() * 1e9 / points.len() as f64
    };
    let rows = [
        (
            "plain 3D (`multiband_footprint`, N=32)",
            time(&mut |p| f64::from(tex.sphere.multiband_footprint([p[0], p[1], p[2]], &fp, &fb))),
        ),
        (
            "projected 3D (`multiband_projected`, s in the plane)",
            time(&mut |p| {
                f64::from(tex.sphere.multiband_projected(
                    [p[0], p[1], p[2]],
                    normal,
                    &fb,
                    fp.in_plane(normal).log2_width(),
                ))
            }),
        ),
        (
            "time-varying 4D (`multiband` at (p, t), N=16)",
            time(&mut |p| {
                f64::from(tile4.multiband(
                    {
                        let q = [p[0], p[1], p[2]];
                        [q[0], q[1], q[2], p[3]]
                    },
                    &fb,
                    fp.log2_width(),
                ))
            }),
        ),
        (
            "curl, 3 components (`curl_footprint`)",
            time(&mut |p| f64::from(tex.sphere.curl_footprint([p[0], p[1], p[2]], &fp, &fb)[0])),
        ),
    ];
    println!(
        "### Opt-in effects: cost per lookup ({visible} of {} bands visible, 1 thread)",
        scene::BANDS
    );
    println!();
    println!("| lookup | ns per lookup | ns per visible band |");
    println!("|---|---|---|");
    for (name, ns) in rows {
        println!("| {name} | {ns:.0} | {:.0} |", ns / visible as f64);
    }
    println!();
    std::hint::black_box(sink);
    Ok(())
}

/// The colour of a pixel: the noise in grey (`[-RANGE, RANGE]` to black..white) where the
/// pixel's centre sees a surface, a pale blue where it sees the sky (for the eye only: the sky
/// has no noise, and the errors are measured on surface pixels).
fn colour(value: f32, sky: bool) -> [u8; 3] {
    if sky {
        [176, 200, 228]
    } else {
        let g = ((value / RANGE * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8;
        [g, g, g]
    }
}

/// A rendering as an RGB PNG.
fn write_image(
    path: &Path,
    values: &[f32],
    info: &[PixelInfo],
    size: usize,
) -> std::io::Result<()> {
    let px: Vec<u8> = values
        .iter()
        .zip(info)
        .flat_map(|(&v, p)| colour(v, p.surface.is_none()))
        .collect();
    image::write_png(path, &px, size, size, png::ColorType::Rgb)
}

/// Crops `(x0, y0, w, h)` of renderings side by side with a white gap (of the 512x512
/// images: (2) and (3) around the horizon and the sphere for `docs/scene-strip.png`; (1), (3)
/// and (5) in the rows below the horizon for `docs/scene-anisotropic.png`).
fn write_strip(
    path: &Path,
    images: &[&Vec<f32>],
    info: &[PixelInfo],
    size: usize,
    (x0, y0, w, h): (usize, usize, usize, usize),
) -> std::io::Result<()> {
    let gap = 8;
    let stride = images.len() * (w + gap) - gap;
    let mut px = vec![255u8; 3 * stride * h];
    for (k, img) in images.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                let i = (y0 + y) * size + x0 + x;
                let at = 3 * (y * stride + k * (w + gap) + x);
                px[at..at + 3].copy_from_slice(&colour(img[i], info[i].surface.is_none()));
            }
        }
    }
    image::write_png(path, &px, stride, h, png::ColorType::Rgb)
}

/// The error of (3) (one isotropic lookup) and (5) (anisotropic probes) per distance band
/// and per anisotropy class, with their band evaluations.
fn anisotropy_tables(
    view: &Scene,
    bands: &Bands<{ scene::BANDS }>,
    info: &[PixelInfo],
    truth: &scene::Truth,
    [before, after]: [&Render; 2],
    [before_time, after_time]: [Duration; 2],
    spectrum: &str,
) {
    let ours = Lookup::Culled(FadeWindow::default());
    let probed = Lookup::Probed(FadeWindow::default(), scene::PROBES);
    // Band evaluations per pixel of each rendering (0 for the sky).
    let per_pixel = |lookup: Lookup| -> Vec<u64> {
        (0..view.height)
            .flat_map(|y| (0..view.width).map(move |x| (x, y)))
            .map(|(x, y)| {
                view.hit_pixel(x, y)
                    .map_or(0, |hit| view.bands_evaluated(bands, &hit, lookup) as u64)
            })
            .collect()
    };
    let (evals_before, evals_after) = (per_pixel(ours), per_pixel(probed));
    let interior = |i: usize| truth.interior[i];
    let row = |label: String, mask: &dyn Fn(usize) -> bool| {
        let (a, count) = scene::rms(&before.values, &truth.values, mask);
        if count == 0 {
            return;
        }
        let (b, _) = scene::rms(&after.values, &truth.values, mask);
        let sum = |e: &[u64]| (0..e.len()).filter(|&i| mask(i)).map(|i| e[i]).sum::<u64>();
        let (ea, eb) = (sum(&evals_before), sum(&evals_after));
        let growth = if ea == 0 {
            "(from 0)".to_string()
        } else {
            format!("{:.2}x", eb as f64 / ea as f64)
        };
        println!(
            "| {label} | {count} | {a:.4} | {b:.4} | {:.2} | {:.2} | {:.2} | {growth} |",
            b / a,
            ea as f64 / count as f64,
            eb as f64 / count as f64,
        );
    };
    let header = |what: &str| {
        println!("| {what} | pixels | RMS (3) | RMS (5) | (5) / (3) | band evaluations per pixel, (3) | (5) | (5) / (3) |");
        println!("|---|---|---|---|---|---|---|---|");
    };
    println!("### Anisotropic footprints: {spectrum}");
    println!();
    println!(
        "One lookup (3) against up to {} lookups per band (5), each against the truth of its own texture.",
        scene::PROBES
    );
    println!();
    println!(
        "Anisotropy = the footprint's longer semi-axis over its shorter one. Time per frame, 1 thread, interleaved rows: (3) {:.1} ms, (5) {:.1} ms ({:.2}x).",
        before_time.as_secs_f64() * 1e3,
        after_time.as_secs_f64() * 1e3,
        after_time.as_secs_f64() / before_time.as_secs_f64()
    );
    println!();
    header("anisotropy");
    row("all".into(), &interior);
    for (class, label) in scene::ANISOTROPY_CLASSES.iter().enumerate() {
        row(label.to_string(), &|i| {
            interior(i) && scene::anisotropy_class(info[i].anisotropy) == class
        });
    }
    row(">= 8".into(), &|i| interior(i) && info[i].anisotropy >= 8.0);
    println!();
    let (lo, hi) = (-9, 3);
    header("s (distance)");
    for bin in lo..=hi {
        let label = if bin == lo {
            format!("< {}", lo + 1)
        } else if bin == hi {
            format!(">= {hi}")
        } else {
            format!("{bin}..{}", bin + 1)
        };
        row(label, &|i| {
            interior(i) && scene::distance_bin(info[i].s, lo, hi) == bin
        });
    }
    println!();
}
