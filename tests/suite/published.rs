//! The published pipeline (the transcription of the paper's `GenerateNoiseTile` in
//! testkit/src/published.rs) against the crate's tiles: with the odd-offset copy aligned it
//! gives the crate's tiles bit for bit, and with the copy as the paper prints it (`ix`
//! outermost) it gives other tiles, which differ from the crate's by exactly the transposition
//! of the copied term. The transcription is 3D only, as the paper's code is.

use wavelet_noise_testkit::published;

use published::{generate_noise_tile, generate_noise_tile_with, OddOffsetCopy};
use wavelet_noise::Tile;

/// The crate's `N^3` tile for `seed`.
fn crate_tile<const N: usize>(seed: u64) -> Vec<f32> {
    Tile::<_, N, 3>::generate(vec![0.0f32; N * N * N], seed)
        .unwrap()
        .into_inner()
}

/// The paper's odd offset: `n / 2`, made odd.
fn published_offset(n: usize) -> usize {
    let o = n / 2;
    if o.is_multiple_of(2) {
        o + 1
    } else {
        o
    }
}

/// The crate's odd offset: the paper's, except `n / 2 + 2` for an odd `n / 2 > 1` (the paper's
/// `n / 2` is then half the period, and the tile would repeat along the diagonal).
fn crate_offset(n: usize) -> usize {
    match published_offset(n) {
        o if o == n / 2 && n > 2 => o + 2,
        o => o,
    }
}

/// `pre` plus the copy whose value at `(x, y, z)` is `pre` at `source(x, y, z)`, summed as the
/// pipeline sums (`noise[i] += temp1[i]`). Axis 0 is fastest, in the crate and the paper alike.
fn plus_copy(
    pre: &[f32],
    n: usize,
    source: impl Fn(usize, usize, usize) -> (usize, usize, usize),
) -> Vec<f32> {
    let mut out = vec![0.0f32; n * n * n];
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let (sx, sy, sz) = source(x, y, z);
                let i = x + y * n + z * n * n;
                out[i] = pre[i] + pre[sx + sy * n + sz * n * n];
            }
        }
    }
    out
}

fn bits(values: &[f32]) -> Vec<u32> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// The step-4 tile (before any odd-offset copy) and the shift `w(v) = (v + o) mod N`.
fn step_four<const N: usize>(seed: u64, o: usize) -> (Vec<f32>, impl Fn(usize) -> usize) {
    let pre = generate_noise_tile_with(N as i32, seed, OddOffsetCopy::Skipped).data;
    (pre, move |v: usize| (v + o) % N)
}

/// The crate's tile is the step-4 tile plus that tile shifted by the crate's offset along every
/// axis; where that offset is the paper's (`N = 0 mod 4`, and `N = 2`) the aligned pipeline
/// gives it bit for bit, and where it is not (`N = 2 mod 4`) a different tile.
fn aligned_is_the_crates<const N: usize>(seed: u64) {
    let ours = crate_tile::<N>(seed);
    let (pre, w) = step_four::<N>(seed, crate_offset(N));
    let shifted = plus_copy(&pre, N, |x, y, z| (w(x), w(y), w(z)));
    assert_eq!(bits(&shifted), bits(&ours), "N = {N}, seed {seed}: shifted");
    let aligned = generate_noise_tile(N as i32, seed);
    assert_eq!(aligned.n, N as i32);
    if crate_offset(N) == published_offset(N) {
        assert_eq!(
            bits(&aligned.data),
            bits(&ours),
            "N = {N}, seed {seed}: the aligned pipeline"
        );
    } else {
        assert_ne!(bits(&aligned.data), bits(&ours), "N = {N}, seed {seed}");
    }
}

/// The loop as printed adds the step-4 tile shifted and transposed (x and z swapped), so it
/// agrees with the aligned pipeline (the crate's tile, for `N = 0 mod 4`) on the plane x == z,
/// where the transposition is the identity, and is another tile off it (two distinct
/// Gaussian-derived terms almost never round to the same sum).
fn printed_is_transposed<const N: usize>(seed: u64) {
    let ours = generate_noise_tile(N as i32, seed).data;
    let (pre, w) = step_four::<N>(seed, published_offset(N));
    let printed = generate_noise_tile_with(N as i32, seed, OddOffsetCopy::Published).data;
    let transposed = plus_copy(&pre, N, |x, y, z| (w(z), w(y), w(x)));
    assert_eq!(
        bits(&printed),
        bits(&transposed),
        "N = {N}, seed {seed}: the printed copy is the transposed one"
    );
    let (mut off_plane, mut differ) = (0usize, 0usize);
    for z in 0..N {
        for y in 0..N {
            for x in 0..N {
                let i = x + y * N + z * N * N;
                if x == z {
                    assert_eq!(printed[i].to_bits(), ours[i].to_bits(), "({x}, {y}, {z})");
                } else {
                    off_plane += 1;
                    differ += usize::from(printed[i].to_bits() != ours[i].to_bits());
                }
            }
        }
    }
    println!("published: N = {N}, seed {seed}: {differ} of {off_plane} off-plane values differ");
    assert!(
        differ * 100 >= off_plane * 99,
        "N = {N}, seed {seed}: only {differ} of {off_plane} off-plane values differ"
    );
}

#[test]
fn published_pipeline_with_the_aligned_copy_is_the_crates_tile() {
    aligned_is_the_crates::<2>(5);
    aligned_is_the_crates::<4>(3);
    aligned_is_the_crates::<6>(2005);
    aligned_is_the_crates::<16>(0);
    aligned_is_the_crates::<16>(7);
    aligned_is_the_crates::<32>(1);
}

#[test]
fn published_odd_offset_copy_is_transposed() {
    printed_is_transposed::<2>(5);
    printed_is_transposed::<4>(3);
    printed_is_transposed::<6>(2005);
    printed_is_transposed::<16>(0);
    printed_is_transposed::<16>(7);
    printed_is_transposed::<32>(1);
}
