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
    /// An output byte buffer is too short for what an [`export`](crate::export) writer puts
    /// into it.
    OutputTooShort {
        /// The number of bytes the writer needs.
        needed: usize,
        /// The length of the buffer that was passed.
        actual: usize,
    },
    /// Bytes passed as a raw tile do not start with
    /// [`RAW_MAGIC`](crate::export::RAW_MAGIC).
    NotRawTile,
    /// A raw tile's header names another size or dimension than the tile type it is read as.
    RawShape {
        /// `N` of the tile type.
        expected_n: usize,
        /// `D` of the tile type.
        expected_d: usize,
        /// `N` in the header.
        n: u32,
        /// `D` in the header.
        d: u32,
    },
    /// A raw tile is not exactly [`raw_len`](crate::export::raw_len)`(N, D)` bytes long.
    RawLength {
        /// `16 + 4 N^D`.
        expected: usize,
        /// The number of bytes that was passed.
        actual: usize,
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
    /// A value a [`Quantiles`](crate::distribution::Quantiles) table is built from (a quantile, a
    /// sample, a histogram edge or weight) is NaN or infinite, or an inverse CDF left the `f32`
    /// range.
    NonFiniteValue {
        /// Which input: `"values"`, `"inverse_cdf"`, `"samples"`, `"edges"` or `"weights"`.
        which: &'static str,
        /// Position of the first offending value.
        index: usize,
    },
    /// Values that must be in non-decreasing order (quantiles, sorted samples, histogram
    /// edges) are not.
    Unsorted {
        /// Which input: `"values"`, `"samples"` or `"edges"`.
        which: &'static str,
        /// Position of the first value that is smaller than the one before it.
        index: usize,
    },
    /// A histogram weight is negative.
    NegativeWeight {
        /// Position of the first negative weight.
        index: usize,
    },
    /// A histogram needs one more edge than it has bins.
    HistogramShape {
        /// The number of edges that was passed.
        edges: usize,
        /// The number of weights that was passed.
        weights: usize,
    },
    /// No samples, no bins, or a total weight of zero: there is no distribution to build.
    EmptyDistribution,
    /// An [`AnalysisFilter`](crate::filter::AnalysisFilter) radius outside `1..=max`.
    FilterRadius {
        /// The radius that was asked for.
        radius: usize,
        /// The largest radius of the filter it was cut from.
        max: usize,
    },
    /// A list of analysis taps whose length is zero, odd or more than
    /// `2 * MAX_ANALYSIS_RADIUS`.
    TapCount {
        /// The number of taps that was passed.
        len: usize,
    },
    /// An analysis tap that is NaN, infinite or larger than 1 in magnitude.
    InvalidTap {
        /// Position of the first offending tap.
        index: usize,
    },
    /// The output buffer of a batched fill does not hold exactly one value per point.
    FillLength {
        /// The number of points.
        expected: usize,
        /// The length of the buffer that was passed.
        actual: usize,
    },
    /// Per-point normals or footprints of an [`Eval`](crate::Eval) do not hold exactly one
    /// value per point of the batch.
    PerPointLength {
        /// The number of points.
        expected: usize,
        /// The number of per-point values that was passed.
        actual: usize,
    },
    /// A projected evaluation asked of a tile that is not three-dimensional.
    NotThreeDimensional {
        /// The tile's dimension.
        dimensions: usize,
    },
    /// A [`Seamless`](crate::Seamless) texture's size along grid axis `axis` is 0, or too
    /// large for its points to be exact (`size · period` beyond the `f64` range, `period /
    /// size` below it, or `size` beyond `2^53 / N`); `axis` at least the tile's dimension
    /// (with `size` 0) means more grid axes than the tile has.
    SeamlessShape {
        /// The grid axis.
        axis: usize,
        /// The number of texels along it.
        size: usize,
    },
    /// A [`Seamless`](crate::Seamless) texture of bands with
    /// [`Decorrelation::Rotations`](crate::Decorrelation::Rotations) on a 2D or 3D tile (the
    /// rotated bands share no period a texture could span) or with
    /// [`Decorrelation::Aperiodic`](crate::Decorrelation::Aperiodic) (which has no period).
    SeamlessDecorrelation,
    /// An origin coordinate is NaN or infinite.
    NonFiniteOrigin {
        /// The first offending axis.
        axis: usize,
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
            Error::OutputTooShort { needed, actual } => write!(
                f,
                "output buffer has {actual} bytes, the writer needs at least {needed}"
            ),
            Error::NotRawTile => write!(
                f,
                "bytes do not start with the raw tile magic `WNTILEv1`"
            ),
            Error::RawShape {
                expected_n,
                expected_d,
                n,
                d,
            } => write!(
                f,
                "raw tile is N = {n}, D = {d}, expected N = {expected_n}, D = {expected_d}"
            ),
            Error::RawLength { expected, actual } => write!(
                f,
                "raw tile has {actual} bytes, expected 16 + 4 N^D = {expected}"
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
            Error::NonFiniteValue { which, index } => write!(
                f,
                "`{which}` value {index} is NaN, infinite or outside the f32 range"
            ),
            Error::Unsorted { which, index } => write!(
                f,
                "`{which}` must be in non-decreasing order, but value {index} is smaller than the one before it"
            ),
            Error::NegativeWeight { index } => {
                write!(f, "histogram weight {index} is negative")
            }
            Error::HistogramShape { edges, weights } => write!(
                f,
                "a histogram of {weights} bins needs {} edges, got {edges}",
                weights + 1
            ),
            Error::EmptyDistribution => write!(
                f,
                "no samples or no histogram mass: there is no distribution to build"
            ),
            Error::FilterRadius { radius, max } => write!(
                f,
                "analysis filter radius must be between 1 and {max}, got {radius}"
            ),
            Error::TapCount { len } => write!(
                f,
                "an analysis filter needs an even number of taps from 2 to {}, got {len}",
                2 * crate::filter::MAX_ANALYSIS_RADIUS
            ),
            Error::InvalidTap { index } => {
                write!(f, "analysis tap {index} is not finite or exceeds 1 in magnitude")
            }
            Error::FillLength { expected, actual } => write!(
                f,
                "fill buffer has {actual} values, the batch has {expected} points"
            ),
            Error::PerPointLength { expected, actual } => write!(
                f,
                "{actual} per-point values given for a batch of {expected} points"
            ),
            Error::NotThreeDimensional { dimensions } => write!(
                f,
                "projected noise needs a 3D tile, this one has {dimensions} dimensions"
            ),
            Error::SeamlessShape { axis, size } => write!(
                f,
                "a seamless texture cannot have {size} texels along grid axis {axis} (0, too many for exact points, or more axes than the tile)"
            ),
            Error::SeamlessDecorrelation => write!(
                f,
                "rotated bands (2D, 3D) share no period and aperiodic bands have none: a seamless texture needs Decorrelation::Offsets"
            ),
            Error::NonFiniteOrigin { axis } => {
                write!(f, "origin coordinate {axis} is not finite")
            }
        }
    }
}

impl core::error::Error for Error {}
