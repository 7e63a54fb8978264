//! The baseline of the `.text` budget (.ci/budgets.sh): the same `#![no_std] #![no_main]`
//! scaffolding as `minimal.rs` without the crate, so that the C runtime's start-up code the
//! linker adds to every host executable can be told apart from the crate's code.
#![no_std]
#![no_main]

extern crate wavelet_noise_no_std_check;

#[no_mangle]
extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    0
}
