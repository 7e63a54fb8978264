//! Puts memory.x where cortex-m-rt's link.x finds it, and bakes the flash table: the 16³ tile of
//! the golden table (`golden::TILE_HASHES[0]`), generated here on the host by the same crate,
//! written as a Rust array literal that src/flash.rs includes. Printing with `{:?}` round-trips
//! every `f32` exactly; the firmware checks the table's hash against the pin and against the
//! tile it generates itself.
use std::{env, fmt::Write as _, fs, path::PathBuf};

use wavelet_noise::Tile;
use wavelet_noise_testkit::golden;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    fs::copy("memory.x", out.join("memory.x")).expect("memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");

    let pin = golden::TILE_HASHES[0];
    assert_eq!((pin.n, pin.d), (16, 3), "the flash table is the 16^3 pin");
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], pin.seed).expect("tile");
    let mut src = String::from("[\n");
    for row in tile.coefficients().chunks(8) {
        src.push_str("   ");
        for v in row {
            write!(src, " {v:?},").expect("write");
        }
        src.push('\n');
    }
    src.push_str("]\n");
    fs::write(out.join("flash_table.rs"), src).expect("flash_table.rs");
}
