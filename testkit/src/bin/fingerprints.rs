//! Prints the determinism fingerprints (FNV-1a over the `f32` bits of tiles and of values sampled
//! from them), one `label: hash` line each. `.ci/determinism.sh` runs it in debug, release and
//! release with `-C target-cpu=native` and fails unless all three print the same lines;
//! `tests/stability/` pins the same hashes.
//!
//! ```text
//! cargo run --release -p wavelet-noise-testkit --bin fingerprints
//! ```

use wavelet_noise_testkit::determinism;

fn main() {
    for (label, hash) in determinism::all() {
        println!("{label}: {hash:016x}");
    }
}
