#![no_main]
//! `cargo +nightly fuzz run tiles3d`: see `check_tiles3d` in fuzz/src/checks/ for the invariants.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| wavelet_noise_fuzz::check_tiles3d(data));
