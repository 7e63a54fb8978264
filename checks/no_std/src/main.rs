//! Builds a 16^3 tile in a stack buffer without std or alloc, samples it, and checks the
//! tile's bits against the hash pinned for the std build (`golden::TILE_HASHES[0]`, the table
//! of the test kit that tests/suite/basics.rs checks).
//! Exit status 0 and a `no_std tile hash ...` line mean the no_std build gives the same bits
//! as the std build.
#![no_std]
#![no_main]

extern crate wavelet_noise_no_std_check;

use wavelet_noise_testkit::golden;

use wavelet_noise::filter::{AnalysisFilter, Truncation};
use wavelet_noise::{Bands, Decorrelation, GenerateOptions, Tile};

/// The pinned tile this check rebuilds: `16^3`, seed 0.
const GOLDEN: golden::GoldenTile = golden::TILE_HASHES[0];

#[link(name = "c")]
extern "C" {
    fn write(fd: i32, buf: *const u8, count: usize) -> isize;
}

fn print(bytes: &[u8]) {
    // SAFETY: `bytes` is a valid, initialised buffer of `bytes.len()` bytes for the duration
    // of the call; fd 1 is stdout and `write` does not retain the pointer.
    unsafe {
        write(1, bytes.as_ptr(), bytes.len());
    }
}

fn hex(mut v: u64, out: &mut [u8; 16]) {
    for slot in out.iter_mut().rev() {
        *slot = b"0123456789abcdef"[(v & 0xf) as usize];
        v >>= 4;
    }
}

#[no_mangle]
extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    if (GOLDEN.n, GOLDEN.d) != (16, 3) {
        return 2;
    }
    let tile = match Tile::<_, 16, 3>::generate([0.0f32; 4096], GOLDEN.seed) {
        Ok(t) => t,
        Err(_) => return 2,
    };
    let h = golden::fnv1a(tile.coefficients());
    let bands = match Bands::new(-3, [1.0, 0.5, 0.25, 0.125]) {
        Ok(b) => b,
        Err(_) => return 2,
    };
    // The accuracy knobs: a short analysis filter and rotated bands.
    let short = match AnalysisFilter::exact(4, Truncation::Drop) {
        Ok(f) => GenerateOptions::new().with_filter(f),
        Err(_) => return 2,
    };
    let fast = match Tile::<_, 8, 2>::generate_with([0.0f32; 64], 0, &short) {
        Ok(t) => t,
        Err(_) => return 2,
    };
    let rotated = bands.with_decorrelation(Decorrelation::Rotations);
    let v = tile.sample([1.25f32, 2.5, 3.75])
        + tile.sample_projected([1.25f32, 2.5, 3.75], [0.0, 0.6, 0.8])
        + tile.multiband([1.25f32, 2.5, 3.75], &bands, -2.0)
        + tile.multiband([1.25f32, 2.5, 3.75], &rotated, -2.0)
        + fast.multiband([1.25f32, 2.5], &rotated, -2.0);
    let mut digits = [0u8; 16];
    hex(h, &mut digits);
    print(b"no_std tile hash 0x");
    print(&digits);
    print(if h == GOLDEN.hash {
        b" (matches std)\n"
    } else {
        b" (DIFFERS from std)\n"
    });
    if h == GOLDEN.hash && v.is_finite() {
        0
    } else {
        1
    }
}
