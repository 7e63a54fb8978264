//! The crate's one error type.

use core::fmt;

/// Everything that can go wrong when building filters, tiles or band sets.
///
/// Every fallible entry point of the crate answers with this enum instead of panicking. The
/// variants say what was expected and what was given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Error {
    /// A tile buffer does not hold exactly `N^D` coefficients.
    BufferLength {
        /// `N^D` for the tile type.
        expected: usize,
        /// The length of the buffer that was passed.
        actual: usize,
    },
    /// A filter row length `n` is zero or odd: the half-resolution grid needs an even `n > 0`.
    RowLength {
        /// The row length that was passed.
        n: usize,
    },
    /// A filter stride is zero.
    ZeroStride,
    /// A slice is too short for the values a filter reads or writes at the given stride.
    SliceTooShort {
        /// Which argument: `"from"` or `"to"`.
        which: &'static str,
        /// The smallest length that holds every indexed element.
        needed: usize,
        /// The slice's length.
        actual: usize,
    },
    /// An index computation (`n * stride` and the like) would overflow `usize`.
    Overflow,
    /// A coefficient passed to [`Tile::from_coefficients`](crate::Tile::from_coefficients) is
    /// NaN, infinite or larger in magnitude than [`MAX_COEFFICIENT`](crate::MAX_COEFFICIENT).
    InvalidCoefficient {
        /// Position of the first offending coefficient.
        index: usize,
    },
    /// A band weight is NaN or infinite.
    NonFiniteWeight {
        /// Position of the first offending weight.
        index: usize,
    },
    /// A [`FadeWindow`](crate::FadeWindow) needs finite `start <= end`.
    InvalidFadeWindow,
    /// A band's frequency exponent `first_band + b + 1` lies outside
    /// [`MIN_BAND`](crate::MIN_BAND)`..=`[`MAX_BAND`](crate::MAX_BAND).
    BandOutOfRange {
        /// The `first_band` that was passed.
        first_band: i32,
        /// The number of bands.
        count: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::BufferLength { expected, actual } => write!(
                f,
                "tile buffer has {actual} coefficients, expected N^D = {expected}"
            ),
            Error::RowLength { n } => {
                write!(f, "filter row length must be even and > 0, got {n}")
            }
            Error::ZeroStride => write!(f, "filter stride must be > 0, got 0"),
            Error::SliceTooShort {
                which,
                needed,
                actual,
            } => write!(
                f,
                "`{which}` slice has {actual} elements, the filter needs at least {needed}"
            ),
            Error::Overflow => write!(f, "index arithmetic overflows usize"),
            Error::InvalidCoefficient { index } => write!(
                f,
                "coefficient {index} is not finite or exceeds the supported magnitude"
            ),
            Error::NonFiniteWeight { index } => {
                write!(f, "band weight {index} is not finite")
            }
            Error::InvalidFadeWindow => {
                write!(f, "fade window must have finite start <= end")
            }
            Error::BandOutOfRange { first_band, count } => write!(
                f,
                "bands {first_band}..{first_band}+{count} leave the supported exponent range {}..={}",
                crate::MIN_BAND,
                crate::MAX_BAND
            ),
        }
    }
}

impl core::error::Error for Error {}
