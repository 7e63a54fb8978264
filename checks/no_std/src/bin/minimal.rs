//! The smallest useful no_std program, for the `.text` budget (.ci/budgets.sh): it generates a
//! 16^3 tile in a stack buffer and samples it once. The seed and the point come from `argc`,
//! so that nothing can be evaluated at compile time; the exit status is 0 for a finite value.
#![no_std]
#![no_main]

extern crate wavelet_noise_no_std_check;

use wavelet_noise::Tile;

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
