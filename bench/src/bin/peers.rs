//! Times the kernel and its peers side by side in one run and prints a markdown table of
//! ns/sample and the ratios against the crate's own speed targets (docs/performance.md).
//!
//! `cargo run --release -p wavelet-noise-bench --bin peers [rounds]` (add `--features rayon` for the parallel
//! rows). Every case is timed once per round, the rounds interleave the cases (so a change of
//! machine load hits all of them alike) and the table shows the median of the rounds.
//! `bench/benches/peers.rs` has the same cases under criterion.

use wavelet_noise_bench::*;
use wavelet_noise_testkit::published;

use std::hint::black_box;
use std::time::Instant;

use noise::NoiseFn;

/// A timed case: `run` evaluates `samples` samples and returns something to keep.
struct Case<'a> {
    name: &'static str,
    samples: usize,
    /// At most this many rounds (the slow generation cases).
    rounds: usize,
    run: Box<dyn FnMut() -> f32 + 'a>,
    times: Vec<f64>,
}

impl Case<'_> {
    fn median(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    }
}

fn case<'a>(
    name: &'static str,
    samples: usize,
    rounds: usize,
    run: impl FnMut() -> f32 + 'a,
) -> Case<'a> {
    Case {
        name,
        samples,
        rounds,
        run: Box::new(run),
        times: Vec::new(),
    }
}

/// The footprint of the filtered value and gradient cases: a quarter of a lattice unit, which
/// fades the two finest of the eight bands (the default window).
const GRADIENT_FOOTPRINT: wavelet_noise::Footprint<3> = wavelet_noise::Footprint::Width(0.25);

/// An anisotropic footprint, 8:1, a quarter of a lattice unit long: the finer bands are
/// averaged over up to 8 probes along it (at most 16 allowed).
const ANISOTROPIC: wavelet_noise::Footprint<3> = wavelet_noise::Footprint::Differentials {
    dx: [0.25, 0.0, 0.0],
    dy: [0.0, 0.03125, 0.0],
};

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    let tile = tile();
    let small =
        wavelet_noise::Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 2005).unwrap();
    let published = published::generate_noise_tile(N as i32, 2005);
    assert_eq!(
        published.data,
        tile.coefficients(),
        "the transcription makes the crate's tile"
    );
    let points = random_points();
    let normals = random_normals();
    for &p in points.iter().take(1000) {
        let (a, b) = (tile.sample(p), published.w_noise(p));
        assert!((a - b).abs() < 1e-5, "WNoise transcription: {a} vs {b}");
    }
    let bands = bands8();
    let footprint_bands = wavelet_noise::FootprintBands::new(bands);
    let (fast, fast_fbm) = (fastnoise_perlin(), fastnoise_fbm8());
    let (perlin, fbm) = (noise_perlin(), noise_fbm8());
    let (row, plane, volume) = (row_grid(), plane_grid(), volume_grid());
    let volume_len = SIDE * SIDE * SIDE;
    let mut bufs: Vec<Vec<f32>> = (0..12).map(|_| vec![0.0f32; volume_len]).collect();
    let mut bufs = bufs.iter_mut();
    let mut buf = move || bufs.next().unwrap();
    let (b1, b2, b3, b4, b5, b6, b7, b8) = (buf(), buf(), buf(), buf(), buf(), buf(), buf(), buf());
    #[cfg(feature = "rayon")]
    let (b9, b10, b11, b12) = (buf(), buf(), buf(), buf());
    let n3 = N * N * N;
    let mut gen_buffer = Some(vec![0.0f32; n3]);
    let n3_64 = 64 * 64 * 64;
    let mut gen64_buffer = Some(vec![0.0f32; n3_64]);
    #[cfg(feature = "rayon")]
    let mut par_gen_buffer = Some(vec![0.0f32; n3]);
    let sub = POINTS / 16;
    let (mut batch, mut small_batch) = (vec![0.0f32; POINTS], vec![0.0f32; POINTS]);
    let (mut projected_batch, mut projected_batch64) = (vec![0.0f32; sub], vec![0.0f32; sub]);
    let mut multiband_batch = vec![0.0f32; sub];
    let mut footprint_batch = vec![0.0f32; sub];
    let mut footprint_gradient_batch = vec![0.0f32; sub * 4];
    let anisotropic_bands = footprint_bands.with_max_anisotropy(16);
    let (mut gradient_batch, mut multiband_gradient_batch) =
        (vec![0.0f32; POINTS * 4], vec![0.0f32; sub * 4]);
    let points64: Vec<[f64; 3]> = points.iter().map(|p| p.map(f64::from)).collect();

    let mut cases = vec![
        case("sample", POINTS, rounds, || {
            points.iter().map(|&p| tile.sample(black_box(p))).sum()
        }),
        case("published WNoise", POINTS, rounds, || {
            points
                .iter()
                .map(|&p| published.w_noise(black_box(p)))
                .sum()
        }),
        case("fastnoise-lite Perlin 3D", POINTS, rounds, || {
            let f = |p: [f32; 3]| fast.get_noise_3d(p[0], p[1], p[2]);
            points.iter().map(|&p| f(black_box(p))).sum()
        }),
        case("noise-rs Perlin 3D", POINTS, rounds, || {
            let f = |p: [f32; 3]| perlin.get(p.map(f64::from)) as f32;
            points.iter().map(|&p| f(black_box(p))).sum()
        }),
        case("sample, N = 32 tile (fits L2)", POINTS, rounds, || {
            points.iter().map(|&p| small.sample(black_box(p))).sum()
        }),
        case("sample_points (batched)", POINTS, rounds, || {
            tile.sample_points(black_box(&points), &mut batch).unwrap();
            batch[1]
        }),
        case(
            "sample_points, N = 32 tile (fits L2)",
            POINTS,
            rounds,
            || {
                small
                    .sample_points(black_box(&points), &mut small_batch)
                    .unwrap();
                small_batch[1]
            },
        ),
        case(
            "fill projected, f32 points, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..sub]),
                        &wavelet_noise::Eval::projected([0.0, 0.0, 1.0]),
                        &mut projected_batch[..sub],
                    )
                    .unwrap();
                projected_batch[1]
            },
        ),
        case(
            "fill projected, f64 points, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points64[..sub]),
                        &wavelet_noise::Eval::projected([0.0, 0.0, 1.0]),
                        &mut projected_batch64[..sub],
                    )
                    .unwrap();
                projected_batch64[1]
            },
        ),
        case(
            "sample_projected, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let pn = points.iter().zip(&normals).take(sub);
                pn.map(|(&p, &n)| small.sample_projected(black_box(p), n))
                    .sum()
            },
        ),
        case("sample_projected", sub, rounds, || {
            let pn = points.iter().zip(&normals).take(sub);
            pn.map(|(&p, &n)| tile.sample_projected(black_box(p), n))
                .sum()
        }),
        case("published WProjectedNoise", sub / 4, rounds, || {
            let pn = points.iter().zip(&normals).take(sub / 4);
            pn.map(|(&p, &n)| published.w_projected_noise(black_box(p), n))
                .sum()
        }),
        case("multiband, 8 bands", sub, rounds, || {
            let f = |p| tile.multiband(p, &bands, f32::NEG_INFINITY);
            points.iter().take(sub).map(|&p| f(black_box(p))).sum()
        }),
        case(
            "multiband, 8 bands, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| small.multiband(p, &bands, f32::NEG_INFINITY);
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "fill multiband over points, 8 bands, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..sub]),
                        &wavelet_noise::Eval::multiband(&bands, f32::NEG_INFINITY),
                        &mut multiband_batch[..sub],
                    )
                    .unwrap();
                multiband_batch[1]
            },
        ),
        case(
            "sample_with_gradient, N = 32 tile (fits L2)",
            POINTS,
            rounds,
            || {
                let f = |p| {
                    let (v, g) = small.sample_with_gradient(p);
                    v + g[0] + g[1] + g[2]
                };
                points.iter().map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "fill plain gradient over points, N = 32 tile (fits L2)",
            POINTS,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..]),
                        &wavelet_noise::Eval::plain_with_gradient(),
                        &mut gradient_batch,
                    )
                    .unwrap();
                gradient_batch[1]
            },
        ),
        case(
            "multiband_with_gradient, 8 bands, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| {
                    let (v, g) = small.multiband_with_gradient(p, &bands, f32::NEG_INFINITY);
                    v + g[0] + g[1] + g[2]
                };
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "fill multiband gradient over points, 8 bands, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..sub]),
                        &wavelet_noise::Eval::multiband_with_gradient(&bands, f32::NEG_INFINITY),
                        &mut multiband_gradient_batch,
                    )
                    .unwrap();
                multiband_gradient_batch[1]
            },
        ),
        case("multiband, 2 of 8 visible", sub, rounds, || {
            let f = |p| tile.multiband(p, &bands, TWO_BANDS_VISIBLE);
            points.iter().take(sub).map(|&p| f(black_box(p))).sum()
        }),
        case(
            "multiband_footprint, 8 bands, width 1/4, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| small.multiband_footprint(p, &GRADIENT_FOOTPRINT, &footprint_bands);
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "multiband_footprint, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| small.multiband_footprint(p, &ANISOTROPIC, &anisotropic_bands);
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "fill footprint over points, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..sub]),
                        &wavelet_noise::Eval::footprint(ANISOTROPIC, &anisotropic_bands),
                        &mut footprint_batch[..sub],
                    )
                    .unwrap();
                footprint_batch[1]
            },
        ),
        case(
            "multiband_footprint_with_gradient, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| {
                    let (v, g) = small.multiband_footprint_with_gradient(
                        p,
                        &ANISOTROPIC,
                        &anisotropic_bands,
                    );
                    v + g[0] + g[1] + g[2]
                };
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "fill footprint gradient over points, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                small
                    .fill(
                        black_box(&points[..sub]),
                        &wavelet_noise::Eval::footprint_with_gradient(
                            ANISOTROPIC,
                            &anisotropic_bands,
                        ),
                        &mut footprint_gradient_batch,
                    )
                    .unwrap();
                footprint_gradient_batch[1]
            },
        ),
        case(
            "multiband_footprint_with_gradient, 8 bands, width 1/4, N = 32 tile (fits L2)",
            sub,
            rounds,
            || {
                let f = |p| {
                    let (v, g) = small.multiband_footprint_with_gradient(
                        p,
                        &GRADIENT_FOOTPRINT,
                        &footprint_bands,
                    );
                    v + g[0] + g[1] + g[2]
                };
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "multiband_footprint, 8 bands, width 1/4",
            sub,
            rounds,
            || {
                let f = |p| tile.multiband_footprint(p, &GRADIENT_FOOTPRINT, &footprint_bands);
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case(
            "multiband_footprint_with_gradient, 8 bands, width 1/4",
            sub,
            rounds,
            || {
                let f = |p| {
                    let (v, g) = tile.multiband_footprint_with_gradient(
                        p,
                        &GRADIENT_FOOTPRINT,
                        &footprint_bands,
                    );
                    v + g[0] + g[1] + g[2]
                };
                points.iter().take(sub).map(|&p| f(black_box(p))).sum()
            },
        ),
        case("fastnoise-lite FBm Perlin, 8 octaves", sub, rounds, || {
            let f = |p: [f32; 3]| fast_fbm.get_noise_3d(p[0], p[1], p[2]);
            points.iter().take(sub).map(|&p| f(black_box(p))).sum()
        }),
        case("noise-rs Fbm<Perlin>, 8 octaves", sub, rounds, || {
            let f = |p: [f32; 3]| fbm.get(p.map(f64::from)) as f32;
            points.iter().take(sub).map(|&p| f(black_box(p))).sum()
        }),
        case("fill, row of 4096", 4096, rounds, || {
            tile.fill(&row, &wavelet_noise::Eval::plain(), &mut b1[..4096])
                .unwrap();
            b1[1]
        }),
        case("per-point sample, same row", 4096, rounds, || {
            per_point_row(&row, |p| tile.sample(p), &mut b2[..4096]);
            b2[1]
        }),
        case("fill, plane 256 x 256", 65536, rounds, || {
            tile.fill(&plane, &wavelet_noise::Eval::plain(), &mut b3[..65536])
                .unwrap();
            b3[1]
        }),
        case("per-point sample, same plane", 65536, rounds, || {
            per_point_plane(&plane, |p| tile.sample(p), &mut b4[..65536]);
            b4[1]
        }),
        case("fill, volume 64^3", volume_len, rounds, || {
            tile.fill(&volume, &wavelet_noise::Eval::plain(), b5)
                .unwrap();
            b5[1]
        }),
        case("per-point sample, same volume", volume_len, rounds, || {
            per_point_volume(&volume, |p| tile.sample(p), b6);
            b6[1]
        }),
        case(
            "simdnoise simplex 3D, 64^3 (AVX2)",
            volume_len,
            rounds,
            || simd_simplex_volume()[1],
        ),
        case(
            "fill multiband, 8 bands, volume 64^3",
            volume_len,
            rounds,
            || {
                tile.fill(
                    &volume,
                    &wavelet_noise::Eval::multiband(&bands, GRID_FOOTPRINT),
                    b7,
                )
                .unwrap();
                b7[1]
            },
        ),
        case(
            "simdnoise fbm 3D, 8 octaves, 64^3 (AVX2)",
            volume_len,
            rounds,
            || simd_fbm_volume()[1],
        ),
        case(
            "fill projected, plane 256 x 256",
            65536,
            rounds.min(3),
            || {
                tile.fill(
                    &plane,
                    &wavelet_noise::Eval::projected([0.0, 0.0, 1.0]),
                    &mut b8[..65536],
                )
                .unwrap();
                b8[1]
            },
        ),
        case("generate, N = 128, D = 3", n3, rounds.min(5), || {
            let t = Tile3::generate(gen_buffer.take().unwrap(), 2005).unwrap();
            let v = t.variance();
            gen_buffer = Some(t.into_inner());
            v
        }),
        case("generate, N = 64, D = 3", n3_64, rounds.min(5), || {
            let t = wavelet_noise::Tile::<_, 64, 3>::generate(gen64_buffer.take().unwrap(), 2005)
                .unwrap();
            let v = t.variance();
            gen64_buffer = Some(t.into_inner());
            v
        }),
        case(
            "published GenerateNoiseTile, n = 64",
            n3_64,
            rounds.min(3),
            || published::generate_noise_tile(64, 2005).data[1],
        ),
        case(
            "published GenerateNoiseTile, n = 128",
            n3,
            rounds.min(3),
            || published::generate_noise_tile(N as i32, 2005).data[1],
        ),
    ];
    #[cfg(feature = "rayon")]
    {
        cases.push(case(
            "par_generate, N = 128, D = 3",
            n3,
            rounds.min(5),
            || {
                let t = Tile3::par_generate(
                    par_gen_buffer.take().unwrap(),
                    2005,
                    &wavelet_noise::GenerateOptions::new(),
                )
                .unwrap();
                let v = t.variance();
                par_gen_buffer = Some(t.into_inner());
                v
            },
        ));
        cases.push(case("par_fill, volume 64^3", volume_len, rounds, || {
            tile.par_fill(&volume, &wavelet_noise::Eval::plain(), b9)
                .unwrap();
            b9[1]
        }));
        // The same fills, eight calls in a row: a caller filling volume after volume keeps
        // the pool's threads awake, where a single call between other work pays for waking
        // them (on this VM, up to about 0.2 ms a call).
        cases.push(case(
            "fill, volume 64^3, 8 calls in a row",
            8 * volume_len,
            rounds,
            || {
                for _ in 0..8 {
                    tile.fill(&volume, &wavelet_noise::Eval::plain(), b11)
                        .unwrap();
                }
                b11[1]
            },
        ));
        cases.push(case(
            "par_fill, volume 64^3, 8 calls in a row",
            8 * volume_len,
            rounds,
            || {
                for _ in 0..8 {
                    tile.par_fill(&volume, &wavelet_noise::Eval::plain(), b12)
                        .unwrap();
                }
                b12[1]
            },
        ));
        cases.push(case(
            "par_fill multiband, 8 bands, volume 64^3",
            volume_len,
            rounds,
            || {
                tile.par_fill(
                    &volume,
                    &wavelet_noise::Eval::multiband(&bands, GRID_FOOTPRINT),
                    b10,
                )
                .unwrap();
                b10[1]
            },
        ));
    }

    for c in cases.iter_mut() {
        black_box((c.run)()); // warm up
    }
    for round in 0..rounds {
        for c in cases.iter_mut() {
            if round < c.rounds {
                let start = Instant::now();
                black_box((c.run)());
                c.times
                    .push(start.elapsed().as_nanos() as f64 / c.samples as f64);
            }
        }
    }

    let ns = |name: &str| {
        cases
            .iter()
            .find(|c| c.name == name)
            .map(Case::median)
            .unwrap_or(f64::NAN)
    };
    // (case, reference, target: ratio ours / reference at most this)
    let mut rows: Vec<(&str, &str, Option<f64>)> = vec![
        ("sample", "published WNoise", Some(0.8)),
        ("sample", "fastnoise-lite Perlin 3D", Some(1.0)),
        ("sample", "noise-rs Perlin 3D", None),
        (
            "sample, N = 32 tile (fits L2)",
            "fastnoise-lite Perlin 3D",
            Some(1.0),
        ),
        (
            "sample_points (batched)",
            "fastnoise-lite Perlin 3D",
            Some(0.5),
        ),
        (
            "sample_points, N = 32 tile (fits L2)",
            "fastnoise-lite Perlin 3D",
            Some(0.3),
        ),
        ("sample_points (batched)", "sample", None),
        (
            "fill projected, f32 points, N = 32 tile (fits L2)",
            "sample_points, N = 32 tile (fits L2)",
            Some(4.0),
        ),
        (
            "fill projected, f64 points, N = 32 tile (fits L2)",
            "sample_points, N = 32 tile (fits L2)",
            Some(4.0),
        ),
        (
            "fill, row of 4096",
            "per-point sample, same row",
            Some(0.25),
        ),
        (
            "fill, plane 256 x 256",
            "per-point sample, same plane",
            Some(0.25),
        ),
        (
            "fill, volume 64^3",
            "per-point sample, same volume",
            Some(0.25),
        ),
        (
            "fill, volume 64^3",
            "simdnoise simplex 3D, 64^3 (AVX2)",
            Some(1.0),
        ),
        (
            "fill multiband, 8 bands, volume 64^3",
            "simdnoise fbm 3D, 8 octaves, 64^3 (AVX2)",
            Some(1.0),
        ),
        (
            "sample_projected, N = 32 tile (fits L2)",
            "sample, N = 32 tile (fits L2)",
            Some(5.0),
        ),
        ("sample_projected", "sample", None),
        ("sample_projected", "published WProjectedNoise", None),
        ("fill projected, plane 256 x 256", "sample_projected", None),
        (
            "multiband, 8 bands",
            "fastnoise-lite FBm Perlin, 8 octaves",
            Some(1.0),
        ),
        (
            "multiband, 8 bands",
            "noise-rs Fbm<Perlin>, 8 octaves",
            Some(0.3),
        ),
        (
            "multiband, 8 bands, N = 32 tile (fits L2)",
            "fastnoise-lite FBm Perlin, 8 octaves",
            Some(1.0),
        ),
        (
            "fill multiband over points, 8 bands, N = 32 tile (fits L2)",
            "fastnoise-lite FBm Perlin, 8 octaves",
            Some(0.6),
        ),
        (
            "fill multiband over points, 8 bands, N = 32 tile (fits L2)",
            "multiband, 8 bands, N = 32 tile (fits L2)",
            None,
        ),
        (
            "fill footprint over points, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            "multiband_footprint, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            None,
        ),
        (
            "fill footprint gradient over points, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            "multiband_footprint_with_gradient, 8 bands, 8:1 footprint, N = 32 tile (fits L2)",
            None,
        ),
        (
            "fill plain gradient over points, N = 32 tile (fits L2)",
            "sample_with_gradient, N = 32 tile (fits L2)",
            None,
        ),
        (
            "sample_with_gradient, N = 32 tile (fits L2)",
            "sample, N = 32 tile (fits L2)",
            None,
        ),
        (
            "fill multiband gradient over points, 8 bands, N = 32 tile (fits L2)",
            "multiband_with_gradient, 8 bands, N = 32 tile (fits L2)",
            None,
        ),
        (
            "multiband_with_gradient, 8 bands, N = 32 tile (fits L2)",
            "multiband, 8 bands, N = 32 tile (fits L2)",
            None,
        ),
        ("multiband, 2 of 8 visible", "multiband, 8 bands", Some(0.3)),
        (
            "multiband_footprint_with_gradient, 8 bands, width 1/4",
            "multiband_footprint, 8 bands, width 1/4",
            Some(1.6),
        ),
        (
            "multiband_footprint_with_gradient, 8 bands, width 1/4, N = 32 tile (fits L2)",
            "multiband_footprint, 8 bands, width 1/4, N = 32 tile (fits L2)",
            Some(1.6),
        ),
        (
            "generate, N = 64, D = 3",
            "published GenerateNoiseTile, n = 64",
            Some(0.5),
        ),
        (
            "generate, N = 128, D = 3",
            "published GenerateNoiseTile, n = 128",
            Some(0.5),
        ),
    ];
    if cfg!(feature = "rayon") {
        let speedup = Some(1.0 / 1.7);
        rows.push((
            "par_generate, N = 128, D = 3",
            "generate, N = 128, D = 3",
            speedup,
        ));
        rows.push(("par_fill, volume 64^3", "fill, volume 64^3", speedup));
        rows.push((
            "par_fill, volume 64^3, 8 calls in a row",
            "fill, volume 64^3, 8 calls in a row",
            speedup,
        ));
        rows.push((
            "par_fill multiband, 8 bands, volume 64^3",
            "fill multiband, 8 bands, volume 64^3",
            speedup,
        ));
    }

    println!("| case | ns/sample | against | ns/sample | ratio | target | met |");
    println!("|---|---:|---|---:|---:|---:|:---:|");
    for (ours, theirs, target) in rows {
        let (a, b) = (ns(ours), ns(theirs));
        let ratio = a / b;
        let (target_text, met) = match target {
            Some(t) => (format!("≤ {t:.2}"), if ratio <= t { "yes" } else { "no" }),
            None => ("".to_string(), ""),
        };
        println!(
            "| {ours} | {} | {theirs} | {} | {ratio:.3} | {target_text} | {met} |",
            format_ns(a),
            format_ns(b)
        );
    }
    println!();
    println!(
        "Median of {rounds} interleaved rounds (generation: of {} and {}); {} thread(s) available.",
        rounds.min(5),
        rounds.min(3),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!("{}", machine_line());
}

/// The CPU, and the path the batched rows took: `sample_points` and the point fills use
/// their lane-wise arithmetic on targets with vector units, compiled for the target features
/// of this build (no run-time dispatch: docs/design.md, "Batches of points").
fn machine_line() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".to_string());
    let compiled: Vec<&str> = [
        ("sse2", cfg!(target_feature = "sse2")),
        ("sse4.1", cfg!(target_feature = "sse4.1")),
        ("avx", cfg!(target_feature = "avx")),
        ("avx2", cfg!(target_feature = "avx2")),
        ("neon", cfg!(target_feature = "neon")),
        ("simd128", cfg!(target_feature = "simd128")),
    ]
    .into_iter()
    .filter_map(|(name, on)| on.then_some(name))
    .collect();
    #[cfg(target_arch = "x86_64")]
    let available: Vec<&str> = [
        ("avx2", std::arch::is_x86_feature_detected!("avx2")),
        ("fma", std::arch::is_x86_feature_detected!("fma")),
        ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
    ]
    .into_iter()
    .filter_map(|(name, on)| on.then_some(name))
    .collect();
    #[cfg(not(target_arch = "x86_64"))]
    let available: Vec<&str> = Vec::new();
    format!(
        "CPU: {cpu} ({arch}); batched path: lane-wise arithmetic compiled for [{}]; the CPU also has [{}], unused by this build.",
        compiled.join(", "),
        available.join(", "),
        arch = std::env::consts::ARCH,
    )
}

fn format_ns(ns: f64) -> String {
    if ns >= 100.0 {
        format!("{ns:.0}")
    } else if ns >= 10.0 {
        format!("{ns:.1}")
    } else {
        format!("{ns:.2}")
    }
}
