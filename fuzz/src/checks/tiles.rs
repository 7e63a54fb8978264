//! Tiles: fuzzed sizes, seeds and coefficients, generated and built from coefficients, then
//! evaluated at fuzzed points in every mode.

use super::*;

/// A few points for evaluating a fuzzed tile: decoded from the input, finite or not.
fn points<const D: usize>(input: &mut Bytes<'_>) -> [[f64; D]; 3] {
    let mut pts = [[0.0; D]; 3];
    for p in pts.iter_mut() {
        for x in p.iter_mut() {
            *x = input.f64_edgy();
        }
    }
    pts
}

/// Evaluate `tile` at `pts` in every way its dimension offers: nothing may panic, a finite
/// point gives a finite value and a non-finite one gives the documented `0.0`.
fn evaluate_tile<S: AsRef<[f32]>, const N: usize, const D: usize>(
    tile: &Tile<S, N, D>,
    pts: &[[f64; D]],
    input: &mut Bytes<'_>,
) where
    Dim<D>: Projection<D>,
{
    let bands = Bands::new(-2, [1.0, 0.5, 0.25]).expect("valid bands");
    for p in pts {
        let finite = p.iter().all(|x| x.is_finite());
        let v = tile.sample(*p);
        let (g, grad) = tile.sample_with_gradient(*p);
        let m = tile.multiband(*p, &bands, f32::NEG_INFINITY);
        if finite {
            assert!(v.is_finite(), "sample({p:?}) = {v}");
            assert_eq!(g.to_bits(), v.to_bits(), "gradient's value at {p:?}");
            assert!(
                grad.iter().all(|d| d.is_finite()),
                "gradient {grad:?} at {p:?}"
            );
            assert!(m.is_finite(), "multiband({p:?}) = {m}");
        } else {
            assert_eq!((v, g, grad, m), (0.0, 0.0, [0.0; D], 0.0), "at {p:?}");
        }
    }
    // The variances are means of squares in f32: never NaN or negative, and finite unless
    // the coefficients pass sqrt(f32::MAX) ~ 1.84e19 (the documented overflow to +inf).
    let largest = tile
        .coefficients()
        .iter()
        .fold(0.0f32, |m, c| m.max(c.abs()));
    let (plain, projected) = (tile.variance(), tile.projected_variance());
    assert!(
        plain >= 0.0 && projected >= 0.0,
        "variances {plain}, {projected}"
    );
    if largest <= 1.8e19 {
        assert!(
            plain.is_finite(),
            "variance {plain} for coefficients up to {largest}"
        );
    }
    let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    Dim::<D>::evaluate_projected(tile, pts, normal);
}

/// Has a normal a direction (the crate's rule: no NaN, not all zero)?
pub(super) fn has_direction(normal: [f32; 3]) -> bool {
    !normal.iter().any(|c| c.is_nan()) && normal.iter().any(|&c| c != 0.0)
}

/// The dimension of a tile as a type, so that generic checks can add projected evaluation
/// exactly when `D == 3`.
pub struct Dim<const D: usize>;

/// Projected evaluation where the dimension has it (3), nothing elsewhere.
pub trait Projection<const D: usize> {
    /// Projected evaluation of `tile` at `pts` with `normal`: finite for a finite point and a
    /// normal with a direction, `0.0` otherwise.
    fn evaluate_projected<S: AsRef<[f32]>, const N: usize>(
        tile: &Tile<S, N, D>,
        pts: &[[f64; D]],
        normal: [f32; 3],
    );
}

macro_rules! no_projection {
    ($($d:literal),*) => {$(
        impl Projection<$d> for Dim<$d> {
            fn evaluate_projected<S: AsRef<[f32]>, const N: usize>(
                _: &Tile<S, N, $d>,
                _: &[[f64; $d]],
                _: [f32; 3],
            ) {
            }
        }
    )*};
}
no_projection!(1, 2, 4);

impl Projection<3> for Dim<3> {
    fn evaluate_projected<S: AsRef<[f32]>, const N: usize>(
        tile: &Tile<S, N, 3>,
        pts: &[[f64; 3]],
        normal: [f32; 3],
    ) {
        let bands = Bands::new(-3, [1.0, 0.7]).expect("valid bands");
        let directed = has_direction(normal);
        for p in pts {
            let finite = p.iter().all(|x| x.is_finite());
            let v = tile.sample_projected(*p, normal);
            let m = tile.multiband_projected(*p, normal, &bands, f32::NEG_INFINITY);
            if finite && directed {
                assert!(v.is_finite(), "sample_projected({p:?}, {normal:?}) = {v}");
                assert!(
                    m.is_finite(),
                    "multiband_projected({p:?}, {normal:?}) = {m}"
                );
            } else {
                assert_eq!((v, m), (0.0, 0.0), "at {p:?}, {normal:?}");
            }
        }
    }
}

/// One (N, D) case of the tile targets: a buffer of a fuzzed length, filled by `generate` (or
/// `generate_with` structured options) or handed to `from_coefficients` with fuzzed contents.
///
/// With `build_3d == false` the 3D cases stop where the crate would accept the buffer, after
/// checking that prediction is the only thing left; the `tiles3d` target runs them whole. A
/// small 3D case costs about as much as the others; the split keeps each target's corpus its
/// own.
fn check_tile_case<const N: usize, const D: usize>(input: &mut Bytes<'_>, build_3d: bool)
where
    Dim<D>: Projection<D>,
{
    let expected = N.pow(D as u32);
    let len = input.len_near(expected, 4 * expected + 8);
    let mode = input.u8();
    let skip_accepted = D == 3 && !build_3d;

    if mode & 1 == 0 {
        // generate: any length but N^D is refused and leaves the buffer alone; N^D gives a
        // finite tile, the same bits whatever the buffer held before. With bit 6 of the mode,
        // `generate_with` and options from the crate's `Arbitrary` impl: any analysis filter
        // (published or exact taps, any valid radius and truncation), the projected variance
        // on or off.
        let options: Option<GenerateOptions> = (mode & 0x40 != 0).then(|| input.structured());
        let seed = input.u64();
        let junk = input.f32_edgy();
        if skip_accepted && len == expected {
            return;
        }
        let build = |buffer: &mut [f32]| match &options {
            Some(o) => Tile::<_, N, D>::generate_with(buffer, seed, o).map(|t| t.variance()),
            None => Tile::<_, N, D>::generate(buffer, seed).map(|t| t.variance()),
        };
        let mut buffer = vec![junk; len];
        let built = match &options {
            Some(o) => Tile::<_, N, D>::generate_with(&mut buffer[..], seed, o),
            None => Tile::<_, N, D>::generate(&mut buffer[..], seed),
        };
        let variance = match built {
            Err(e) => {
                assert_ne!(len, expected, "generate refused a buffer of N^D: {e:?}");
                assert_eq!(
                    e,
                    Error::BufferLength {
                        expected,
                        actual: len
                    }
                );
                let untouched = buffer.iter().all(|c| c.to_bits() == junk.to_bits());
                assert!(untouched, "generate wrote to a buffer it refused");
                return;
            }
            Ok(tile) => {
                assert_eq!(len, expected, "generate accepted a wrong length");
                if let Some(o) = &options {
                    if D == 3 && !o.projected_variance {
                        assert_eq!(
                            tile.projected_variance(),
                            0.0,
                            "projected variance computed although switched off"
                        );
                    }
                }
                let pts = points::<D>(input);
                evaluate_tile(&tile, &pts, input);
                tile.variance()
            }
        };
        // Not `> 0`: a 2-periodic 1D tile is zero up to rounding (the odd-offset copy cancels
        // the only frequency the coarse grid leaves), and its variance can round to 0.
        assert!(
            variance >= 0.0 && variance.is_finite(),
            "variance {variance}"
        );
        assert!(
            buffer.iter().all(|c| c.is_finite()),
            "non-finite tile coefficient"
        );
        let mut clean = vec![0.0f32; expected];
        let again = build(&mut clean[..]).expect("N^D buffer");
        assert_eq!(again.to_bits(), variance.to_bits());
        if options == Some(GenerateOptions::new()) {
            // The default options are the published construction: generate's bits.
            let mut plain = vec![0.0f32; expected];
            let _ = Tile::<_, N, D>::generate(&mut plain[..], seed).expect("N^D buffer");
            assert!(
                plain
                    .iter()
                    .zip(&clean)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "generate_with(GenerateOptions::new()) is not generate"
            );
        }
        let same = buffer
            .iter()
            .zip(&clean)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "generate's tile depends on the buffer's old contents");
    } else {
        // from_coefficients: the length is checked first, then the first coefficient that is
        // not finite or exceeds MAX_COEFFICIENT is named; anything else gives a tile that
        // evaluates to finite values.
        let cycle: Vec<f32> = (0..usize::from(input.u8() % 8) + 1)
            .map(|_| input.f32_edgy())
            .collect();
        let stretch = usize::from(input.u8()) + 1;
        let buffer: Vec<f32> = (0..len)
            .map(|j| cycle[(j / stretch) % cycle.len()])
            .collect();
        let first_bad = buffer
            .iter()
            .position(|c| c.is_nan() || c.is_infinite() || c.abs() > MAX_COEFFICIENT);
        if skip_accepted && len == expected && first_bad.is_none() {
            return;
        }
        match Tile::<_, N, D>::from_coefficients(&buffer[..]) {
            Err(Error::BufferLength {
                expected: e,
                actual,
            }) => {
                assert_eq!((e, actual), (expected, len), "BufferLength fields");
                assert_ne!(len, expected, "from_coefficients refused a buffer of N^D");
            }
            Err(Error::InvalidCoefficient { index }) => {
                assert_eq!(len, expected, "content checked before length");
                assert_eq!(Some(index), first_bad, "InvalidCoefficient index");
            }
            Err(e) => panic!("from_coefficients: unexpected error {e:?}"),
            Ok(tile) => {
                assert_eq!(len, expected, "from_coefficients accepted a wrong length");
                assert_eq!(
                    first_bad, None,
                    "from_coefficients accepted a bad coefficient"
                );
                let pts = points::<D>(input);
                evaluate_tile(&tile, &pts, input);
            }
        }
    }
}

/// Fuzz tile construction for several (N, D), the smallest N and D = 1..4 included (3D only
/// up to the point where the crate accepts the buffer: see [`check_tiles3d`]).
pub fn check_tiles(data: &[u8]) {
    let mut input = Bytes::new(data);
    match input.u8() % 10 {
        // N = 2 in 1D cannot be generated (a compile-time error: it has no band).
        0 => check_tile_case::<6, 1>(&mut input, false),
        1 => check_tile_case::<2, 2>(&mut input, false),
        2 => check_tile_case::<2, 3>(&mut input, false),
        3 => check_tile_case::<2, 4>(&mut input, false),
        4 => check_tile_case::<4, 1>(&mut input, false),
        5 => check_tile_case::<4, 3>(&mut input, false),
        6 => check_tile_case::<4, 4>(&mut input, false),
        7 => check_tile_case::<6, 2>(&mut input, false),
        8 => check_tile_case::<8, 2>(&mut input, false),
        _ => check_tile_case::<16, 1>(&mut input, false),
    }
}

/// The 3D tile cases whole: accepted tiles are built and evaluated, projected noise included
/// (see [`check_tile_case`] for why this is its own target).
pub fn check_tiles3d(data: &[u8]) {
    let mut input = Bytes::new(data);
    match input.u8() % 2 {
        0 => check_tile_case::<2, 3>(&mut input, true),
        _ => check_tile_case::<4, 3>(&mut input, true),
    }
}
