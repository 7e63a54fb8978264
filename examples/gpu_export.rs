//! Exports a 2D and a 3D tile for GPU use: the raw little-endian f32 file (upload its body as an
//! `r32float` texture and sample it with wgsl/wavelet_noise.wgsl), 16-bit grayscale PNGs (one
//! image for the 2D tile, one slice per z for the 3D tile) and a JSON sidecar with the
//! offset/scale that maps the 16-bit samples back to coefficients. Then reads everything back
//! and prints the round-trip errors. Last, a seamless 300x200 texture of multiband noise (the
//! noise itself, not the coefficients) as a 16-bit PNG, for materials that tile it.
//!
//! `cargo run --example gpu_export [output-dir]` (default `out/`).

use wavelet_noise_testkit::png16;

use std::fs;
use std::path::Path;
use wavelet_noise::export::{
    image_shape, raw_len, read_raw, write_quantized_u16_be, write_raw, Quantization,
};
use wavelet_noise::{Bands, Seamless, Tile};

const SEED: u64 = 2005;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "out".into());
    let dir = Path::new(&dir);
    fs::create_dir_all(dir)?;

    let tile2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], SEED)?;
    export(dir, "tile2d_64", &tile2)?;
    let tile3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], SEED)?;
    export(dir, "tile3d_32", &tile3)?;
    seamless_texture(dir)?;
    println!(
        "wrote {}: load the .raw body (from byte 16) as an r32float texture and call \
         wavelet_noise_2d / wavelet_noise_3d from wgsl/wavelet_noise.wgsl",
        dir.display()
    );
    Ok(())
}

fn export<const N: usize, const D: usize>(
    dir: &Path,
    name: &str,
    tile: &Tile<Vec<f32>, N, D>,
) -> Result<(), Box<dyn std::error::Error>> {
    // Raw f32 file.
    let mut raw = vec![0u8; raw_len(N, D).ok_or("tile too large")?];
    write_raw(tile, &mut raw)?;
    let raw_name = format!("{name}.raw");
    fs::write(dir.join(&raw_name), &raw)?;

    // 16-bit PNGs: one image per N x N slice, in coefficient order.
    let q = Quantization::of_tile(tile);
    let mut samples = vec![0u8; 2 * tile.coefficients().len()];
    write_quantized_u16_be(tile.coefficients(), &q, &mut samples)?;
    let (width, height, count) = image_shape(N, D);
    let mut pngs = Vec::new();
    if count > 1 {
        fs::create_dir_all(dir.join(name))?;
    }
    for (k, image) in samples.chunks_exact(2 * width * height).enumerate() {
        let png_name = if count > 1 {
            format!("{name}/slice_{k:03}.png")
        } else {
            format!("{name}.png")
        };
        let file = png16::encode(image, width, height, q.offset(), q.scale())?;
        fs::write(dir.join(&png_name), file)?;
        pngs.push(png_name);
    }

    // Sidecar: how to read both formats back. Floats print in Rust's shortest round-trip form.
    let list = pngs
        .iter()
        .map(|p| format!("\"{p}\""))
        .collect::<Vec<_>>()
        .join(", ");
    let sidecar = format!(
        "{{\n  \"format\": \"wavelet-noise tile\",\n  \"n\": {N},\n  \"d\": {D},\n  \"seed\": {SEED},\n  \
         \"index\": \"x0 + n*(x1 + n*x2)\",\n  \"raw\": \"{raw_name}\",\n  \"raw_header_bytes\": 16,\n  \
         \"raw_body\": \"n^d little-endian f32\",\n  \"png\": [{list}],\n  \"png_layout\": \
         \"16-bit grayscale, width = axis 0, height = axis 1, one image per x2\",\n  \
         \"decode\": \"value = offset + scale * sample\",\n  \"offset\": {},\n  \"scale\": {},\n  \
         \"max_error\": {},\n  \"variance\": {}\n}}\n",
        q.offset(),
        q.scale(),
        q.max_error(),
        tile.variance()
    );
    fs::write(dir.join(format!("{name}.json")), sidecar)?;

    // Read everything back.
    let bytes = fs::read(dir.join(&raw_name))?;
    let back = read_raw::<_, N, D>(&bytes, vec![0.0f32; tile.coefficients().len()])?;
    let raw_identical = back
        .coefficients()
        .iter()
        .zip(tile.coefficients())
        .all(|(a, b)| a.to_bits() == b.to_bits());
    let mut worst = 0.0f32;
    for (k, png_name) in pngs.iter().enumerate() {
        let decoded = png16::decode(&fs::read(dir.join(png_name))?)?;
        let offset = decoded.offset.ok_or("offset chunk missing")?;
        let scale = decoded.scale.ok_or("scale chunk missing")?;
        for (i, &u) in decoded.samples.iter().enumerate() {
            let value = offset + scale * f32::from(u);
            worst = worst.max((value - tile.coefficients()[k * width * height + i]).abs());
        }
    }
    println!(
        "{name}: {} bytes raw (bits identical after reading back: {raw_identical}), {} PNG(s) \
         {width}x{height}, offset {} scale {:e}: max |png - coefficient| = {worst:e} \
         (bound {:e})",
        raw.len(),
        pngs.len(),
        q.offset(),
        q.scale(),
        q.max_error()
    );
    if !raw_identical || worst > q.max_error() {
        return Err("round trip outside the documented bounds".into());
    }
    Ok(())
}

/// `seamless_300x200.png`: six bands of a 2D tile (N = 16) over their period, 300 x 200 texels
/// that wrap, culled at the texel's width, quantised to 16 bits; read back, with the error
/// checked against the quantisation's bound and the seam checked to wrap.
fn seamless_texture(dir: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 16 * 16], SEED)?;
    let bands = Bands::new(-1, [1.0, 0.707, 0.5, 0.354, 0.25, 0.177])?;
    let (width, height) = (300, 200);
    let texture = Seamless::multiband(&tile, &bands, [0.0, 0.0], [width, height])?;
    let mut texels = vec![0.0f32; width * height];
    tile.fill(texture.grid(), &texture.eval(), &mut texels)?;
    let q = Quantization::of(&texels)?;
    let mut samples = vec![0u8; 2 * texels.len()];
    write_quantized_u16_be(&texels, &q, &mut samples)?;
    let name = "seamless_300x200.png";
    fs::write(
        dir.join(name),
        png16::encode(&samples, width, height, q.offset(), q.scale())?,
    )?;
    let decoded = png16::decode(&fs::read(dir.join(name))?)?;
    let worst = decoded
        .samples
        .iter()
        .zip(&texels)
        .map(|(&u, &v)| (q.decode(u) - v).abs())
        .fold(0.0f32, f32::max);
    // The texel past each edge is the first one of its row or column.
    let wraps = (0..height).all(|j| texture.texel(&tile, [width, j]) == texels[j * width])
        && (0..width).all(|i| texture.texel(&tile, [i, height]) == texels[i]);
    println!(
        "{name}: period {}, log2_width {:.3}, offset {} scale {:e}: max |png - texel| = {worst:e} \
         (bound {:e}); wraps: {wraps}",
        texture.period(),
        texture.log2_width(),
        q.offset(),
        q.scale(),
        q.max_error()
    );
    if !wraps || worst > q.max_error() {
        return Err("seamless texture outside the documented bounds".into());
    }
    Ok(())
}
