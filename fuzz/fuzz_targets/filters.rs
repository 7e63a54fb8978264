#![no_main]
//! `cargo +nightly fuzz run filters`: see `check_filters` in fuzz/src/checks/ for the invariants.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| wavelet_noise_fuzz::check_filters(data));
