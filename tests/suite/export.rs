//! Export formats seen from outside: the raw file round trip (bits and documented layout), its
//! errors, and the 16-bit quantisation through real PNG files, decoded with the `png` crate.

use wavelet_noise_testkit::png16;

use wavelet_noise::export::{
    image_shape, raw_len, read_raw, write_quantized_u16_be, write_raw, Quantization,
    RAW_HEADER_LEN, RAW_MAGIC,
};
use wavelet_noise::{Error, Tile};

fn raw_bytes<const N: usize, const D: usize>(tile: &Tile<Vec<f32>, N, D>) -> Vec<u8> {
    let mut bytes = vec![0u8; raw_len(N, D).unwrap()];
    assert_eq!(write_raw(tile, &mut bytes), Ok(bytes.len()));
    bytes
}

fn round_trip<const N: usize, const D: usize>(seed: u64) {
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
    let bytes = raw_bytes(&tile);
    // The documented layout, read independently of `read_raw`.
    assert_eq!(bytes.len(), 16 + 4 * N.pow(D as u32));
    assert_eq!(&bytes[..8], b"WNTILEv1");
    assert_eq!(bytes[8..12], (N as u32).to_le_bytes());
    assert_eq!(bytes[12..16], (D as u32).to_le_bytes());
    for (i, c) in tile.coefficients().iter().enumerate() {
        let at = 16 + 4 * i;
        let v = f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
        assert_eq!(v.to_bits(), c.to_bits(), "coefficient {i}");
    }
    // Back through from_coefficients: the same bits, the same statistics, the same noise.
    let back = read_raw::<_, N, D>(&bytes, vec![0.0f32; N.pow(D as u32)]).unwrap();
    let bits = |t: &[f32]| t.iter().map(|c| c.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(back.coefficients()), bits(tile.coefficients()));
    assert_eq!(back.variance().to_bits(), tile.variance().to_bits());
    assert_eq!(
        back.projected_variance().to_bits(),
        tile.projected_variance().to_bits()
    );
    let p = [1.7f64; D].map(|x| x * seed as f64);
    assert_eq!(back.sample(p).to_bits(), tile.sample(p).to_bits());
}

#[test]
fn raw_round_trip_gives_identical_bits() {
    round_trip::<8, 1>(1);
    round_trip::<64, 2>(2);
    round_trip::<16, 3>(3);
    round_trip::<6, 3>(4);
    round_trip::<4, 4>(5);
}

#[test]
fn raw_body_is_the_header_free_texture() {
    let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 8).unwrap();
    let bytes = raw_bytes(&tile);
    assert_eq!(RAW_HEADER_LEN, 16);
    assert_eq!(RAW_MAGIC, *b"WNTILEv1");
    // Texel (x, y, z) of an 8x8x8 r32float texture is at byte 4 * (x + 8 * (y + 8 * z)).
    let texel = |x: usize, y: usize, z: usize| {
        let at = RAW_HEADER_LEN + 4 * (x + 8 * (y + 8 * z));
        f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
    };
    // The noise at an integer point is 27 texels weighted 1/8, 3/4, 1/8 per axis.
    let w = [0.125f64, 0.75, 0.125];
    let mut expected = 0.0;
    for (k, wz) in w.iter().enumerate() {
        for (j, wy) in w.iter().enumerate() {
            for (i, wx) in w.iter().enumerate() {
                expected += wx * wy * wz * f64::from(texel((2 + i) % 8, (4 + j) % 8, (7 + k) % 8));
            }
        }
    }
    let got = f64::from(tile.sample([3.0f32, 5.0, 0.0]));
    assert!((got - expected).abs() < 1e-6, "{got} vs {expected}");
}

#[test]
fn raw_errors_say_what_is_wrong() {
    let tile = Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 1).unwrap();
    let good = raw_bytes(&tile);

    let mut short = vec![0xaau8; good.len() - 1];
    assert_eq!(
        write_raw(&tile, &mut short),
        Err(Error::OutputTooShort {
            needed: good.len(),
            actual: good.len() - 1
        })
    );
    assert!(
        short.iter().all(|&b| b == 0xaa),
        "nothing is written on error"
    );
    // A longer buffer is fine: only the first raw_len bytes are written.
    let mut long = vec![0xaau8; good.len() + 3];
    assert_eq!(write_raw(&tile, &mut long), Ok(good.len()));
    assert_eq!(&long[..good.len()], &good[..]);
    assert_eq!(&long[good.len()..], &[0xaa; 3]);

    let read = |b: &[u8]| read_raw::<_, 8, 2>(b, vec![0.0f32; 64]).map(|_| ());
    assert_eq!(read(&good), Ok(()));
    assert_eq!(read(&good[..10]), Err(Error::NotRawTile));
    let mut bad_magic = good.clone();
    bad_magic[6] = b'V';
    assert_eq!(read(&bad_magic), Err(Error::NotRawTile));
    assert_eq!(
        read_raw::<_, 4, 3>(&good, vec![0.0f32; 64]).map(|_| ()),
        Err(Error::RawShape {
            expected_n: 4,
            expected_d: 3,
            n: 8,
            d: 2
        })
    );
    assert_eq!(
        read(&good[..good.len() - 4]),
        Err(Error::RawLength {
            expected: good.len(),
            actual: good.len() - 4
        })
    );
    let mut longer = good.clone();
    longer.push(0);
    assert_eq!(
        read(&longer),
        Err(Error::RawLength {
            expected: good.len(),
            actual: good.len() + 1
        })
    );
    assert_eq!(
        read_raw::<_, 8, 2>(&good, vec![0.0f32; 63]).map(|_| ()),
        Err(Error::BufferLength {
            expected: 64,
            actual: 63
        })
    );
    let mut nan = good.clone();
    nan[16 + 4 * 5..16 + 4 * 6].copy_from_slice(&f32::NAN.to_le_bytes());
    assert_eq!(read(&nan), Err(Error::InvalidCoefficient { index: 5 }));
    // Messages name both sides.
    let msg = Error::RawShape {
        expected_n: 4,
        expected_d: 3,
        n: 8,
        d: 2,
    }
    .to_string();
    assert!(msg.contains('8') && msg.contains('4') && msg.contains('3') && msg.contains('2'));
}

#[test]
fn image_shape_follows_the_coefficient_order() {
    assert_eq!(image_shape(8, 1), (8, 1, 1));
    assert_eq!(image_shape(8, 2), (8, 8, 1));
    assert_eq!(image_shape(8, 3), (8, 8, 8));
    assert_eq!(image_shape(8, 4), (8, 8, 64));
    for d in 1..=4 {
        let (w, h, count) = image_shape(6, d);
        assert_eq!(w * h * count, 6usize.pow(d as u32));
    }
}

#[test]
fn quantisation_spans_the_values_with_the_smallest_scale() {
    let tile = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 4).unwrap();
    let c = tile.coefficients();
    let q = Quantization::of_tile(&tile);
    assert_eq!(Quantization::of(c), Ok(q));
    let lo = c.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = c.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    assert_eq!(q.offset(), lo);
    let top = |scale: f32| f64::from(q.offset()) + 65535.0 * f64::from(scale);
    assert!(top(q.scale()) >= f64::from(hi));
    assert!(top(f32::from_bits(q.scale().to_bits() - 1)) < f64::from(hi));
    assert_eq!(q.encode(lo), 0);
    assert_eq!(q.encode(hi), 65535);
    // Out of range and NaN values clamp.
    assert_eq!(q.encode(lo - 1.0), 0);
    assert_eq!(q.encode(hi + 1.0), 65535);
    assert_eq!(q.encode(f32::NAN), 0);
    // The bound: half a step plus the f32 rounding of the decode.
    let half_step = 0.5 * f64::from(q.scale());
    let span = 65535.0 * f64::from(q.scale());
    let rounding = (span + f64::from(lo).abs().max(top(q.scale()).abs())) * 2f64.powi(-23);
    let documented = half_step + rounding;
    assert!(f64::from(q.max_error()) >= documented);
    assert!(f64::from(q.max_error()) <= documented * (1.0 + 2f64.powi(-22)));

    // Every coefficient: its level is the nearest one (exact reconstruction within half a
    // step, up to the f64 rounding of the encoder) and the f32 decode is within max_error.
    let (mut worst_exact, mut worst_f32) = (0.0f64, 0.0f64);
    for &v in c {
        let u = q.encode(v);
        let exact = f64::from(q.offset()) + f64::from(q.scale()) * f64::from(u);
        let e = (exact - f64::from(v)).abs();
        assert!(
            e <= half_step * (1.0 + 1e-12),
            "{v}: level {u}, error {e:e}"
        );
        worst_exact = worst_exact.max(e);
        let e32 = (f64::from(q.decode(u)) - f64::from(v)).abs();
        assert!(
            e32 <= f64::from(q.max_error()),
            "{v}: level {u}, error {e32:e}"
        );
        worst_f32 = worst_f32.max(e32);
    }
    println!(
        "N=32 3D: offset {}, scale {:e}, half step {half_step:e}, max_error {:e}; measured \
         max error {worst_exact:e} (exact decode), {worst_f32:e} (f32 decode)",
        q.offset(),
        q.scale(),
        q.max_error()
    );
}

#[test]
fn quantisation_of_degenerate_and_invalid_values() {
    let q = Quantization::of(&[2.5; 10]).unwrap();
    assert_eq!((q.offset(), q.scale()), (2.5, 0.0));
    assert_eq!(q.decode(q.encode(2.5)), 2.5);
    let q = Quantization::of(&[]).unwrap();
    assert_eq!((q.offset(), q.scale()), (0.0, 0.0));
    assert_eq!(
        Quantization::of(&[0.0, 1.0, f32::INFINITY]),
        Err(Error::InvalidCoefficient { index: 2 })
    );
    assert_eq!(
        Quantization::of(&[0.0, f32::NAN]),
        Err(Error::InvalidCoefficient { index: 1 })
    );
    // The extreme range keeps the bound (no overflow in scale or decode).
    let q = Quantization::of(&[-1e30, 1e30]).unwrap();
    for v in [-1e30f32, 0.0, 3.3e29, 1e30] {
        assert!((q.decode(q.encode(v)) - v).abs() <= q.max_error(), "{v}");
    }
    let mut out = [0u8; 3];
    assert_eq!(
        write_quantized_u16_be(&[0.0, 1.0], &q, &mut out),
        Err(Error::OutputTooShort {
            needed: 4,
            actual: 3
        })
    );
}

/// Quantise a tile, write each image as a 16-bit PNG, decode it with the png crate and check
/// every coefficient against the bound. Returns the largest error seen.
fn png_round_trip<const N: usize, const D: usize>(seed: u64) -> (f64, Quantization) {
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
    let c = tile.coefficients();
    let q = Quantization::of_tile(&tile);
    let mut samples = vec![0u8; 2 * c.len()];
    assert_eq!(
        write_quantized_u16_be(c, &q, &mut samples),
        Ok(samples.len())
    );
    let (w, h, count) = image_shape(N, D);
    let mut worst = 0.0f64;
    for (k, image) in samples.chunks_exact(2 * w * h).enumerate() {
        let file = png16::encode(image, w, h, q.offset(), q.scale()).unwrap();
        let decoded = png16::decode(&file).unwrap();
        assert_eq!((decoded.width, decoded.height), (w, h));
        // The text chunks give back the same offset and scale bits.
        assert_eq!(decoded.offset.map(f32::to_bits), Some(q.offset().to_bits()));
        assert_eq!(decoded.scale.map(f32::to_bits), Some(q.scale().to_bits()));
        for (i, &u) in decoded.samples.iter().enumerate() {
            let v = c[k * w * h + i];
            let err = (f64::from(q.decode(u)) - f64::from(v)).abs();
            assert!(
                err <= f64::from(q.max_error()),
                "image {k}, sample {i}: {err:e}"
            );
            worst = worst.max(err);
        }
        assert_eq!(decoded.samples.len(), w * h);
        assert!(k < count);
    }
    (worst, q)
}

#[test]
fn png_round_trip_is_within_the_stated_quantisation_error() {
    for (name, (worst, q)) in [
        ("2D N=64", png_round_trip::<64, 2>(1)),
        ("3D N=16 (16 slices)", png_round_trip::<16, 3>(2)),
        ("3D N=32 (32 slices)", png_round_trip::<32, 3>(3)),
    ] {
        println!(
            "{name}: scale {:e}, max_error {:e}, measured max |decoded - coefficient| {worst:e}",
            q.scale(),
            q.max_error()
        );
        // Nearest-level rounding of ~N^D values leaves some value close to half a step.
        assert!(worst > 0.4 * f64::from(q.scale()));
    }
}

/// `read_raw` validates before it writes: on any error, storage lent to it (`&mut [f32]`) is
/// left exactly as it was, as `fill` leaves its output.
#[test]
fn read_raw_errors_write_nothing() {
    let tile = Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 5).unwrap();
    let good = raw_bytes(&tile);
    let bad_values = [f32::NAN, f32::INFINITY, -f32::INFINITY, 2e30, -f32::MAX];
    for (k, &bad) in bad_values.iter().enumerate() {
        let index = 7 * k + 3;
        let mut bytes = good.clone();
        let at = RAW_HEADER_LEN + 4 * index;
        bytes[at..at + 4].copy_from_slice(&bad.to_le_bytes());
        let mut storage = [7.5f32; 64];
        let got = read_raw::<_, 8, 2>(&bytes, &mut storage[..]).map(|_| ());
        assert_eq!(got, Err(Error::InvalidCoefficient { index }));
        assert!(storage.iter().all(|&v| v == 7.5), "{bad}: storage written");
    }
    // The other errors, for completeness: none writes either.
    let mut storage = [7.5f32; 64];
    assert!(read_raw::<_, 8, 2>(&good[..good.len() - 1], &mut storage[..]).is_err());
    assert!(read_raw::<_, 4, 3>(&good, &mut storage[..]).is_err());
    assert!(storage.iter().all(|&v| v == 7.5));
    // And the good file still reads, bit for bit.
    let read = read_raw::<_, 8, 2>(&good, &mut storage[..]).unwrap();
    assert_eq!(read.coefficients(), tile.coefficients());
}
