//! What every `#![no_std] #![no_main]` host binary of this crate needs besides its `main`: a
//! panic handler, the unwinding personality symbol core's unwind tables name, and the C
//! runtime's start-up code (`_start` calls `__libc_start_main`, which calls `main`). Each
//! binary links it with `extern crate wavelet_noise_no_std_check;`.
#![no_std]

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

// Nothing unwinds under panic = "abort"; the symbol only has to exist.
#[no_mangle]
extern "C" fn rust_eh_personality() {}

#[link(name = "c")]
extern "C" {}
