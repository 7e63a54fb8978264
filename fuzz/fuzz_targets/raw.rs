#![no_main]
//! `cargo +nightly fuzz run raw`: see `check_raw` in fuzz/src/checks/ for the invariants.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| wavelet_noise_fuzz::check_raw(data));
