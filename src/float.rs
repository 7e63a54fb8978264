//! The floating-point type a point is computed in: `f64` for `f64` points, `f32` for `f32`
//! points, end to end (band points, band sums, footprints, projected windows).
//!
//! A single-precision FPU (a Cortex-M4F) runs every `f64` operation as a software routine, so
//! an `f32` point widened to `f64` costs tens of times a plain sample there. One generic
//! implementation over [`Real`] keeps the two precisions the same algorithm: the `f64`
//! instantiation performs the operations that define the pinned `f64` bits, the `f32` one the
//! same operations in `f32`. The few places where `f32`'s range needs care (band
//! exponents beyond its normal powers of two) are the hooks of the trait.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

use crate::coord;

/// `f32` values computed side by side in the lane loops (rows filtered together, points
/// split together, the window and weight passes of projected noise): eight, two SSE vectors.
pub(crate) const LANES: usize = 8;

/// `f32` or `f64`: the arithmetic of an evaluation.
pub trait Real:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// `1/2`.
    const HALF: Self;
    /// The largest finite value.
    const MAX: Self;
    /// `1.5 * 2^(mantissa bits)`: adding it rounds an `x` of at most half that to an integer.
    const ROUNDING_BIAS: Self;
    /// Below this magnitude [`ROUNDING_BIAS`](Self::ROUNDING_BIAS) rounds to an integer.
    const BIAS_LIMIT: Self;
    /// The band exponents whose powers of two (and `N` times them) are normal numbers, so
    /// that the lane reduction applies: every band exponent for `f64`.
    const LANE_EXPONENTS: (i32, i32);

    /// `v` (exact).
    fn from_f32(v: f32) -> Self;
    /// `self` rounded to `f32` (`as f32`).
    fn to_f32(self) -> f32;
    /// `v`, for `|v| < 2^24` (exact).
    fn from_small(v: i32) -> Self;
    /// `v` (`as`).
    fn from_usize(v: usize) -> Self;
    /// `self as u32` (truncation, saturating).
    fn to_u32(self) -> u32;
    /// `self` truncated towards zero, for `|self|` below the quotient limit of
    /// [`exact_quotient`](Self::exact_quotient) (one integer conversion each way).
    fn trunc_small(self) -> Self;
    /// `self as usize` (truncation, saturating).
    fn to_usize(self) -> usize;
    /// `|self|`.
    fn abs(self) -> Self;
    /// Neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// NaN.
    fn is_nan(self) -> bool;
    /// The larger of the two, as `f64::max`.
    fn max(self, other: Self) -> Self;
    /// `libm`'s square root of this precision.
    fn sqrt(self) -> Self;
    /// `libm`'s base-2 logarithm of this precision.
    fn log2(self) -> Self;
    /// `libm`'s ceiling of this precision.
    fn ceil(self) -> Self;
    /// `2^e` for `e` in the normal range of the type.
    fn pow2(e: i32) -> Self;
    /// `self · 2^e`, correctly rounded, for any `e` in the band range.
    fn scale(self, e: i32) -> Self;
    /// `(self · 2^e) mod period` exactly, for a finite `self`, an integer-valued `period` and
    /// an `e` beyond the normal powers of two of the type (never called for `f64`).
    fn reduce_scaled_far(self, e: i32, period: Self) -> Self;
    /// `true` where `floor(q) · period` is exact for `|q|` below the quotient limit of
    /// [`coord::reduce`] (`2^40` for `f64`; for `f32` the limit left by the bits of `period`).
    fn exact_quotient(quotient: Self, period: Self) -> bool;
    /// The lattice split of a plain or reduced coordinate below [`BIAS_LIMIT`](Self::BIAS_LIMIT)
    /// (`coord::split_near` of this precision).
    fn split_near<const N: usize>(self) -> (usize, f32);
    /// The lattice split of any finite coordinate (`coord::split_point` of this precision).
    fn split_point<const N: usize>(self) -> (usize, f32);
    /// The value of this precision from a pair kept for both (a tile's normalisations).
    fn pick(wide: f64, narrow: f32) -> Self;
    /// The cell of a finite coordinate modulo `n` and its offset in the cell, in `[0, 1]`: for
    /// `f64` those of the exact remainder ([`coord::reduce`]); for `f32`
    /// the floor of the point itself and the exact `x - floor(x)` (rounded once only for a
    /// negative `x` above `-1`), which keeps the bits a remainder `x + n` would round away.
    fn cell_fraction(self, n: usize) -> (usize, f32);
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const HALF: Self = 0.5;
    const MAX: Self = f64::MAX;
    const ROUNDING_BIAS: Self = 6_755_399_441_055_744.0;
    const BIAS_LIMIT: Self = 2_251_799_813_685_248.0;
    const LANE_EXPONENTS: (i32, i32) = (i32::MIN, i32::MAX);

    #[inline(always)]
    fn from_f32(v: f32) -> Self {
        f64::from(v)
    }
    #[inline(always)]
    fn to_f32(self) -> f32 {
        self as f32
    }
    #[inline(always)]
    fn from_small(v: i32) -> Self {
        f64::from(v)
    }
    #[inline(always)]
    fn from_usize(v: usize) -> Self {
        v as f64
    }
    #[inline(always)]
    fn to_u32(self) -> u32 {
        self as u32
    }
    #[inline(always)]
    fn trunc_small(self) -> Self {
        self as i64 as f64
    }
    #[inline(always)]
    fn to_usize(self) -> usize {
        self as usize
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    #[inline(always)]
    fn log2(self) -> Self {
        libm::log2(self)
    }
    #[inline(always)]
    fn ceil(self) -> Self {
        libm::ceil(self)
    }
    #[inline(always)]
    fn pow2(e: i32) -> Self {
        coord::pow2(e)
    }
    #[inline(always)]
    fn scale(self, e: i32) -> Self {
        self * coord::pow2(e)
    }
    #[inline(always)]
    fn reduce_scaled_far(self, e: i32, period: Self) -> Self {
        // Every band exponent keeps N · 2^-e normal in f64: the near route applies.
        coord::reduce(self * coord::pow2(e), period)
    }
    #[inline(always)]
    fn exact_quotient(quotient: Self, _period: Self) -> bool {
        quotient.abs() < 1_099_511_627_776.0 // 2^40
    }
    #[inline(always)]
    fn split_near<const N: usize>(self) -> (usize, f32) {
        coord::split_near::<N>(self)
    }
    #[inline(always)]
    fn split_point<const N: usize>(self) -> (usize, f32) {
        coord::split_point::<N>(self)
    }
    #[inline(always)]
    fn pick(wide: f64, _narrow: f32) -> Self {
        wide
    }
    #[inline(always)]
    fn cell_fraction(self, n: usize) -> (usize, f32) {
        let r = coord::reduce(self, n as f64);
        let cell = r as u32 as usize;
        (cell, (r - cell as f64) as f32)
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const HALF: Self = 0.5;
    const MAX: Self = f32::MAX;
    const ROUNDING_BIAS: Self = 12_582_912.0;
    const BIAS_LIMIT: Self = 4_194_304.0;
    // 2^-e and N · 2^-e (N <= 2^12) stay normal, and 2^e too.
    const LANE_EXPONENTS: (i32, i32) = (-126, 110);

    #[inline(always)]
    fn from_f32(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn to_f32(self) -> f32 {
        self
    }
    #[inline(always)]
    fn from_small(v: i32) -> Self {
        v as f32
    }
    #[inline(always)]
    fn from_usize(v: usize) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_u32(self) -> u32 {
        self as u32
    }
    #[inline(always)]
    fn trunc_small(self) -> Self {
        // Below 2^22 here: the 32-bit conversion (an FPU instruction, where i64 is a call).
        self as i32 as f32
    }
    #[inline(always)]
    fn to_usize(self) -> usize {
        self as usize
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f32::max(self, other)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        libm::sqrtf(self)
    }
    #[inline(always)]
    fn log2(self) -> Self {
        libm::log2f(self)
    }
    #[inline(always)]
    fn ceil(self) -> Self {
        libm::ceilf(self)
    }
    #[inline(always)]
    fn pow2(e: i32) -> Self {
        debug_assert!((-126..=127).contains(&e));
        // Wrapping: the same sum for `e` in range, and no overflow path for one that is not.
        f32::from_bits((127i32.wrapping_add(e) as u32) << 23)
    }
    #[inline(always)]
    fn scale(self, e: i32) -> Self {
        if (-126..=127).contains(&e) {
            self * Self::pow2(e)
        } else {
            libm::scalbnf(self, e)
        }
    }
    fn reduce_scaled_far(self, e: i32, period: Self) -> Self {
        reduce_scaled_f32_far(self, e, period)
    }
    #[inline(always)]
    fn exact_quotient(quotient: Self, period: Self) -> bool {
        // floor(q) · period is exact when the bits of floor(q) and of the odd part of period
        // fit in the 24 of the mantissa.
        let mantissa = (period.to_bits() & 0x007f_ffff) | 0x0080_0000;
        let period_bits = 24 - mantissa.trailing_zeros() as i32;
        // Below 2^22 too, where the rounding bias of the lanes finds the floor.
        quotient.abs() < Self::pow2((24 - period_bits).min(22))
    }
    #[inline(always)]
    fn split_near<const N: usize>(self) -> (usize, f32) {
        coord::split_f32_near::<N>(self)
    }
    #[inline(always)]
    fn split_point<const N: usize>(self) -> (usize, f32) {
        coord::split_f32::<N>(self)
    }
    #[inline(always)]
    fn pick(_wide: f64, narrow: f32) -> Self {
        narrow
    }
    #[inline(always)]
    fn cell_fraction(self, n: usize) -> (usize, f32) {
        if self.abs() < Self::BIAS_LIMIT {
            let t = self as i32;
            // `t > self > -BIAS_LIMIT` here: no wrap, and no overflow path.
            let floor = if t as f32 > self {
                t.wrapping_sub(1)
            } else {
                t
            };
            // n <= MAX_N fits i32; the remainder is in 0..n.
            let cell = floor.rem_euclid(n as i32) as usize;
            (cell, self - floor as f32)
        } else {
            // A multiple of 1/2: its remainder is exact.
            let r = coord::reduce(self, n as f32);
            let cell = r as u32 as usize;
            (cell, r - cell as f32)
        }
    }
}

/// `(x · 2^e) mod period` exactly, in integer arithmetic, for a finite `f32` `x`, a
/// positive integer `period` below `2^24` and `e > 0`: `x = m · 2^k` with an integer `m`
/// below `2^24`, so `x · 2^e = m · 2^(k + e)`, reduced as an integer (`k + e >= 0`) or as a
/// fixed-point number with `-(k + e)` fraction bits. The one rounding is that of a negative
/// `x`'s remainder `period - r`, to `f32`, as [`coord::reduce`] rounds it.
#[cold]
#[inline(never)]
fn reduce_scaled_f32_far(x: f32, e: i32, period: f32) -> f32 {
    let bits = x.to_bits();
    let raw = ((bits >> 23) & 0xff) as i32;
    let (m, k) = if raw == 0 {
        (bits & 0x007f_ffff, -149)
    } else {
        ((bits & 0x007f_ffff) | 0x0080_0000, raw - 150)
    };
    if m == 0 {
        return 0.0;
    }
    // A period below 1 is outside the contract; it reduces nothing.
    let Some(p) = core::num::NonZero::new(period as u128) else {
        return 0.0;
    };
    // The exponents of the bands are far from the ends of `i32`; saturating keeps one that
    // was not out of the overflow paths.
    let j = k.saturating_add(e);
    let (r, fraction_bits) = if j >= 0 {
        // m · 2^j mod p by square and multiply (the operands stay below p^2 < 2^48, so the
        // products never wrap).
        let (mut power, mut base, mut n) = (1u128 % p, 2u128 % p, j as u32);
        while n > 0 {
            if n & 1 == 1 {
                power = power.wrapping_mul(base) % p;
            }
            base = base.wrapping_mul(base) % p;
            n >>= 1;
        }
        ((u128::from(m) % p).wrapping_mul(power) % p, 0)
    } else if j > -100 {
        let shift = j.unsigned_abs();
        let Some(r) = u128::from(m).checked_rem(p.get() << shift) else {
            return 0.0;
        };
        (r, shift as i32)
    } else {
        // Below 2^-76 · 2^24: smaller than the period, the value itself.
        return libm::scalbnf(x, e);
    };
    let r = if x < 0.0 && r != 0 {
        // r < p << fraction_bits.
        (p.get() << fraction_bits).wrapping_sub(r)
    } else {
        r
    };
    let v = libm::scalbnf(r as f32, -fraction_bits);
    if v < period {
        v
    } else {
        0.0
    }
}
