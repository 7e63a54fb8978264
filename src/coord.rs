//! Points in `f32` or `f64`, and their exact reduction modulo the tile period.
//!
//! Every evaluation reduces its point modulo `N` before anything else. The remainder of a
//! floating-point division is exact, and so is scaling by a power of two, so a point far from
//! the origin keeps every bit of fraction its own type carries (the published code computes
//! `2 * p * pow(2, b)` in single precision and loses it).

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A coordinate type accepted by the evaluation functions: `f32` or `f64`.
///
/// `f32` points are widened to `f64` (exactly) and take the same path, so a point gives the
/// same value whichever of the two types carries it.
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

/// `2^40`: below this quotient `floor(x / period) * period` is an exact product.
const EXACT_QUOTIENT: f64 = 1_099_511_627_776.0;

/// `x mod period` in `[0, period)` for finite `x` and a finite `period > 0`.
///
/// The remainder is exact (it equals `x - q * period` for an integer `q` without rounding),
/// except for a negative `x` closer to zero than `period / 2`: its remainder `x + period` is
/// larger than `|x|`, and is rounded once to nearest if `x` has bits below the `f64` grid at
/// `period` (for an `f32` point that happens only within `period * 2^-29` of zero; for `f64`
/// points in most of `(-period / 2, 0)`). The `t` that [`lattice`] derives from such a
/// remainder is then rounded twice and can be one `f32` ulp off the correctly rounded value.
/// A remainder that rounds up to `period` is returned as `0.0`, its periodic twin.
#[inline]
pub(crate) fn reduce(x: f64, period: f64) -> f64 {
    if (0.0..period).contains(&x) {
        return x;
    }
    let quotient = x / period;
    let mut r = if quotient.abs() < EXACT_QUOTIENT {
        // q * period is exact (an integer times a power-of-two multiple of N that fits in 53
        // bits) and the subtraction is exact when its true result is at most |x| (see above).
        x - floor_small(quotient) * period
    } else {
        libm::fmod(x, period)
    };
    // The rounded quotient may be one off; the exact remainder then lies in (-period, 0) or
    // [period, 2 * period).
    if r < 0.0 {
        r += period;
    }
    if r >= period {
        r -= period;
    }
    if (0.0..period).contains(&r) {
        r
    } else {
        0.0
    }
}

/// `floor(q)` for `|q| < 2^40`, equal to `libm::floor` there (the integer conversion truncates
/// towards zero in one instruction; libm's portable floor works on the bit pattern).
///
/// A `-0.0` or a negative `q` above `-1` gives `0.0` or `-1.0` as floor does, except that
/// `floor(-0.0)` is `-0.0` and this gives `+0.0`; callers only multiply the result by a
/// positive period and subtract it from a non-zero `x`, where the sign of a zero is lost.
#[inline]
fn floor_small(q: f64) -> f64 {
    let t = q as i64 as f64;
    if t > q {
        t - 1.0
    } else {
        t
    }
}

/// `2^e` as an `f64`, for `e` in `-1022..=1023` (a normal number, so `x * pow2(e)` is the
/// correctly rounded `x · 2^e`, which is what `ldexp` returns: both round once).
#[inline]
pub(crate) fn pow2(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// `(x * 2^exponent) mod period`, exact, for finite `x`, an integer-valued `period > 0` and
/// `exponent` in the band range: reduces before scaling so that nothing overflows.
#[inline]
pub(crate) fn reduce_scaled(x: f64, exponent: i32, period: f64) -> f64 {
    if exponent >= 0 {
        // x * 2^e mod P == ((x mod P * 2^-e) * 2^e): both scalings are exact because
        // P * 2^-e is a normal number for every exponent in the band range.
        let r = reduce(x, period * pow2(-exponent));
        reduce(r * pow2(exponent), period)
    } else {
        reduce(x * pow2(exponent), period)
    }
}

/// Where a reduced coordinate `r` in `[0, N)` falls on the B-spline lattice: the index of the
/// middle coefficient (`ceil(r - 0.5)`, in `0..=N`) and `t = mid - (r - 0.5)` in `[0, 1]`.
///
/// Computed from the cell's integer part and fraction, so `t` carries the full precision of
/// the fraction instead of that of `r - 0.5`.
#[inline]
pub(crate) fn lattice(r: f64) -> (usize, f32) {
    // r is in [0, N] with N <= MAX_N, so the 32-bit conversion (one instruction) is floor.
    let cell = r as u32 as usize;
    let frac = r - cell as f64;
    if frac > 0.5 {
        (cell + 1, (1.5 - frac) as f32)
    } else {
        (cell, (0.5 - frac) as f32)
    }
}
