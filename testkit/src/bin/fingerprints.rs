//! Prints the determinism fingerprints (FNV-1a over the `f32` bits of tiles and of values sampled
//! from them) and the mode pins (every other evaluation path of `f64` points), one
//! `label: hash` line each. `.ci/determinism.sh` runs it in debug, release and release with
//! `-C target-cpu=native` and fails unless all three print the same lines; `.ci/cross.sh` runs
//! it on other architectures and on wasm32; `tests/suite/stability/` and `tests/modes.rs` pin the same
//! hashes. With `--pinned` it prints the pinned tables (`golden::FINGERPRINTS`, then
//! `golden::MODES`) in the same form instead, so that a script can compare a run with the pins
//! by `diff`.
//!
//! ```text
//! cargo run --release -p wavelet-noise-testkit --bin fingerprints
//! cargo run --release -p wavelet-noise-testkit --bin fingerprints -- --pinned
//! ```

use std::process::ExitCode;

use wavelet_noise_testkit::{determinism, golden, modes};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let lines: Vec<(&str, u64)> = match args.as_slice() {
        [] => determinism::all().into_iter().chain(modes::all()).collect(),
        [flag] if flag == "--pinned" => golden::FINGERPRINTS
            .iter()
            .chain(golden::MODES.iter())
            .copied()
            .collect(),
        _ => {
            eprintln!("usage: fingerprints [--pinned]");
            return ExitCode::from(2);
        }
    };
    for (label, hash) in lines {
        println!("{label}: {hash:016x}");
    }
    ExitCode::SUCCESS
}
