//! The baseline of the `.text` budget (.ci/budgets.sh): the same `#![no_std] #![no_main]`
//! scaffolding as `minimal.rs` without the crate, so that the C runtime's start-up code the
//! linker adds to every host executable can be told apart from the crate's code.
#![no_std]
#![no_main]

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
extern "C" fn rust_eh_personality() {}

// The C runtime's start-up code (`_start` calls `__libc_start_main`, which calls `main`).
#[link(name = "c")]
extern "C" {}

#[no_mangle]
extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    0
}
