//! Generates one 128^3 tile and nothing else, for measuring generation time and peak memory:
//! `cargo build --release --example generate && /usr/bin/time -v target/release/examples/generate`
//! (`par` as argument uses `Tile::par_generate`, with `--features rayon`).

use std::time::Instant;
use wavelet_noise::Tile;

const N: usize = 128;

fn main() -> Result<(), wavelet_noise::Error> {
    let parallel = std::env::args().nth(1).as_deref() == Some("par");
    let buffer = vec![0.0f32; N * N * N];
    let start = Instant::now();
    let tile = if parallel {
        par_generate(buffer)?
    } else {
        Tile::<_, N, 3>::generate(buffer, 2005)?
    };
    let elapsed = start.elapsed();
    println!(
        "{} N = {N}, D = 3: {:.1} ms, variance {:.4}, projected variance {:.4}",
        if parallel { "par_generate" } else { "generate" },
        elapsed.as_secs_f64() * 1e3,
        tile.variance(),
        tile.projected_variance()
    );
    Ok(())
}

#[cfg(feature = "rayon")]
fn par_generate(buffer: Vec<f32>) -> Result<Tile<Vec<f32>, N, 3>, wavelet_noise::Error> {
    Tile::par_generate(buffer, 2005, &wavelet_noise::GenerateOptions::new())
}

#[cfg(not(feature = "rayon"))]
fn par_generate(_: Vec<f32>) -> Result<Tile<Vec<f32>, N, 3>, wavelet_noise::Error> {
    eprintln!("`par` needs the rayon feature: cargo run --release --features rayon --example generate par");
    std::process::exit(2)
}
