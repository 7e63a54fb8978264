//! Raw, unconstrained values at the public constructors and entry points: grid dimensions and
//! steps of any bits (products past `usize`, zero dimensions), footprints and differentials
//! near `f32::MAX`, NaN and infinities, normals that are zero, NaN or huge, band exponents at
//! the ends of `i32`, slices whose lengths do not match, raw tiles with any coefficient. Each
//! case asserts only what the docs promise: the documented `Err`, or a culled, zero or finite
//! value.
//!
//! Input: the first byte picks the case (its value mod 8); every value after it is read raw
//! (little-endian bit patterns, see [`Bytes`]), so a seed spells its case out exactly.

use super::*;
use wavelet_noise::export::{raw_len, read_raw, write_raw};
use wavelet_noise::Eval;

type T3 = Tile<Vec<f32>, 4, 3>;
type T2 = Tile<Vec<f32>, 4, 2>;

fn tile3() -> &'static T3 {
    static TILE: OnceLock<T3> = OnceLock::new();
    TILE.get_or_init(|| T3::generate(vec![0.0; 64], 7).expect("tile"))
}

fn tile2() -> &'static T2 {
    static TILE: OnceLock<T2> = OnceLock::new();
    TILE.get_or_init(|| T2::generate(vec![0.0; 16], 8).expect("tile"))
}

/// Three ordinary bands (the raw values go elsewhere).
fn bands3() -> Bands<3> {
    Bands::new(-2, [1.0, 0.5, 0.25]).expect("bands")
}

/// The largest grid the check evaluates (a larger one is only checked for its `Err`).
const MAX_EVALUATED: usize = 4096;

/// See the module doc.
pub fn check_raw(data: &[u8]) {
    let mut input = Bytes::new(data);
    match input.u8() % 8 {
        0 => grid_fill(&mut input),
        1 => in_plane(&mut input),
        2 => transfer(&mut input),
        3 => raw_tile(&mut input),
        4 => bands(&mut input),
        5 => per_point_lengths(&mut input),
        6 => footprint_values(&mut input),
        _ => coefficients(&mut input),
    }
}

/// A raw dimension: often 0, 1, `usize::MAX` or near it, otherwise any 64 bits.
fn dim(input: &mut Bytes<'_>) -> usize {
    let raw = input.u64();
    match input.u8() % 4 {
        0 => (raw % 6) as usize,
        1 => usize::MAX - (raw % 3) as usize,
        _ => raw as usize,
    }
}

/// A grid fill with raw dimensions, origin and steps (any `f64` bits) and an output buffer
/// of the right length (when the grid fits [`MAX_EVALUATED`]) or of a raw length below it:
/// `Overflow` exactly when the point count overflows `usize`, `FillLength` for a buffer of
/// another length (untouched then), otherwise every value finite.
fn grid_fill(input: &mut Bytes<'_>) {
    let g = input.u8() % 3 + 1;
    let dims = [dim(input), dim(input), dim(input)];
    let origin: [f64; 3] = core::array::from_fn(|_| input.f64());
    let steps: [[f64; 3]; 3] = core::array::from_fn(|_| core::array::from_fn(|_| input.f64()));
    let wanted_len = usize::from(input.u16()) % (MAX_EVALUATED + 1);
    let mode = input.u8();
    let normal: [f32; 3] = core::array::from_fn(|_| input.f32());
    match g {
        1 => fill_one(
            Grid::row(origin, steps[0], dims[0]),
            wanted_len,
            mode,
            normal,
        ),
        2 => fill_one(
            Grid::plane(origin, [steps[0], steps[1]], dims[0], dims[1]),
            wanted_len,
            mode,
            normal,
        ),
        _ => fill_one(Grid::volume(origin, steps, dims), wanted_len, mode, normal),
    }
}

fn fill_one<const G: usize>(grid: Grid<3, G>, wanted_len: usize, mode: u8, normal: [f32; 3]) {
    let tile = tile3();
    let len = grid.len();
    let product = if grid.dims().contains(&0) {
        Some(0)
    } else {
        grid.dims()
            .iter()
            .try_fold(1usize, |n, &d| n.checked_mul(d))
    };
    assert_eq!(len, product, "Grid::len of {:?}", grid.dims());
    // The right length where the grid is small enough to evaluate, a raw one otherwise.
    let out_len = match len {
        Some(n) if n <= MAX_EVALUATED && mode & 0x80 == 0 => n,
        _ => wanted_len,
    };
    let sentinel = 12345.0f32;
    let mut out = vec![sentinel; out_len];
    let bands = bands3();
    let result = match mode % 3 {
        0 => tile.fill(&grid, &Eval::plain(), &mut out),
        1 => tile.fill(&grid, &Eval::multiband(&bands, -1.0), &mut out),
        _ => tile.fill(&grid, &Eval::projected(normal), &mut out),
    };
    match len {
        None => assert_eq!(result, Err(Error::Overflow), "{:?}", grid.dims()),
        Some(n) if n != out_len => assert_eq!(
            result,
            Err(Error::FillLength {
                expected: n,
                actual: out_len
            })
        ),
        Some(_) => {
            assert_eq!(result, Ok(()), "{:?}", grid.dims());
            assert!(
                out.iter().all(|v| v.is_finite()),
                "non-finite fill value over {:?}",
                grid.dims()
            );
        }
    }
    if result.is_err() {
        assert!(out.iter().all(|&v| v == sentinel), "a failed fill wrote");
    }
}

/// Raw differentials (often near `f32::MAX`) in the plane of a raw normal: a width or a
/// zero or NaN normal returns the footprint unchanged, finite differentials stay free of NaN,
/// and `log2_width` is never NaN (`+inf` for an infinite footprint, every band culled).
fn in_plane(input: &mut Bytes<'_>) {
    let dx: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let dy: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let normal: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let f = if input.u8() == 1 {
        Footprint::Width(dx[0])
    } else {
        Footprint::Differentials { dx, dy }
    };
    let flat = f.in_plane(normal);
    let bits = |f: &Footprint<3>| match *f {
        Footprint::Width(w) => vec![w.to_bits()],
        Footprint::Differentials { dx, dy } => dx.iter().chain(&dy).map(|c| c.to_bits()).collect(),
    };
    let zero_or_nan = normal.iter().any(|c| c.is_nan()) || normal.iter().all(|&c| c == 0.0);
    if matches!(f, Footprint::Width(_)) || zero_or_nan {
        assert_eq!(
            bits(&flat),
            bits(&f),
            "in_plane changed {f:?} for {normal:?}"
        );
    }
    if let Footprint::Differentials { dx: fx, dy: fy } = flat {
        if dx.iter().chain(&dy).all(|c| c.is_finite()) {
            assert!(
                fx.iter().chain(&fy).all(|c| !c.is_nan()),
                "in_plane of finite {f:?} in {normal:?}: {flat:?}"
            );
        }
    }
    for g in [f, flat] {
        let s = g.log2_width();
        assert!(!s.is_nan(), "log2_width of {g:?} is NaN");
    }
    footprint_value(&flat, normal);
}

/// `Footprint::transfer` of raw rays: an infinite width exactly for non-finite input or a
/// ray parallel to the surface, otherwise differentials free of NaN; never a NaN `s`.
fn transfer(input: &mut Bytes<'_>) {
    let direction: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let d_direction: [[f32; 3]; 2] =
        core::array::from_fn(|_| core::array::from_fn(|_| input.f32_edgy()));
    let distance = input.f32_edgy();
    let normal: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let f = Footprint::transfer(direction, d_direction, distance, normal);
    let finite = direction.iter().chain(&normal).all(|c| c.is_finite())
        && d_direction.iter().flatten().all(|c| c.is_finite())
        && distance.is_finite();
    let facing: f64 = (0..3)
        .map(|i| f64::from(direction[i]) * f64::from(normal[i]))
        .fold(0.0, |a, b| a + b);
    if !finite || facing == 0.0 {
        assert_eq!(
            f,
            Footprint::Width(f32::INFINITY),
            "transfer({direction:?}, {d_direction:?}, {distance}, {normal:?})"
        );
    }
    if let Footprint::Differentials { dx, dy } = f {
        assert!(
            dx.iter().chain(&dy).all(|c| !c.is_nan()),
            "transfer gave NaN: {f:?}"
        );
    }
    assert!(!f.log2_width().is_nan(), "log2_width of {f:?} is NaN");
    footprint_value(&f, normal);
}

/// The footprint-driven values of a footprint: finite, at an ordinary point.
fn footprint_value(f: &Footprint<3>, normal: [f32; 3]) {
    let tile = tile3();
    let bands = FootprintBands::new(bands3()).with_max_anisotropy(4);
    let p = [0.3f32, 1.7, 2.9];
    let v = tile.multiband_footprint(p, f, &bands);
    assert!(v.is_finite(), "multiband_footprint at {f:?}: {v}");
    let mut out = [0.0f32; 1];
    let fill = tile.fill(
        &[p][..],
        &Eval::footprint_on_surface(*f, normal, &bands),
        &mut out,
    );
    assert_eq!(fill, Ok(()));
    assert!(
        out[0].is_finite(),
        "footprint on surface at {f:?}: {}",
        out[0]
    );
}

/// `read_raw` of a written tile with raw changes: a coefficient of any bits, a header word,
/// the length, and a storage of another length. Exactly the documented error, in the
/// documented order, and the storage untouched on an error; otherwise the bytes read back.
fn raw_tile(input: &mut Bytes<'_>) {
    let tile = tile2();
    let mut bytes = vec![0u8; raw_len(4, 2).expect("len")];
    write_raw(tile, &mut bytes).expect("write");
    let at = usize::from(input.u8()) % 16;
    let value = input.f32();
    bytes[16 + 4 * at..20 + 4 * at].copy_from_slice(&value.to_le_bytes());
    let header = input.u8();
    if header & 1 != 0 {
        let word = 8 + 4 * usize::from(header >> 1 & 1);
        bytes[word..word + 4].copy_from_slice(&input.u32().to_le_bytes());
    }
    if header & 4 != 0 {
        bytes.resize(usize::from(input.u16()) % 200, 0x7f);
    }
    if header & 8 != 0 {
        if let Some(b) = bytes.first_mut() {
            *b ^= 1;
        }
    }
    let storage_len = if header & 16 != 0 {
        usize::from(input.u8()) % 40
    } else {
        16
    };
    let sentinel = -7.5f32;
    let mut storage = vec![sentinel; storage_len];
    let result = read_raw::<_, 4, 2>(&bytes, &mut storage[..]).map(|t| t.coefficients().to_vec());
    let word = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().expect("word"));
    let expected_len = raw_len(4, 2).expect("len");
    let coefficient =
        |i: usize| f32::from_le_bytes(bytes[16 + 4 * i..20 + 4 * i].try_into().expect("f32"));
    let expected = if bytes.len() < 16 || bytes[..8] != *b"WNTILEv1" {
        Err(Error::NotRawTile)
    } else if word(8) != 4 || word(12) != 2 {
        Err(Error::RawShape {
            expected_n: 4,
            expected_d: 2,
            n: word(8),
            d: word(12),
        })
    } else if bytes.len() != expected_len {
        Err(Error::RawLength {
            expected: expected_len,
            actual: bytes.len(),
        })
    } else if storage_len != 16 {
        Err(Error::BufferLength {
            expected: 16,
            actual: storage_len,
        })
    } else if let Some(index) =
        (0..16).find(|&i| !coefficient(i).is_finite() || coefficient(i).abs() > MAX_COEFFICIENT)
    {
        Err(Error::InvalidCoefficient { index })
    } else {
        Ok((0..16).map(coefficient).collect::<Vec<_>>())
    };
    match (&result, &expected) {
        (Ok(got), Ok(want)) => assert!(
            got.iter()
                .zip(want)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "read_raw changed the coefficients"
        ),
        _ => assert_eq!(result, expected, "read_raw"),
    }
    if result.is_err() {
        assert!(
            storage.iter().all(|&v| v == sentinel),
            "read_raw wrote into the storage on {result:?}"
        );
    }
}

/// `Bands::new` with any `first_band` (the ends of `i32` too) and raw weights, with a raw
/// fade window and `s`: the documented error, or bands whose evaluation is finite, whose
/// visible bands are a prefix and whose fades are in `[0, 1]`.
fn bands(input: &mut Bytes<'_>) {
    let first = match input.u8() % 4 {
        0 => i32::MAX - i32::from(input.u8() % 4),
        1 => i32::MIN + i32::from(input.u8() % 4),
        _ => input.u32() as i32,
    };
    let weights: [f32; 3] = core::array::from_fn(|_| input.f32_edgy());
    let (start, end) = (input.f32_edgy(), input.f32_edgy());
    let s = input.f32_edgy();
    let result = Bands::new(first, weights);
    let lowest = i64::from(first) + 1;
    if let Some(index) = weights.iter().position(|w| !w.is_finite()) {
        assert_eq!(result, Err(Error::NonFiniteWeight { index }));
        return;
    }
    if lowest < i64::from(MIN_BAND) || lowest + 2 > i64::from(MAX_BAND) {
        assert_eq!(
            result,
            Err(Error::BandOutOfRange {
                first_band: first,
                count: 3
            })
        );
        return;
    }
    let bands = result.expect("valid bands");
    let tile = tile3();
    for p in [[0.3f32, 1.7, 2.9], [3e38, -3e38, 1e-40]] {
        let v = tile.multiband(p, &bands, s);
        assert!(v.is_finite(), "multiband at {p:?}, s = {s}: {v}");
    }
    let Ok(window) = FadeWindow::new(start, end) else {
        assert!(!(start.is_finite() && end.is_finite() && start <= end));
        return;
    };
    let fb = FootprintBands::with_window(bands, window);
    let visible = fb.visible(s);
    assert_eq!(visible.start, 0, "visible({s}) not a prefix");
    for b in 0..3 {
        let fade = fb.fade(b, s);
        assert!((0.0..=1.0).contains(&fade), "fade({b}, {s}) = {fade}");
        assert_eq!(
            fade != 0.0,
            visible.contains(&b),
            "visible({s}) and fade({b})"
        );
    }
}

/// Per-point fills whose points, per-point footprints, normals and output have raw lengths:
/// `FillLength` for the output, then `PerPointLength` for a per-point slice, and nothing
/// written; with every length equal, finite values.
fn per_point_lengths(input: &mut Bytes<'_>) {
    let lens: [usize; 4] = core::array::from_fn(|_| usize::from(input.u8() % 6));
    let points: Vec<[f32; 3]> = (0..lens[0])
        .map(|_| core::array::from_fn(|_| input.f32_edgy()))
        .collect();
    let footprints: Vec<Footprint<3>> = (0..lens[1])
        .map(|_| Footprint::Width(input.f32_edgy()))
        .collect();
    let normals: Vec<[f32; 3]> = (0..lens[2])
        .map(|_| core::array::from_fn(|_| input.f32_edgy()))
        .collect();
    let sentinel = 99.0f32;
    let mut out = vec![sentinel; lens[3]];
    let bands = FootprintBands::new(bands3());
    let eval = Eval::footprint_on_surface(&footprints[..], &normals[..], &bands);
    let result = tile3().fill(&points[..], &eval, &mut out);
    let n = points.len();
    if out.len() != n {
        assert_eq!(
            result,
            Err(Error::FillLength {
                expected: n,
                actual: out.len()
            })
        );
    } else if footprints.len() != n || normals.len() != n {
        let actual = if footprints.len() != n {
            footprints.len()
        } else {
            normals.len()
        };
        assert_eq!(
            result,
            Err(Error::PerPointLength {
                expected: n,
                actual
            })
        );
    } else {
        assert_eq!(result, Ok(()));
        assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
        return;
    }
    assert!(out.iter().all(|&v| v == sentinel), "a failed fill wrote");
}

/// Footprints of raw bits (widths and differentials) at raw points in 2D and 3D: finite
/// values, and a culled (zero) value for an infinite or NaN footprint.
fn footprint_values(input: &mut Bytes<'_>) {
    let f: Footprint<3> = if input.u8() & 1 == 0 {
        Footprint::Width(input.f32())
    } else {
        Footprint::Differentials {
            dx: core::array::from_fn(|_| input.f32()),
            dy: core::array::from_fn(|_| input.f32()),
        }
    };
    let p: [f32; 3] = core::array::from_fn(|_| input.f32());
    let bands = FootprintBands::new(bands3()).with_max_anisotropy(u32::from(input.u8()));
    let v = tile3().multiband_footprint(p, &f, &bands);
    assert!(v.is_finite(), "multiband_footprint({p:?}, {f:?}) = {v}");
    if f.log2_width() == f32::INFINITY {
        assert_eq!(v, 0.0, "an infinite footprint {f:?} showed a band");
    }
    let f2: Footprint<2> = match f {
        Footprint::Width(w) => Footprint::Width(w),
        Footprint::Differentials { dx, dy } => Footprint::Differentials {
            dx: [dx[0], dx[1]],
            dy: [dy[0], dy[1]],
        },
    };
    let v2 = tile2().multiband_footprint([p[0], p[1]], &f2, &bands);
    assert!(v2.is_finite(), "multiband_footprint 2D at {f2:?}: {v2}");
}

/// `Tile::from_coefficients` with a slice of raw length and raw values: `BufferLength`, or
/// `InvalidCoefficient` of the first invalid value, or a tile whose variance is not NaN.
fn coefficients(input: &mut Bytes<'_>) {
    let len = input.len_near(64, 200);
    let values: Vec<f32> = (0..len).map(|_| input.f32_edgy()).collect();
    let result = T3::from_coefficients(values.clone());
    if len != 64 {
        assert_eq!(
            result.err(),
            Some(Error::BufferLength {
                expected: 64,
                actual: len
            })
        );
        return;
    }
    match values
        .iter()
        .position(|c| !c.is_finite() || c.abs() > MAX_COEFFICIENT)
    {
        Some(index) => assert_eq!(result.err(), Some(Error::InvalidCoefficient { index })),
        None => {
            let tile = result.expect("valid coefficients");
            assert!(!tile.variance().is_nan());
            assert!(tile.sample([0.5f32, 1.5, 2.5]).is_finite());
        }
    }
}
