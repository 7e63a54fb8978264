//! The smallest useful no_std program, for the `.text` budget (.ci/budgets.sh): it generates a
//! 16^3 tile in a stack buffer and samples it once. The seed and the point come from `argc`,
//! so that nothing can be evaluated at compile time; the exit status is 0 for a finite value.
#![no_std]
#![no_main]

use wavelet_noise::Tile;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

// core ships with unwind tables that name this symbol; nothing unwinds under panic = "abort".
#[no_mangle]
extern "C" fn rust_eh_personality() {}

// The C runtime's start-up code (`_start` calls `__libc_start_main`, which calls `main`).
#[link(name = "c")]
extern "C" {}

#[no_mangle]
extern "C" fn main(argc: i32, _argv: *const *const u8) -> i32 {
    let Ok(tile) = Tile::<_, 16, 3>::generate([0.0f32; 4096], argc as u64) else {
        return 2;
    };
    let v = tile.sample([argc as f32 * 0.37, 1.5, 2.25]);
    if v.is_finite() {
        0
    } else {
        1
    }
}
