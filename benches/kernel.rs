//! Criterion benches of the kernel's accuracy/speed knobs: tile generation per size, dimension
//! and analysis filter radius; evaluation per mode at random points and along coherent rows.
//!
//! `cargo bench --bench kernel` (a few minutes: small samples, short measurement times). The
//! accuracy side of every knob is measured by `cargo run --release -p wavelet-noise-bench --bin tradeoffs`.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use wavelet_noise::filter::{AnalysisFilter, Truncation};
use wavelet_noise::{Bands, Decorrelation, Eval, GenerateOptions, Tile};

/// Points per evaluation bench iteration.
const POINTS: usize = 4096;

/// The generation filters: label and filter, shortest first.
fn filters() -> Vec<(String, AnalysisFilter)> {
    let mut out = Vec::new();
    for (r, t) in [
        (2, Truncation::Rescale),
        (4, Truncation::Drop),
        (8, Truncation::Drop),
    ] {
        out.push((
            format!("r{r}"),
            AnalysisFilter::published(r, t).expect("valid radius"),
        ));
    }
    out.push(("r16_published".into(), AnalysisFilter::PUBLISHED));
    out.push((
        "r32_exact".into(),
        AnalysisFilter::exact(32, Truncation::Drop).expect("valid radius"),
    ));
    out
}

/// Generation per filter. In 3D the filter benches skip the projected variance (an
/// autocorrelation over at most a 32^3 box, a cost of its own that would hide the filter's);
/// one more bench, `r16_published_projected_variance`, is the default generation with it.
fn generate_case<const N: usize, const D: usize>(group: &mut BenchmarkGroup<'_, WallTime>) {
    let mut buffer = vec![0.0f32; N.pow(D as u32)];
    group.throughput(Throughput::Elements(buffer.len() as u64));
    let mut cases: Vec<(String, GenerateOptions)> = filters()
        .into_iter()
        .map(|(label, filter)| {
            let options = GenerateOptions::new()
                .with_filter(filter)
                .with_projected_variance(false);
            (label, options)
        })
        .collect();
    if D == 3 {
        cases.push((
            "r16_published_projected_variance".into(),
            GenerateOptions::new(),
        ));
    }
    for (label, options) in cases {
        group.bench_function(format!("N{N}_D{D}/{label}"), |b| {
            b.iter(|| {
                let tile = Tile::<_, N, D>::generate_with(&mut buffer[..], black_box(7), &options)
                    .expect("buffer has N^D values");
                black_box(tile.variance())
            })
        });
    }
}

fn generation(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(800));
    generate_case::<16, 2>(&mut group);
    generate_case::<32, 2>(&mut group);
    generate_case::<64, 2>(&mut group);
    generate_case::<128, 2>(&mut group);
    generate_case::<16, 3>(&mut group);
    generate_case::<32, 3>(&mut group);
    generate_case::<64, 3>(&mut group);
    generate_case::<128, 3>(&mut group);
    group.finish();
}

/// Deterministic points: `POINTS` random ones in `[0, 1000)^D`, and a coherent row of
/// `POINTS` at spacing 1/16 (a scanline at 16 pixels per unit).
fn points<const D: usize>() -> (Vec<[f64; D]>, Vec<[f64; D]>) {
    let mut rng = wavelet_noise_testkit::rng::Points(0x9e37_79b9_7f4a_7c15);
    let mut unit = move || rng.unit();
    let random = (0..POINTS)
        .map(|_| [(); D].map(|_| unit() * 1000.0))
        .collect();
    let row = (0..POINTS)
        .map(|i| {
            let mut p = [0.37f64; D];
            p[0] = 3.1 + i as f64 / 16.0;
            p
        })
        .collect();
    (random, row)
}

fn eval_group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600))
        .throughput(Throughput::Elements(POINTS as u64));
    group
}

fn evaluation(c: &mut Criterion) {
    let tile3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 1).expect("buffer");
    let tile2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 1).expect("buffer");
    let (random3, row3) = points::<3>();
    let (random2, row2) = points::<2>();
    let normal = [0.3f32, -0.4, 0.866];
    // Normals from the points themselves, pointing every way (`sample_projected` scales them
    // to unit length).
    let normals: Vec<[f32; 3]> = random3
        .iter()
        .map(|p| p.map(|x| (x / 500.0 - 1.0) as f32))
        .collect();

    let mut group = eval_group(c, "sample");
    for (layout, pts3, pts2) in [("random", &random3, &random2), ("row", &row3, &row2)] {
        let f32_3: Vec<[f32; 3]> = pts3.iter().map(|p| p.map(|x| x as f32)).collect();
        group.bench_function(format!("D3_N32_f64/{layout}"), |b| {
            b.iter(|| pts3.iter().map(|&p| tile3.sample(p)).sum::<f32>())
        });
        group.bench_function(format!("D3_N32_f32/{layout}"), |b| {
            b.iter(|| f32_3.iter().map(|&p| tile3.sample(p)).sum::<f32>())
        });
        let mut out = vec![0.0f32; POINTS];
        group.bench_function(format!("D3_N32_f32_sample_points/{layout}"), |b| {
            b.iter(|| {
                tile3
                    .sample_points(&f32_3, &mut out)
                    .expect("one value per point");
                out[1]
            })
        });
        group.bench_function(format!("D2_N64_f64/{layout}"), |b| {
            b.iter(|| pts2.iter().map(|&p| tile2.sample(p)).sum::<f32>())
        });
        group.bench_function(format!("D3_N32_gradient/{layout}"), |b| {
            b.iter(|| {
                pts3.iter()
                    .map(|&p| {
                        let (v, g) = tile3.sample_with_gradient(p);
                        v + g[0] + g[1] + g[2]
                    })
                    .sum::<f32>()
            })
        });
        // The same values and gradients through `fill` over the point slice (the lanes of
        // `sample_points`, with the gradient sums beside the value's).
        let mut with_gradient = vec![0.0f32; pts3.len() * 4];
        group.bench_function(format!("D3_N32_gradient_fill/{layout}"), |b| {
            b.iter(|| {
                tile3
                    .fill(&pts3[..], &Eval::plain_with_gradient(), &mut with_gradient)
                    .expect("four floats per point");
                with_gradient[1]
            })
        });
        group.bench_function(format!("D3_N32_projected/{layout}"), |b| {
            b.iter(|| {
                pts3.iter()
                    .map(|&p| tile3.sample_projected(p, normal))
                    .sum::<f32>()
            })
        });
        // A normal per point, as on a curved surface: the per-normal constants are recomputed
        // every time.
        group.bench_function(format!("D3_N32_projected_normals/{layout}"), |b| {
            b.iter(|| {
                pts3.iter()
                    .zip(&normals)
                    .map(|(&p, &n)| tile3.sample_projected(p, n))
                    .sum::<f32>()
            })
        });
    }
    group.finish();

    let mut group = eval_group(c, "multiband");
    multiband_cases::<1>(&mut group, &tile3, &random3, &row3);
    multiband_cases::<2>(&mut group, &tile3, &random3, &row3);
    multiband_cases::<4>(&mut group, &tile3, &random3, &row3);
    multiband_cases::<8>(&mut group, &tile3, &random3, &row3);
    group.finish();
}

/// `K` bands with exponents -3.. (first band -4), unculled (`s = -inf`) and culled at the
/// footprint that keeps `ceil(K/2)` of them; offsets and rotations.
fn multiband_cases<const K: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    tile: &Tile<Vec<f32>, 32, 3>,
    random: &[[f64; 3]],
    row: &[[f64; 3]],
) {
    let weights = core::array::from_fn(|b| 0.5f32.powi(b as i32));
    let offsets = Bands::<K>::new(-4, weights).expect("valid bands");
    let rotations = offsets.with_decorrelation(Decorrelation::Rotations);
    let culled_s = 4.0 - K.div_ceil(2) as f32;
    for (layout, pts) in [("random", random), ("row", row)] {
        for (cull, s) in [("all", f32::NEG_INFINITY), ("culled", culled_s)] {
            for (dec, bands) in [("offsets", &offsets), ("rotations", &rotations)] {
                if dec == "rotations" && cull == "culled" {
                    continue;
                }
                group.bench_function(format!("K{K}_{cull}_{dec}/{layout}"), |b| {
                    b.iter(|| {
                        pts.iter()
                            .map(|&p| tile.multiband(p, bands, black_box(s)))
                            .sum::<f32>()
                    })
                });
                // The same values through `fill` over the point slice: the shown bands found
                // once, the bands of 8 points at a time in lanes (the vector path).
                let mut out = vec![0.0f32; pts.len()];
                group.bench_function(format!("K{K}_{cull}_{dec}_fill/{layout}"), |b| {
                    b.iter(|| {
                        let eval = Eval::multiband(bands, black_box(s));
                        tile.fill(pts, &eval, &mut out)
                            .expect("one value per point");
                        out[1]
                    })
                });
            }
            // Values and gradients, offsets: per point, then through `fill` over the slice.
            let bands = &offsets;
            group.bench_function(format!("K{K}_{cull}_offsets_gradient/{layout}"), |b| {
                b.iter(|| {
                    pts.iter()
                        .map(|&p| {
                            let (v, g) = tile.multiband_with_gradient(p, bands, black_box(s));
                            v + g[0] + g[1] + g[2]
                        })
                        .sum::<f32>()
                })
            });
            let mut out = vec![0.0f32; pts.len() * 4];
            group.bench_function(format!("K{K}_{cull}_offsets_gradient_fill/{layout}"), |b| {
                b.iter(|| {
                    let eval = Eval::multiband_with_gradient(bands, black_box(s));
                    tile.fill(pts, &eval, &mut out)
                        .expect("four floats per point");
                    out[1]
                })
            });
        }
    }
}

criterion_group!(benches, generation, evaluation);
criterion_main!(benches);
