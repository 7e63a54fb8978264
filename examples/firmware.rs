//! A firmware-style tile: fixed-size storage, no heap, no `std` in the noise path.
//!
//! Everything in `mod firmware` below uses only `core`, `wavelet_noise` and `heapless`, the
//! way a `#![no_std]` microcontroller build would (checks/no_std proves the crate itself links
//! without std or an allocator); this file is an ordinary example binary only so that `main`
//! can print what it computed.
//!
//! It shows three ways to hold a tile:
//! - generated at boot into a local `[f32; 4096]` array (16 KiB of RAM for a 16³ tile);
//! - generated into a `heapless::Vec<f32, 4096>` (the same bits: the tile depends only on
//!   `(N, D, seed)`);
//! - baked at build time into a `static` table, which a microcontroller keeps in flash, and
//!   wrapped with `Tile::from_coefficients(&FLASH_TABLE[..])`: no RAM for the coefficients and
//!   no generation at boot. `cargo run --example firmware -- --print-table` prints that table.
//!
//! `cargo run --example firmware`

mod firmware {
    use heapless::Vec;
    use wavelet_noise::{Bands, Error, Tile};

    /// Tile size and coefficient count of the boot-time tile: 16³ = 4096 values, 16 KiB.
    pub const N: usize = 16;
    pub const LEN: usize = N * N * N;

    /// Seed of every tile here.
    pub const SEED: u64 = 2005;

    /// An 8x8 2D tile for seed 2005, index `x0 + 8 * x1`, as `--print-table` prints it. In
    /// firmware a `static` of plain data is placed in flash (`.rodata`), so borrowing it costs
    /// no RAM. A real build would generate this file from a build script or the host tool
    /// (`Tile::generate` gives the same bits on the host as on the device) and `include!` it.
    pub static FLASH_TABLE: [f32; 64] = [
        1.7370971,
        -2.4463854,
        -0.040041298,
        -0.14063996,
        0.5754266,
        -0.44264084,
        0.7399205,
        -2.6091652,
        3.2941666,
        -0.20159787,
        1.7548234,
        0.48327327,
        1.1945289,
        -1.3544884,
        0.66543096,
        -1.0656562,
        -0.6098918,
        -1.4833865,
        -0.89929134,
        -0.8231289,
        -0.35403198,
        0.4751053,
        0.3764699,
        -0.68770677,
        -0.91379493,
        1.0019187,
        -0.84438056,
        2.4281664,
        -1.9696225,
        -2.1642036,
        0.2586314,
        1.6608891,
        -0.67885315,
        0.12939441,
        -1.2530996,
        2.4611828,
        1.4529145,
        0.43870363,
        3.0066714,
        -0.7966648,
        0.8668605,
        0.3806661,
        -0.45355964,
        0.3535193,
        -3.8829014,
        0.48599228,
        -2.7009637,
        0.17997769,
        -2.712246,
        2.3612647,
        -0.29153693,
        -0.47440952,
        1.2247558,
        1.6074684,
        0.36499637,
        -0.20824957,
        -0.12329729,
        1.401305,
        -0.42095554,
        -0.7055605,
        -0.77343917,
        -0.1880969,
        1.4092147,
        -0.056844115,
    ];

    /// The flash table as a tile: borrows the `static`, checks the values and computes the
    /// tile's variance (one pass over 64 values).
    pub fn flash_tile() -> Result<Tile<&'static [f32], 8, 2>, Error> {
        Tile::from_coefficients(&FLASH_TABLE[..])
    }

    /// A 16³ tile generated into a stack array (the array moves into the tile; the caller
    /// decides where the tile lives: stack, a `static` cell, a RAM section).
    pub fn array_tile() -> Result<Tile<[f32; LEN], N, 3>, Error> {
        Tile::generate([0.0f32; LEN], SEED)
    }

    /// The same tile in a `heapless::Vec` (capacity 4096, length set to 4096 first: a tile
    /// needs exactly N^D values).
    pub fn heapless_tile() -> Result<Tile<Vec<f32, LEN>, N, 3>, Error> {
        let mut storage: Vec<f32, LEN> = Vec::new();
        // Cannot fail: the length equals the capacity.
        let _ = storage.resize(LEN, 0.0);
        Tile::generate(storage, SEED)
    }

    /// One frame of a 32-pixel LED strip: 3D noise along the strip (x) and over time (z), in
    /// four octaves (2^-3 to 2^0 cycles per pixel), mapped to brightness 0..=255. The pixel
    /// footprint is one unit (`s = log2(1) = 0`), at which all four octaves are kept; a coarser
    /// strip (`s > 0`) would fade out the finest octave first instead of letting it flicker.
    pub fn led_frame<S: AsRef<[f32]>>(
        tile: &Tile<S, N, 3>,
        time: f32,
        out: &mut [u8; 32],
    ) -> Result<(), Error> {
        let bands = Bands::new(-4, [1.0, 0.5, 0.25, 0.125])?;
        for (i, led) in out.iter_mut().enumerate() {
            let p = [i as f32, 0.0, time];
            let v = tile.multiband(p, &bands, 0.0);
            // Multiband output has variance ~1; map ±2 sigma to the full range.
            let level = (v * 0.25 + 0.5) * 255.0;
            *led = if level <= 0.0 {
                0
            } else if level >= 255.0 {
                255
            } else {
                level as u8
            };
        }
        Ok(())
    }

    /// A few plain values and a gradient, for the printout.
    pub fn probe<S: AsRef<[f32]>>(tile: &Tile<S, N, 3>) -> (f32, f32, [f32; 3]) {
        let a = tile.sample([1.5f32, 2.25, 3.0]);
        let b = tile.sample_projected([1.5f32, 2.25, 3.0], [0.0, 0.0, 1.0]);
        let (_, g) = tile.sample_with_gradient([1.5f32, 2.25, 3.0]);
        (a, b, g)
    }
}

use wavelet_noise::Tile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().any(|a| a == "--print-table") {
        // The host tool: the same generate call, printed as Rust source for the flash table.
        let tile = Tile::<_, 8, 2>::generate([0.0f32; 64], firmware::SEED)?;
        println!("pub static FLASH_TABLE: [f32; 64] = [");
        for row in tile.coefficients().chunks(8) {
            let values: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            println!("    {},", values.join(", "));
        }
        println!("];");
        return Ok(());
    }

    let array = firmware::array_tile()?;
    let heapless = firmware::heapless_tile()?;
    let same = array.coefficients() == heapless.coefficients();
    println!(
        "16^3 tile: {} bytes of f32 in a [f32; {}] and in a heapless::Vec, same bits: {same}",
        core::mem::size_of_val(array.coefficients()),
        firmware::LEN
    );
    let (plain, projected, gradient) = firmware::probe(&array);
    println!("sample = {plain}, projected = {projected}, gradient = {gradient:?}");

    let mut frame = [0u8; 32];
    for step in 0..4 {
        firmware::led_frame(&heapless, step as f32 * 0.25, &mut frame)?;
        println!("led frame {step}: {frame:?}");
    }

    // The flash table must be the tile the device would generate: tile bits are part of the
    // crate's determinism promise, so a mismatch means a breaking change of the crate.
    let flash = firmware::flash_tile()?;
    let generated = Tile::<_, 8, 2>::generate([0.0f32; 64], firmware::SEED)?;
    let matches = flash
        .coefficients()
        .iter()
        .zip(generated.coefficients())
        .all(|(a, b)| a.to_bits() == b.to_bits());
    println!(
        "flash table (8x8, seed {}): same bits as generate: {matches}, sample(3.5, 1.25) = {}",
        firmware::SEED,
        flash.sample([3.5f32, 1.25])
    );
    if !same || !matches {
        return Err(
            "tile bits differ (regenerate the flash table with --print-table after a \
             deliberate change of the tile bits)"
                .into(),
        );
    }
    Ok(())
}
