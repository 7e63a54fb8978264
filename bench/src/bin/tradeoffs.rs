//! What accuracy costs in time. For every knob of the crate this measures, in one run, the
//! accuracy of the real output (a DFT of the tile or of an evaluated image, a supersampled
//! reference, a variance estimate) and the time it takes, prints markdown tables, and writes a
//! plot of accuracy against time with the Pareto front of each trade-off marked.
//!
//! `cargo run --release -p wavelet-noise-bench --bin tradeoffs [plot.svg]` (default `docs/tradeoffs.svg`).
//! Timings are the minimum over repeated runs, on whatever machine this runs on; the table
//! header names it.

use wavelet_noise_testkit::rng::Points;
use wavelet_noise_testkit::spectrum;

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use wavelet_noise::filter::{AnalysisFilter, Truncation};
use wavelet_noise::{Bands, Decorrelation, GenerateOptions, Tile};

/// Image samples per unit for the band energy of evaluated noise.
const SAMPLES_PER_UNIT: usize = 4;
/// Points per timed evaluation run.
const TIMED_POINTS: usize = 4096;

/// The best least-squares filters of radius 2 and 4 (not cuts of the infinite filter):
/// `python3 docs/exact_taps.py --constrained 2` (and `4`), rounded to f32.
const LEAST_SQUARES_2: [f32; 4] = [0.061_956_52, 0.549_456_5, 0.549_456_5, 0.061_956_52];
const LEAST_SQUARES_4: [f32; 8] = [
    -0.023_611_69,
    -0.196_068_27,
    0.040_299_49,
    0.635_584_85,
    0.635_584_85,
    0.040_299_49,
    -0.196_068_27,
    -0.023_611_69,
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let svg_path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/tradeoffs.svg"));
    let mut out = String::new();
    if std::env::args().nth(1).as_deref() == Some("--aperiodic") {
        writeln!(out, "Machine: {}", machine())?;
        writeln!(
            out,
            "Command: `cargo run --release -p wavelet-noise-bench --bin tradeoffs -- --aperiodic`"
        )?;
        writeln!(out)?;
        aperiodic(&mut out)?;
        print!("{out}");
        return Ok(());
    }
    writeln!(out, "Machine: {}", machine())?;
    writeln!(
        out,
        "Command: `cargo run --release -p wavelet-noise-bench --bin tradeoffs` (times: minimum of repeated runs)"
    )?;
    writeln!(out)?;

    let mut panels = Vec::new();
    filters(&mut out, &mut panels)?;
    sizes(&mut out)?;
    modes(&mut out, &mut panels)?;
    aliasing(&mut out, &mut panels)?;
    decorrelation(&mut out, &mut panels)?;
    aperiodic(&mut out)?;

    writeln!(
        out,
        "Total run time {:.1} s.",
        started.elapsed().as_secs_f64()
    )?;
    print!("{out}");
    if let Some(dir) = svg_path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&svg_path, plot(&panels))?;
    println!("Plot written to {}", svg_path.display());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Analysis filter

/// Name, filter, 2D tile / image below / image above / 3D tile energy fractions, 2D / 3D
/// generation seconds.
type Measured = (&'static str, AnalysisFilter, f64, f64, f64, f64, f64, f64);

fn filters(out: &mut String, panels: &mut Vec<Panel>) -> Result<(), Box<dyn std::error::Error>> {
    let cut = |r, t| AnalysisFilter::published(r, t);
    let rows: Vec<(&str, AnalysisFilter)> = vec![
        ("published r16 (default)", AnalysisFilter::PUBLISHED),
        ("r2 drop", cut(2, Truncation::Drop)?),
        ("r2 rescale", cut(2, Truncation::Rescale)?),
        ("r2 fold", cut(2, Truncation::FoldIntoEnds)?),
        (
            "r2 least-squares",
            AnalysisFilter::from_taps(&LEAST_SQUARES_2)?,
        ),
        ("r4 drop", cut(4, Truncation::Drop)?),
        ("r4 rescale", cut(4, Truncation::Rescale)?),
        ("r4 fold", cut(4, Truncation::FoldIntoEnds)?),
        (
            "r4 least-squares",
            AnalysisFilter::from_taps(&LEAST_SQUARES_4)?,
        ),
        ("r8 drop", cut(8, Truncation::Drop)?),
        ("r8 rescale", cut(8, Truncation::Rescale)?),
        (
            "exact r12 rescale",
            AnalysisFilter::exact(12, Truncation::Rescale)?,
        ),
        ("exact r32", AnalysisFilter::exact(32, Truncation::Drop)?),
    ];
    writeln!(out, "### Analysis filter (tile generation)")?;
    writeln!(out)?;
    writeln!(
        out,
        "Energy below the band: the fraction of a tile's DFT energy with every |k_i| < N/4 \
         (2D: mean of 4 tiles; 3D: of 2), and of an image of the 2D tile at {SAMPLES_PER_UNIT} \
         samples per unit over one period (mean of 2; above = some |k_i| >= N/2). White noise \
         has 25% (2D) and 12.5% (3D) below. Generation: coefficients and plain variance (3D \
         without the projected variance, see the next table); filters with the same \
         number of taps do the same work, so their times are pooled (the fastest run of any)."
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| filter | taps | Σ taps | tile below, 2D N=64 | image below / above, 2D | tile below, 3D N=32 | generate 2D N=64 | generate 3D N=32 |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|")?;
    let mut measured: Vec<Measured> = Vec::new();
    for (name, filter) in rows {
        let options = GenerateOptions::new()
            .with_filter(filter)
            .with_projected_variance(false);
        let mut below2 = 0.0;
        let (mut image_below, mut image_above) = (0.0, 0.0);
        for seed in 0..4 {
            let tile = Tile::<_, 64, 2>::generate_with(vec![0.0f32; 64 * 64], seed, &options)?;
            below2 += spectrum::energy_below_band(tile.coefficients(), 64, 2) / 4.0;
            if seed < 2 {
                let e = period_image_energy(&tile);
                image_below += e.below / 2.0;
                image_above += e.above / 2.0;
            }
        }
        let mut below3 = 0.0;
        for seed in 0..2 {
            let tile = Tile::<_, 32, 3>::generate_with(vec![0.0f32; 32768], seed, &options)?;
            below3 += spectrum::energy_below_band(tile.coefficients(), 32, 3) / 2.0;
        }
        let mut buffer2 = vec![0.0f32; 64 * 64];
        let gen2 = min_seconds(15, || {
            Tile::<_, 64, 2>::generate_with(&mut buffer2[..], 9, &options).map(|t| t.variance())
        });
        let mut buffer3 = vec![0.0f32; 32768];
        let gen3 = min_seconds(5, || {
            Tile::<_, 32, 3>::generate_with(&mut buffer3[..], 9, &options).map(|t| t.variance())
        });
        measured.push((
            name,
            filter,
            below2,
            image_below,
            image_above,
            below3,
            gen2,
            gen3,
        ));
    }
    // Filters with the same number of taps do the same work: pool their times (the fastest).
    let pooled = |len: usize, pick: fn(&Measured) -> f64| {
        measured
            .iter()
            .filter(|m| m.1.taps().len() == len)
            .map(pick)
            .fold(f64::INFINITY, f64::min)
    };
    let mut points = Vec::new();
    for m in &measured {
        let (name, filter, below2, image_below, image_above, below3, _, _) = *m;
        let len = filter.taps().len();
        let (gen2, gen3) = (pooled(len, |m| m.6), pooled(len, |m| m.7));
        let sum: f64 = filter.taps().iter().map(|&a| f64::from(a)).sum();
        writeln!(
            out,
            "| {name} | {len} | {sum:.4} | {} | {} / {} | {} | {:.3} ms | {:.2} ms |",
            pct(below2),
            pct(image_below),
            pct(image_above),
            pct(below3),
            gen2 * 1e3,
            gen3 * 1e3
        )?;
        points.push(Point::new(name, gen2 * 1e3, 100.0 * below2));
    }
    writeln!(out)?;
    panels.push(Panel {
        title: "Tile generation, 2D N=64: analysis filter".into(),
        x_label: "generation time (ms)".into(),
        y_label: "tile energy below band (%)".into(),
        y_from_zero: true,
        points,
        floor: None,
    });
    Ok(())
}

/// Band energy of an image of a 2D tile over one period at `SAMPLES_PER_UNIT`.
fn period_image_energy<const N: usize>(tile: &Tile<Vec<f32>, N, 2>) -> spectrum::BandEnergy {
    let side = N * SAMPLES_PER_UNIT;
    let img = image(side, |x, y| tile.sample([x, y]));
    spectrum::band_energy(&img, side, side, N / 4, N / 2)
}

/// A `side × side` image at `SAMPLES_PER_UNIT`, pixel centres at `(i + 1/2) / spu`.
fn image(side: usize, f: impl Fn(f64, f64) -> f32) -> Vec<f32> {
    let at = |i: usize| (i as f64 + 0.5) / SAMPLES_PER_UNIT as f64;
    (0..side * side)
        .map(|i| f(at(i % side), at(i / side)))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Tile size and dimension

fn sizes(out: &mut String) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "### Tile size N and dimension D (published filter)")?;
    writeln!(out)?;
    writeln!(
        out,
        "The noise repeats every N units. Multiband: 4 bands (exponents -2..1, weights 1, 1/2, \
         1/4, 1/8), variance of the normalised output at 40000 random points (1 is exact). \
         Sampling: plain f64 points, random in [0, 1000)^D or along a row at 1/16 spacing. \
         Generation: default options; in 3D, in parentheses, without the projected variance \
         (`with_projected_variance(false)`: the tile's autocorrelation over at most a 32^3 box)."
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| D | N | memory | tile below band | single-band variance | multiband variance | generate | ns/sample random | ns/sample row |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|---|")?;
    size_row::<16, 2>(out)?;
    size_row::<32, 2>(out)?;
    size_row::<64, 2>(out)?;
    size_row::<128, 2>(out)?;
    size_row::<16, 3>(out)?;
    size_row::<32, 3>(out)?;
    size_row::<64, 3>(out)?;
    size_row::<128, 3>(out)?;
    writeln!(out)?;
    Ok(())
}

fn size_row<const N: usize, const D: usize>(
    out: &mut String,
) -> Result<(), Box<dyn std::error::Error>> {
    let len = N.pow(D as u32);
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; len], 1)?;
    let below = spectrum::energy_below_band(tile.coefficients(), N, D);
    let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125])?;
    let var = variance(&random_points::<D>(40_000, 16.0 * N as f64, 5), |p| {
        tile.multiband(p, &bands, f32::NEG_INFINITY)
    });
    let reps = if len >= 1 << 20 { 2 } else { 5 };
    let mut buffer = vec![0.0f32; len];
    let generate = min_seconds(reps, || {
        Tile::<_, N, D>::generate(&mut buffer[..], 2).map(|t| t.variance())
    });
    let without = GenerateOptions::new().with_projected_variance(false);
    let generate_cell = if D == 3 {
        let bare = min_seconds(reps, || {
            Tile::<_, N, D>::generate_with(&mut buffer[..], 2, &without).map(|t| t.variance())
        });
        format!("{} ({})", ms(generate), ms(bare))
    } else {
        ms(generate)
    };
    let random = ns_per_sample(&random_points::<D>(TIMED_POINTS, 1000.0, 3), |p| {
        tile.sample(p)
    });
    let row = ns_per_sample(&row_points::<D>(), |p| tile.sample(p));
    writeln!(
        out,
        "| {D} | {N} | {} KiB | {} | {:.4} | {var:.4} | {generate_cell} | {random:.1} | {row:.1} |",
        len * 4 / 1024,
        pct(below),
        tile.variance()
    )?;
    Ok(())
}

fn ms(seconds: f64) -> String {
    if seconds < 0.01 {
        format!("{:.3} ms", seconds * 1e3)
    } else {
        format!("{:.1} ms", seconds * 1e3)
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation modes

fn modes(out: &mut String, panels: &mut Vec<Panel>) -> Result<(), Box<dyn std::error::Error>> {
    let t2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 1)?;
    let t3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 1)?;
    let std3 = f64::from(t3.variance()).sqrt();
    let random3 = random_points::<3>(TIMED_POINTS, 1000.0, 7);
    let row3 = row_points::<3>();

    // Precision of far points: the value at O + q against the value at q (exact, by
    // periodicity: O is a multiple of N), as a fraction of the noise's standard deviation.
    let near = random_points::<3>(20_000, 32.0, 11);
    let far_error = |offset: f64, single: bool| -> f64 {
        let sq: f64 = near
            .iter()
            .map(|&q| {
                let p = q.map(|x| x + offset);
                let v = if single {
                    t3.sample(p.map(|x| x as f32))
                } else {
                    t3.sample(p)
                };
                (f64::from(v) - f64::from(t3.sample(q))).powi(2)
            })
            .sum();
        (sq / near.len() as f64).sqrt() / std3
    };
    // Central differences against the analytic gradient.
    let h = 1e-3;
    let (mut err_sq, mut grad_sq) = (0.0, 0.0);
    for &p in &near {
        let (_, g) = t3.sample_with_gradient(p);
        let fd = central_differences(&t3, p, h);
        for axis in 0..3 {
            err_sq += f64::from(fd[axis] - g[axis]).powi(2);
            grad_sq += f64::from(g[axis]).powi(2);
        }
    }
    let fd_error = (err_sq / grad_sq).sqrt();

    // 2D views: a 2D tile, a slice of the 3D tile, the projected 3D noise on the same plane.
    let e2 = period_image_energy(&t2);
    let side3 = 32 * SAMPLES_PER_UNIT;
    let z = 5.3;
    let slice = image(side3, |x, y| t3.sample([x, y, z]));
    let projected = image(side3, |x, y| {
        t3.sample_projected([x, y, z], [0.0, 0.0, 1.0])
    });
    let es = spectrum::band_energy(&slice, side3, side3, 8, 16);
    let ep = spectrum::band_energy(&projected, side3, side3, 8, 16);
    let normal = [0.0f32, 0.0, 1.0];

    let random2 = random_points::<2>(TIMED_POINTS, 1000.0, 7);
    let row2 = row_points::<2>();
    let random3_f32: Vec<[f32; 3]> = random3.iter().map(|p| p.map(|x| x as f32)).collect();
    let row3_f32: Vec<[f32; 3]> = row3.iter().map(|p| p.map(|x| x as f32)).collect();
    let precision = |single| {
        format!(
            "RMS error at 10^4: {:.1e}, at 2^20: {:.1e}",
            far_error(10_016.0, single),
            far_error(1_048_576.0, single)
        )
    };
    let gradient = |p: [f64; 3]| {
        let (v, g) = t3.sample_with_gradient(p);
        v + g[0] + g[1] + g[2]
    };
    let differences = |p: [f64; 3]| {
        let g = central_differences(&t3, p, h);
        g[0] + g[1] + g[2]
    };
    let projected_z = |p: [f64; 3]| t3.sample_projected(p, normal);
    let energy =
        |e: spectrum::BandEnergy| format!("image below {} / above {}", pct(e.below), pct(e.above));
    let rows: Vec<(String, String, f64, f64)> = vec![
        (
            "sample, f64 points".into(),
            precision(false),
            ns_per_sample(&random3, |p| t3.sample(p)),
            ns_per_sample(&row3, |p| t3.sample(p)),
        ),
        (
            "sample, f32 points".into(),
            precision(true),
            ns_per_sample(&random3_f32, |p| t3.sample(p)),
            ns_per_sample(&row3_f32, |p| t3.sample(p)),
        ),
        (
            "sample_with_gradient (analytic)".into(),
            "exact derivative of the spline".into(),
            ns_per_sample(&random3, gradient),
            ns_per_sample(&row3, gradient),
        ),
        (
            format!("gradient by central differences, h = {h}"),
            format!("relative RMS error {fd_error:.1e}"),
            ns_per_sample(&random3, differences),
            ns_per_sample(&row3, differences),
        ),
        (
            "2D tile N=64, plain".into(),
            energy(e2),
            ns_per_sample(&random2, |p| t2.sample(p)),
            ns_per_sample(&row2, |p| t2.sample(p)),
        ),
        (
            "3D N=32, slice z = 5.3".into(),
            energy(es),
            ns_per_sample(&random3, |p| t3.sample(p)),
            ns_per_sample(&row3, |p| t3.sample(p)),
        ),
        (
            "3D N=32, projected, normal z".into(),
            energy(ep),
            ns_per_sample(&random3, projected_z),
            ns_per_sample(&row3, projected_z),
        ),
    ];
    writeln!(out, "### Evaluation mode (3D N=32 unless named)")?;
    writeln!(out)?;
    writeln!(
        out,
        "Precision: RMS of value(O + q) - value(q) over 20000 points q (exact by periodicity), \
         in units of the noise's standard deviation, for offsets O near 10^4 and 2^20. Images: \
         one period at {SAMPLES_PER_UNIT} samples per unit, band N/4 <= |k| < N/2 cycles per \
         period."
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| mode | accuracy | ns/sample random | ns/sample row |"
    )?;
    writeln!(out, "|---|---|---|---|")?;
    for (name, accuracy, random, row) in &rows {
        writeln!(out, "| {name} | {accuracy} | {random:.1} | {row:.1} |")?;
    }
    writeln!(out)?;
    panels.push(Panel {
        title: "2D views: image energy below the band".into(),
        x_label: "ns/sample (random points)".into(),
        y_label: "image energy below band (%)".into(),
        y_from_zero: true,
        points: vec![
            Point::new("2D tile", rows[4].2, 100.0 * e2.below),
            Point::new("3D slice", rows[5].2, 100.0 * es.below),
            Point::new("3D projected", rows[6].2, 100.0 * ep.below),
        ],
        floor: None,
    });
    Ok(())
}

fn central_differences(tile: &Tile<Vec<f32>, 32, 3>, p: [f64; 3], h: f64) -> [f32; 3] {
    let mut g = [0.0f32; 3];
    for (axis, out) in g.iter_mut().enumerate() {
        let (mut a, mut b) = (p, p);
        a[axis] += h;
        b[axis] -= h;
        *out = ((f64::from(tile.sample(a)) - f64::from(tile.sample(b))) / (2.0 * h)) as f32;
    }
    g
}

// ---------------------------------------------------------------------------------------------
// Bands, culling and aliasing

/// Pixels per side of the aliasing images.
const PIXELS: usize = 128;
/// Supersamples per pixel side of the reference.
const SUPER: usize = 8;

fn aliasing(out: &mut String, panels: &mut Vec<Panel>) -> Result<(), Box<dyn std::error::Error>> {
    let tile = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 1)?;
    let weights: [f32; 8] = std::array::from_fn(|b| (-(b as f32) / 2.0).exp2());
    writeln!(
        out,
        "### Bands and culling: aliasing at a pixel footprint of 2^log2_width units"
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "2D N=64 tile; bands with exponents -4.. (first band -5), weights 2^(-b/2). A \
         {PIXELS}x{PIXELS} image with pixel spacing 2^log2_width, one sample per pixel, against the \
         reference: all 8 bands averaged over {SUPER}x{SUPER} supersamples per pixel (a box \
         filter). RMS error in units of the noise's standard deviation (1). Culled: \
         `multiband(p, bands, log2_width)` (bands fade out as they would alias); unculled: log2_width = -inf."
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| s | reference RMS | bands | RMS error, all bands | RMS error, culled | ns/pixel, all | ns/pixel, culled |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|")?;
    for s in [-1.0f32, 0.0, 1.0] {
        let spacing = f64::from(s).exp2();
        let origin = [17.3, -41.9];
        let all = Bands::new(-5, weights)?;
        let reference: Vec<f64> = (0..PIXELS * PIXELS)
            .map(|i| {
                let (px, py) = ((i % PIXELS) as f64, (i / PIXELS) as f64);
                let mut sum = 0.0;
                for a in 0..SUPER * SUPER {
                    let fx = ((a % SUPER) as f64 + 0.5) / SUPER as f64;
                    let fy = ((a / SUPER) as f64 + 0.5) / SUPER as f64;
                    let p = [
                        origin[0] + (px + fx) * spacing,
                        origin[1] + (py + fy) * spacing,
                    ];
                    sum += f64::from(tile.multiband(p, &all, f32::NEG_INFINITY));
                }
                sum / (SUPER * SUPER) as f64
            })
            .collect();
        let reference_rms =
            (reference.iter().map(|v| v * v).sum::<f64>() / reference.len() as f64).sqrt();
        let pixels: Vec<[f64; 2]> = (0..PIXELS * PIXELS)
            .map(|i| {
                [
                    origin[0] + ((i % PIXELS) as f64 + 0.5) * spacing,
                    origin[1] + ((i / PIXELS) as f64 + 0.5) * spacing,
                ]
            })
            .collect();
        let mut points = Vec::new();
        // RMS error against the reference and ns/pixel of the first k bands.
        let case = |k: usize, culled: bool| -> (f64, f64) {
            // The first k bands of the full sum: `Bands::new` normalises the k weights to
            // unit length, so scale back to their share of all eight.
            let mut w = weights;
            for x in w.iter_mut().skip(k) {
                *x = 0.0;
            }
            let bands = Bands::new(-5, w).expect("finite weights");
            let share = |ws: &[f32]| ws.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>();
            let scale = (share(&weights[..k]) / share(&weights)).sqrt() as f32;
            let footprint = if culled { s } else { f32::NEG_INFINITY };
            let render = |p: [f64; 2]| scale * tile.multiband(p, &bands, footprint);
            let err = (pixels
                .iter()
                .zip(&reference)
                .map(|(&p, &r)| (f64::from(render(p)) - r).powi(2))
                .sum::<f64>()
                / reference.len() as f64)
                .sqrt();
            (err, ns_per_sample(&pixels[..TIMED_POINTS], render))
        };
        for k in [1usize, 2, 4, 6, 8] {
            let (err_all, ns_all) = case(k, false);
            let (err_culled, ns_culled) = case(k, true);
            writeln!(
                out,
                "| {s} | {reference_rms:.3} | {k} | {err_all:.4} | {err_culled:.4} | {ns_all:.1} | {ns_culled:.1} |"
            )?;
            if s == 0.0 {
                points.push(Point::new(&format!("{k} all"), ns_all, err_all));
                points.push(Point::new(&format!("{k} culled"), ns_culled, err_culled));
            }
        }
        if s == 0.0 {
            panels.push(Panel {
                title: "Multiband at footprint s = 0: bands and culling".into(),
                x_label: "ns/pixel".into(),
                y_label: "RMS error vs 8x8 box reference".into(),
                y_from_zero: true,
                points,
                floor: None,
            });
        }
    }
    writeln!(out)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Decorrelation

fn decorrelation(
    out: &mut String,
    panels: &mut Vec<Panel>,
) -> Result<(), Box<dyn std::error::Error>> {
    let t2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 3)?;
    let t3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 3)?;
    let floor2 = contrast_floor(16, 20_000);
    writeln!(out, "### Band decorrelation: variance over the cell")?;
    writeln!(out)?;
    writeln!(
        out,
        "K equal-weight bands with exponents -K+1..0 (the finest band is the tile itself). \
         Variance after normalisation: 40000 random points (1 is exact). Cell contrast: the \
         variance at the points k + f, k random integer points, for each sub-cell offset f in \
         {{0, 1/4, 1/2, 3/4}}^D (20000 points per offset in 2D, 10000 in 3D); max/min over f. \
         The estimator alone gives {:.3} (2D) and {:.3} (3D) for noise whose variance is the \
         same everywhere.",
        floor2,
        contrast_floor(64, 10_000)
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| D | bands | variance, offsets | variance, rotations | contrast, offsets | contrast, rotations | ns/sample, offsets | ns/sample, rotations |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|")?;
    let mut points = Vec::new();
    decorrelation_rows::<1>(out, &t2, &t3, &mut points)?;
    decorrelation_rows::<2>(out, &t2, &t3, &mut points)?;
    decorrelation_rows::<4>(out, &t2, &t3, &mut points)?;
    decorrelation_rows::<8>(out, &t2, &t3, &mut points)?;
    writeln!(out)?;
    panels.push(Panel {
        title: "Decorrelation, 2D N=64: cell variance contrast".into(),
        x_label: "ns/sample (random points)".into(),
        y_label: "variance max/min over the cell".into(),
        y_from_zero: false,
        points,
        floor: Some((floor2, "estimator floor (uniform variance)".into())),
    });
    Ok(())
}

fn decorrelation_rows<const K: usize>(
    out: &mut String,
    t2: &Tile<Vec<f32>, 64, 2>,
    t3: &Tile<Vec<f32>, 32, 3>,
    points: &mut Vec<Point>,
) -> Result<(), Box<dyn std::error::Error>> {
    let offsets = Bands::new(-(K as i32), [1.0f32; K])?;
    let rotations = offsets.with_decorrelation(Decorrelation::Rotations);
    let all = f32::NEG_INFINITY;
    // (variance, contrast, ns/sample) of each decorrelation, in 2D and 3D.
    let mut two = Vec::new();
    let mut three = Vec::new();
    for bands in [offsets, rotations] {
        let extent2 = 64.0 * (1 << K) as f64;
        two.push((
            variance(&random_points::<2>(40_000, extent2, 1), |p| {
                t2.multiband(p, &bands, all)
            }),
            cell_contrast::<2>(20_000, |p| t2.multiband(p, &bands, all)),
            ns_per_sample(&random_points::<2>(TIMED_POINTS, 1000.0, 2), |p| {
                t2.multiband(p, &bands, all)
            }),
        ));
        let extent3 = 32.0 * (1 << K) as f64;
        three.push((
            variance(&random_points::<3>(40_000, extent3, 1), |p| {
                t3.multiband(p, &bands, all)
            }),
            cell_contrast::<3>(10_000, |p| t3.multiband(p, &bands, all)),
            ns_per_sample(&random_points::<3>(TIMED_POINTS, 1000.0, 2), |p| {
                t3.multiband(p, &bands, all)
            }),
        ));
    }
    for (d, r) in [(2, &two), (3, &three)] {
        writeln!(
            out,
            "| {d} | {K} | {:.4} | {:.4} | {:.3} | {:.3} | {:.1} | {:.1} |",
            r[0].0, r[1].0, r[0].1, r[1].1, r[0].2, r[1].2
        )?;
    }
    points.push(Point::new(&format!("{K} offsets"), two[0].2, two[0].1));
    points.push(Point::new(&format!("{K} rotations"), two[1].2, two[1].1));
    Ok(())
}

/// Max/min over sub-cell offsets `f` in `{0, 1/4, 1/2, 3/4}^D` of the variance of `noise` at
/// `k + f`, `k` random integer points in `[0, 2^20)^D`.
fn cell_contrast<const D: usize>(count: usize, noise: impl Fn([f64; D]) -> f32) -> f64 {
    let offsets = 4usize.pow(D as u32);
    let variances: Vec<f64> = (0..offsets)
        .map(|o| {
            let f: [f64; D] = std::array::from_fn(|axis| ((o >> (2 * axis)) & 3) as f64 / 4.0);
            let mut rng = Points(0x9e37_79b9 ^ (o as u64 + 1) << 20);
            let values: Vec<f64> = (0..count)
                .map(|_| {
                    let p: [f64; D] =
                        std::array::from_fn(|axis| (rng.unit() * 1048576.0).floor() + f[axis]);
                    f64::from(noise(p))
                })
                .collect();
            moments(&values).1
        })
        .collect();
    let max = variances.iter().cloned().fold(f64::MIN, f64::max);
    let min = variances.iter().cloned().fold(f64::MAX, f64::min);
    max / min
}

/// The same estimator on independent standard normal values: what `cell_contrast` reports for
/// noise whose variance is the same everywhere (median of 5 runs).
fn contrast_floor(offsets: usize, count: usize) -> f64 {
    let mut runs: Vec<f64> = (0..5)
        .map(|run| {
            let mut rng = Points(0x5151 + run);
            let variances: Vec<f64> = (0..offsets)
                .map(|_| {
                    let values: Vec<f64> = (0..count).map(|_| normal(&mut rng)).collect();
                    moments(&values).1
                })
                .collect();
            let max = variances.iter().cloned().fold(f64::MIN, f64::max);
            let min = variances.iter().cloned().fold(f64::MAX, f64::min);
            max / min
        })
        .collect();
    runs.sort_by(|a, b| a.total_cmp(b));
    runs[2]
}

// ---------------------------------------------------------------------------------------------
// Aperiodic bands

/// The cost of `Decorrelation::Aperiodic` against the periodic offsets, one band and four, in
/// 1D to 4D (random points, ns per sample), and its worst lag correlation over a wider sample
/// than the test's.
fn aperiodic(out: &mut String) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "### Aperiodic bands: cost")?;
    writeln!(out)?;
    writeln!(
        out,
        "`Decorrelation::Aperiodic` against `Decorrelation::Offsets`: ns per sample at \
         {TIMED_POINTS} random points in [0, 1000)^D (f64 points), one band (exponent 0) and \
         four equal bands (exponents -3..0); the ratio is the cost per band relative to the \
         periodic lookup. Worst |correlation| between the noise at p and at p + k N e (one band; \
         k in 1, 2, 3, 5, 8, 1024, 65537, 2^20; e the axes and the diagonal; 2^16 (1D) to 2^12 (4D) \
         random points in [0, 4096 N)^D)."
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "| D | N | bands | ns/sample, offsets | ns/sample, aperiodic | ratio | worst lag correlation |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|")?;
    aperiodic_rows::<64, 1>(out, 1 << 16)?;
    aperiodic_rows::<64, 2>(out, 1 << 15)?;
    aperiodic_rows::<32, 3>(out, 1 << 14)?;
    aperiodic_rows::<16, 4>(out, 1 << 12)?;
    writeln!(out)?;
    Ok(())
}

fn aperiodic_rows<const N: usize, const D: usize>(
    out: &mut String,
    correlation_points: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], 5)?;
    let all = f32::NEG_INFINITY;
    let points = random_points::<D>(TIMED_POINTS, 1000.0, 3);
    let one = Bands::new(-1, [1.0f32])?;
    let four = Bands::new(-4, [1.0f32; 4])?;
    let ap1 = one.with_decorrelation(Decorrelation::Aperiodic);
    let ap4 = four.with_decorrelation(Decorrelation::Aperiodic);
    let (o1, a1) = (
        ns_per_sample(&points, |p| tile.multiband(p, &one, all)),
        ns_per_sample(&points, |p| tile.multiband(p, &ap1, all)),
    );
    let (o4, a4) = (
        ns_per_sample(&points, |p| tile.multiband(p, &four, all)),
        ns_per_sample(&points, |p| tile.multiband(p, &ap4, all)),
    );
    let corr = worst_lag_correlation::<N, D>(correlation_points, |p| tile.multiband(p, &ap1, all));
    writeln!(
        out,
        "| {D} | {N} | 1 | {o1:.1} | {a1:.1} | {:.2} | {corr:.4} |",
        a1 / o1
    )?;
    writeln!(
        out,
        "| {D} | {N} | 4 | {o4:.1} | {a4:.1} | {:.2} | |",
        a4 / o4
    )?;
    Ok(())
}

fn worst_lag_correlation<const N: usize, const D: usize>(
    count: usize,
    noise: impl Fn([f64; D]) -> f32,
) -> f64 {
    let period = N as f64;
    let points = random_points::<D>(count, 4096.0 * period, 7);
    let here: Vec<f64> = points.iter().map(|&p| f64::from(noise(p))).collect();
    let mut worst = 0.0f64;
    for direction in 0..=D {
        for k in [1.0, 2.0, 3.0, 5.0, 8.0, 1024.0, 65_537.0, 1_048_576.0] {
            let there: Vec<f64> = points
                .iter()
                .map(|p| {
                    let mut q = *p;
                    for (axis, x) in q.iter_mut().enumerate() {
                        if direction == D || direction == axis {
                            *x += k * period;
                        }
                    }
                    f64::from(noise(q))
                })
                .collect();
            let (ma, va) = moments(&here);
            let (mb, vb) = moments(&there);
            let cov = here
                .iter()
                .zip(&there)
                .map(|(a, b)| (a - ma) * (b - mb))
                .sum::<f64>()
                / here.len() as f64;
            worst = worst.max((cov / (va * vb).sqrt()).abs());
        }
    }
    worst
}

// ---------------------------------------------------------------------------------------------
// Measurement helpers

/// The shortest of `reps` runs of `f`, in seconds.
fn min_seconds<R>(reps: usize, mut f: impl FnMut() -> R) -> f64 {
    (0..reps)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Nanoseconds per evaluation of `f` over `points` (minimum of 7 passes).
fn ns_per_sample<P: Copy>(points: &[P], f: impl Fn(P) -> f32) -> f64 {
    let seconds = min_seconds(7, || points.iter().map(|&p| f(black_box(p))).sum::<f32>());
    seconds * 1e9 / points.len() as f64
}

fn moments(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    (mean, var)
}

fn variance<const D: usize>(points: &[[f64; D]], f: impl Fn([f64; D]) -> f32) -> f64 {
    let values: Vec<f64> = points.iter().map(|&p| f64::from(f(p))).collect();
    moments(&values).1
}

/// A normal value from the test generator, by Box–Muller.
fn normal(rng: &mut Points) -> f64 {
    let u = 1.0 - rng.unit();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.unit()).cos()
}

fn random_points<const D: usize>(count: usize, extent: f64, seed: u64) -> Vec<[f64; D]> {
    let mut rng = Points(0x2545_f491_4f6c_dd1d ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    (0..count)
        .map(|_| std::array::from_fn(|_| rng.unit() * extent))
        .collect()
}

/// A scanline: `TIMED_POINTS` points 1/16 apart along axis 0.
fn row_points<const D: usize>() -> Vec<[f64; D]> {
    (0..TIMED_POINTS)
        .map(|i| {
            std::array::from_fn(|axis| {
                if axis == 0 {
                    3.1 + i as f64 / 16.0
                } else {
                    0.37
                }
            })
        })
        .collect()
}

fn pct(fraction: f64) -> String {
    format!("{:.2}%", 100.0 * fraction)
}

/// The CPU model and core count, as far as the OS tells.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "{model}, {cores} cores available, {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

// ---------------------------------------------------------------------------------------------
// Plot

struct Point {
    label: String,
    x: f64,
    y: f64,
}

impl Point {
    fn new(label: &str, x: f64, y: f64) -> Self {
        Point {
            label: label.into(),
            x,
            y,
        }
    }
}

struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    y_from_zero: bool,
    points: Vec<Point>,
    /// A horizontal reference line and its label.
    floor: Option<(f64, String)>,
}

/// Indices of the points no other point beats on both time and error, by increasing time.
fn pareto_front(points: &[Point]) -> Vec<usize> {
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            !points.iter().enumerate().any(|(j, q)| {
                j != i
                    && q.x <= points[i].x
                    && q.y <= points[i].y
                    && (q.x < points[i].x || q.y < points[i].y)
            })
        })
        .collect();
    front.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    front
}

/// A 2x2 grid of scatter plots (log time axis), SVG by hand.
fn plot(panels: &[Panel]) -> String {
    let (pw, ph) = (520.0, 380.0);
    let cols = 2;
    let rows = panels.len().div_ceil(cols);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="11">"#,
        pw * cols as f64,
        ph * rows as f64 + 30.0
    );
    let _ = writeln!(
        svg,
        r#"<rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-size="14">wavelet-noise: accuracy vs time (red: Pareto front, lower left is better). cargo run --release -p wavelet-noise-bench --bin tradeoffs</text>"#
    );
    for (i, panel) in panels.iter().enumerate() {
        let (ox, oy) = ((i % cols) as f64 * pw, (i / cols) as f64 * ph + 30.0);
        panel_svg(&mut svg, panel, ox, oy, pw, ph);
    }
    svg.push_str("</svg>\n");
    svg
}

fn panel_svg(svg: &mut String, panel: &Panel, ox: f64, oy: f64, pw: f64, ph: f64) {
    let (left, right, top, bottom) = (ox + 60.0, ox + pw - 20.0, oy + 30.0, oy + ph - 45.0);
    let fold =
        |f: fn(f64, f64) -> f64, start: f64, v: &mut dyn Iterator<Item = f64>| v.fold(start, f);
    let x_min = fold(f64::min, f64::MAX, &mut panel.points.iter().map(|p| p.x));
    let x_max = fold(f64::max, f64::MIN, &mut panel.points.iter().map(|p| p.x));
    // Log time axis between the 1-2-5 values around the data.
    let ticks_x: Vec<f64> = (-3..7)
        .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
        .collect();
    let x0 = ticks_x
        .iter()
        .cloned()
        .filter(|&t| t <= x_min)
        .fold(1e-3, f64::max);
    let x1 = ticks_x
        .iter()
        .cloned()
        .filter(|&t| t >= x_max)
        .fold(1e7, f64::min);
    let y_min = fold(f64::min, f64::MAX, &mut panel.points.iter().map(|p| p.y));
    let y_max = fold(f64::max, f64::MIN, &mut panel.points.iter().map(|p| p.y));
    let low = if panel.y_from_zero { 0.0 } else { y_min };
    let step = nice_step((y_max - low) / 5.0);
    let y0 = (low / step).floor() * step;
    let y1 = ((y_max + 0.5 * step) / step).ceil() * step;
    let (lx0, lx1) = (x0.log10(), x1.log10());
    let px = |x: f64| left + (x.log10() - lx0) / (lx1 - lx0) * (right - left);
    let py = |y: f64| bottom - (y - y0) / (y1 - y0) * (bottom - top);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" font-size="13" font-weight="bold">{}</text>"#,
        left,
        oy + 18.0,
        panel.title
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{left}" y="{top}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        right - left,
        bottom - top
    );
    for &v in ticks_x.iter().filter(|&&t| t >= x0 && t <= x1) {
        let x = px(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{bottom}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"##,
            bottom + 14.0,
            tick_label(v)
        );
    }
    let mut v = y0;
    while v <= y1 + step * 1e-6 {
        let y = py(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" y1="{y:.1}" x2="{right}" y2="{y:.1}" stroke="#eee"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            left - 4.0,
            y + 4.0,
            tick_label(v)
        );
        v += step;
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        (left + right) / 2.0,
        bottom + 32.0,
        panel.x_label
    );
    let _ = writeln!(
        svg,
        r#"<text transform="translate({},{}) rotate(-90)" text-anchor="middle">{}</text>"#,
        ox + 14.0,
        (top + bottom) / 2.0,
        panel.y_label
    );
    let front = pareto_front(&panel.points);
    let mut path = String::new();
    for (n, &i) in front.iter().enumerate() {
        let p = &panel.points[i];
        if n == 0 {
            let _ = write!(path, "M{:.1},{:.1}", px(p.x), py(p.y));
        } else {
            let prev = &panel.points[front[n - 1]];
            let _ = write!(
                path,
                " L{:.1},{:.1} L{:.1},{:.1}",
                px(p.x),
                py(prev.y),
                px(p.x),
                py(p.y)
            );
        }
    }
    let _ = writeln!(
        svg,
        r##"<path d="{path}" fill="none" stroke="#c00" stroke-dasharray="4,3"/>"##
    );
    // Labels go to the first free spot around their point (boxes of 5.2 px per character).
    let mut placed: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut marks: Vec<(bool, String)> = Vec::new();
    let mut order: Vec<usize> = (0..panel.points.len()).collect();
    order.sort_by_key(|&i| !front.contains(&i));
    for i in order {
        let p = &panel.points[i];
        let on_front = front.contains(&i);
        let (fill, stroke) = if on_front {
            ("#c00", "#c00")
        } else {
            ("white", "#666")
        };
        let (cx, cy) = (px(p.x), py(p.y));
        let w = 5.2 * p.label.chars().count() as f64;
        let candidates = [
            (6.0, -4.0),
            (6.0, 10.0),
            (-6.0 - w, -4.0),
            (-6.0 - w, 10.0),
            (6.0, -15.0),
            (6.0, 21.0),
            (-6.0 - w, -15.0),
            (-6.0 - w, 21.0),
            (6.0, 32.0),
            (6.0, -26.0),
        ];
        let free = |&(dx, dy): &(f64, f64)| {
            let (x, y) = (cx + dx, cy + dy - 9.0);
            x >= left
                && x + w <= right
                && y >= top
                && y + 10.0 <= bottom
                && placed
                    .iter()
                    .all(|&(a, b, c, d)| x + w <= a || x >= c || y + 10.0 <= b || y >= d)
        };
        let (dx, dy) = candidates
            .iter()
            .copied()
            .find(free)
            .unwrap_or(candidates[0]);
        placed.push((cx + dx, cy + dy - 9.0, cx + dx + w, cy + dy + 1.0));
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="{stroke}">{}</text>"##,
            cx + dx,
            cy + dy,
            p.label
        );
        marks.push((
            on_front,
            format!(
                r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="4" fill="{fill}" stroke="{stroke}"/>"##
            ),
        ));
    }
    // The front on top of points it coincides with.
    marks.sort_by_key(|m| m.0);
    for (_, mark) in marks {
        let _ = writeln!(svg, "{mark}");
    }
    if let Some((level, label)) = &panel.floor {
        let y = py(*level);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" y1="{y:.1}" x2="{right}" y2="{y:.1}" stroke="#888" stroke-dasharray="2,2"/><text x="{}" y="{:.1}" font-size="9" fill="#888" text-anchor="end">{label}</text>"##,
            right - 4.0,
            y + 11.0
        );
    }
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let raw = if raw > 0.0 { raw } else { 1.0 };
    let base = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * base)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * base)
}

fn tick_label(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else if v.abs() >= 1.0 {
        format!("{}", (v * 100.0).round() / 100.0)
    } else {
        format!("{}", (v * 1000.0).round() / 1000.0)
    }
}
