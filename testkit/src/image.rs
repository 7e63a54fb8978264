//! 8-bit PNG output of images (through the `png` crate).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Write a grey image, mapping `[-range, range]` to black..white.
pub fn write_grey(path: &Path, img: &[f32], w: usize, h: usize, range: f32) -> std::io::Result<()> {
    let bytes: Vec<u8> = img
        .iter()
        .map(|&v| ((v / range * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8)
        .collect();
    write_png(path, &bytes, w, h, png::ColorType::Grayscale)
}

/// Write 8-bit pixels (`Grayscale` or `Rgb`).
pub fn write_png(
    path: &Path,
    bytes: &[u8],
    w: usize,
    h: usize,
    color: png::ColorType,
) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let file = BufWriter::new(File::create(path)?);
    let mut enc = png::Encoder::new(file, w as u32, h as u32);
    enc.set_color(color);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(std::io::Error::other)?;
    writer
        .write_image_data(bytes)
        .map_err(std::io::Error::other)?;
    Ok(())
}
