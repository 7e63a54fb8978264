//! Filters: the crate's downsample and upsample against naive transcriptions of the paper's
//! sums over fuzzed rows, lengths and strides.

use super::*;

/// The analysis taps `a[-16..16]` as the paper's code prints them (`aCoeffs`, appendix 1,
/// with its one asymmetry: `0.003545` against `0.003546`), typed in independently of the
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
