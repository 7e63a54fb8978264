//! Counting instructions. Under `qemu-system-arm -icount shift=0` every instruction advances
//! the virtual clock by 1 ns, and the MPS2 board's CMSDK APB timer 0 counts that clock down at
//! 25 MHz: one tick per 40 instructions. Each figure is the mean over enough repetitions that
//! the tick (and the loop around the calls, measured and subtracted) weighs under 0.1 %.
//! [`calibrate`] checks the premise on a loop of known length before anything is trusted.

use core::ptr::{read_volatile, write_volatile};

/// CMSDK APB timer 0 of the MPS2 (AN385/AN386 memory map).
const TIMER0: usize = 0x4000_0000;
const CTRL: usize = TIMER0;
const VALUE: usize = TIMER0 + 0x04;
const RELOAD: usize = TIMER0 + 0x08;

/// Instructions per timer tick: a 25 MHz timer on a 1 GHz virtual instruction clock.
pub const PER_TICK: u64 = 40;

/// Instructions one measurement should span, so that one tick is at most 1/25 000 of it.
pub const SPAN: u64 = 1_000_000;

/// Starts timer 0 counting down from `u32::MAX`, free-running.
pub fn start() {
    // SAFETY: the timer's registers, at the addresses of the board's memory map; nothing else
    // in this program uses the timer.
    unsafe {
        write_volatile(CTRL as *mut u32, 0);
        write_volatile(RELOAD as *mut u32, u32::MAX);
        write_volatile(VALUE as *mut u32, u32::MAX);
        write_volatile(CTRL as *mut u32, 1);
    }
}

/// The timer's current count (it counts down).
#[inline(always)]
fn now() -> u32 {
    // SAFETY: a read of the timer's VALUE register.
    unsafe { read_volatile(VALUE as *const u32) }
}

/// Instructions spent in `reps` calls of `f`, loop included.
#[inline(never)]
fn run(reps: u32, f: &mut dyn FnMut()) -> u64 {
    let t0 = now();
    for _ in 0..reps {
        f();
    }
    let t1 = now();
    u64::from(t0.wrapping_sub(t1)) * PER_TICK
}

/// Instructions of one call of `f` (to the tick).
pub fn once(f: &mut dyn FnMut()) -> u64 {
    run(1, f)
}

/// Instructions per call of `f`, which took about `once` instructions: the mean over as many
/// calls as make about [`SPAN`] instructions, less the loop's own cost per iteration.
pub fn per_call(f: &mut dyn FnMut(), once: u64) -> u64 {
    let reps = (SPAN / once.max(PER_TICK)).clamp(1, 100_000) as u32;
    let total = run(reps, f);
    let empty = run(reps, &mut || core::hint::black_box(()));
    total.saturating_sub(empty) / u64::from(reps)
}

/// A loop of exactly `2 * n` instructions (`subs`, `bne`), plus the moves around it.
#[inline(never)]
fn known_loop(n: u32) {
    // SAFETY: register arithmetic only.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {0}, {0}, #1",
            "bne 2b",
            inout(reg) n => _,
            options(nomem, nostack),
        );
    }
}

/// Whether the clock counts instructions: a loop of 2 000 000 instructions must measure
/// within 0.1 % (`-icount shift=0` missing, another timer rate or another board fail here).
/// Returns the measured figure.
pub fn calibrate() -> Result<u64, u64> {
    let n = 1_000_000;
    let measured = run(1, &mut || known_loop(core::hint::black_box(n)));
    let expected = 2 * u64::from(n);
    if measured.abs_diff(expected) <= expected / 1000 {
        Ok(measured)
    } else {
        Err(measured)
    }
}
