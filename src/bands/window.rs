//! Which bands a footprint shows: the fade window and the bands with it.

use core::ops::Range;

use super::{Bands, MAX_ANISOTROPY};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::Error;
#[cfg(doc)]
use crate::Tile;

/// Where the last visible band fades out, in terms of `j = log2_width + first_band + b` (the
/// paper's culling variable): band `b` keeps none of its weight for `j >= end`, all of it for `j <=
/// start`, and a linear ramp in between (`start == end` is a hard cut, the integer culling that
/// makes bands pop).
///
/// At a given `j` the band's energy lies between `2^(j-1)` and `2^j` cycles per pixel: at
/// `j = -1` its upper edge is the Nyquist frequency of one sample per pixel, at `j = 0` its
/// lower edge is. The cost of a window depends only on `end`: bands with `j < end` are
/// evaluated.
///
/// # Examples
/// ```
/// use wavelet_noise::FadeWindow;
/// let w = FadeWindow::new(-0.5, 0.5)?;
/// assert_eq!(w.fade(0.0), 0.5);
/// assert_eq!(FadeWindow::PAPER.fade(-0.25), 0.25);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FadeWindow {
    start: f32,
    end: f32,
}

impl FadeWindow {
    /// The paper's rule, `fade = clamp(-j, 0, 1)`: what [`Bands`] are faded by (in
    /// [`Tile::multiband`] and [`Bands::fade`]).
    pub const PAPER: FadeWindow = FadeWindow {
        start: -1.0,
        end: 0.0,
    };

    /// The paper's window moved up by half a band, `-0.5..0.5`: a band is at half weight
    /// where its upper edge is the pixel's sampling frequency.
    pub const CENTRED: FadeWindow = FadeWindow {
        start: -0.5,
        end: 0.5,
    };

    /// `-1..1`, the default of [`FootprintBands`]: a band fades from whole, where its upper
    /// edge is the pixel's Nyquist frequency (`j = -1`), to nothing, where its lower edge is
    /// the pixel's sampling frequency (`j = 1`), at which a one-pixel box filter has its first
    /// zero. Against a box-filtered truth it has the lowest RMS error of the windows measured
    /// on the scene of `examples/scene.rs` that cost the same (the cost depends only on `end`:
    /// this one evaluates one band more than the paper's where a band is fading): 24% below
    /// the paper's window there, while ending later buys only 3% more for 15% more
    /// evaluations (docs/scene.md).
    ///
    /// It keeps up to half of a band that lies above the Nyquist frequency, which a box
    /// filter passes too; for animation, where such energy shimmers, [`PAPER`](Self::PAPER)
    /// is the conservative choice.
    pub const WIDE: FadeWindow = FadeWindow {
        start: -1.0,
        end: 1.0,
    };

    /// A window from `start` to `end`.
    ///
    /// # Errors
    /// [`Error::InvalidFadeWindow`] unless both are finite and `start <= end`.
    pub fn new(start: f32, end: f32) -> Result<Self, Error> {
        if start.is_finite() && end.is_finite() && start <= end {
            Ok(FadeWindow { start, end })
        } else {
            Err(Error::InvalidFadeWindow)
        }
    }

    /// Where the fade begins (weight 1 up to here).
    pub fn start(&self) -> f32 {
        self.start
    }

    /// Where the fade ends (weight 0 from here on).
    pub fn end(&self) -> f32 {
        self.end
    }

    /// The weight a band keeps at `j`: 0 for `j >= end`, else 1 for `j <= start`, linear
    /// between (so a hard cut keeps a band while `j < end`, as the paper's integer rule does).
    /// A NaN `j` keeps the whole band (a NaN `log2_width` culls nothing). Inside the ramp
    /// the weight is never 0: where `(end - j) / (end - start)` is below the smallest `f32`
    /// (ramps wider than about 2^100) it is that smallest positive value, so that "`j < end`"
    /// and "a non-zero weight" stay the same thing.
    #[inline]
    pub fn fade(&self, j: f64) -> f32 {
        self.fade_in(j)
    }

    /// [`fade`](Self::fade) computed in the precision of `j` (that of the point).
    #[inline]
    pub(crate) fn fade_in<F: Real>(&self, j: F) -> f32 {
        let (start, end) = (F::from_f32(self.start), F::from_f32(self.end));
        if j.is_nan() {
            1.0
        } else if j >= end {
            0.0
        } else if j <= start {
            1.0
        } else {
            ((end - j) / (end - start)).to_f32().max(f32::from_bits(1))
        }
    }
}

impl Default for FadeWindow {
    /// [`FadeWindow::WIDE`].
    fn default() -> Self {
        FadeWindow::WIDE
    }
}

/// A set of [`Bands`] with the [`FadeWindow`] that culls them by footprint: what the
/// footprint-driven entry points ([`Tile::multiband_footprint`], [`Tile::multiband`] and the
/// footprint [`Eval`](crate::Eval)) take.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, FadeWindow, FootprintBands};
/// let bands = FootprintBands::new(Bands::new(-2, [1.0; 8])?);
/// assert_eq!(bands.window(), FadeWindow::WIDE);
/// // At log2_width = 0 bands b with j = log2_width - 2 + b < 1 are visible: 0, 1 and 2.
/// assert_eq!(bands.visible(0.0), 0..3);
/// assert_eq!(bands.visible(f32::NEG_INFINITY), 0..8);
/// assert_eq!(bands.visible(9.0), 0..0);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintBands<const K: usize> {
    bands: Bands<K>,
    window: FadeWindow,
    max_anisotropy: u32,
}

impl<const K: usize> FootprintBands<K> {
    /// `bands` with the default window, [`FadeWindow::WIDE`].
    pub fn new(bands: Bands<K>) -> Self {
        Self::with_window(bands, FadeWindow::default())
    }

    /// `bands` with `window`; [`FadeWindow::PAPER`] fades as the [`Bands`] alone do.
    pub fn with_window(bands: Bands<K>, window: FadeWindow) -> Self {
        FootprintBands {
            bands,
            window,
            max_anisotropy: 1,
        }
    }

    /// These bands with up to `probes` lookups per anisotropic footprint (1, the default, is one
    /// isotropic lookup culled by the footprint's longer axis, bit for bit
    /// [`multiband`](crate::Tile::multiband) at [`Footprint::log2_width`]; 0 acts as 1; values
    /// above [`MAX_ANISOTROPY`] are capped).
    ///
    /// With more than one allowed, a [`Footprint::Differentials`] whose longer semi-axis is more
    /// than twice its shorter one is filtered band by band, by lookups along the longer axis of
    /// its ellipse: every band is culled across the pixel at 1.875 times the shorter axis (with
    /// the window's fade); a band that this leaves is looked up at `n = min(probes,
    /// ceil(longer / spacing))` points spread evenly over the pixel's extent along the longer
    /// axis, `spacing` being a quarter of the band's wavelength `2^-(first_band + b)` but no
    /// less than the width across, averaged with equal weights (the box filter of the pixel
    /// along that axis) and faded at `max(1.875 · shorter, longer / n)`. A band whose quarter
    /// wavelength covers the longer axis takes one lookup at the centre (faded as the isotropic
    /// lookup fades it); finer bands take more, up to `probes`, and the finest, capped, fade
    /// out as their spacing approaches their wavelength: the detail across a grazing pixel that
    /// one lookup blurs away is kept without aliasing along it, and the coarse bands cost one
    /// lookup each. A near-isotropic pixel, a width and a zero or non-finite footprint cost one
    /// (isotropic) lookup, and so does a pixel whose every band would get at most one.
    /// [`lookups`](Self::lookups) says how many lookups each band gets. The rule (width across,
    /// spacing, weights) is the one that measures best for its cost on the scene of
    /// `examples/scene.rs`, on two spectra (docs/scene.md).
    ///
    /// The entry points that honour it: [`Tile::multiband_footprint`] (on a 4D tile the probes
    /// follow the footprint in all four coordinates, so differentials with zero time
    /// components probe at the point's time), the footprint [`Eval`](crate::Eval)s (plain
    /// and on a surface, where the probes run along the footprint in the surface's plane) and
    /// [`Tile::curl_footprint`].
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let isotropic = FootprintBands::new(Bands::new(-2, [1.0, 0.7, 0.5, 0.35])?);
    /// let anisotropic = isotropic.with_max_anisotropy(16);
    /// // A grazing pixel: 1/64 unit across, 1 unit deep.
    /// let grazing = Footprint::Differentials { dx: [0.015625f32, 0.0], dy: [0.0, 1.0] };
    /// // One lookup shows the three bands coarser than the pixel is long; the probes keep the
    /// // fourth, and take more lookups for the finer bands.
    /// assert_eq!(isotropic.lookups(&grazing), [1, 1, 1, 0]);
    /// assert_eq!(anisotropic.lookups(&grazing), [1, 2, 4, 8]);
    /// let (one, many) = (tile.multiband_footprint([3.5f32, 1.25], &grazing, &isotropic),
    ///                    tile.multiband_footprint([3.5f32, 1.25], &grazing, &anisotropic));
    /// assert!(one != many);
    /// // A square pixel costs one lookup either way, with the same bits.
    /// let square = Footprint::Differentials { dx: [0.1f32, 0.0], dy: [0.0, 0.1] };
    /// assert_eq!(anisotropic.lookups(&square), isotropic.lookups(&square));
    /// assert_eq!(tile.multiband_footprint([3.5f32, 1.25], &square, &anisotropic),
    ///            tile.multiband_footprint([3.5f32, 1.25], &square, &isotropic));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub const fn with_max_anisotropy(mut self, probes: u32) -> Self {
        self.max_anisotropy = if probes < 1 {
            1
        } else if probes > MAX_ANISOTROPY {
            MAX_ANISOTROPY
        } else {
            probes
        };
        self
    }

    /// The most probes an anisotropic footprint gets (1 to
    /// [`MAX_ANISOTROPY`]; 1 by default).
    pub fn max_anisotropy(&self) -> u32 {
        self.max_anisotropy
    }

    /// How the footprint entry points evaluate `footprint`, band by band: `lookups[b]` is the
    /// number of points band `b` is evaluated at, 0 for a band the footprint culls (or whose
    /// weight is zero). The cost of a lookup is the sum, in band evaluations. One lookup is a
    /// 1 for each band [`visible`](Self::visible) at [`Footprint::log2_width`] (a prefix of
    /// ones); anisotropic probes give the coarse bands one lookup and the finer ones more.
    pub fn lookups<const D: usize>(&self, footprint: &Footprint<D>) -> [u32; K] {
        let mut lookups = [0u32; K];
        match Probes::<D, f64>::of(footprint, self) {
            Some(probes) => {
                for (count, range) in probes.groups() {
                    let group = self.only(range);
                    for band in group.shown::<f64>(probes.log2_width(count)) {
                        if let Some(l) = lookups.get_mut(band.index) {
                            *l = count;
                        }
                    }
                }
            }
            None => {
                for band in self.shown::<f64>(footprint.log2_width()) {
                    if let Some(l) = lookups.get_mut(band.index) {
                        *l = 1;
                    }
                }
            }
        }
        lookups
    }

    /// These bands with the weights outside `range` zero: what one group of probes evaluates.
    #[inline]
    pub(crate) fn only(&self, range: Range<usize>) -> Self {
        FootprintBands {
            bands: self.bands.only(range),
            ..*self
        }
    }

    /// The bands.
    pub fn bands(&self) -> &Bands<K> {
        &self.bands
    }

    /// The fade window.
    pub fn window(&self) -> FadeWindow {
        self.window
    }

    /// How much of band `b` a pixel of footprint `2^log2_width` keeps: the window's fade at
    /// `j = log2_width + first_band + b`.
    #[inline]
    pub fn fade(&self, b: usize, log2_width: f32) -> f32 {
        self.fade_in::<f64>(b, log2_width)
    }

    /// [`fade`](Self::fade) computed in `F` (the precision of the point).
    #[inline]
    pub(crate) fn fade_in<F: Real>(&self, b: usize, log2_width: f32) -> f32 {
        let j = F::from_f32(log2_width) + F::from_small(self.bands.first_band()) + F::from_usize(b);
        self.window.fade_in(j)
    }

    /// The bands a pixel of footprint `2^log2_width` can show, `0..k`: exactly those with a
    /// non-zero [`fade`](Self::fade) (`j < end`). Lower bands are never culled, so the visible set
    /// is always a prefix. A NaN `log2_width` shows every band.
    ///
    /// This range is what the footprint-driven evaluations iterate over, so their cost is its
    /// length times the cost of one band.
    #[inline]
    pub fn visible(&self, log2_width: f32) -> Range<usize> {
        self.visible_in::<f64>(log2_width)
    }

    /// [`visible`](Self::visible) computed in `F` (the precision of the point), the prefix of
    /// the bands [`fade_in`](Self::fade_in) keeps.
    #[inline]
    pub(crate) fn visible_in<F: Real>(&self, log2_width: f32) -> Range<usize> {
        if log2_width.is_nan() {
            return 0..K;
        }
        // Band b shows while its j = (log2_width + first_band) + b, computed as `fade` computes it,
        // is below `end`. j grows with b (rounding is monotone), so the bands that show are a
        // prefix; `b < end - log2_width - first_band` finds its length up to the rounding of the
        // two sums (log2_width + first_band is inexact for a log2_width far below one ulp of
        // first_band), which the loops settle with `fade`'s own j.
        let base = F::from_f32(log2_width) + F::from_small(self.bands.first_band());
        let end = F::from_f32(self.window.end);
        let shows = |b: usize| (base + F::from_usize(b)) < end;
        let limit = end - base;
        let mut count = if limit <= F::ZERO {
            0
        } else if limit >= F::from_usize(K) {
            K
        } else {
            limit.ceil().to_usize()
        };
        while count > 0 && !shows(count - 1) {
            count -= 1;
        }
        while count < K && shows(count) {
            count = count.saturating_add(1);
        }
        0..count
    }
}

/// One band that a footprint shows: which it is and how much of it is kept.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Band {
    /// The band's index `b` in its set.
    pub(crate) index: usize,
    /// Its frequency exponent `first_band + b + 1`.
    pub(crate) exponent: i32,
    /// Its unit weight times its fade; never zero.
    pub(crate) weight: f32,
    /// Its fade alone.
    pub(crate) fade: f32,
}

impl<const K: usize> FootprintBands<K> {
    /// The bands a footprint `2^log2_width` shows, in band order, with their faded weights: every
    /// band of [`visible`](Self::visible) whose weight times fade is not zero. This is the one band
    /// loop: the per-point sums, the fills, curl and the retained standard deviation all walk it.
    #[inline]
    pub(crate) fn shown<F: Real>(&self, log2_width: f32) -> impl Iterator<Item = Band> + '_ {
        let weights = self.bands.unit_weights();
        self.visible_in::<F>(log2_width).filter_map(move |b| {
            // `visible` never passes K; `get` says so without a panic path. A zero weight (a
            // band outside a group of probes) needs no fade.
            let unit = *weights.get(b)?;
            if unit == 0.0 {
                return None;
            }
            let fade = self.fade_in::<F>(b, log2_width);
            let weight = unit * fade;
            (weight != 0.0).then(|| Band {
                index: b,
                exponent: self.bands.exponent(b),
                weight,
                fade,
            })
        })
    }
}
