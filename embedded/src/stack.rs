//! Stack high-water marks by painting: a non-inlined function fills the stack below its own
//! stack pointer with a pattern and returns; the measured call then runs over the paint, and
//! the lowest word no longer holding the pattern is how deep it went. Counted is everything
//! below the measuring frame's stack pointer: the call's frames and the closure's that makes
//! it (arguments passed by value, the returned value). What is passed by reference (tiles,
//! bands, point slices, output buffers: statics here) is not counted.

use core::ptr::read_volatile;
use core::sync::atomic::{AtomicUsize, Ordering};

/// The lowest address any measured call reached.
static LOWEST: AtomicUsize = AtomicUsize::new(usize::MAX);

/// The paint: an unlikely word (also written by `paint`'s assembly).
const PATTERN: u32 = 0xc3a5_5a3c;

/// How far below the stack pointer the paint reaches; a mark at the bottom is refused.
pub const PAINT_BYTES: usize = 256 * 1024;

/// The stack pointer.
#[inline(always)]
fn sp() -> usize {
    let sp: usize;
    // SAFETY: reads a register.
    unsafe { core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack)) };
    sp
}

/// Paints every word from `bottom` up to the stack pointer. In assembly and without a frame of
/// its own, so that nothing it must keep lies in the painted range (a Rust function may read
/// the stack pointer before pushing its return address).
#[unsafe(naked)]
extern "C" fn paint(bottom: usize) {
    core::arch::naked_asm!(
        "movw r1, #0x5a3c",
        "movt r1, #0xc3a5",
        "mov r2, sp",
        "1:",
        "cmp r0, r2",
        "bhs 2f",
        "str r1, [r0], #4",
        "b 1b",
        "2:",
        "bx lr",
    )
}

/// Bytes of stack `f` used, or `None` when the mark reached the bottom of the paint.
#[inline(never)]
pub fn used(f: &mut dyn FnMut()) -> Option<usize> {
    let top = sp();
    paint(top - PAINT_BYTES);
    f();
    let bottom = top - PAINT_BYTES;
    let mut a = bottom;
    // SAFETY: the region just painted, below this frame's stack pointer.
    while a < top && unsafe { read_volatile(a as *const u32) } == PATTERN {
        a += 4;
    }
    if a == bottom {
        None
    } else {
        LOWEST.fetch_min(a, Ordering::Relaxed);
        Some(top - a)
    }
}

/// The whole run's high-water mark: bytes from the reset stack pointer (the top of RAM) down
/// to the lowest word a measured call wrote.
pub fn deepest() -> usize {
    let start = core::ptr::addr_of!(_stack_start) as usize;
    start.saturating_sub(LOWEST.load(Ordering::Relaxed))
}

extern "C" {
    /// The end of `.bss` and `.uninit` (cortex-m-rt's link.x): the stack may grow down to it.
    static __sheap: u32;
    /// The initial stack pointer (cortex-m-rt's link.x: the top of RAM).
    static _stack_start: u32;
}

/// Whether the paint fits between the end of the statics and the stack pointer.
pub fn check_room() -> bool {
    let end = core::ptr::addr_of!(__sheap) as usize;
    sp() >= end + PAINT_BYTES + 4096
}

/// A frame of known size: `used` must measure it as 4096 bytes plus a little.
#[inline(never)]
pub fn known_frame() {
    let buf = [0x5au8; 4096];
    core::hint::black_box(&buf);
}
