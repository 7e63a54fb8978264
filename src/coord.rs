//! Points in `f32` or `f64`, their exact reduction modulo the tile period, and where they fall
//! on the B-spline lattice.
//!
//! Every evaluation reduces its point modulo `N` before anything else. The remainder of a
//! floating-point division is exact, and so is scaling by a power of two, so a point far from
//! the origin keeps every bit of fraction its own type carries (the published code computes
//! `2 * p * pow(2, b)` in single precision and loses it).
//!
//! A plain evaluation does not need the remainder itself, only the lattice cell modulo `N` and
//! the fraction of the point within it: [`Coord`]'s sealed `split` finds both without a
//! division, from the integer nearest to the point (a rounding bias: exact, and branch-free)
//! with the cell reduced modulo `N` in integer arithmetic.

use crate::float::Real;

mod sealed {
    /// The per-type part of [`super::Coord`]: the lattice split of a plain evaluation.
    pub trait Sealed: Copy {
        /// The precision the evaluations of such a point compute in: the point's own.
        type Float: crate::float::Real;
        /// The coordinate in [`Sealed::Float`] (itself).
        fn to_float(self) -> Self::Float;
        /// Where the finite coordinate falls on the lattice of an `n`-periodic tile, as
        /// [`super::lattice`] of its remainder modulo `n` says, with the middle index wrapped
        /// into `0..n`.
        fn split<const N: usize>(self) -> (usize, f32);
        /// [`Sealed::split`] of any coordinate: `None` if it is NaN or infinite.
        fn split_checked<const N: usize>(self) -> Option<(usize, f32)>;
        /// Whether [`Sealed::split_near`] applies: the coordinate is finite and small enough
        /// for the rounding bias.
        fn near(self) -> bool;
        /// [`Sealed::split`] of a coordinate that is [`Sealed::near`], without a branch.
        fn split_near<const N: usize>(self) -> (usize, f32);
    }

    impl Sealed for f32 {
        type Float = f32;
        #[inline(always)]
        fn to_float(self) -> f32 {
            self
        }
        #[inline(always)]
        fn split<const N: usize>(self) -> (usize, f32) {
            // The exact f64 remainder of an f32 never rounds except for a negative x within
            // N * 2^-29 of zero; the split of x itself never rounds before t, so it is the
            // remainder's split everywhere else and the correctly rounded t there.
            super::split_f32::<N>(self)
        }
        #[inline(always)]
        fn split_checked<const N: usize>(self) -> Option<(usize, f32)> {
            super::split_f32_checked::<N>(self)
        }
        #[inline(always)]
        fn near(self) -> bool {
            self.abs() < super::F32_SPLIT_LIMIT
        }
        #[inline(always)]
        fn split_near<const N: usize>(self) -> (usize, f32) {
            super::split_f32_near::<N>(self)
        }
    }

    impl Sealed for f64 {
        type Float = f64;
        #[inline(always)]
        fn to_float(self) -> f64 {
            self
        }
        #[inline(always)]
        fn split<const N: usize>(self) -> (usize, f32) {
            super::split_remainder::<N>(self)
        }
        #[inline(always)]
        fn split_checked<const N: usize>(self) -> Option<(usize, f32)> {
            super::split_remainder_checked::<N>(self)
        }
        #[inline(always)]
        fn near(self) -> bool {
            // Below 2^51 the remainder x + N of split_remainder is below it too.
            self.abs() < super::SPLIT_LIMIT
        }
        #[inline(always)]
        fn split_near<const N: usize>(self) -> (usize, f32) {
            super::split_near::<N>(super::remainder_operand::<N>(self))
        }
    }
}

/// A coordinate type accepted by the evaluation functions: `f32` or `f64`.
///
/// A point is computed in its own precision: `f64` points in `f64`, `f32` points in `f32`
/// (band points, band sums, footprints, projected windows), so that an `f32` point costs no
/// `f64` arithmetic (which a single-precision FPU runs in software). The plain evaluations
/// (`sample`, `sample_with_gradient`, `sample_points`) give the same value whichever of the two
/// types carries a point, with one exception: for a negative coordinate within `N * 2^-29` of
/// zero the `f64` remainder `x + N` rounds before the lattice split, and an `f32` point's
/// `t = mid - (x - 1/2)` is the correctly rounded one while an `f64` point's is rounded twice
/// (one `f32` ulp apart at most, and only for `N > 32`). The band, footprint and projected
/// evaluations of an `f32` point differ from those of the same point as `f64` by the rounding
/// of `f32` arithmetic (docs/numerical-guarantees.md states the bound a test asserts).
pub trait Coord: Copy + sealed::Sealed {
    /// The coordinate as `f64` (exact for both implementations).
    fn to_f64(self) -> f64;
}
impl Coord for f32 {
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl Coord for f64 {
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

/// `x mod period` in `[0, period)` for finite `x` and a finite `period > 0`.
///
/// The remainder is exact (it equals `x - q * period` for an integer `q` without rounding),
/// except for a negative `x` closer to zero than `period / 2`: its remainder `x + period` is
/// larger than `|x|`, and is rounded once to nearest if `x` has bits below the `f64` grid at
/// `period` (for an `f32` point that happens only within `period * 2^-29` of zero; for `f64`
/// points in most of `(-period / 2, 0)`). The `t` that [`lattice`] derives from such a
/// remainder is then rounded twice and can be one `f32` ulp off the correctly rounded value
/// (the plain evaluation of an `f32` point splits the point itself instead, see
/// [`split_point`], and gets the correctly rounded `t`; `f64` points and the band and projected
/// paths keep this remainder). A remainder that rounds up to `period` is returned as `0.0`, its
/// periodic twin.
#[inline]
pub(crate) fn reduce<F: Real>(x: F, period: F) -> F {
    if (F::ZERO..period).contains(&x) {
        return x;
    }
    let quotient = x / period;
    let mut r = if F::exact_quotient(quotient, period) {
        // q * period is exact (an integer times a power-of-two multiple of N that fits in 53
        // bits) and the subtraction is exact when its true result is at most |x| (see above).
        x - floor_small(quotient) * period
    } else {
        remainder_far(x, period)
    };
    // The rounded quotient may be one off; the exact remainder then lies in (-period, 0) or
    // [period, 2 * period).
    if r < F::ZERO {
        r += period;
    }
    if r >= period {
        r -= period;
    }
    if (F::ZERO..period).contains(&r) {
        r
    } else {
        F::ZERO
    }
}

/// `x - trunc(x / period) * period` exactly (the C `fmod`), for finite `x` and a finite
/// `period > 0`, by long division: subtract the largest `period · 2^k` that fits, down to
/// `period`. Each subtraction is exact (the two operands are within a factor of two of each
/// other), so the result is the exact remainder, with the sign of `x`.
///
/// `libm::fmod` computes the same value, but through integer reducers whose internal
/// assertions the optimiser cannot remove; this loop has no panic path. It runs once per
/// binary order of magnitude between `x` and `period` (at most about 2100 steps, for
/// coordinates near `f64::MAX` on the finest band), and only for quotients of `2^40` and more.
#[inline(never)]
fn remainder_far<F: Real>(x: F, period: F) -> F {
    let two = F::ONE + F::ONE;
    let mut r = x.abs();
    let mut step = period;
    // The largest period · 2^k not above r (exact: scaling by two).
    while step <= r * F::HALF && step * two <= F::MAX {
        step = step * two;
    }
    while step >= period {
        if r >= step {
            r -= step;
        }
        step = step * F::HALF;
    }
    if x < F::ZERO {
        -r
    } else {
        r
    }
}

/// `floor(q)` for `|q| < 2^40`, equal to `libm::floor` there (the integer conversion truncates
/// towards zero in one instruction; libm's portable floor works on the bit pattern).
///
/// A `-0.0` or a negative `q` above `-1` gives `0.0` or `-1.0` as floor does, except that
/// `floor(-0.0)` is `-0.0` and this gives `+0.0`; callers only multiply the result by a
/// positive period and subtract it from a non-zero `x`, where the sign of a zero is lost.
#[inline]
fn floor_small<F: Real>(q: F) -> F {
    let t = q.trunc_small();
    if t > q {
        t - F::ONE
    } else {
        t
    }
}

/// `2^e` as an `f64`, for `e` in `-1022..=1023` (a normal number, so `x * pow2(e)` is the
/// correctly rounded `x · 2^e`, which is what `ldexp` returns: both round once).
#[inline]
pub(crate) fn pow2(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    // Wrapping: the same sum for `e` in range, and no overflow path for one that is not.
    f64::from_bits((1023i32.wrapping_add(e) as u64) << 52)
}

/// [`reduce`]`(x, period)` with the same bits where the second value is `true`, written for
/// lanes (several bands' coordinates at once): no branch on `x`, the floor of the quotient
/// from the rounding bias, and the quotient a product where `reciprocal` is the exact
/// `1 / period` (a power-of-two period, where `x * reciprocal` is the correctly rounded
/// `x / period`).
///
/// `x - floor(x / period) * period` is `reduce`'s remainder before its fix-ups; where it already
/// lies in `[0, period)` and the quotient is below `2^40` the fix-ups change nothing and this is
/// the result (for an `x` in `[0, period)`, which `reduce` returns at once, the quotient is below
/// 1 and the remainder is `x`). Elsewhere (a quotient beyond `2^40`, or a remainder that needs a
/// fix-up: a rounded quotient next to an integer, a negative `x` whose `x + period` rounds up to
/// the period) the second value is `false` and the caller takes `reduce`. With an exact
/// quotient that happens only for such negative `x` within half an ulp of the period of zero.
/// The bias floor equals `reduce`'s `floor_small` below `2^51` (a `-0.0` quotient included: both
/// give `+0.0`).
#[inline(always)]
pub(crate) fn reduce_lane<F: Real>(x: F, period: F, reciprocal: Option<F>) -> (F, bool) {
    let quotient = match reciprocal {
        Some(r) => x * r,
        None => x / period,
    };
    let nearest = (quotient + F::ROUNDING_BIAS) - F::ROUNDING_BIAS;
    let floor = if nearest > quotient {
        nearest - F::ONE
    } else {
        nearest
    };
    let r = x - floor * period;
    let exact = F::exact_quotient(quotient, period) & (r >= F::ZERO) & (r < period);
    (r, exact)
}

/// `1 / (N * 2^-e)` for `e >= 0` if it is exact (a power-of-two `N`), for [`reduce_lane`]: a
/// power of two in the normal range for every band exponent and supported `N`.
#[inline(always)]
pub(crate) fn exact_reciprocal<const N: usize, F: Real>(e: i32) -> Option<F> {
    N.is_power_of_two()
        .then(|| F::pow2(e) * F::pow2(-(N.trailing_zeros() as i32)))
}

/// `(x * 2^exponent) mod period`, exact, for finite `x`, an integer-valued `period > 0` and
/// `exponent` in the band range: reduces before scaling so that nothing overflows.
/// For `f32` the exponents beyond [`Real::LANE_EXPONENTS`] (where `P * 2^-e` or `2^e` is not a
/// normal `f32`) are reduced by [`Real::reduce_scaled_far`] and [`Real::scale`].
#[inline]
pub(crate) fn reduce_scaled<F: Real>(x: F, exponent: i32, period: F) -> F {
    let (_, highest) = F::LANE_EXPONENTS;
    if exponent > highest {
        x.reduce_scaled_far(exponent, period)
    } else if exponent >= 0 {
        // x * 2^e mod P == ((x mod P * 2^-e) * 2^e): both scalings are exact because
        // P * 2^-e is a normal number for every exponent in the band range.
        let r = reduce(x, period * F::pow2(-exponent));
        reduce(r * F::pow2(exponent), period)
    } else {
        reduce(x.scale(exponent), period)
    }
}

/// Where a reduced coordinate `r` in `[0, N)` falls on the B-spline lattice: the index of the
/// middle coefficient (`ceil(r - 0.5)`, in `0..=N`) and `t = mid - (r - 0.5)` in `[0, 1]`.
///
/// Computed from the cell's integer part and fraction, so `t` carries the full precision of
/// the fraction instead of that of `r - 0.5`.
#[inline]
pub(crate) fn lattice<F: Real>(r: F) -> (usize, f32) {
    // r is in [0, N] with N <= MAX_N, so the 32-bit conversion (one instruction) is floor.
    let cell = r.to_u32() as usize;
    let frac = r - F::from_usize(cell);
    if frac > F::HALF {
        (cell + 1, (F::ONE + F::HALF - frac).to_f32())
    } else {
        (cell, (F::HALF - frac).to_f32())
    }
}

/// `1.5 * 2^52`: adding it to an `x` with `|x| < 2^51` rounds `x` to an integer (the sum's ulp
/// is one) and leaves that integer, plus the constant, in the low bits of the sum's pattern.
const ROUNDING_BIAS: f64 = 6_755_399_441_055_744.0;

/// Below this magnitude [`split_point`] finds the nearest integer with [`ROUNDING_BIAS`].
const SPLIT_LIMIT: f64 = 2_251_799_813_685_248.0; // 2^51

/// `mid` wrapped into `0..n`, for `mid` in `0..=n`.
#[inline(always)]
pub(crate) fn wrap_mid<const N: usize>(mid: usize) -> usize {
    if N.is_power_of_two() {
        mid & (N - 1)
    } else if mid >= N {
        mid - N
    } else {
        mid
    }
}

/// The lattice split of a finite `x` from the integer `k` nearest to it and the offset
/// `d = x - k` in `[-1/2, 1/2]` (exact), with the cell reduced modulo `N` as an integer: no
/// division, and no data-dependent branch besides the (predictable) magnitude check that
/// sends integers beyond `2^51` to the exact remainder.
///
/// `mid = ceil(x - 1/2)` is `k`, or `k - 1` when `d = -1/2`, and `t = mid + 1/2 - x` is
/// `1/2 - d` (`+0` in the second case): the operation `lattice` rounds,
/// on the same operand, wherever `lattice(reduce(x, N))` has an exact remainder, that is for
/// every `x` except a negative one in `(-N/2, 0)` with bits below the `f64` grid at `N`; there
/// this `t` is the correctly rounded one (see [`reduce`]).
#[inline(always)]
pub(crate) fn split_point<const N: usize>(x: f64) -> (usize, f32) {
    if x.abs() < SPLIT_LIMIT {
        split_near::<N>(x)
    } else {
        split_large::<N, f64>(x)
    }
}

/// [`split_point`] of any `x`: `None` if it is NaN or infinite.
#[inline(always)]
pub(crate) fn split_point_checked<const N: usize>(x: f64) -> Option<(usize, f32)> {
    if x.abs() < SPLIT_LIMIT {
        Some(split_near::<N>(x))
    } else {
        split_large_checked::<N, f64>(x)
    }
}

/// [`split_point`] for `|x| < 2^51`.
#[inline(always)]
pub(crate) fn split_near<const N: usize>(x: f64) -> (usize, f32) {
    let biased = x + ROUNDING_BIAS;
    let nearest = biased - ROUNDING_BIAS;
    let d = x - nearest;
    // d = -1/2 (a tie rounded up, to even) is the one case where mid is k - 1 and t is +0
    // rather than 1. Integer masks on the bit patterns rather than a choice between two
    // floats, which the compiler would turn into a branch.
    let down = u64::from(d.to_bits() == (-0.5f64).to_bits());
    let t = ((0.5 - d) as f32).to_bits() & (down as u32).wrapping_sub(1);
    // The pattern of `biased` is that of the bias plus `nearest` as a two's complement integer
    // (the bias's pattern is a multiple of 2^51, and so of every supported N).
    let mid = biased.to_bits().wrapping_sub(down);
    let mid = if N.is_power_of_two() {
        (mid as usize) & (N - 1)
    } else {
        (mid.wrapping_sub(ROUNDING_BIAS.to_bits()) as i64).rem_euclid(N as i64) as usize
    };
    (mid, f32::from_bits(t))
}

/// [`split_large`], or `None` for a NaN or infinite `x`.
#[cold]
#[inline(never)]
fn split_large_checked<const N: usize, F: Real>(x: F) -> Option<(usize, f32)> {
    if x.is_finite() {
        Some(split_large::<N, F>(x))
    } else {
        None
    }
}

/// [`split_point`] of an integer-valued `x` too large for the rounding bias: every bit of
/// its exact remainder is in the cell. Out of line, so that the common path stays small
/// enough for the compiler to unroll the axes.
#[cold]
#[inline(never)]
fn split_large<const N: usize, F: Real>(x: F) -> (usize, f32) {
    let (mid, t) = lattice(reduce(x, F::from_usize(N)));
    (wrap_mid::<N>(mid), t)
}

/// `1.5 * 2^23`, the [`ROUNDING_BIAS`] of `f32`.
const ROUNDING_BIAS_F32: f32 = 12_582_912.0;

/// [`split_point`] of an `f32` `x` (widened exactly), computed in `f32`.
///
/// For `|x| < 2^22` the nearest integer `k` comes from [`ROUNDING_BIAS_F32`], `d = x - k` is
/// exact and `t = 1/2 - d` is rounded once, to nearest, as the `f64` route rounds it: there
/// `1/2 - d` is exact in `f64` unless `|x| < 2^-29`, where both round to 1/2. Larger `x` (a
/// multiple of 1/2) take the `f64` route.
#[inline(always)]
pub(crate) fn split_f32<const N: usize>(x: f32) -> (usize, f32) {
    if x.abs() < F32_SPLIT_LIMIT {
        split_f32_near::<N>(x)
    } else {
        split_f32_large::<N>(x)
    }
}

/// [`split_f32`] of any `x`: `None` if it is NaN or infinite.
#[inline(always)]
pub(crate) fn split_f32_checked<const N: usize>(x: f32) -> Option<(usize, f32)> {
    if x.abs() < F32_SPLIT_LIMIT {
        Some(split_f32_near::<N>(x))
    } else {
        // The exact remainder of an integer-valued x, in f32: the split of the f64 route.
        split_large_checked::<N, f32>(x)
    }
}

/// `2^22`: below it [`ROUNDING_BIAS_F32`] rounds an `f32` to an integer.
const F32_SPLIT_LIMIT: f32 = 4_194_304.0;

/// [`split_f32`] for `|x| < 2^22` (see [`split_near`]).
#[inline(always)]
pub(crate) fn split_f32_near<const N: usize>(x: f32) -> (usize, f32) {
    let biased = x + ROUNDING_BIAS_F32;
    let nearest = biased - ROUNDING_BIAS_F32;
    let d = x - nearest;
    let down = u32::from(d.to_bits() == (-0.5f32).to_bits());
    let t = (0.5 - d).to_bits() & down.wrapping_sub(1);
    // The bias's pattern is a multiple of 2^22, and so of every supported N.
    let mid = biased.to_bits().wrapping_sub(down);
    let mid = if N.is_power_of_two() {
        (mid as usize) & (N - 1)
    } else {
        (mid.wrapping_sub(ROUNDING_BIAS_F32.to_bits()) as i32).rem_euclid(N as i32) as usize
    };
    (mid, f32::from_bits(t))
}

/// [`split_f32`] beyond `2^22`, out of line, in `f32`.
#[cold]
#[inline(never)]
fn split_f32_large<const N: usize>(x: f32) -> (usize, f32) {
    // x is a multiple of 1/2 here: its remainder is exact in f32 as in f64, and so is the
    // split of it.
    split_large::<N, f32>(x)
}

/// The lattice split of a finite `x`, bit for bit `lattice(reduce(x, N))` with the middle index
/// wrapped into `0..N`: [`split_point`] of `x`, or of the remainder `x + N` rounded as
/// [`reduce`] rounds it for a negative `x` in `(-N/2, 0)`.
#[inline(always)]
pub(crate) fn split_remainder<const N: usize>(x: f64) -> (usize, f32) {
    split_point::<N>(remainder_operand::<N>(x))
}

/// [`split_remainder`] of any `x`: `None` if it is NaN or infinite.
#[inline(always)]
pub(crate) fn split_remainder_checked<const N: usize>(x: f64) -> Option<(usize, f32)> {
    split_point_checked::<N>(remainder_operand::<N>(x))
}

/// What [`split_remainder`] splits: `x`, or for a negative `x` in `(-N/2, 0)` the remainder
/// `x + N`, rounded as [`reduce`] rounds it. A remainder that rounds up to N is the cell N,
/// which wraps to 0 as `reduce`'s 0.0 does.
#[inline(always)]
pub(crate) fn remainder_operand<const N: usize>(x: f64) -> f64 {
    let n = N as f64;
    if x < 0.0 && x > -0.5 * n {
        x + n
    } else {
        x
    }
}

/// `p` in its own precision, or `None` if a coordinate is not finite (every evaluation gives
/// the mean, 0, there).
#[inline]
pub(crate) fn finite<T: Coord, const D: usize>(p: [T; D]) -> Option<[T::Float; D]> {
    // Loops rather than `array::map`, which the compiler leaves out of line here.
    let mut r = [<T::Float as Real>::ZERO; D];
    for (r, x) in r.iter_mut().zip(p) {
        *r = x.to_float();
        if !r.is_finite() {
            return None;
        }
    }
    Some(r)
}

/// `p` reduced into `[0, N)^D`, or `None` if a coordinate is not finite.
#[inline]
pub(crate) fn reduced<T: Coord, const N: usize, const D: usize>(
    p: [T; D],
) -> Option<[T::Float; D]> {
    let mut r = finite(p)?;
    for r in r.iter_mut() {
        *r = reduce(*r, <T::Float as Real>::from_usize(N));
    }
    Some(r)
}

/// The first three coordinates (the projected modes run on 3D tiles only, which
/// [`Eval::check`](crate::Eval) ensures).
#[inline]
pub(crate) fn as_3d<const D: usize, F: Real>(p: [F; D]) -> [F; 3] {
    core::array::from_fn(|a| if a < D { p[a] } else { F::ZERO })
}

/// `mid - 1`, `mid`, `mid + 1` modulo `n`, for `mid` in `0..=n`.
#[inline]
pub(crate) fn wrapped_neighbours(mid: usize, n: usize) -> [usize; 3] {
    let m = if mid >= n { mid - n } else { mid };
    let lo = if m == 0 { n - 1 } else { m - 1 };
    // `m >= n - 1` is `m + 1 == n` for `m < n`, without an overflow path for others.
    let hi = if m >= n.wrapping_sub(1) { 0 } else { m + 1 };
    [lo, m, hi]
}

#[cfg(test)]
mod tests {
    /// The long division gives `libm::fmod`'s exact remainder, bit for bit, over huge and
    /// tiny quotients, both signs, integer and power-of-two-scaled periods.
    #[test]
    fn remainder_far_is_fmod() {
        let mut rng = wavelet_noise_testkit::rng::Points(0x0123_4567_89ab_cdef);
        let mut next = || rng.next_u64();
        for i in 0..200_000u32 {
            let bits = next();
            // Any finite x of magnitude 2^-60 .. 2^1023.
            let exponent = 963 + (bits >> 52) % 1060;
            let x = f64::from_bits((bits & 0x800f_ffff_ffff_ffff) | (exponent.min(2046) << 52));
            let n = [2.0, 16.0, 30.0, 128.0, 4096.0][i as usize % 5];
            let scale = pow2(-((next() % 1000) as i32));
            let period = if i % 3 == 0 { n } else { n * scale * 61.0 };
            let (ours, theirs) = (remainder_far(x, period), libm::fmod(x, period));
            assert_eq!(
                ours.to_bits(),
                theirs.to_bits(),
                "x = {x:e}, period = {period:e}"
            );
        }
        assert_eq!(remainder_far(f64::MAX, 3.0), libm::fmod(f64::MAX, 3.0));
        assert_eq!(
            remainder_far(-f64::MAX, 2.0).to_bits(),
            libm::fmod(-f64::MAX, 2.0).to_bits()
        );
    }

    use super::*;

    fn check_f32<const N: usize>(x: f32) {
        // The f32 route, the f64 route of the same point, and (where the remainder is exact)
        // the remainder's lattice split.
        let direct = split_f32::<N>(x);
        let wide = split_point::<N>(f64::from(x));
        assert_eq!(
            (direct.0, direct.1.to_bits()),
            (wide.0, wide.1.to_bits()),
            "x = {x:e}"
        );
        let rounds = x < 0.0 && f64::from(x) > -(N as f64) * 0.5;
        if !rounds || f64::from(x) + N as f64 - N as f64 == f64::from(x) {
            let (mid, t) = lattice(reduce(f64::from(x), N as f64));
            assert_eq!(
                (direct.0, direct.1.to_bits()),
                (wrap_mid::<N>(mid), t.to_bits()),
                "x = {x:e}"
            );
        }
    }

    #[test]
    fn the_f32_split_has_the_bits_of_the_f64_split() {
        // Every 251st finite f32 bit pattern of either sign (a step coprime to the 2^23
        // mantissa patterns of a binade, so every binade is sampled at 33 000 fractions), and
        // every pattern near the piece boundaries of the split (ties, the f32 bias range, 2^51
        // in f64).
        for bits in (0..0x7f80_0000u32).step_by(251) {
            for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
                check_f32::<32>(x);
                check_f32::<6>(x);
            }
        }
        for centre in [
            0.5f32,
            1.5,
            2.5,
            31.5,
            4_194_304.0,
            8_388_608.0,
            16_777_216.0,
        ] {
            let c = centre.to_bits();
            for bits in c - 3000..c + 3000 {
                for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
                    check_f32::<32>(x);
                    check_f32::<4096>(x);
                    check_f32::<10>(x);
                }
            }
        }
    }

    #[test]
    fn the_f64_split_has_the_bits_of_the_remainder_split() {
        let mut rng = wavelet_noise_testkit::rng::Points(0x2545_f491_4f6c_dd1d);
        for i in 0..2_000_000u64 {
            let r = rng.next_u64();
            // Random patterns of magnitude 2^-60 to 2^61, and half-integers and their neighbours.
            let x = if i % 2 == 0 {
                let exponent = 963 + (r >> 52) % 121; // 2^-60 ..= 2^60
                f64::from_bits((r & 0x800f_ffff_ffff_ffff) | exponent << 52)
            } else {
                let h = ((r >> 20) % 4096) as f64 * 0.5 - 1024.0;
                f64::from_bits((h.to_bits() as i64 + (r % 5) as i64 - 2) as u64)
            };
            let (m, t) = lattice(reduce(x, 32.0));
            let got = split_remainder::<32>(x);
            assert_eq!(
                (got.0, got.1.to_bits()),
                (wrap_mid::<32>(m), t.to_bits()),
                "x = {x:e}"
            );
            let (m, t) = lattice(reduce(x, 6.0));
            let got = split_remainder::<6>(x);
            assert_eq!(
                (got.0, got.1.to_bits()),
                (wrap_mid::<6>(m), t.to_bits()),
                "x = {x:e}"
            );
        }
    }
}
