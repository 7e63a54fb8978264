//! Prints the determinism fingerprints (FNV-1a over the `f32` bits of tiles and of values sampled
//! from them) and the mode pins (every other evaluation path of `f64` points), one
//! `label: hash` line each. `.ci/determinism.sh` runs it in debug, release and release with
//! `-C target-cpu=native` and fails unless all three print the same lines; `tests/stability/`
//! and `tests/modes.rs` pin the same hashes.
//!
//! ```text
//! cargo run --release -p wavelet-noise-testkit --bin fingerprints
//! ```

use wavelet_noise_testkit::{determinism, modes};

fn main() {
    for (label, hash) in determinism::all().into_iter().chain(modes::all()) {
        println!("{label}: {hash:016x}");
    }
}
