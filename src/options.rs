//! Options of tile generation: the accuracy/speed knobs that change a tile's coefficients.

use crate::filter::AnalysisFilter;

/// How [`Tile::generate_with`](crate::Tile::generate_with) builds a tile.
///
/// The default is the paper's construction, and gives the same bits as
/// [`Tile::generate`](crate::Tile::generate).
///
/// # Examples
/// ```
/// use wavelet_noise::filter::{AnalysisFilter, Truncation};
/// use wavelet_noise::{GenerateOptions, Tile};
///
/// // Radius 4 generates about three times faster than the published radius 16 and leaves
/// // about twice as much energy below the band (see docs/tradeoffs.md).
/// let fast = GenerateOptions::new().with_filter(AnalysisFilter::exact(4, Truncation::Rescale)?);
/// let tile = Tile::<_, 32, 2>::generate_with(vec![0.0f32; 32 * 32], 7, &fast)?;
/// assert!(tile.sample([3.5f32, 1.25]).is_finite());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct GenerateOptions {
    /// The analysis filter of the downsample step; [`AnalysisFilter::PUBLISHED`] by default.
    pub filter: AnalysisFilter,
}

impl GenerateOptions {
    /// The default options: the published construction.
    pub const fn new() -> Self {
        GenerateOptions {
            filter: AnalysisFilter::PUBLISHED,
        }
    }

    /// These options with the analysis filter `filter`.
    pub const fn with_filter(mut self, filter: AnalysisFilter) -> Self {
        self.filter = filter;
        self
    }
}
