//! The flash-baked tile: the 16³ tile of the golden table (`golden::TILE_HASHES[0]`), generated
//! on the host by build.rs and compiled in as a `static` of plain data, which the linker places
//! in `.rodata`, in flash. `Tile::from_coefficients(&FLASH_TABLE[..])` borrows it: no RAM for
//! the coefficients and no generation at boot, only the variance pass of `from_coefficients`.
//! The firmware checks the table's hash against the pin and against the tile it generates.

/// The coefficients, index `x0 + 16 * (x1 + 16 * x2)`.
pub static FLASH_TABLE: [f32; 4096] = include!(concat!(env!("OUT_DIR"), "/flash_table.rs"));
