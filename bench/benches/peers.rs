//! The kernel against its peers: noise-rs, fastnoise-lite, simdnoise and a transcription of
//! the published C code (Cook & DeRose 2005, appendix 1), per sample, same machine, same run.
//! `cargo bench -p wavelet-noise-bench --bench peers` (add `--features rayon` for the parallel cases);
//! `cargo run --release -p wavelet-noise-bench --bin peers` prints the same cases as one table of ratios.

use wavelet_noise_bench::*;
use wavelet_noise_testkit::published;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use noise::NoiseFn;

fn sample(c: &mut Criterion) {
    let tile = tile();
    let published = published::generate_noise_tile(N as i32, 2005);
    let points = random_points();
    let normals = random_normals();
    let (fast, perlin) = (fastnoise_perlin(), noise_perlin());
    let mut g = c.benchmark_group("sample_3d_random_points");
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function("wavelet_noise sample", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| tile.sample(black_box(p)))
                .sum::<f32>()
        })
    });
    let mut out = vec![0.0f32; POINTS];
    g.bench_function("wavelet_noise sample_points", |b| {
        b.iter(|| {
            tile.sample_points(black_box(&points), &mut out).unwrap();
            out[1]
        })
    });
    g.bench_function("published WNoise", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| published.w_noise(black_box(p)))
                .sum::<f32>()
        })
    });
    g.bench_function("fastnoise-lite Perlin 3D", |b| {
        b.iter(|| {
            let f = |p: [f32; 3]| fast.get_noise_3d(p[0], p[1], p[2]);
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.bench_function("noise-rs Perlin 3D", |b| {
        b.iter(|| {
            let f = |p: [f32; 3]| perlin.get(p.map(f64::from)) as f32;
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.bench_function("wavelet_noise sample_projected", |b| {
        b.iter(|| {
            let pn = points.iter().zip(&normals);
            pn.map(|(&p, &n)| tile.sample_projected(black_box(p), n))
                .sum::<f32>()
        })
    });
    g.finish();
    // The published projected noise is slow: a sixteenth of the points.
    let mut g = c.benchmark_group("sample_projected_published_subset");
    g.throughput(Throughput::Elements((POINTS / 16) as u64));
    g.bench_function("published WProjectedNoise", |b| {
        b.iter(|| {
            let pn = points.iter().zip(&normals).take(POINTS / 16);
            pn.map(|(&p, &n)| published.w_projected_noise(black_box(p), n))
                .sum::<f32>()
        })
    });
    g.finish();
}

fn multiband(c: &mut Criterion) {
    let tile = tile();
    let points = random_points();
    let bands = bands8();
    let (fast, fbm) = (fastnoise_fbm8(), noise_fbm8());
    let mut g = c.benchmark_group("multiband_8_octaves_random_points");
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function("wavelet_noise multiband, 8 bands", |b| {
        b.iter(|| {
            let f = |p| tile.multiband(p, &bands, f32::NEG_INFINITY);
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.bench_function("wavelet_noise multiband, 2 of 8 visible", |b| {
        b.iter(|| {
            let f = |p| tile.multiband(p, &bands, TWO_BANDS_VISIBLE);
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.bench_function("fastnoise-lite FBm Perlin, 8 octaves", |b| {
        b.iter(|| {
            let f = |p: [f32; 3]| fast.get_noise_3d(p[0], p[1], p[2]);
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.bench_function("noise-rs Fbm<Perlin>, 8 octaves", |b| {
        b.iter(|| {
            let f = |p: [f32; 3]| fbm.get(p.map(f64::from)) as f32;
            points.iter().map(|&p| f(black_box(p))).sum::<f32>()
        })
    });
    g.finish();
}

fn fills(c: &mut Criterion) {
    let tile = tile();
    let bands = bands8();
    let (row, plane, volume) = (row_grid(), plane_grid(), volume_grid());
    let mut out = vec![0.0f32; SIDE * SIDE * SIDE];

    let mut g = c.benchmark_group("fill_row_4096");
    g.throughput(Throughput::Elements(4096));
    g.bench_function("wavelet_noise fill", |b| {
        b.iter(|| {
            tile.fill(&row, &wavelet_noise::Eval::plain(), &mut out[..4096])
                .unwrap()
        })
    });
    g.bench_function("wavelet_noise per-point sample", |b| {
        b.iter(|| per_point_row(&row, |p| tile.sample(p), &mut out[..4096]))
    });
    g.finish();

    let mut g = c.benchmark_group("fill_plane_256x256");
    g.throughput(Throughput::Elements(65536));
    g.bench_function("wavelet_noise fill", |b| {
        b.iter(|| {
            tile.fill(&plane, &wavelet_noise::Eval::plain(), &mut out[..65536])
                .unwrap()
        })
    });
    g.bench_function("wavelet_noise per-point sample", |b| {
        b.iter(|| per_point_plane(&plane, |p| tile.sample(p), &mut out[..65536]))
    });
    g.finish();

    let mut g = c.benchmark_group("fill_volume_64x64x64");
    g.throughput(Throughput::Elements((SIDE * SIDE * SIDE) as u64));
    g.sample_size(20);
    g.bench_function("wavelet_noise fill", |b| {
        b.iter(|| {
            tile.fill(&volume, &wavelet_noise::Eval::plain(), &mut out)
                .unwrap()
        })
    });
    g.bench_function("wavelet_noise per-point sample", |b| {
        b.iter(|| per_point_volume(&volume, |p| tile.sample(p), &mut out))
    });
    g.bench_function("simdnoise simplex 3D (AVX2)", |b| {
        b.iter(simd_simplex_volume)
    });
    g.bench_function("wavelet_noise fill multiband, 8 bands", |b| {
        b.iter(|| {
            tile.fill(
                &volume,
                &wavelet_noise::Eval::multiband(&bands, GRID_FOOTPRINT),
                &mut out,
            )
            .unwrap()
        })
    });
    g.bench_function("simdnoise fbm 3D, 8 octaves (AVX2)", |b| {
        b.iter(simd_fbm_volume)
    });
    #[cfg(feature = "rayon")]
    g.bench_function("wavelet_noise par_fill", |b| {
        b.iter(|| {
            tile.par_fill(&volume, &wavelet_noise::Eval::plain(), &mut out)
                .unwrap()
        })
    });
    g.finish();
}

fn generate(c: &mut Criterion) {
    let mut g = c.benchmark_group("generate_128x128x128");
    g.sample_size(10);
    g.throughput(Throughput::Elements((N * N * N) as u64));
    let mut buffer = vec![0.0f32; N * N * N];
    g.bench_function("wavelet_noise generate", |b| {
        b.iter(|| {
            let t = Tile3::generate(std::mem::take(&mut buffer), 2005).unwrap();
            buffer = t.into_inner();
        })
    });
    #[cfg(feature = "rayon")]
    g.bench_function("wavelet_noise par_generate", |b| {
        b.iter(|| {
            let t = Tile3::par_generate(
                std::mem::take(&mut buffer),
                2005,
                &wavelet_noise::GenerateOptions::new(),
            )
            .unwrap();
            buffer = t.into_inner();
        })
    });
    g.bench_function("published GenerateNoiseTile", |b| {
        b.iter(|| published::generate_noise_tile(N as i32, 2005))
    });
    g.finish();
}

criterion_group!(benches, sample, multiband, fills, generate);
criterion_main!(benches);
