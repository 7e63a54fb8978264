//! The invariants the fuzz targets check, as plain functions over raw bytes.
//!
//! Each `check_*` function decodes its input with [`Bytes`] and panics when the crate breaks a
//! promise; the libFuzzer targets in `fuzz_targets/` are one-line wrappers, and
//! `tests/fuzz_corpus.rs` includes this file with `#[path]` to replay the committed corpora on
//! stable. The file therefore depends on nothing but `wavelet_noise` and `std`.

use std::sync::OnceLock;

use wavelet_noise::distribution::normal_cdf;
use wavelet_noise::filter::{downsample, upsample, ANALYSIS_COEFFS, REFINEMENT_COEFFS};
use wavelet_noise::{
    inverse_normal_cdf, threshold_for_coverage, to_uniform, Bands, Decorrelation, Error,
    FadeWindow, Footprint, FootprintBands, Grid, Quantiles, Tile, MAX_BAND, MAX_COEFFICIENT,
    MIN_BAND,
};

// ---------------------------------------------------------------------------------------------
// Input decoding

/// A reader over fuzz input that never fails: past the end every read gives zero, so every
/// input, including the empty one, decodes to some case.
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data }
    }

    /// The next byte, or 0.
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    fn array<const K: usize>(&mut self) -> [u8; K] {
        let mut out = [0u8; K];
        for b in out.iter_mut() {
            *b = self.u8();
        }
        out
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.array())
    }

    /// The next four bytes, little-endian.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }

    /// The next eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.array())
    }

    /// An arbitrary `f32` bit pattern.
    pub fn f32(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }

    /// An arbitrary `f64` bit pattern.
    pub fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }

    /// An `f32` that is often special: a tag byte picks NaN, an infinity, a huge, tiny or
    /// boundary value, or (for most tags) the raw bits that follow. The fuzzer finds the edge
    /// cases from one byte instead of four.
    pub fn f32_edgy(&mut self) -> f32 {
        match self.u8() {
            0 => 0.0,
            1 => -0.0,
            2 => f32::NAN,
            3 => f32::INFINITY,
            4 => f32::NEG_INFINITY,
            5 => f32::MAX,
            6 => f32::MIN,
            7 => MAX_COEFFICIENT,
            8 => -MAX_COEFFICIENT,
            9 => f32::from_bits(MAX_COEFFICIENT.to_bits() + 1),
            10 => f32::from_bits(1), // the smallest subnormal
            11 => f32::MIN_POSITIVE,
            12 => f32::EPSILON,
            13 => 1.0,
            14 => -1.0,
            15 => 0.5,
            16..=63 => f32::from(self.u8() as i8) * 0.125,
            _ => self.f32(),
        }
    }

    /// An `f64` that is often special (as [`f32_edgy`](Self::f32_edgy)).
    pub fn f64_edgy(&mut self) -> f64 {
        match self.u8() {
            0 => 0.0,
            1 => -0.0,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => f64::MAX,
            6 => f64::MIN,
            7 => 9.007_199_254_740_992e15, // 2^53
            8 => -1.0e300,
            9 => f64::from_bits(1),
            10 => f64::MIN_POSITIVE,
            11 => f64::EPSILON,
            12 => -f64::EPSILON,
            13 => 0.5,
            14 => -0.5,
            15 => 1.0 - f64::EPSILON / 2.0, // just below 1
            16..=63 => f64::from(self.u16() as i16) * (1.0 / 64.0),
            _ => self.f64(),
        }
    }

    /// A length near `around`: usually `around` shifted by a small signed delta (so that both
    /// the exact length and its neighbours come up often), sometimes anything up to `max`.
    pub fn len_near(&mut self, around: usize, max: usize) -> usize {
        let tag = self.u8();
        let len = if tag < 192 {
            let delta = self.u8() as i8 as isize;
            let delta = if tag < 128 { 0 } else { delta };
            (around as isize).saturating_add(delta).max(0) as usize
        } else {
            self.u16() as usize
        };
        len.min(max)
    }
}

/// `a == b` as values, bit for bit, except that the sign of a zero and the payload of a NaN
/// do not count: the crate and the naive sums below run the same operations in the same
/// order, so they agree exactly, but the naive sums start from their first term while the
/// crate's start from `+0.0`.
fn same_value(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0) || (a.is_nan() && b.is_nan())
}

// ---------------------------------------------------------------------------------------------
// Filters

/// The analysis taps `a[-16..16]` as DESIGN.md publishes them, typed in independently of the
/// crate's table.
pub const PUBLISHED_ANALYSIS: [f32; 32] = [
    0.000334, -0.001528, 0.000410, 0.003545, -0.000938, -0.008233, 0.002172, 0.019120, -0.005040,
    -0.044412, 0.011655, 0.103311, -0.025936, -0.243780, 0.033979, 0.655340, 0.655340, 0.033979,
    -0.243780, -0.025936, 0.103311, 0.011655, -0.044412, -0.005040, 0.019120, 0.002172, -0.008233,
    -0.000938, 0.003546, 0.000410, -0.001528, 0.000334,
];

/// `p[-2..2]` of the quadratic B-spline refinement.
pub const PUBLISHED_REFINEMENT: [f32; 4] = [0.25, 0.75, 0.75, 0.25];

/// `a[j]` for `j` in `-16..16`.
fn a(j: i64) -> f32 {
    PUBLISHED_ANALYSIS[(j + 16) as usize]
}

/// `p[j]` for `j` in `-2..2`.
fn p(j: i64) -> f32 {
    PUBLISHED_REFINEMENT[(j + 2) as usize]
}

/// Naive downsample, written from the formula and nothing else:
/// `to[i] = Σ_{k = 2i-16}^{2i+15} a[k - 2i] · from[(k mod n) · stride]`, `k` ascending.
/// Returns the `n / 2` outputs.
pub fn naive_downsample(from: &[f32], n: usize, stride: usize) -> Vec<f32> {
    let n_i = n as i64;
    (0..n / 2)
        .map(|i| {
            let c = 2 * i as i64;
            (c - 16..c + 16)
                .map(|k| a(k - c) * from[k.rem_euclid(n_i) as usize * stride])
                .reduce(|s, t| s + t)
                .unwrap_or(0.0)
        })
        .collect()
}

/// Naive upsample: `to[i] = Σ_{k ∈ {i/2, i/2+1}} p[i - 2k] · from[(k mod n/2) · stride]`,
/// `k` ascending. Returns the `n` outputs.
pub fn naive_upsample(from: &[f32], n: usize, stride: usize) -> Vec<f32> {
    let half = (n / 2) as i64;
    (0..n as i64)
        .map(|i| {
            (i / 2..=i / 2 + 1)
                .map(|k| p(i - 2 * k) * from[k.rem_euclid(half) as usize * stride])
                .reduce(|s, t| s + t)
                .unwrap_or(0.0)
        })
        .collect()
}

/// The error a filter call must return for these arguments, or `None` if it must succeed.
/// `from_count` and `to_count` are the numbers of values each slice must hold.
fn expected_filter_error(
    n: usize,
    stride: usize,
    from_len: usize,
    to_len: usize,
    from_count: usize,
    to_count: usize,
) -> Option<Error> {
    if n == 0 || n % 2 == 1 {
        return Some(Error::RowLength { n });
    }
    if stride == 0 {
        return Some(Error::ZeroStride);
    }
    for (which, len, count) in [("from", from_len, from_count), ("to", to_len, to_count)] {
        // (count - 1) * stride + 1 in u128, which cannot overflow, then compared with usize.
        let needed = (count as u128 - 1) * stride as u128 + 1;
        let Ok(needed) = usize::try_from(needed) else {
            return Some(Error::Overflow);
        };
        if len < needed {
            return Some(Error::SliceTooShort {
                which,
                needed,
                actual: len,
            });
        }
    }
    None
}

/// The largest slice the filters target allocates: keeps executions fast.
const MAX_ROW_SLICE: usize = 1 << 13;

/// Fuzz `downsample` and `upsample` with arbitrary shapes and contents.
///
/// Every call returns the exact error the documentation lists for its arguments, or succeeds;
/// on success every written value equals the naive formula, and no other element of `to`
/// changes (on error none does).
pub fn check_filters(data: &[u8]) {
    assert_eq!(ANALYSIS_COEFFS, PUBLISHED_ANALYSIS, "analysis taps");
    assert_eq!(REFINEMENT_COEFFS, PUBLISHED_REFINEMENT, "refinement taps");

    let mut input = Bytes::new(data);
    let op = input.u8();
    let is_down = op & 1 == 0;
    // Mostly small rows (where the taps wrap several times round the row), some long ones,
    // and rarely huge values that only the overflow and length checks may see.
    let n = match op >> 1 {
        0..=99 => usize::from(input.u8()),
        100..=119 => usize::from(input.u16() % 600),
        _ => usize::MAX - usize::from(input.u8()),
    };
    let stride = match input.u8() {
        0..=239 => usize::from(input.u8() % 9),
        240..=247 => usize::from(input.u16()),
        _ => usize::MAX - usize::from(input.u8()),
    };
    let (from_count, to_count) = if is_down { (n, n / 2) } else { (n / 2, n) };
    let span = |count: usize| {
        count
            .saturating_sub(1)
            .saturating_mul(stride)
            .saturating_add(1)
    };
    let from_len = input.len_near(span(from_count), MAX_ROW_SLICE);
    let to_len = input.len_near(span(to_count), MAX_ROW_SLICE);

    // Contents: a short cycle of values drawn from the input (NaN, infinities, huge values
    // included), so that short inputs still fill long rows.
    let cycle: Vec<f32> = (0..usize::from(input.u8() % 16) + 1)
        .map(|_| input.f32_edgy())
        .collect();
    let from: Vec<f32> = (0..from_len)
        .map(|j| cycle[j % cycle.len()] * if j % 3 == 1 { -0.5 } else { 1.0 })
        .collect();
    // `to` starts as a distinctive pattern (bit patterns the filters never produce by chance,
    // NaN payloads included) so that any stray write shows.
    let salt = input.u32();
    let before: Vec<f32> = (0..to_len)
        .map(|j| f32::from_bits(0x7fc0_1234 ^ salt.wrapping_mul(j as u32 | 1)))
        .collect();
    let mut to = before.clone();

    let result = if is_down {
        downsample(&from, &mut to, n, stride)
    } else {
        upsample(&from, &mut to, n, stride)
    };
    let expected = expected_filter_error(n, stride, from_len, to_len, from_count, to_count);
    let what = if is_down { "downsample" } else { "upsample" };
    match (result, expected) {
        (Err(e), Some(x)) => {
            assert_eq!(e, x, "{what}(n = {n}, stride = {stride}): wrong error");
            let unchanged = to
                .iter()
                .zip(&before)
                .all(|(t, b)| t.to_bits() == b.to_bits());
            assert!(unchanged, "{what} wrote to `to` before returning {e:?}");
        }
        (Ok(()), None) => {
            let want = if is_down {
                naive_downsample(&from, n, stride)
            } else {
                naive_upsample(&from, n, stride)
            };
            assert_eq!(want.len(), to_count);
            for (j, (got, old)) in to.iter().zip(&before).enumerate() {
                if j % stride == 0 && j / stride < to_count {
                    let w = want[j / stride];
                    assert!(
                        same_value(*got, w),
                        "{what}(n = {n}, stride = {stride}): output {} is {got:e} ({:#x}), \
                         the formula gives {w:e} ({:#x})",
                        j / stride,
                        got.to_bits(),
                        w.to_bits()
                    );
                } else {
                    assert_eq!(
                        got.to_bits(),
                        old.to_bits(),
                        "{what}(n = {n}, stride = {stride}) wrote to[{j}], which is not an output"
                    );
                }
            }
        }
        (got, want) => {
            panic!("{what}(n = {n}, stride = {stride}, from {from_len}, to {to_len}): returned {got:?}, expected {want:?}")
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tiles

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
fn has_direction(normal: [f32; 3]) -> bool {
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

/// One (N, D) case of the tile targets: a buffer of a fuzzed length, filled by `generate` or
/// handed to `from_coefficients` with fuzzed contents.
///
/// With `build_3d == false` the 3D cases stop where the crate would accept the buffer, after
/// checking that prediction is the only thing left; the `tiles3d` target runs them whole. The
/// split dates from when an accepted 3D tile cost ~40 ms (its projected variance was then
/// estimated from 16384 samples). It is computed exactly now and a small 3D case costs about
/// as much as the others, but the split is kept so each target's corpus stays its own.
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
        // finite tile, the same bits whatever the buffer held before.
        let seed = input.u64();
        let junk = input.f32_edgy();
        if skip_accepted && len == expected {
            return;
        }
        let mut buffer = vec![junk; len];
        let variance = match Tile::<_, N, D>::generate(&mut buffer[..], seed) {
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
        let again = Tile::<_, N, D>::generate(&mut clean[..], seed).expect("N^D buffer");
        assert_eq!(again.variance().to_bits(), variance.to_bits());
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

// ---------------------------------------------------------------------------------------------
// Evaluation

/// The fixed tiles of the evaluate target, generated once per process.
struct Fixed {
    d1: Tile<Vec<f32>, 8, 1>,
    d1_small: Tile<Vec<f32>, 2, 1>,
    d2: Tile<Vec<f32>, 8, 2>,
    d3: Tile<Vec<f32>, 8, 3>,
    d3_small: Tile<Vec<f32>, 2, 3>,
    d4: Tile<Vec<f32>, 4, 4>,
    /// A 3D tile at the limits of `from_coefficients`: a checkerboard of `±MAX_COEFFICIENT`.
    d3_huge: Tile<Vec<f32>, 4, 3>,
    /// A 3D tile of subnormal coefficients, whose variance is tiny: the normalisation of
    /// multiband noise must not blow up.
    d3_tiny: Tile<Vec<f32>, 4, 3>,
}

fn fixed() -> &'static Fixed {
    static FIXED: OnceLock<Fixed> = OnceLock::new();
    FIXED.get_or_init(|| Fixed {
        d1: Tile::generate(vec![0.0; 8], 1).expect("N^D"),
        // N = 2 in 1D has no band to generate; wrap the only non-trivial 2-periodic row.
        d1_small: Tile::from_coefficients(vec![1.0, -1.0]).expect("N^D"),
        d2: Tile::generate(vec![0.0; 64], 3).expect("N^D"),
        d3: Tile::generate(vec![0.0; 512], 4).expect("N^D"),
        d3_small: Tile::generate(vec![0.0; 8], 5).expect("N^D"),
        d4: Tile::generate(vec![0.0; 256], 6).expect("N^D"),
        d3_huge: Tile::from_coefficients(
            (0..64)
                .map(|i: usize| match (i ^ (i >> 2) ^ (i >> 4)) & 1 {
                    0 => MAX_COEFFICIENT,
                    _ => -MAX_COEFFICIENT,
                })
                .collect(),
        )
        .expect("valid coefficients"),
        d3_tiny: Tile::from_coefficients(
            (0..64u32)
                .map(|i| f32::from_bits(i.wrapping_mul(2_654_435_761) % 7))
                .collect(),
        )
        .expect("valid coefficients"),
    })
}

/// `a + b` if the sum is exact in `f64` (its rounding error, by TwoSum, is zero).
fn exact_sum64(a: f64, b: f64) -> Option<f64> {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

/// `a + b` if the sum is exact in `f32`.
fn exact_sum32(a: f32, b: f32) -> Option<f32> {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

/// The bands of an evaluate case, or `None` when `Bands::new` rightly refused them (the
/// refusal itself is checked here).
fn fuzzed_bands<const K: usize>(first_band: i32, weights: [f32; K]) -> Option<Bands<K>> {
    let bad_weight = weights.iter().position(|w| !w.is_finite());
    let lowest = i64::from(first_band) + 1;
    let highest = lowest + K as i64 - 1;
    let out_of_range = K > 0 && (lowest < i64::from(MIN_BAND) || highest > i64::from(MAX_BAND));
    match Bands::new(first_band, weights) {
        Ok(bands) => {
            assert_eq!(bad_weight, None, "Bands accepted weight {weights:?}");
            assert!(
                !out_of_range,
                "Bands accepted first_band {first_band} with {K} bands"
            );
            let u = bands.unit_weights();
            assert!(u.iter().all(|w| w.is_finite() && w.abs() <= 1.0 + 1e-6));
            Some(bands)
        }
        Err(Error::NonFiniteWeight { index }) => {
            assert_eq!(Some(index), bad_weight, "NonFiniteWeight index");
            None
        }
        Err(Error::BandOutOfRange {
            first_band: f,
            count,
        }) => {
            assert_eq!(bad_weight, None, "weights are checked first");
            assert!(out_of_range, "BandOutOfRange for {first_band}, {K}");
            assert_eq!((f, count), (first_band, K));
            None
        }
        Err(e) => panic!("Bands::new: unexpected {e:?}"),
    }
}

/// The checks of one fuzzed point against one fixed tile (any D).
fn check_point<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    p32: [f32; D],
    p64: [f64; D],
    bands: Option<&Bands<K>>,
    s: f32,
) {
    let nf = N as f64;
    // f64 points
    let finite = p64.iter().all(|x| x.is_finite());
    let v = tile.sample(p64);
    let (g, grad) = tile.sample_with_gradient(p64);
    if finite {
        assert!(v.is_finite(), "sample({p64:?}) = {v}");
        assert_eq!(v.to_bits(), g.to_bits(), "gradient's value at {p64:?}");
        assert!(
            grad.iter().all(|d| d.is_finite()),
            "gradient {grad:?} at {p64:?}"
        );
        // Periodicity on every axis, and on all at once, wherever p + k N is exact.
        for k in [1.0, -1.0, 3.0] {
            let mut all = p64;
            let mut all_exact = true;
            for axis in 0..D {
                let Some(q) = exact_sum64(p64[axis], k * nf) else {
                    all_exact = false;
                    continue;
                };
                all[axis] = q;
                let mut shifted = p64;
                shifted[axis] = q;
                assert_eq!(
                    tile.sample(shifted).to_bits(),
                    v.to_bits(),
                    "sample not periodic: {p64:?} vs {shifted:?}"
                );
            }
            if all_exact {
                assert_eq!(
                    tile.sample_with_gradient(all),
                    (v, grad),
                    "{p64:?} vs {all:?}"
                );
            }
        }
    } else {
        assert_eq!(
            (v, g, grad),
            (0.0, 0.0, [0.0; D]),
            "non-finite point {p64:?}"
        );
    }

    // f32 points: the same value as the same point in f64, and periodic too.
    let w = tile.sample(p32);
    assert_eq!(
        w.to_bits(),
        tile.sample(p32.map(f64::from)).to_bits(),
        "f32 and f64 disagree at {p32:?}"
    );
    if p32.iter().all(|x| x.is_finite()) {
        assert!(w.is_finite(), "sample({p32:?}) = {w}");
        for axis in 0..D {
            if let Some(q) = exact_sum32(p32[axis], N as f32) {
                let mut shifted = p32;
                shifted[axis] = q;
                assert_eq!(
                    tile.sample(shifted).to_bits(),
                    w.to_bits(),
                    "{p32:?} vs {shifted:?}"
                );
            }
        }
    }

    let Some(bands) = bands else { return };
    let m = tile.multiband(p64, bands, s);
    if !finite {
        assert_eq!(m, 0.0, "multiband at non-finite {p64:?}");
        return;
    }
    assert!(m.is_finite(), "multiband({p64:?}, {bands:?}, {s}) = {m}");
    assert_eq!(
        tile.multiband(p64, bands, f32::INFINITY),
        0.0,
        "s = +inf culls every band"
    );
    if s.is_nan() {
        let all = tile.multiband(p64, bands, f32::NEG_INFINITY);
        assert_eq!(m.to_bits(), all.to_bits(), "NaN s must keep every band");
    }
    let m32 = tile.multiband(p32, bands, s);
    if p32.iter().all(|x| x.is_finite()) {
        assert!(
            m32.is_finite(),
            "multiband({p32:?}, {bands:?}, {s}) = {m32}"
        );
    }
    assert_eq!(
        m32.to_bits(),
        tile.multiband(p32.map(f64::from), bands, s).to_bits()
    );
    // Every band is periodic in p with period N * 2^-exponent, so the sum is periodic with
    // the largest of them (N for bands at exponents >= 0).
    let lowest = bands.exponent(0).min(0);
    if K > 0 && lowest > -40 {
        let period = nf * (1u64 << -lowest) as f64;
        for axis in 0..D {
            if let Some(q) = exact_sum64(p64[axis], period) {
                let mut shifted = p64;
                shifted[axis] = q;
                assert_eq!(
                    tile.multiband(shifted, bands, s).to_bits(),
                    m.to_bits(),
                    "multiband not periodic with period {period}: {p64:?} vs {shifted:?}"
                );
            }
        }
    }
}

/// Projected checks for a fixed 3D tile.
fn check_projected<const N: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    p32: [f32; 3],
    p64: [f64; 3],
    normal: [f32; 3],
    bands: Option<&Bands<K>>,
    s: f32,
) {
    let finite = p64.iter().all(|x| x.is_finite());
    let directed = has_direction(normal);
    let v = tile.sample_projected(p64, normal);
    if !(finite && directed) {
        assert_eq!(v, 0.0, "sample_projected({p64:?}, {normal:?})");
        if let Some(bands) = bands {
            assert_eq!(tile.multiband_projected(p64, normal, bands, s), 0.0);
        }
        return;
    }
    assert!(v.is_finite(), "sample_projected({p64:?}, {normal:?}) = {v}");
    // Only the line of the normal counts: the weights depend on n_i (n . d), which is even in
    // n, and the support on |n_i|, so the opposite normal gives the same bits; and so does an
    // exact power-of-two rescaling, as the normal is divided by its largest component first.
    let opposite = tile.sample_projected(p64, normal.map(|c| -c));
    assert_eq!(
        opposite.to_bits(),
        v.to_bits(),
        "normal {normal:?} against its opposite"
    );
    const TWO_POW_64: f32 = 18_446_744_073_709_551_616.0;
    for scale in [1.0 / TWO_POW_64, TWO_POW_64] {
        let scaled = normal.map(|c| c * scale);
        let exact = scaled
            .iter()
            .zip(&normal)
            .all(|(s, c)| s.is_finite() && (s / scale).to_bits() == c.to_bits());
        if exact {
            assert_eq!(
                tile.sample_projected(p64, scaled).to_bits(),
                v.to_bits(),
                "normal {normal:?} scaled by {scale}"
            );
        }
    }
    assert_eq!(
        tile.sample_projected(p32, normal).to_bits(),
        tile.sample_projected(p32.map(f64::from), normal).to_bits()
    );
    for axis in 0..3 {
        if let Some(q) = exact_sum64(p64[axis], N as f64) {
            let mut shifted = p64;
            shifted[axis] = q;
            assert_eq!(
                tile.sample_projected(shifted, normal).to_bits(),
                v.to_bits(),
                "sample_projected not periodic: {p64:?} vs {shifted:?}"
            );
        }
    }
    if let Some(bands) = bands {
        let m = tile.multiband_projected(p64, normal, bands, s);
        assert!(
            m.is_finite(),
            "multiband_projected({p64:?}, {normal:?}, {bands:?}, {s}) = {m}"
        );
        assert_eq!(
            tile.multiband_projected(p64, normal, bands, f32::INFINITY),
            0.0
        );
        if s.is_nan() {
            let all = tile.multiband_projected(p64, normal, bands, f32::NEG_INFINITY);
            assert_eq!(m.to_bits(), all.to_bits(), "NaN s must keep every band");
        }
    }
}

fn check_evaluate_k<const K: usize>(input: &mut Bytes<'_>, which: u8) {
    let f = fixed();
    // Band parameters: first_band mostly small, sometimes at or beyond the range limits.
    let first_band = match input.u8() {
        0..=199 => i32::from(input.u8() as i8) / 4,
        200..=219 => MAX_BAND - i32::from(input.u8() % 8),
        220..=239 => MIN_BAND - 2 + i32::from(input.u8() % 8),
        _ => input.u32() as i32,
    };
    let weights: [f32; K] = core::array::from_fn(|_| input.f32_edgy());
    let s = input.f32_edgy();
    let bands = fuzzed_bands(first_band, weights);
    let bands = bands.as_ref();

    let mut p64 = [0.0f64; 4];
    for x in p64.iter_mut() {
        *x = input.f64_edgy();
    }
    let mut p32 = [0.0f32; 4];
    for x in p32.iter_mut() {
        *x = input.f32_edgy();
    }
    let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    match which % 8 {
        0 => check_point(&f.d1, [p32[0]], [p64[0]], bands, s),
        1 => check_point(&f.d1_small, [p32[0]], [p64[0]], bands, s),
        2 => check_point(&f.d2, [p32[0], p32[1]], [p64[0], p64[1]], bands, s),
        3 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            check_point(&f.d3, q32, q64, bands, s);
            check_projected(&f.d3, q32, q64, normal, bands, s);
        }
        4 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            check_point(&f.d3_small, q32, q64, bands, s);
            check_projected(&f.d3_small, q32, q64, normal, bands, s);
        }
        5 | 6 => {
            let (q32, q64) = ([p32[0], p32[1], p32[2]], [p64[0], p64[1], p64[2]]);
            let tile = if which % 8 == 5 {
                &f.d3_huge
            } else {
                &f.d3_tiny
            };
            check_point(tile, q32, q64, bands, s);
            check_projected(tile, q32, q64, normal, bands, s);
        }
        _ => check_point(&f.d4, p32, p64, bands, s),
    }
}

/// Fuzz evaluation of fixed tiles in D = 1..4 with arbitrary points, normals and bands.
pub fn check_evaluate(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    match tag >> 4 {
        0 => check_evaluate_k::<0>(&mut input, tag),
        1..=3 => check_evaluate_k::<1>(&mut input, tag),
        4..=11 => check_evaluate_k::<3>(&mut input, tag),
        _ => check_evaluate_k::<6>(&mut input, tag),
    }
}

// ---------------------------------------------------------------------------------------------
// Batched fills

/// One fill against the per-point calls: a wrong buffer length is `Err(FillLength)` and leaves
/// the buffer as it was; otherwise the fill writes every point, each value equal to `single`
/// at that point.
fn check_one_fill<const D: usize, const G: usize>(
    grid: &Grid<D, G>,
    len: usize,
    fill: impl Fn(&mut [f32]) -> Result<(), Error>,
    single: impl Fn([f64; D]) -> f32,
) {
    let expected = grid.len().expect("small grid");
    let sentinel = -1234.5f32;
    let mut out = vec![sentinel; len];
    match fill(&mut out) {
        Err(Error::FillLength {
            expected: e,
            actual,
        }) => {
            assert_eq!((e, actual), (expected, len), "FillLength fields");
            assert_ne!(len, expected, "Err for the right length");
            assert!(
                out.iter().all(|&v| v.to_bits() == sentinel.to_bits()),
                "buffer changed on Err"
            );
        }
        Err(other) => panic!("unexpected error {other:?}"),
        Ok(()) => {
            assert_eq!(len, expected, "Ok for a wrong length");
            let dims = grid.dims();
            for (i, &v) in out.iter().enumerate() {
                let mut rest = i;
                let index: [usize; G] = core::array::from_fn(|a| {
                    let k = rest % dims[a].max(1);
                    rest /= dims[a].max(1);
                    k
                });
                let want = single(grid.point(index));
                assert!(
                    same_value(v, want),
                    "point {index:?}: fill {v} vs per point {want}"
                );
            }
        }
    }
}

/// Three fuzzed bands (weights, then `first_band` as a signed byte over `divisor`; a default
/// set where `Bands::new` rightly refuses them), rotated when the tag's top bit is set.
fn three_bands(input: &mut Bytes<'_>, tag: u8, divisor: i32) -> Bands<3> {
    let weights = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    let first_band = i32::from(input.u8() as i8) / divisor;
    let bands = fuzzed_bands(first_band, weights)
        .unwrap_or_else(|| Bands::new(-2, [1.0, 0.5, 0.25]).expect("bands"));
    if tag & 0x80 != 0 {
        bands.with_decorrelation(Decorrelation::Rotations)
    } else {
        bands
    }
}

/// Fuzz the batched fills (`Grid` rows, planes and volumes; plain, multiband, projected) with
/// arbitrary origins, steps, shapes, band parameters and output lengths against fixed tiles.
pub fn check_fills(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    let f = fixed();
    let bands = three_bands(&mut input, tag, 8);
    let s = input.f32_edgy();
    let dims = [
        usize::from(input.u8() % 13),
        usize::from(input.u8() % 7),
        usize::from(input.u8() % 4),
    ];
    let origin: [f64; 3] = core::array::from_fn(|_| coordinate(&mut input));
    let steps: [[f64; 3]; 3] =
        core::array::from_fn(|_| core::array::from_fn(|_| coordinate(&mut input)));
    let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    let delta = input.u8();
    let len_for = |n: usize| match delta % 8 {
        0 => n + 1,
        1 => n.saturating_sub(1),
        _ => n,
    };
    match tag % 5 {
        0 => {
            let grid = Grid::row([origin[0]], [steps[0][0]], dims[0]);
            let t = &f.d1;
            check_one_fill(
                &grid,
                len_for(dims[0]),
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len_for(dims[0]),
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        1 => {
            let o2 = [origin[0], origin[1]];
            let st = [[steps[0][0], steps[0][1]], [steps[1][0], steps[1][1]]];
            let grid = Grid::plane(o2, st, dims[0], dims[1]);
            let n = dims[0] * dims[1];
            let t = &f.d2;
            check_one_fill(
                &grid,
                len_for(n),
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len_for(n),
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        4 => {
            // 4D: no fast path, so every fill takes the per-point fallback.
            let w = coordinate(&mut input);
            let dw: [f64; 3] = core::array::from_fn(|_| coordinate(&mut input));
            let o4 = [origin[0], origin[1], origin[2], w];
            let st: [[f64; 4]; 3] =
                core::array::from_fn(|g| [steps[g][0], steps[g][1], steps[g][2], dw[g]]);
            let grid = Grid::volume(o4, st, [dims[0], dims[1], dims[2]]);
            let len = len_for(dims[0] * dims[1] * dims[2]);
            let t = &f.d4;
            check_one_fill(
                &grid,
                len,
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len,
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        _ => {
            let grid = Grid::volume(origin, steps, [dims[0], dims[1], dims[2]]);
            let len = len_for(dims[0] * dims[1] * dims[2]);
            if tag % 5 == 2 {
                check_volume_fills(&f.d3, &grid, len, normal, &bands, s);
            } else {
                check_volume_fills(&f.d3_small, &grid, len, normal, &bands, s);
            }
        }
    }
}

/// The four fills of a 3D tile over a volume grid.
fn check_volume_fills<const N: usize, const K: usize>(
    t: &Tile<Vec<f32>, N, 3>,
    grid: &Grid<3, 3>,
    len: usize,
    normal: [f32; 3],
    bands: &Bands<K>,
    s: f32,
) {
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::plain(), o),
        |p| t.sample(p),
    );
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::multiband(bands, s), o),
        |p| t.multiband(p, bands, s),
    );
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::projected(normal), o),
        |p| t.sample_projected(p, normal),
    );
    check_one_fill(
        grid,
        len,
        |o| {
            t.fill(
                grid,
                &wavelet_noise::Eval::multiband_projected(normal, bands, s),
                o,
            )
        },
        |p| t.multiband_projected(p, normal, bands, s),
    );
}

// ---------------------------------------------------------------------------------------------
// Footprint-driven evaluation

/// A footprint: a width, or differentials, each component often special.
fn fuzzed_footprint<const D: usize>(input: &mut Bytes<'_>) -> Footprint<D> {
    if input.u8().is_multiple_of(2) {
        Footprint::Width(input.f32_edgy())
    } else {
        Footprint::Differentials {
            dx: core::array::from_fn(|_| input.f32_edgy()),
            dy: core::array::from_fn(|_| input.f32_edgy()),
        }
    }
}

/// One of the named windows, or a fuzzed one (whose refusal is checked).
fn fuzzed_window(input: &mut Bytes<'_>) -> FadeWindow {
    match input.u8() % 4 {
        0 => FadeWindow::PAPER,
        1 => FadeWindow::WIDE,
        2 => FadeWindow::CENTRED,
        _ => {
            let (start, end) = (input.f32_edgy(), input.f32_edgy());
            let valid = start.is_finite() && end.is_finite() && start <= end;
            match FadeWindow::new(start, end) {
                Ok(w) => {
                    assert!(valid, "FadeWindow::new accepted {start}..{end}");
                    assert_eq!(
                        (w.start().to_bits(), w.end().to_bits()),
                        (start.to_bits(), end.to_bits())
                    );
                    w
                }
                Err(Error::InvalidFadeWindow) => {
                    assert!(!valid, "FadeWindow::new refused {start}..{end}");
                    FadeWindow::WIDE
                }
                Err(e) => panic!("FadeWindow::new: unexpected {e:?}"),
            }
        }
    }
}

/// `visible(s)` is a prefix of the bands, and exactly those whose fade is not zero.
fn check_visible<const K: usize>(bands: &FootprintBands<K>, s: f32) {
    let visible = bands.visible(s);
    assert_eq!(visible.start, 0, "visible({s}) = {visible:?}");
    assert!(visible.end <= K, "visible({s}) = {visible:?} of {K}");
    for b in 0..K {
        let fade = bands.fade(b, s);
        assert!((0.0..=1.0).contains(&fade), "fade({b}, {s}) = {fade}");
        assert_eq!(
            b < visible.end,
            fade != 0.0,
            "band {b} at s = {s}: visible {visible:?}, fade {fade}, window {:?}",
            bands.window()
        );
    }
}

/// A coordinate that is usually a small multiple of 1/8 and sometimes anything.
fn coordinate(input: &mut Bytes<'_>) -> f64 {
    if input.u8().is_multiple_of(4) {
        input.f64_edgy()
    } else {
        f64::from(input.u8() as i8) / 8.0
    }
}

/// The checks every footprint-driven value shares: finite, and 0 for a non-finite point.
fn check_footprint_value(v: f32, finite_point: bool, what: &str) {
    assert!(v.is_finite(), "{what}: {v}");
    if !finite_point {
        assert_eq!(v, 0.0, "{what}: non-finite point gave {v}");
    }
}

fn check_curl_footprint<const N: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    p: [f64; 3],
    footprint: &Footprint<3>,
    bands: &FootprintBands<3>,
) {
    let v = tile.curl_footprint(p, footprint, bands);
    assert!(v.iter().all(|c| c.is_finite()), "curl_footprint {v:?}");
    let culled = bands.visible(footprint.log2_width()).is_empty();
    if !p.iter().all(|x| x.is_finite()) || culled {
        assert_eq!(v, [0.0; 3], "curl_footprint: nothing to show but {v:?}");
    }
    let single = tile.curl(p);
    assert!(single.iter().all(|c| c.is_finite()), "curl {single:?}");
}

/// Fuzz the footprint-driven entry points (`sample_footprint` in 2D and 3D,
/// `sample_footprint_on_surface`, `sample_footprint_at_time`, `curl_footprint`) and the
/// footprint arithmetic (`log2_width`, `in_plane`, `transfer`, `FadeWindow`, `visible`)
/// against fixed tiles. Besides no panic and finite output: `visible` is exactly the bands
/// with a non-zero fade, and with the paper's window every footprint-driven value equals the
/// `multiband` call at the footprint's `s` bit for bit.
pub fn check_footprint(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    let f = fixed();
    let bands = three_bands(&mut input, tag, 2);
    let window = fuzzed_window(&mut input);
    let fb = FootprintBands::with_window(bands, window);
    let paper = FootprintBands::with_window(bands, FadeWindow::PAPER);
    let s = input.f32_edgy();
    check_visible(&fb, s);
    check_visible(&paper, s);
    for b in 0..3 {
        // As values: at j = 0 exactly, Bands::fade clamps -0.0 and gives -0.0.
        let (a, b2) = (paper.fade(b, s), bands.fade(b, s));
        assert!(
            same_value(a, b2),
            "the paper's window is Bands::fade (band {b}, s = {s}): {a} vs {b2}"
        );
    }
    let p: [f64; 4] = core::array::from_fn(|_| coordinate(&mut input));
    let finite = |q: &[f64]| q.iter().all(|x| x.is_finite());
    match tag % 4 {
        0 => {
            let fp = fuzzed_footprint::<2>(&mut input);
            let s = fp.log2_width();
            check_visible(&fb, s);
            let q = [p[0], p[1]];
            let v = f.d2.sample_footprint(q, &fp, &fb);
            check_footprint_value(v, finite(&q), "sample_footprint 2D");
            let v = f.d2.sample_footprint(q, &fp, &paper);
            let want = f.d2.multiband(q, &bands, s);
            assert!(
                same_value(v, want),
                "2D paper window {v} vs multiband {want}"
            );
        }
        1 => {
            let fp = fuzzed_footprint::<3>(&mut input);
            let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
            let q = [p[0], p[1], p[2]];
            check_visible(&fb, fp.in_plane(normal).log2_width());
            let v =
                f.d3.multiband_projected(q, normal, &fb, fp.in_plane(normal).log2_width());
            check_footprint_value(v, finite(&q), "sample_footprint_on_surface");
            if !has_direction(normal) {
                assert_eq!(v, 0.0, "no normal gave {v}");
            }
            if let Footprint::Width(_) = fp {
                // A width lies in every plane: the same s as the plain footprint.
                let v =
                    f.d3.multiband_projected(q, normal, &paper, fp.in_plane(normal).log2_width());
                let want = f.d3.multiband_projected(q, normal, &bands, fp.log2_width());
                assert!(
                    same_value(v, want),
                    "surface paper window {v} vs multiband_projected {want}"
                );
            }
            let v = f.d3.sample_footprint(q, &fp, &paper);
            let want = f.d3.multiband(q, &bands, fp.log2_width());
            assert!(
                same_value(v, want),
                "3D paper window {v} vs multiband {want}"
            );
            // The transfer of a ray's differentials to the surface: an infinite width for a
            // ray along the surface or non-finite input, differentials otherwise.
            let direction = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
            let dd = [
                [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
                [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
            ];
            let distance = input.f32_edgy();
            let moved = Footprint::transfer(direction, dd, distance, normal);
            let facing: f64 = (0..3)
                .map(|i| f64::from(direction[i]) * f64::from(normal[i]))
                .sum();
            let all_finite =
                direction.iter().chain(&normal).all(|c| c.is_finite()) && distance.is_finite();
            if !all_finite || facing == 0.0 || !facing.is_finite() {
                assert_eq!(moved, Footprint::Width(f32::INFINITY), "transfer {moved:?}");
            } else {
                assert!(
                    matches!(moved, Footprint::Differentials { .. }),
                    "transfer {moved:?}"
                );
            }
            let v =
                f.d3.multiband_projected(q, normal, &fb, moved.in_plane(normal).log2_width());
            check_footprint_value(v, finite(&q), "sample_footprint_on_surface, transferred");
        }
        2 => {
            let fp = fuzzed_footprint::<3>(&mut input);
            let q = [p[0], p[1], p[2]];
            let v =
                f.d4.multiband([q[0], q[1], q[2], p[3]], &fb, fp.log2_width());
            check_footprint_value(v, finite(&p), "sample_footprint_at_time");
            let v =
                f.d4.multiband([q[0], q[1], q[2], p[3]], &paper, fp.log2_width());
            let want = f.d4.multiband(p, &bands, fp.log2_width());
            assert!(
                same_value(v, want),
                "4D paper window {v} vs multiband {want}"
            );
        }
        _ => {
            let fp = fuzzed_footprint::<3>(&mut input);
            let q = [p[0], p[1], p[2]];
            match input.u8() % 3 {
                0 => check_curl_footprint(&f.d3, q, &fp, &fb),
                1 => check_curl_footprint(&f.d3_huge, q, &fp, &fb),
                _ => check_curl_footprint(&f.d3_tiny, q, &fp, &fb),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Distribution control

/// The documented error of `check_sorted` over `values` named `which`, if any.
fn expected_sorted_error(which: &'static str, values: &[f32]) -> Option<Error> {
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Some(Error::NonFiniteValue { which, index });
    }
    values
        .windows(2)
        .position(|w| w[1] < w[0])
        .map(|i| Error::Unsorted {
            which,
            index: i + 1,
        })
}

/// A table's promises: sorted nodes; `apply` within the end nodes, monotone, NaN the median;
/// `remap` is `apply` of `to_uniform`.
fn check_table<const K: usize>(q: &Quantiles<K>, input: &mut Bytes<'_>) {
    let v = q.values();
    assert!(v.iter().all(|x| x.is_finite()), "table {v:?}");
    assert!(
        v.windows(2).all(|w| w[0] <= w[1]),
        "table not sorted: {v:?}"
    );
    let mut us = [
        input.f32_edgy(),
        input.f32_edgy(),
        input.f32_edgy(),
        0.0,
        1.0,
    ];
    us.sort_by(f32::total_cmp);
    let mut last = f32::NEG_INFINITY;
    for &u in us.iter().filter(|u| !u.is_nan()) {
        let a = q.apply(u);
        assert!(
            (v[0]..=v[K - 1]).contains(&a),
            "apply({u}) = {a} outside {v:?}"
        );
        assert!(a >= last, "apply not monotone at {u}: {a} < {last}");
        last = a;
    }
    assert_eq!(
        q.apply(f32::NAN).to_bits(),
        q.apply(0.5).to_bits(),
        "apply(NaN)"
    );
    // As values: interpolation can turn a -0.0 node into 0.0.
    assert!(
        same_value(q.apply(0.0), v[0]),
        "apply(0) = {} vs {}",
        q.apply(0.0),
        v[0]
    );
    assert!(
        same_value(q.apply(1.0), v[K - 1]),
        "apply(1) = {} vs {}",
        q.apply(1.0),
        v[K - 1]
    );
    let noise = input.f32_edgy();
    assert_eq!(
        q.remap(noise).to_bits(),
        q.apply(to_uniform(noise)).to_bits(),
        "remap({noise})"
    );
}

/// Samples: a fuzzed count of values, usually small multiples of 1/4 so that ties and order
/// come up, sometimes special.
fn fuzzed_samples(input: &mut Bytes<'_>) -> Vec<f32> {
    let len = usize::from(input.u8() % 48);
    (0..len)
        .map(|_| {
            let b = input.u8();
            if b < 224 {
                f32::from(b as i8) * 0.25
            } else {
                input.f32_edgy()
            }
        })
        .collect()
}

fn check_quantiles_k<const K: usize>(input: &mut Bytes<'_>, which: u8) {
    match which % 4 {
        0 => {
            let values: [f32; K] = core::array::from_fn(|_| input.f32_edgy());
            let want = expected_sorted_error("values", &values);
            match (Quantiles::<K>::from_values(values), want) {
                (Ok(q), None) => {
                    assert_eq!(q.values(), &values);
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_values({values:?})"),
                (got, want) => panic!("from_values({values:?}): {got:?}, expected {want:?}"),
            }
        }
        1 => {
            let mut samples = fuzzed_samples(input);
            if input.u8().is_multiple_of(2) {
                // Mostly sorted input, so that the success path is fuzzed too.
                samples.sort_by(f32::total_cmp);
            }
            let want = if samples.is_empty() {
                Some(Error::EmptyDistribution)
            } else {
                expected_sorted_error("samples", &samples)
            };
            match (Quantiles::<K>::from_sorted_samples(&samples), want) {
                (Ok(q), None) => {
                    let v = q.values();
                    let last = samples.len() - 1;
                    assert!(
                        same_value(v[0], samples[0]),
                        "first node {} vs {}",
                        v[0],
                        samples[0]
                    );
                    assert!(
                        same_value(v[K - 1], samples[last]),
                        "last node {} vs {}",
                        v[K - 1],
                        samples[last]
                    );
                    for (i, &x) in v.iter().enumerate() {
                        // Node i lies between the order statistics around i·last/(K-1).
                        let lo = i * last / (K - 1);
                        let hi = (lo + 1).min(last);
                        let exact = (i * last).is_multiple_of(K - 1);
                        if exact {
                            assert!(
                                same_value(x, samples[lo]),
                                "node {i}: {x} vs {}",
                                samples[lo]
                            );
                        } else {
                            assert!(
                                (samples[lo]..=samples[hi]).contains(&x),
                                "node {i} = {x} outside samples[{lo}..={hi}]"
                            );
                        }
                    }
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_sorted_samples"),
                (got, want) => {
                    panic!("from_sorted_samples({samples:?}): {got:?}, expected {want:?}")
                }
            }
        }
        2 => {
            let samples = fuzzed_samples(input);
            let mut sorted = samples.clone();
            sorted.sort_by(f32::total_cmp);
            let mut work = samples.clone();
            let got = Quantiles::<K>::from_samples(&mut work);
            if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
                assert_eq!(
                    got,
                    Err(Error::NonFiniteValue {
                        which: "samples",
                        index
                    })
                );
                assert_eq!(
                    work.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    samples.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    "from_samples reordered its input before refusing it"
                );
            } else {
                assert_eq!(
                    got,
                    Quantiles::<K>::from_sorted_samples(&sorted),
                    "from_samples"
                );
                if let Ok(q) = got {
                    check_table(&q, input);
                }
            }
        }
        _ => {
            let bins = usize::from(input.u8() % 12);
            let edge_count = match input.u8() % 8 {
                0 => bins,
                1 => bins + 2,
                _ => bins + 1,
            };
            let mut edges: Vec<f32> = fuzzed_samples(input);
            edges.resize(edge_count, 1.0);
            if !input.u8().is_multiple_of(4) {
                edges.sort_by(f32::total_cmp);
            }
            let weights: Vec<f32> = (0..bins)
                .map(|_| match input.u8() {
                    0..=31 => 0.0,
                    32..=39 => input.f32_edgy(),
                    b => f32::from(b - 39),
                })
                .collect();
            let got = Quantiles::<K>::from_histogram(&edges, &weights);
            let total: f64 = weights.iter().map(|&w| f64::from(w)).sum();
            let want = if edges.len() != weights.len() + 1 {
                Some(Error::HistogramShape {
                    edges: edges.len(),
                    weights: weights.len(),
                })
            } else if let Some(e) = expected_sorted_error("edges", &edges) {
                Some(e)
            } else if let Some(index) = weights.iter().position(|w| !w.is_finite()) {
                Some(Error::NonFiniteValue {
                    which: "weights",
                    index,
                })
            } else if let Some(index) = weights.iter().position(|&w| w < 0.0) {
                Some(Error::NegativeWeight { index })
            } else if total <= 0.0 {
                Some(Error::EmptyDistribution)
            } else {
                None
            };
            match (got, want) {
                (Ok(q), None) => {
                    let first = weights.iter().position(|&w| w > 0.0).expect("some mass");
                    let last = weights.iter().rposition(|&w| w > 0.0).expect("some mass");
                    let v = q.values();
                    assert!(
                        same_value(v[0], edges[first]),
                        "first node {} vs {}",
                        v[0],
                        edges[first]
                    );
                    assert!(
                        same_value(v[K - 1], edges[last + 1]),
                        "last node {} vs {}",
                        v[K - 1],
                        edges[last + 1]
                    );
                    check_table(&q, input);
                }
                (Err(e), Some(w)) => assert_eq!(e, w, "from_histogram({edges:?}, {weights:?})"),
                (got, want) => {
                    panic!("from_histogram({edges:?}, {weights:?}): {got:?}, expected {want:?}")
                }
            }
        }
    }
}

/// Fuzz the distribution control: `Quantiles` built from values, sorted and unsorted samples
/// and histograms (the exact documented error, or a table whose nodes are where the docs say),
/// every table's `apply` / `remap`, and the scalar maps `to_uniform`, `normal_cdf`,
/// `inverse_normal_cdf` and `threshold_for_coverage` (in range, finite, monotone, and their
/// documented values at NaN and at the ends).
pub fn check_distribution(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    match tag % 4 {
        0 => check_quantiles_k::<2>(&mut input, tag >> 2),
        1 => check_quantiles_k::<3>(&mut input, tag >> 2),
        2 => check_quantiles_k::<17>(&mut input, tag >> 2),
        _ => {
            let (a, b) = (input.f32_edgy(), input.f32_edgy());
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            let (ua, ub) = (to_uniform(lo), to_uniform(hi));
            for (x, u) in [(lo, ua), (hi, ub)] {
                assert!((0.0..=1.0).contains(&u), "to_uniform({x}) = {u}");
            }
            if lo <= hi {
                assert!(
                    ua <= ub,
                    "to_uniform not monotone: {lo} -> {ua}, {hi} -> {ub}"
                );
            }
            assert_eq!(to_uniform(f32::NAN), 0.5);
            let x = input.f64_edgy();
            let c = normal_cdf(x);
            if x.is_nan() {
                assert_eq!(c, 0.5);
            } else {
                assert!((0.0..=1.0).contains(&c), "normal_cdf({x}) = {c}");
            }
            let (pa, pb) = (input.f64_edgy(), input.f64_edgy());
            let (plo, phi) = if pa <= pb { (pa, pb) } else { (pb, pa) };
            let (za, zb) = (inverse_normal_cdf(plo), inverse_normal_cdf(phi));
            for (p, z) in [(plo, za), (phi, zb)] {
                assert!(z.is_finite(), "inverse_normal_cdf({p}) = {z}");
                if p <= 0.0 {
                    assert_eq!(z, -f64::MAX, "inverse_normal_cdf({p})");
                } else if p >= 1.0 {
                    assert_eq!(z, f64::MAX, "inverse_normal_cdf({p})");
                }
            }
            if plo <= phi {
                assert!(
                    za <= zb,
                    "inverse_normal_cdf not monotone: {plo} -> {za}, {phi} -> {zb}"
                );
            }
            assert_eq!(inverse_normal_cdf(f64::NAN), 0.0);
            let coverage = input.f32_edgy();
            let t = threshold_for_coverage(coverage);
            assert!(t.is_finite(), "threshold_for_coverage({coverage}) = {t}");
            if coverage.is_nan() || coverage <= 0.0 {
                assert_eq!(t, f32::MAX, "threshold_for_coverage({coverage})");
            } else if coverage >= 1.0 {
                assert_eq!(t, -f32::MAX, "threshold_for_coverage({coverage})");
            }
        }
    }
}
