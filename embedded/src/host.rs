//! Talking to the host through Arm semihosting (`bkpt 0xab` on M-profile): text to qemu's
//! stdout and the exit status of the run, so that CI sees a failed check as a failed step.

use core::fmt;

/// SYS_WRITE0: write a NUL-terminated string to the debug console.
const SYS_WRITE0: usize = 0x04;
/// SYS_EXIT_EXTENDED: stop with a reason and a status (qemu passes the status on as its own
/// exit status; plain SYS_EXIT on 32-bit Arm can only say "success" or "failure").
const SYS_EXIT_EXTENDED: usize = 0x20;
/// ADP_Stopped_ApplicationExit: the program ended by itself.
const APPLICATION_EXIT: usize = 0x20026;

/// One semihosting call.
///
/// # Safety
/// `arg` must be what the operation `op` expects (a pointer to its parameter block or string).
unsafe fn call(op: usize, arg: usize) -> usize {
    let ret;
    // SAFETY (of the asm itself): the breakpoint traps into the debugger (qemu), which reads
    // r0/r1 and writes r0; no other register or memory the compiler knows of changes.
    unsafe {
        core::arch::asm!("bkpt #0xab", inout("r0") op => ret, in("r1") arg, options(nostack));
    }
    ret
}

/// The console: `write!(Console, ...)` prints through SYS_WRITE0, 127 bytes at a time.
pub struct Console;

impl fmt::Write for Console {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let mut buf = [0u8; 128];
        for chunk in s.as_bytes().chunks(buf.len() - 1) {
            buf[..chunk.len()].copy_from_slice(chunk);
            buf[chunk.len()] = 0;
            // SAFETY: `buf` is NUL-terminated within its length and lives across the call.
            unsafe {
                call(SYS_WRITE0, buf.as_ptr() as usize);
            }
        }
        Ok(())
    }
}

/// Prints a formatted line on the host's stdout.
#[macro_export]
macro_rules! println {
    ($($arg:tt)*) => {{
        use core::fmt::Write as _;
        let _ = writeln!($crate::host::Console, $($arg)*);
    }};
}

/// Ends the run: qemu exits with `status`.
pub fn exit(status: u32) -> ! {
    let block = [APPLICATION_EXIT, status as usize];
    loop {
        // SAFETY: the parameter block is two words, reason then status, as the call expects.
        unsafe {
            call(SYS_EXIT_EXTENDED, block.as_ptr() as usize);
        }
    }
}
