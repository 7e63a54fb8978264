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
    /// How many points estimate a 3D tile's projected variance (the normalisation of
    /// [`Tile::multiband_projected`](crate::Tile::multiband_projected)); 16384 by default.
    /// Each point is one projected and one plain evaluation, and at the default this estimate
    /// is most of the cost of generating a 3D tile of up to 64^3. Zero skips it: the tile's
    /// [`projected_variance`](crate::Tile::projected_variance) is then 0 and
    /// `multiband_projected` returns 0, as for tiles of other dimensions. Ignored unless
    /// `D = 3`.
    pub projected_variance_samples: usize,
}

impl GenerateOptions {
    /// The default options: the published construction.
    pub const fn new() -> Self {
        GenerateOptions {
            filter: AnalysisFilter::PUBLISHED,
            projected_variance_samples: crate::variance::PROJECTED_SAMPLES,
        }
    }

    /// These options with the analysis filter `filter`.
    pub const fn with_filter(mut self, filter: AnalysisFilter) -> Self {
        self.filter = filter;
        self
    }

    /// These options with `samples` points for the projected variance estimate.
    pub const fn with_projected_variance_samples(mut self, samples: usize) -> Self {
        self.projected_variance_samples = samples;
        self
    }
}

impl Default for GenerateOptions {
    /// [`GenerateOptions::new`].
    fn default() -> Self {
        Self::new()
    }
}
