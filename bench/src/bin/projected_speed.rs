//! Times `sample` and `sample_projected` on the same N = 32 tile side by side in one run and
//! prints ns/sample and the ratio projected / plain (the crate's speed target: at most 5).
//!
//! `cargo run --release -p wavelet-noise-bench --bin projected_speed [rounds]`. Every case is timed once per
//! round on its next slice of points, sized so that each takes about half a millisecond: the
//! rounds interleave the cases finely (so a change of machine load hits all of them alike) and
//! the table shows the median of the rounds.

use std::hint::black_box;
use std::time::Instant;

use wavelet_noise::Tile;

/// Points in all.
const POINTS: usize = 1 << 16;
/// Points per round of `sample`, and of the projected cases.
const PLAIN_CHUNK: usize = 8192;
const PROJECTED_CHUNK: usize = 512;

use wavelet_noise_testkit::rng::Points as Uniform;

fn median(times: &mut [f64]) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(301);
    let tile = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 2005).expect("buffer");
    let mut u = Uniform(0x5eed_0001);
    let points: Vec<[f32; 3]> = (0..POINTS)
        .map(|_| [0, 1, 2].map(|_| (u.unit() * 200.0) as f32))
        .collect();
    let mut u = Uniform(0x5eed_0002);
    let normals: Vec<[f32; 3]> = (0..POINTS)
        .map(|_| {
            let z = 2.0 * u.unit() - 1.0;
            let rho = (1.0 - z * z).max(0.0).sqrt();
            let a = std::f64::consts::TAU * u.unit();
            [(rho * a.cos()) as f32, (rho * a.sin()) as f32, z as f32]
        })
        .collect();
    let fixed = [0.3f32, -0.4, 0.866];

    type Run<'a> = Box<dyn Fn(usize) -> f32 + 'a>;
    let chunk = |size: usize, round: usize| {
        let at = round * size % POINTS;
        at..at + size
    };
    let cases: Vec<(&str, usize, Run)> = vec![
        (
            "sample",
            PLAIN_CHUNK,
            Box::new(|r| {
                let p = &points[chunk(PLAIN_CHUNK, r)];
                p.iter().map(|&p| tile.sample(black_box(p))).sum()
            }),
        ),
        (
            "sample_projected, random normals",
            PROJECTED_CHUNK,
            Box::new(|r| {
                let range = chunk(PROJECTED_CHUNK, r);
                let pn = points[range.clone()].iter().zip(&normals[range]);
                pn.map(|(&p, &n)| tile.sample_projected(black_box(p), n))
                    .sum()
            }),
        ),
        (
            "sample_projected, fixed normal",
            PROJECTED_CHUNK,
            Box::new(|r| {
                let f = |p| tile.sample_projected(black_box(p), fixed);
                points[chunk(PROJECTED_CHUNK, r)]
                    .iter()
                    .map(|&p| f(p))
                    .sum()
            }),
        ),
        (
            "sample_projected, normal +z",
            PROJECTED_CHUNK,
            Box::new(|r| {
                let f = |p| tile.sample_projected(black_box(p), [0.0, 0.0, 1.0]);
                points[chunk(PROJECTED_CHUNK, r)]
                    .iter()
                    .map(|&p| f(p))
                    .sum()
            }),
        ),
    ];

    let mut times = vec![Vec::new(); cases.len()];
    let mut keep = 0.0f32;
    for round in 0..rounds {
        for (t, (_, size, run)) in times.iter_mut().zip(&cases) {
            let start = Instant::now();
            keep += run(round);
            t.push(start.elapsed().as_secs_f64() * 1e9 / *size as f64);
        }
    }
    black_box(keep);
    let medians: Vec<f64> = times.iter_mut().map(|t| median(t)).collect();
    println!("| case | ns/sample (median of {rounds}) | / sample |");
    println!("|---|---:|---:|");
    for ((name, _, _), m) in cases.iter().zip(&medians) {
        println!("| {name} | {m:.1} | {:.2}x |", m / medians[0]);
    }
}
