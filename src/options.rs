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
/// // Radius 4 does a quarter of the published filter's work and leaves about twice as much
/// // of the tile's energy below its band (docs/tradeoffs.md has the measurements).
/// let fast = GenerateOptions::new().with_filter(AnalysisFilter::exact(4, Truncation::Drop)?);
/// let tile = Tile::<_, 32, 2>::generate_with(vec![0.0f32; 32 * 32], 7, &fast)?;
/// assert!(tile.sample([3.5f32, 1.25]).is_finite());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct GenerateOptions {
    /// The analysis filter of the downsample step; [`AnalysisFilter::PUBLISHED`] by default.
    pub filter: AnalysisFilter,
    /// Whether a 3D tile computes its projected variance (the normalisation of
    /// [`Tile::multiband_projected`](crate::Tile::multiband_projected)); on by default. It
    /// costs up to 12 M multiply-adds (about 10 ms for N >= 32). Off skips it: the tile's
    /// [`projected_variance`](crate::Tile::projected_variance) is then 0 and
    /// `multiband_projected` returns 0, as for tiles of other dimensions. Ignored unless
    /// `D = 3`.
    pub projected_variance: bool,
}

impl GenerateOptions {
    /// The default options: the published construction.
    pub const fn new() -> Self {
        GenerateOptions {
            filter: AnalysisFilter::PUBLISHED,
            projected_variance: true,
        }
    }

    /// These options with the analysis filter `filter`.
    pub const fn with_filter(mut self, filter: AnalysisFilter) -> Self {
        self.filter = filter;
        self
    }

    /// These options with the projected variance computed (`true`, the default) or skipped.
    pub const fn with_projected_variance(mut self, compute: bool) -> Self {
        self.projected_variance = compute;
        self
    }
}

impl Default for GenerateOptions {
    /// [`GenerateOptions::new`].
    fn default() -> Self {
        Self::new()
    }
}
