//! Multiband noise: Cook & DeRose 2005, section 3.4 (`WMultibandNoise`), with a continuous
//! fade instead of integer band culling and with per-band decorrelating offsets.
//!
//! Everything that sums bands goes through [`FootprintBands::shown`] (which bands a footprint
//! `2^log2_width` shows, and their faded weights) and the band geometry here ([`band_point`], the
//! offsets and rotations); [`band_sum`] is the scalar sum on top of them, in band order.

use core::ops::Range;

use crate::coord::{exact_reciprocal, reduce, reduce_lane, reduce_scaled};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::Error;
#[cfg(doc)]
use crate::Tile;

/// The smallest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
pub const MIN_BAND: i32 = -1000;
/// The largest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
///
/// The limits keep `N * 2^-exponent` a normal `f64`, which is what makes the coordinate
/// reduction of every band exact.
pub const MAX_BAND: i32 = 1000;

/// The largest number of probes [`FootprintBands::with_max_anisotropy`] allows: a footprint
/// 128 times longer than wide (a plane seen within a fraction of a degree of grazing) still
/// gets probes as wide as twice its shorter axis.
pub const MAX_ANISOTROPY: u32 = 64;

/// A set of `K` noise bands: band `b` is the tile evaluated at `p * 2^(first_band + b + 1)`,
/// weighted by `w_b`.
///
/// The weights are stored normalised to unit Euclidean length (computed in `f64` after
/// dividing by the largest magnitude, so weights from `1e-20` to `1e20` neither under- nor
/// overflow); the output of [`Tile::multiband`](crate::Tile::multiband) is then divided by the
/// tile's single-band standard deviation, which gives variance 1 when nothing is culled.
///
/// # Examples
/// ```
/// use wavelet_noise::Bands;
/// // Four octaves with a 1/f spectrum, the lowest at frequency 2^-2 of the tile lattice.
/// let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125])?;
/// assert_eq!(bands.len(), 4);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bands<const K: usize> {
    first_band: i32,
    unit_weights: [f32; K],
    decorrelation: Decorrelation,
}

/// How the bands of a [`Bands`] are kept off each other's lattice.
///
/// Every band is the same tile at another scale, so without decorrelation the lattice points
/// of a coarse band are lattice points of every finer band, and their grid-aligned patterns
/// (a band's variance is about twice as large at lattice points as between them) add up in
/// step.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Decorrelation, Tile};
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3)?;
/// let offsets = Bands::new(-3, [1.0, 0.5, 0.25])?;
/// let rotated = offsets.with_decorrelation(Decorrelation::Rotations);
/// let (a, b) = (tile.multiband([2.5f32, 7.0], &offsets, f32::NEG_INFINITY),
///               tile.multiband([2.5f32, 7.0], &rotated, f32::NEG_INFINITY));
/// assert!(a.is_finite() && b.is_finite() && a != b);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Decorrelation {
    /// A fixed offset per band exponent (the default): the bands' lattices are shifted
    /// against each other but stay parallel.
    #[default]
    Offsets,
    /// The offset and, for `D = 2` and `D = 3`, a fixed rotation per band exponent, so no two
    /// bands share lattice directions either; the variance pattern of a band no longer lines
    /// up with the coordinate grid. The rotations are rational (entries `k / m`, `m` at most
    /// 61) and each band's point is reduced modulo `m * N` before it is rotated, so the
    /// reduction stays exact and the noise stays continuous everywhere. One and four
    /// dimensional tiles use the offsets alone. Costs a 3x3 (2x2) product per band and
    /// rotates the normal of projected noise with the band.
    Rotations,
}

impl<const K: usize> Bands<K> {
    /// Bands `first_band .. first_band + K` with weights `weights`.
    ///
    /// All-zero weights are accepted and give noise that is zero everywhere.
    ///
    /// # Errors
    /// [`Error::NonFiniteWeight`] for a NaN or infinite weight; [`Error::BandOutOfRange`] if a
    /// band's exponent `first_band + b + 1` leaves [`MIN_BAND`]`..=`[`MAX_BAND`].
    pub fn new(first_band: i32, weights: [f32; K]) -> Result<Self, Error> {
        if let Some(index) = weights.iter().position(|w| !w.is_finite()) {
            return Err(Error::NonFiniteWeight { index });
        }
        let lowest = i64::from(first_band) + 1;
        let highest = lowest + K as i64 - 1;
        if K > 0 && (lowest < i64::from(MIN_BAND) || highest > i64::from(MAX_BAND)) {
            return Err(Error::BandOutOfRange {
                first_band,
                count: K,
            });
        }
        let largest = weights
            .iter()
            .fold(0.0f64, |m, w| m.max(f64::from(w.abs())));
        let mut unit_weights = [0.0f32; K];
        if largest > 0.0 {
            let sum_sq: f64 = weights
                .iter()
                .map(|&w| {
                    let s = f64::from(w) / largest;
                    s * s
                })
                .sum();
            let norm = libm::sqrt(sum_sq);
            for (u, &w) in unit_weights.iter_mut().zip(&weights) {
                *u = (f64::from(w) / largest / norm) as f32;
            }
        }
        Ok(Bands {
            first_band,
            unit_weights,
            decorrelation: Decorrelation::Offsets,
        })
    }

    /// These bands with decorrelation `decorrelation` (the default is
    /// [`Decorrelation::Offsets`]).
    pub const fn with_decorrelation(mut self, decorrelation: Decorrelation) -> Self {
        self.decorrelation = decorrelation;
        self
    }

    /// How the bands are decorrelated.
    pub fn decorrelation(&self) -> Decorrelation {
        self.decorrelation
    }

    /// The index of the first band (the paper's `firstBand`).
    pub fn first_band(&self) -> i32 {
        self.first_band
    }

    /// The number of bands, `K`.
    pub fn len(&self) -> usize {
        K
    }

    /// `true` for `K == 0`.
    pub fn is_empty(&self) -> bool {
        K == 0
    }

    /// The weights scaled to unit Euclidean length (all zero if every weight was zero).
    pub fn unit_weights(&self) -> &[f32; K] {
        &self.unit_weights
    }

    /// Band `b`'s frequency exponent `first_band + b + 1`: it is evaluated at
    /// `p * 2^exponent(b)`.
    ///
    /// For `b < len()` it lies in [`MIN_BAND`]`..=`[`MAX_BAND`]. Past the last band (which no
    /// evaluation asks for, but a caller may: `first_band` of an empty set is unchecked) the
    /// sum saturates at `i32::MIN` or `i32::MAX` instead of overflowing.
    #[inline]
    pub fn exponent(&self, b: usize) -> i32 {
        let b = i64::try_from(b).unwrap_or(i64::MAX);
        let e = i64::from(self.first_band)
            .saturating_add(b)
            .saturating_add(1);
        e.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }

    /// How much of band `b` a pixel of footprint `2^log2_width` keeps: [`FadeWindow::PAPER`] at
    /// `j = log2_width + first_band + b`, `clamp(-j, 0, 1)`. Equal to the paper's culling rule at
    /// integer `log2_width` and continuous in between, so a band fades out instead of popping.
    /// `log2_width = -inf` keeps every band, `log2_width = +inf` none; a NaN `log2_width` is treated as `-inf` (nothing
    /// culled), the footprint of an unfiltered lookup.
    #[inline]
    pub fn fade(&self, b: usize, log2_width: f32) -> f32 {
        FootprintBands::with_window(*self, FadeWindow::PAPER).fade(b, log2_width)
    }
}

/// A set of bands with the window that fades them: [`Bands`] (the paper's window) or
/// [`FootprintBands`] (its own). The multiband entry points take either.
pub trait BandSet<const K: usize>: sealed::Sealed {
    /// The bands with their window.
    fn footprint_bands(&self) -> FootprintBands<K>;
}

mod sealed {
    pub trait Sealed {}
    impl<const K: usize> Sealed for super::Bands<K> {}
    impl<const K: usize> Sealed for super::FootprintBands<K> {}
}

impl<const K: usize> BandSet<K> for Bands<K> {
    #[inline]
    fn footprint_bands(&self) -> FootprintBands<K> {
        FootprintBands::with_window(*self, FadeWindow::PAPER)
    }
}

impl<const K: usize> BandSet<K> for FootprintBands<K> {
    #[inline]
    fn footprint_bands(&self) -> FootprintBands<K> {
        *self
    }
}

/// Where the last visible band fades out, in terms of `j = log2_width + first_band + b` (the paper's
/// culling variable): band `b` keeps none of its weight for `j >= end`, all of it for
/// `j <= start`, and a linear ramp in between (`start == end` is a hard cut, the integer
/// culling that makes bands pop).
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

    /// These bands with up to `probes` lookups per anisotropic footprint (1, the default, is
    /// one isotropic lookup culled by the footprint's longer axis, bit for bit
    /// [`multiband`](crate::Tile::multiband) at [`Footprint::log2_width`]; 0 acts as 1; values above
    /// [`MAX_ANISOTROPY`] are capped).
    ///
    /// With more than one allowed, a [`Footprint::Differentials`] whose longer semi-axis is
    /// more than twice its shorter one is evaluated by
    /// `min(probes, ceil(longer / (2 · shorter)))` lookups spread evenly along the longer axis
    /// of its ellipse over the pixel's extent, averaged with equal weights (the box filter of
    /// the pixel along that axis), each culled by `max(2 · shorter, longer / count)`: the
    /// detail across a grazing pixel that one lookup blurs away is kept without aliasing along
    /// it. A near-isotropic pixel, a width and a zero or non-finite footprint cost one
    /// (isotropic) lookup, and so does a pixel whose probes would show no band. Each probe evaluates
    /// only the bands its own width shows; [`lookups`](Self::lookups) says how many probes a
    /// footprint gets. The rule (probe width, spacing, weights) is the one that measures best on
    /// the scene of `examples/scene.rs` (docs/scene.md).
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
    /// assert_eq!(isotropic.lookups(&grazing), (1, 0.0));
    /// assert_eq!(anisotropic.lookups(&grazing), (16, -4.0));
    /// let (one, many) = (tile.multiband_footprint([3.5f32, 1.25], &grazing, &isotropic),
    ///                    tile.multiband_footprint([3.5f32, 1.25], &grazing, &anisotropic));
    /// assert!(one != many);
    /// // A square pixel costs one lookup either way, with the same bits.
    /// let square = Footprint::Differentials { dx: [0.1f32, 0.0], dy: [0.0, 0.1] };
    /// assert_eq!(anisotropic.lookups(&square).0, 1);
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

    /// How the footprint entry points evaluate `footprint`: `(probes, log2_width)`, the number of
    /// lookups and the culling variable of each. Their cost is `probes` times the length of
    /// [`visible`](Self::visible)`(log2_width)` band evaluations. One probe is the isotropic lookup,
    /// `log2_width = footprint.log2_width()`.
    pub fn lookups<const D: usize>(&self, footprint: &Footprint<D>) -> (u32, f32) {
        match Probes::<D, f64>::of(footprint, self) {
            Some(probes) => (probes.count, probes.log2_width),
            None => (1, footprint.log2_width()),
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

    /// The bands a pixel of footprint `2^log2_width` can show, `0..k`: exactly those with a non-zero
    /// [`fade`](Self::fade) (`j < end`). Lower bands are never culled, so the visible set is
    /// always a prefix. A NaN `log2_width` shows every band.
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
        // Band b shows while its j = (log2_width + first_band) + b, computed as `fade` computes it, is
        // below `end`. j grows with b (rounding is monotone), so the bands that show are a
        // prefix; `b < end - log2_width - first_band` finds its length up to the rounding of the two
        // sums (log2_width + first_band is inexact for a log2_width far below one ulp of first_band), which the
        // loops settle with `fade`'s own j.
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
            count += 1;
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
    /// The bands a footprint `2^log2_width` shows, in band order, with their faded weights: every band
    /// of [`visible`](Self::visible) whose weight times fade is not zero. This is the one band
    /// loop: the per-point sums, the fills, curl and the retained standard deviation all walk
    /// it.
    #[inline]
    pub(crate) fn shown<F: Real>(&self, log2_width: f32) -> impl Iterator<Item = Band> + '_ {
        let weights = self.bands.unit_weights();
        self.visible_in::<F>(log2_width).filter_map(move |b| {
            let fade = self.fade_in::<F>(b, log2_width);
            // `visible` never passes K; `get` says so without a panic path.
            let weight = weights.get(b)? * fade;
            (weight != 0.0).then(|| Band {
                index: b,
                exponent: self.bands.exponent(b),
                weight,
                fade,
            })
        })
    }
}

/// A shown band at a point: the reduced point at which it is evaluated, and its rotation
/// (with [`Decorrelation::Rotations`] in 2D and 3D).
pub(crate) struct BandAt<const D: usize, F> {
    pub(crate) point: [F; D],
    pub(crate) rotation: Option<BandRotation>,
}

/// `Σ weight_b · value(band b at p)` over the bands `bands` shows at `log2_width`, in band order, in
/// the point's precision `F`: the sum of every scalar multiband evaluation.
#[inline]
pub(crate) fn band_sum<const N: usize, const D: usize, const K: usize, F: Real>(
    p: [F; D],
    log2_width: f32,
    bands: &FootprintBands<K>,
    mut value: impl FnMut(&BandAt<D, F>) -> f32,
) -> F {
    let decorrelation = bands.bands().decorrelation();
    if let Some(shown) = ShownPoints::<D, K, F>::of::<N>(p, log2_width, bands) {
        let mut sum = F::ZERO;
        for (l, &weight) in shown.weights.iter().enumerate().take(shown.count) {
            let at = BandAt {
                point: shown.point(l),
                rotation: None,
            };
            sum += F::from_f32(weight) * F::from_f32(value(&at));
        }
        return sum;
    }
    let mut sum = F::ZERO;
    for band in bands.shown::<F>(log2_width) {
        let at = band_at::<N, D, F>(p, band, decorrelation);
        sum += F::from_f32(band.weight) * F::from_f32(value(&at));
    }
    sum
}

/// The bands a footprint shows at a point, with [`Decorrelation::Offsets`]: the first `count`
/// lanes hold each shown band's weight and point, in band order.
pub(crate) struct ShownPoints<const D: usize, const K: usize, F> {
    pub(crate) count: usize,
    pub(crate) weights: [f32; K],
    /// `points[axis][l]`: the band point of lane `l`.
    pub(crate) points: [[F; K]; D],
}

impl<const D: usize, const K: usize, F: Real> ShownPoints<D, K, F> {
    /// The shown bands of `bands` at `log2_width` and their points at `p` (what [`band_at`] gives
    /// each), or `None` for [`Decorrelation::Rotations`] or a point beyond the range of the
    /// lanes (see [`band_points`]), which the band loop takes one band at a time.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(
        p: [F; D],
        log2_width: f32,
        bands: &FootprintBands<K>,
    ) -> Option<Self> {
        if bands.bands().decorrelation() != Decorrelation::Offsets {
            return None;
        }
        let mut exponents = [0i32; K];
        let mut weights = [0.0f32; K];
        let mut count = 0;
        for (band, (e, w)) in bands
            .shown::<F>(log2_width)
            .zip(exponents.iter_mut().zip(&mut weights))
        {
            (*e, *w) = (band.exponent, band.weight);
            count += 1;
        }
        let points = band_points::<N, D, K, F>(p, &exponents, count)?;
        Some(ShownPoints {
            count,
            weights,
            points,
        })
    }

    /// The point of lane `l`.
    #[inline(always)]
    pub(crate) fn point(&self, l: usize) -> [F; D] {
        core::array::from_fn(|axis| self.points[axis][l])
    }
}

/// [`band_coordinate`] of every axis of `p` for the bands with the first `count` frequency
/// exponents of `exponents`, with the same bits, computed band-wise as lanes: per axis and band
/// `l`, `points[axis][l]`. `None` where a lane cannot vouch for its bits (see [`band_lane`]: a
/// point beyond `2^40` tiles, a remainder that needs `reduce`'s fix-ups), and the scalar
/// reduction takes over.
///
/// Band coordinates are what random points make expensive: each band's reduction takes a
/// different branch of `reduce` at random, and the bands of a point are independent, so
/// here they are reduced side by side without a branch on the point.
#[inline(always)]
fn band_points<const N: usize, const D: usize, const K: usize, F: Real>(
    p: [F; D],
    exponents: &[i32; K],
    count: usize,
) -> Option<[[F; K]; D]> {
    let mut points = [[F::ZERO; K]; D];
    let mut near = true;
    for (axis, (&x, points)) in p.iter().zip(&mut points).enumerate() {
        // The lanes of shown bands only: culled bands cost nothing.
        for (&e, point) in exponents.iter().zip(points.iter_mut()).take(count) {
            let (w, w_near) = band_lane::<N, F>(x, e, axis);
            near &= w_near;
            *point = w;
        }
    }
    near.then_some(points)
}

/// `band` at the (finite) point `p`: the reduced point at which it is evaluated,
/// `p · 2^exponent`, reduced, plus the band's offset, reduced again. The sum rounds at most once, at the ulp of `2N` (below
/// 1e-12 for every supported N), far under what the `f32` weights resolve.
///
/// With a band rotation `A / m` the scaled point is reduced modulo `m N` (exactly), rotated
/// and reduced modulo `N`: the rotation maps `(m N)Z^D` into `N Z^D`, so this is the rotated
/// point modulo `N`, without seams.
#[inline(always)]
pub(crate) fn band_at<const N: usize, const D: usize, F: Real>(
    p: [F; D],
    band: Band,
    decorrelation: Decorrelation,
) -> BandAt<D, F> {
    let rotation = band_rotation(decorrelation, band.exponent, D);
    let point = match &rotation {
        Some(rotation) => rotated_band_point::<N, D, F>(p, band.exponent, rotation),
        None => {
            // A loop rather than `array::from_fn`, whose closure the compiler leaves out of
            // line (a call per axis and band).
            let mut point = [F::ZERO; D];
            for (axis, (r, &x)) in point.iter_mut().zip(&p).enumerate() {
                *r = band_coordinate::<N, F>(x, band.exponent, axis);
            }
            point
        }
    };
    BandAt { point, rotation }
}

/// The point of a rotated band (see [`band_at`]).
#[inline]
pub(crate) fn rotated_band_point<const N: usize, const D: usize, F: Real>(
    p: [F; D],
    exponent: i32,
    rotation: &BandRotation,
) -> [F; D] {
    let n = F::from_usize(N);
    let period = rotation.denominator::<F>() * n;
    let scaled = p.map(|x| reduce_scaled(x, exponent, period));
    let mut r = rotation.rotate(scaled).map(|x| reduce(x, n));
    for (axis, x) in r.iter_mut().enumerate() {
        *x = reduce(*x + band_offset::<F>(exponent, axis, N), n);
    }
    r
}

/// The normal of a projected band: `normal` turned by the band's rotation, if any.
#[inline]
pub(crate) fn band_normal<F: Real>(normal: [f32; 3], rotation: Option<&BandRotation>) -> [f32; 3] {
    match rotation {
        Some(rotation) => rotation.rotate(normal.map(F::from_f32)).map(F::to_f32),
        None => normal,
    }
}

/// One coordinate of a band point without a rotation (see [`band_at`]): each axis is reduced on its own,
/// which is what lets a batched fill share the work of an axis between the points that have
/// the same coordinate.
#[inline(always)]
pub(crate) fn band_coordinate<const N: usize, F: Real>(x: F, exponent: i32, axis: usize) -> F {
    match band_lane::<N, F>(x, exponent, axis) {
        (w, true) => w,
        _ => {
            let n = F::from_usize(N);
            let x = reduce_scaled(x, exponent, n);
            reduce(x + band_offset::<F>(exponent, axis, N), n)
        }
    }
}

/// [`band_coordinate`] without a branch on `x` (see [`reduce_lane`]), and whether it has its
/// bits: `false` beyond `2^40` tiles, where the quotients leave the range of the lanes, and
/// where a remainder needs one of `reduce`'s fix-ups (see [`reduce_lane`]; with the exact
/// quotients of a power-of-two `N`, only a negative coordinate within an ulp of the period of
/// zero).
///
/// For `exponent >= 0`, as in `reduce_scaled`, `x` is reduced modulo `N 2^-exponent` first, so
/// that the scaling cannot overflow.
///
/// An `f32` band exponent beyond [`Real::LANE_EXPONENTS`] is not a lane's (the scalar
/// reduction scales it in steps).
#[inline(always)]
fn band_lane<const N: usize, F: Real>(x: F, exponent: i32, axis: usize) -> (F, bool) {
    let n = F::from_usize(N);
    let (lowest, highest) = F::LANE_EXPONENTS;
    if exponent < lowest || exponent > highest {
        return (F::ZERO, false);
    }
    // A branch on the band, not the point: the same way for every point in a band loop.
    let (base, first_near) = if exponent >= 0 {
        reduce_lane(
            x,
            n * F::pow2(-exponent),
            exact_reciprocal::<N, F>(exponent),
        )
    } else {
        (x, true)
    };
    let (r, r_near) = reduce_lane(base * F::pow2(exponent), n, exact_reciprocal::<N, F>(0));
    // reduce(r + offset, N) for r + offset in [0, 2N): its quotient is in [1, 2) or rounds up
    // to 2, and either way it leaves the exact r + offset - N.
    let z = r + band_offset::<F>(exponent, axis, N);
    let w = if z < n { z } else { z - n };
    let near = first_near & r_near & (w < n);
    (w, near)
}

/// The decorrelating offset of the band with frequency exponent `exponent` along `axis`, in
/// `[0, n)` in steps of 1/256 (exact in `f32` too: `256 n` is below `2^24`).
///
/// The offsets move each band off the lattice of the others (the paper's remedy for bands that
/// share the tile's grid); they depend only on the exponent, so a band looks the same in every
/// `Bands` that contains it.
#[inline(always)]
pub(crate) fn band_offset<F: Real>(exponent: i32, axis: usize, n: usize) -> F {
    let mut z = (exponent as u32 as u64) << 8 | axis as u64;
    // splitmix64 finaliser
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    let steps = (n as u64) * 256;
    // Below 2^24, so the signed conversion (one instruction) is exact.
    F::from_small((z % steps) as i32) / F::from_usize(256)
}

/// A rotation with rational entries, `matrix / denominator` (orthogonal: `AᵀA = m² I`).
///
/// A rational rotation maps the lattice `(m N)Z^D` into `N Z^D`, so a point reduced modulo
/// `m N` and then rotated lands on the same point modulo `N` as the unreduced point would:
/// the reduction stays exact and the rotated noise has no seams.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BandRotation {
    matrix: [[i32; 3]; 3],
    denominator: i32,
}

/// Plane rotations `(cos, sin) = (a, b) / c` from Pythagorean triples, by exponent mod 8.
/// Their angles (36.9°, 67.4°, 16.3°, 46.4°, 77.3°, 28.1°, 58.1°, 10.4°) differ by at least
/// 26° modulo the square's 90° symmetry from one exponent to the next.
const PLANE_ROTATIONS: [(i32, i32, i32); 8] = [
    (4, 3, 5),
    (5, 12, 13),
    (24, 7, 25),
    (20, 21, 29),
    (9, 40, 41),
    (15, 8, 17),
    (28, 45, 53),
    (60, 11, 61),
];

/// Space rotations from integer quaternions `(w, x, y, z)`, by exponent mod 8 (the matrix is
/// `A / (w² + x² + y² + z²)`). Chosen (offline, by a search over quaternions with norm at
/// most 60) so that each is at least 49° from every symmetry of the cube and no axis maps
/// within 0.85 of an axis, and so that the relative rotation of neighbouring exponents is at
/// least 34° from the cube's symmetries.
const SPACE_ROTATIONS: [[i32; 4]; 8] = [
    [0, 1, 1, 3],
    [1, -2, -4, -1],
    [5, -1, 2, -2],
    [5, 3, 4, 0],
    [3, 6, 2, 0],
    [6, 1, -3, -2],
    [1, -3, -6, 2],
    [6, 3, -2, 0],
];

/// The rotation of the band with frequency exponent `exponent` in `d` dimensions, if
/// [`Decorrelation::Rotations`] rotates it.
#[inline]
pub(crate) fn band_rotation(
    decorrelation: Decorrelation,
    exponent: i32,
    d: usize,
) -> Option<BandRotation> {
    if decorrelation != Decorrelation::Rotations {
        return None;
    }
    let index = exponent.rem_euclid(8) as usize;
    match d {
        2 => {
            let (a, b, c) = PLANE_ROTATIONS[index];
            Some(BandRotation {
                matrix: [[a, -b, 0], [b, a, 0], [0, 0, c]],
                denominator: c,
            })
        }
        3 => {
            let [w, x, y, z] = SPACE_ROTATIONS[index];
            Some(BandRotation {
                matrix: [
                    [
                        w * w + x * x - y * y - z * z,
                        2 * (x * y - w * z),
                        2 * (x * z + w * y),
                    ],
                    [
                        2 * (x * y + w * z),
                        w * w - x * x + y * y - z * z,
                        2 * (y * z - w * x),
                    ],
                    [
                        2 * (x * z - w * y),
                        2 * (y * z + w * x),
                        w * w - x * x - y * y + z * z,
                    ],
                ],
                denominator: w * w + x * x + y * y + z * z,
            })
        }
        _ => None,
    }
}

impl BandRotation {
    /// The period, `m`, of the rotation's lattice in units of `N`: reduce points modulo `m N`
    /// before [`rotate`](Self::rotate).
    #[inline]
    pub(crate) fn denominator<F: Real>(&self) -> F {
        F::from_small(self.denominator)
    }

    /// `A x / m` for the first `D <= 3` axes, summed in axis order.
    #[inline]
    pub(crate) fn rotate<const D: usize, F: Real>(&self, x: [F; D]) -> [F; D] {
        let m = self.denominator::<F>();
        let mut y = [F::ZERO; D];
        for (row, out) in self.matrix.iter().zip(y.iter_mut()) {
            let mut sum = F::ZERO;
            for (&a, &v) in row.iter().zip(&x) {
                sum += F::from_small(a) * v;
            }
            *out = sum / m;
        }
        y
    }

    /// The inverse rotation, `Aᵀ x / m` (the transpose, as the rotation is orthogonal), summed
    /// in axis order: turns a gradient taken in band coordinates back to the input's axes.
    #[inline]
    pub(crate) fn rotate_back<F: Real>(&self, x: [F; 3]) -> [F; 3] {
        let m = self.denominator::<F>();
        core::array::from_fn(|column| {
            let mut sum = F::ZERO;
            for (row, &v) in self.matrix.iter().zip(&x) {
                sum += F::from_small(row[column]) * v;
            }
            sum / m
        })
    }
}
