#![no_main]
//! `cargo +nightly fuzz run fills`: see `check_fills` in fuzz/src/checks/ for the invariants.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| wavelet_noise_fuzz::check_fills(data));
