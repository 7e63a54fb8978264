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
//! division, from `floor(x)` (exact) and the integer cell reduced in integer arithmetic.

mod sealed {
    /// The per-type part of [`super::Coord`]: the lattice split of a plain evaluation.
    pub trait Sealed: Copy {
        /// Where the finite coordinate falls on the lattice of an `n`-periodic tile, as
        /// [`super::lattice`] of its remainder modulo `n` says, with the middle index wrapped
        /// into `0..n`.
        fn split<const N: usize>(self) -> (usize, f32);
        /// Whether the coordinate is neither NaN nor infinite.
        fn finite(self) -> bool;
        /// The coordinate if it is finite, `0.0` otherwise (so that lane-wise code can split
        /// every lane and drop the non-finite ones at the end).
        fn or_zero(self) -> Self;
    }

    impl Sealed for f32 {
        #[inline(always)]
        fn split<const N: usize>(self) -> (usize, f32) {
            // The exact f64 remainder of an f32 never rounds except for a negative x within
            // N * 2^-29 of zero; the split of x itself never rounds before t, so it is the
            // remainder's split everywhere else and the correctly rounded t there.
            super::split_floor::<N>(f64::from(self))
        }
        #[inline(always)]
        fn finite(self) -> bool {
            self.is_finite()
        }
        #[inline(always)]
        fn or_zero(self) -> Self {
            if self.is_finite() {
                self
            } else {
                0.0
            }
        }
    }

    impl Sealed for f64 {
        #[inline(always)]
        fn split<const N: usize>(self) -> (usize, f32) {
            super::split_remainder::<N>(self)
        }
        #[inline(always)]
        fn finite(self) -> bool {
            self.is_finite()
        }
        #[inline(always)]
        fn or_zero(self) -> Self {
            if self.is_finite() {
                self
            } else {
                0.0
            }
        }
    }
}

/// A coordinate type accepted by the evaluation functions: `f32` or `f64`.
///
/// `f32` points are widened to `f64` (exactly), so a point gives the same value whichever of
/// the two types carries it, with one exception in the plain evaluations (`sample`,
/// `sample_with_gradient`, `sample_points`): for a negative coordinate within `N * 2^-29` of
/// zero the `f64` remainder `x + N` rounds before the lattice split, and an `f32` point's
/// `t = mid - (x - 1/2)` is the correctly rounded one while an `f64` point's is rounded twice
/// (one `f32` ulp apart at most, and only for `N > 32`).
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
/// remainder is then rounded twice and can be one `f32` ulp off the correctly rounded value
/// (the plain evaluation of an `f32` point splits the point itself instead, see
/// [`split_floor`], and gets the correctly rounded `t`; `f64` points and the band and projected
/// paths keep this remainder). A remainder that rounds up to `period` is returned as `0.0`, its
/// periodic twin.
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

/// `1.5 * 2^52`: adding it to an `x` with `|x| < 2^51` rounds `x` to an integer (the sum's ulp
/// is one) and leaves that integer, plus the constant, in the low bits of the sum's pattern.
const ROUNDING_BIAS: f64 = 6_755_399_441_055_744.0;

/// Below this magnitude [`split_floor`] finds `floor(x)` with [`ROUNDING_BIAS`].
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

/// The lattice split of a finite `x` from `floor(x)` and the fraction `x - floor(x)`, with the
/// cell reduced modulo `N` as an integer: no division, and no rounding before `t` except in
/// the fraction of a negative `x` above `-2^-30` (where `t` rounds to 1/2 whatever the
/// fraction's last bits are).
///
/// Equal to `lattice(reduce(x, N))` (middle index wrapped) wherever that remainder is exact,
/// that is for every `x` except a negative one in `(-N/2, 0)` with bits below the `f64` grid
/// at `N`; there it gives the correctly rounded `t` (see [`reduce`]).
#[inline(always)]
pub(crate) fn split_floor<const N: usize>(x: f64) -> (usize, f32) {
    if !(x.abs() < SPLIT_LIMIT) {
        // An integer: every bit of the exact remainder is in the cell.
        let (mid, t) = lattice(reduce(x, N as f64));
        return (wrap_mid::<N>(mid), t);
    }
    let biased = x + ROUNDING_BIAS;
    let nearest = biased - ROUNDING_BIAS;
    // The pattern of `biased` is that of the bias plus `nearest` as a two's complement integer
    // (the bias's low 51 bits are zero, so it is a multiple of every supported N).
    let below = nearest > x;
    let cell = (biased.to_bits() as i64).wrapping_sub(below as i64);
    let floor = nearest - f64::from(u8::from(below));
    let frac = x - floor;
    let up = frac > 0.5;
    let cell = if N.is_power_of_two() {
        (cell as usize) & (N - 1)
    } else {
        (cell - ROUNDING_BIAS.to_bits() as i64).rem_euclid(N as i64) as usize
    };
    // `0.5 - frac` or `1.5 - frac`, the operation `lattice` rounds.
    let t = (0.5 + f64::from(u8::from(up))) - frac;
    (wrap_mid::<N>(cell + usize::from(up)), t as f32)
}

/// The lattice split of a finite `x`, bit for bit `lattice(reduce(x, N))` with the middle index
/// wrapped into `0..N`: [`split_floor`] of `x`, or of the remainder `x + N` rounded as
/// [`reduce`] rounds it for a negative `x` in `(-N/2, 0)`.
#[inline(always)]
pub(crate) fn split_remainder<const N: usize>(x: f64) -> (usize, f32) {
    let n = N as f64;
    // A remainder `x + N` that rounds up to N is the cell N, which wraps to 0 as `reduce`'s
    // 0.0 does.
    let x = if x < 0.0 && x > -0.5 * n { x + n } else { x };
    split_floor::<N>(x)
}
