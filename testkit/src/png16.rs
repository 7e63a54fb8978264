//! 16-bit grayscale PNGs of quantised tile images (through the `png` crate), each carrying the
//! map back to coefficients, `value = offset + scale * sample`, in two tEXt chunks.
//!
//! Shared by the `gpu_export` example and tests/suite/export.rs (both through the test kit),
//! so the test decodes exactly what the example writes.
#![allow(dead_code)]

/// tEXt keyword of the offset (the value of sample 0), written in Rust's shortest round-trip
/// form, so parsing it gives back the same `f32`.
pub const OFFSET_KEY: &str = "wavelet-noise offset";
/// tEXt keyword of the scale (the value of one sample step).
pub const SCALE_KEY: &str = "wavelet-noise scale";

/// A decoded image: its size, its samples and the offset and scale found in its text chunks.
pub struct Decoded {
    pub width: usize,
    pub height: usize,
    pub samples: Vec<u16>,
    pub offset: Option<f32>,
    pub scale: Option<f32>,
}

/// Encode `width * height` big-endian 16-bit samples (as
/// `wavelet_noise::export::write_quantized_u16_be` writes them) as a grayscale PNG.
pub fn encode(
    samples_be: &[u8],
    width: usize,
    height: usize,
    offset: f32,
    scale: f32,
) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Sixteen);
    enc.add_text_chunk(OFFSET_KEY.into(), offset.to_string())?;
    enc.add_text_chunk(SCALE_KEY.into(), scale.to_string())?;
    let mut writer = enc.write_header()?;
    writer.write_image_data(samples_be)?;
    writer.finish()?;
    Ok(out)
}

/// Decode a 16-bit grayscale PNG without any transformation of its samples.
pub fn decode(bytes: &[u8]) -> Result<Decoded, png::DecodingError> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder.read_info()?;
    let size = reader.output_buffer_size().unwrap_or(0);
    let mut buf = vec![0u8; size];
    let frame = reader.next_frame(&mut buf)?;
    assert_eq!(frame.color_type, png::ColorType::Grayscale);
    assert_eq!(frame.bit_depth, png::BitDepth::Sixteen);
    let text = |key: &str| {
        reader
            .info()
            .uncompressed_latin1_text
            .iter()
            .find(|c| c.keyword == key)
            .and_then(|c| c.text.parse::<f32>().ok())
    };
    Ok(Decoded {
        width: frame.width as usize,
        height: frame.height as usize,
        samples: buf[..frame.buffer_size()]
            .chunks_exact(2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]))
            .collect(),
        offset: text(OFFSET_KEY),
        scale: text(SCALE_KEY),
    })
}
