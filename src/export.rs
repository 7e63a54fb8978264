//! Tiles for other programs (GPU textures, engines, image tools): a raw little-endian `f32`
//! file and 16-bit quantised samples for grayscale PNGs, written into caller buffers.
//!
//! Nothing here allocates or needs `std`; encoding the PNG container itself is left to the
//! caller's PNG library (the `gpu_export` example uses the `png` crate), which receives the
//! samples exactly as a 16-bit grayscale PNG stores them.

use crate::{Error, Tile, MAX_COEFFICIENT};

/// The first 8 bytes of a raw tile: `WNTILEv1` in ASCII (`v1` is the layout version).
pub const RAW_MAGIC: [u8; 8] = *b"WNTILEv1";

/// The length of a raw tile's header: the magic, then `N` and `D` as little-endian `u32`.
///
/// Sixteen bytes keep the coefficients that follow 16-byte aligned, so the body
/// `bytes[RAW_HEADER_LEN..]` can be handed as it is to a texture upload.
pub const RAW_HEADER_LEN: usize = 16;

/// The quantisation levels of a 16-bit sample: `u16::MAX` steps between the lowest and the
/// highest coefficient.
const STEPS: f64 = 65535.0;

/// The size in bytes of a raw tile of size `n` in `d` dimensions, `16 + 4 n^d`, or `None` on
/// overflow.
///
/// # Examples
/// ```
/// assert_eq!(wavelet_noise::export::raw_len(16, 3), Some(16 + 4 * 4096));
/// ```
pub const fn raw_len(n: usize, d: usize) -> Option<usize> {
    match crate::tile_len(n, d) {
        Some(len) => match len.checked_mul(4) {
            Some(bytes) => bytes.checked_add(RAW_HEADER_LEN),
            None => None,
        },
        None => None,
    }
}

/// Write `tile` as a raw tile into `out` and return the number of bytes written,
/// [`raw_len`]`(N, D)`.
///
/// Layout (all little-endian, whatever the platform):
///
/// | bytes | content |
/// |---|---|
/// | 0..8 | [`RAW_MAGIC`], `WNTILEv1` |
/// | 8..12 | `N` as `u32` |
/// | 12..16 | `D` as `u32` |
/// | 16.. | the `N^D` coefficients as `f32`, index `x0 + N*(x1 + N*(x2 + …))`, axis 0 fastest |
///
/// The body is exactly an `r32float` texture of `N` texels per row, `N` rows per slice (2D
/// and 3D tiles), and reading it back with [`read_raw`] gives the same bits.
///
/// # Errors
/// [`Error::OutputTooShort`] if `out` holds fewer than `raw_len(N, D)` bytes; nothing is
/// written then.
///
/// # Examples
/// ```
/// use wavelet_noise::{export, Tile};
/// let tile = Tile::<_, 8, 2>::generate([0.0f32; 64], 1)?;
/// let mut bytes = [0u8; 16 + 4 * 64];
/// assert_eq!(export::write_raw(&tile, &mut bytes)?, bytes.len());
/// assert_eq!(&bytes[..8], b"WNTILEv1");
/// let back = export::read_raw::<_, 8, 2>(&bytes, [0.0f32; 64])?;
/// assert_eq!(back.coefficients(), tile.coefficients());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn write_raw<S: AsRef<[f32]>, const N: usize, const D: usize>(
    tile: &Tile<S, N, D>,
    out: &mut [u8],
) -> Result<usize, Error> {
    let coeffs = tile.coefficients();
    let needed = 4 * coeffs.len() + RAW_HEADER_LEN;
    if out.len() < needed {
        return Err(Error::OutputTooShort {
            needed,
            actual: out.len(),
        });
    }
    let (header, body) = out[..needed].split_at_mut(RAW_HEADER_LEN);
    header[..8].copy_from_slice(&RAW_MAGIC);
    // N <= MAX_N and D <= 4 (checked at compile time by Tile::LEN), so both fit in u32.
    header[8..12].copy_from_slice(&(N as u32).to_le_bytes());
    header[12..16].copy_from_slice(&(D as u32).to_le_bytes());
    for (chunk, c) in body.chunks_exact_mut(4).zip(coeffs) {
        chunk.copy_from_slice(&c.to_le_bytes());
    }
    Ok(needed)
}

/// Read a raw tile written by [`write_raw`] into `storage` and wrap it as a tile (through
/// [`Tile::from_coefficients`], so the coefficients are validated and the tile's variances
/// recomputed).
///
/// # Errors
/// [`Error::NotRawTile`] unless `bytes` starts with [`RAW_MAGIC`]; [`Error::RawShape`] if the
/// header names another `N` or `D` than the tile type; [`Error::RawLength`] unless `bytes` is
/// exactly [`raw_len`]`(N, D)` long; [`Error::BufferLength`] unless `storage` holds exactly
/// `N^D` values; [`Error::InvalidCoefficient`] for a NaN, infinite or too large coefficient.
/// Nothing is written into `storage` on an error.
pub fn read_raw<S: AsRef<[f32]> + AsMut<[f32]>, const N: usize, const D: usize>(
    bytes: &[u8],
    mut storage: S,
) -> Result<Tile<S, N, D>, Error> {
    let len = Tile::<S, N, D>::LEN;
    if bytes.len() < RAW_HEADER_LEN || bytes[..8] != RAW_MAGIC {
        return Err(Error::NotRawTile);
    }
    let word =
        |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let (n, d) = (word(8), word(12));
    if n as usize != N || d as usize != D {
        return Err(Error::RawShape {
            expected_n: N,
            expected_d: D,
            n,
            d,
        });
    }
    let expected = RAW_HEADER_LEN + 4 * len;
    if bytes.len() != expected {
        return Err(Error::RawLength {
            expected,
            actual: bytes.len(),
        });
    }
    let coeffs = storage.as_mut();
    if coeffs.len() != len {
        return Err(Error::BufferLength {
            expected: len,
            actual: coeffs.len(),
        });
    }
    let values = || {
        bytes[RAW_HEADER_LEN..]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    // Validated before anything is written: storage lent by the caller stays as it was on an
    // error, as a fill's output does.
    if let Some(index) = values().position(|c| !c.is_finite() || c.abs() > MAX_COEFFICIENT) {
        return Err(Error::InvalidCoefficient { index });
    }
    for (c, v) in coeffs.iter_mut().zip(values()) {
        *c = v;
    }
    Tile::from_coefficients(storage)
}

/// The shape of a tile as 2D images: `(width, height, count)`.
///
/// Width is axis 0 and height axis 1; a 3D tile is `N` slices along axis 2 and a 4D tile
/// `N^2` slices (slice `x2 + N*x3`), each `N × N`; a 1D tile is one `N × 1` row. The images
/// follow each other in the coefficient order, so image `k` is the `k`-th run of
/// `width * height` coefficients.
///
/// # Examples
/// ```
/// assert_eq!(wavelet_noise::export::image_shape(32, 3), (32, 32, 32));
/// assert_eq!(wavelet_noise::export::image_shape(64, 2), (64, 64, 1));
/// ```
pub const fn image_shape(n: usize, d: usize) -> (usize, usize, usize) {
    match d {
        0 => (1, 1, 1),
        1 => (n, 1, 1),
        _ => match crate::tile_len(n, d - 2) {
            Some(count) => (n, n, count),
            None => (n, n, usize::MAX),
        },
    }
}

/// The map between 16-bit samples `u` and coefficients: `value = offset + scale * u`.
///
/// [`Quantization::of`] takes `offset` as the lowest value and `scale` as the smallest `f32`
/// with `offset + 65535 * scale >= highest`, so the 65536 levels span the values and each
/// value is encoded as its nearest level: an error of at most `scale / 2` in exact arithmetic.
/// Decoding in `f32`, as a shader does, adds two roundings; [`max_error`](Self::max_error)
/// bounds the total.
///
/// # Examples
/// ```
/// use wavelet_noise::export::Quantization;
/// let q = Quantization::of(&[-1.0, 0.25, 3.0])?;
/// assert_eq!(q.offset(), -1.0);
/// assert_eq!(q.decode(q.encode(-1.0)), -1.0);
/// assert!((q.decode(q.encode(3.0)) - 3.0).abs() <= q.max_error());
/// assert!((q.decode(q.encode(0.25)) - 0.25).abs() <= q.max_error());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantization {
    offset: f32,
    scale: f32,
}

impl Quantization {
    /// The quantisation spanning `values`' lowest to highest value (`scale = 0` if they are
    /// all equal, or if `values` is empty, with `offset = 0`).
    ///
    /// # Errors
    /// [`Error::InvalidCoefficient`] for a NaN, infinite or larger than [`MAX_COEFFICIENT`]
    /// value (a tile's coefficients never are).
    pub fn of(values: &[f32]) -> Result<Self, Error> {
        if let Some(index) = values
            .iter()
            .position(|v| !v.is_finite() || v.abs() > MAX_COEFFICIENT)
        {
            return Err(Error::InvalidCoefficient { index });
        }
        let Some(&first) = values.first() else {
            return Ok(Quantization {
                offset: 0.0,
                scale: 0.0,
            });
        };
        let (lo, hi) = values
            .iter()
            .fold((first, first), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let offset = lo;
        let top = f64::from(hi);
        // Both ends are at most MAX_COEFFICIENT in magnitude, so the quotient is a normal f32.
        let mut scale = ((top - f64::from(lo)) / STEPS) as f32;
        // Round up until the top level reaches the highest value: then every value lies within
        // the levels and its nearest level is at most scale / 2 away. (One or two steps.)
        while f64::from(offset) + STEPS * f64::from(scale) < top {
            scale = f32::from_bits(scale.to_bits() + 1);
        }
        Ok(Quantization { offset, scale })
    }

    /// The quantisation of a tile's coefficients.
    pub fn of_tile<S: AsRef<[f32]>, const N: usize, const D: usize>(tile: &Tile<S, N, D>) -> Self {
        // A tile's coefficients are validated finite and at most MAX_COEFFICIENT.
        Self::of(tile.coefficients()).unwrap_or(Quantization {
            offset: 0.0,
            scale: 0.0,
        })
    }

    /// The value of sample 0 (the lowest coefficient).
    pub fn offset(&self) -> f32 {
        self.offset
    }

    /// The value of one step between samples.
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// The nearest level to `value` (clamped to `0..=65535`; a NaN gives 0).
    pub fn encode(&self, value: f32) -> u16 {
        if self.scale == 0.0 {
            return 0;
        }
        let level =
            libm::round((f64::from(value) - f64::from(self.offset)) / f64::from(self.scale));
        if level >= STEPS {
            u16::MAX
        } else if level > 0.0 {
            level as u16
        } else {
            0 // also NaN
        }
    }

    /// `offset + scale * sample`, in `f32` (the formula a shader evaluates).
    pub fn decode(&self, sample: u16) -> f32 {
        self.offset + self.scale * f32::from(sample)
    }

    /// A bound on `|decode(encode(v)) - v|` for every `v` in the quantised range:
    /// `scale / 2` for the nearest level plus `2^-23 * (65535 * scale + max(|offset|,
    /// |offset + 65535 * scale|))` for the two `f32` roundings of the decode (it allows a
    /// whole ulp per rounding, so it holds for GPUs, which may round either way, too).
    ///
    /// For a typical tile (coefficients within about ±4) it is about `6.2e-5`.
    pub fn max_error(&self) -> f32 {
        let scale = f64::from(self.scale);
        let offset = f64::from(self.offset);
        let top = offset + STEPS * scale;
        let rounding = (STEPS * scale + offset.abs().max(top.abs())) / 8_388_608.0;
        // Rounded up so the f32 bound is not below the f64 one.
        let bound = (0.5 * scale + rounding) as f32;
        f32::from_bits(bound.to_bits() + 1)
    }
}

/// Quantise `values` with `q` into `out` as 16-bit big-endian samples, two bytes per value in
/// order, and return the number of bytes written.
///
/// This is the sample layout of a 16-bit grayscale PNG (rows of [`image_shape`]'s width, top
/// row first): pass the bytes to a PNG encoder set to 16-bit grayscale, one image per
/// `width * height * 2` bytes.
///
/// # Errors
/// [`Error::OutputTooShort`] if `out` holds fewer than `2 * values.len()` bytes; nothing is
/// written then.
///
/// # Examples
/// ```
/// use wavelet_noise::export::{write_quantized_u16_be, Quantization};
/// let values = [0.0f32, 0.25, 1.0];
/// let q = Quantization::of(&values)?;
/// let mut out = [0u8; 6];
/// write_quantized_u16_be(&values, &q, &mut out)?;
/// // 0.25 * 65535 = 16383.75: level 16384.
/// assert_eq!(out, [0, 0, 0x40, 0x00, 0xff, 0xff]);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn write_quantized_u16_be(
    values: &[f32],
    q: &Quantization,
    out: &mut [u8],
) -> Result<usize, Error> {
    let needed = values.len().checked_mul(2).ok_or(Error::Overflow)?;
    if out.len() < needed {
        return Err(Error::OutputTooShort {
            needed,
            actual: out.len(),
        });
    }
    for (chunk, &v) in out.chunks_exact_mut(2).zip(values) {
        chunk.copy_from_slice(&q.encode(v).to_be_bytes());
    }
    Ok(needed)
}
