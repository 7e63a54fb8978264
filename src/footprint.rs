//! Footprint-driven evaluation: Cook & DeRose 2005, section 3.4 (a renderer knows how large each
//! pixel is on the surface, so it evaluates only the bands the pixel can show), with the
//! footprint taken from ray differentials (Igehy 1999) and a configurable fade window.
//!
//! The kernel derives `s = log2(footprint)` once per point, walks only the range of bands that
//! `s` leaves visible (its cost is the number of visible bands, not the number of bands), fades
//! the last one and uses projected evaluation when the caller knows the surface's normal.

use core::ops::Range;

use crate::bands::Bands;
use crate::coord::Coord;
use crate::projected::{projected_value, unit_normal};
use crate::sample::Stencil;
use crate::tile::band_normal;
use crate::tile::Tile;
use crate::Error;

/// How large a pixel is where it meets the noise, in units of the noise's input `p`.
///
/// [`log2_width`](Self::log2_width) turns it into the `s` of [`Bands::fade`]. For
/// differentials that is the footprint's longer axis: one sample per pixel must not alias in
/// any direction, and the direction in which the pixel is longest has the lowest Nyquist
/// frequency; the price is blur along the shorter axis, which only more samples
/// (anisotropic filtering) would avoid.
///
/// # Examples
/// ```
/// use wavelet_noise::Footprint;
/// // A pixel that covers 1/8 unit.
/// assert_eq!(Footprint::<2>::Width(0.125).log2_width(), -3.0);
/// // Seen at a grazing angle: 4 units deep, 1/4 unit wide. The longer axis decides.
/// let grazing = Footprint::Differentials { dx: [0.25f32, 0.0], dy: [0.0, 4.0] };
/// assert_eq!(grazing.log2_width(), 2.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Footprint<const D: usize> {
    /// An isotropic footprint `width` units across (the sign is ignored).
    Width(f32),
    /// The screen-space derivatives of the point: how far `p` moves per pixel step along the
    /// image's x and y axes (ray differentials).
    Differentials {
        /// `dp/dx`.
        dx: [f32; D],
        /// `dp/dy`.
        dy: [f32; D],
    },
}

impl<const D: usize> Footprint<D> {
    /// `s`, the log2 of the footprint's width: `log2(|width|)`, or for differentials the log2
    /// of the farthest `p` moves for a one-pixel step in any direction of the image: the
    /// largest singular value of the `D x 2` matrix `[dx dy]`, the longer semi-axis of the
    /// ellipse a unit circle of the image maps to. Unlike `max(|dx|, |dy|)` it does not change
    /// when the image is rotated.
    ///
    /// A zero footprint gives `-inf` (every band visible), an infinite one `+inf` (none), a NaN
    /// component NaN, which [`FootprintBands`] treats as [`Bands::fade`] does: nothing culled.
    pub fn log2_width(&self) -> f32 {
        match *self {
            Footprint::Width(w) => libm::log2(f64::from(w).abs()) as f32,
            Footprint::Differentials { dx, dy } => {
                if !dx.iter().chain(&dy).all(|c| c.is_finite()) {
                    let nan = dx.iter().chain(&dy).any(|c| c.is_nan());
                    return if nan { f32::NAN } else { f32::INFINITY };
                }
                // f32 squares cannot overflow f64: the Gram matrix is exact enough as it is.
                let (mut a, mut b, mut c) = (0.0f64, 0.0f64, 0.0f64);
                for i in 0..D {
                    let (x, y) = (f64::from(dx[i]), f64::from(dy[i]));
                    a += x * x;
                    b += y * y;
                    c += x * y;
                }
                let half_diff = 0.5 * (a - b);
                let largest = 0.5 * (a + b) + libm::sqrt(half_diff * half_diff + c * c);
                (0.5 * libm::log2(largest)) as f32
            }
        }
    }
}

impl Footprint<3> {
    /// The footprint as it lies in the plane with normal `normal`: the differentials minus
    /// their components along the normal (a width is returned as it is).
    ///
    /// Differentials transferred to a surface ([`transfer`](Self::transfer)) already lie in
    /// its tangent plane, so this only removes rounding and curvature; it matters for
    /// differentials taken in another plane, where the part along the normal is a length
    /// that projected noise does not show. A zero or NaN normal returns `self` unchanged.
    pub fn in_plane(&self, normal: [f32; 3]) -> Self {
        match (*self, unit_normal(normal)) {
            (Footprint::Differentials { dx, dy }, Some(n)) => {
                let flatten = |v: [f32; 3]| {
                    let along = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
                    [0, 1, 2].map(|i| v[i] - along * n[i])
                };
                Footprint::Differentials {
                    dx: flatten(dx),
                    dy: flatten(dy),
                }
            }
            (other, _) => other,
        }
    }

    /// The footprint on a surface hit by a ray from a pinhole camera (Igehy 1999, ray
    /// differential transfer): the ray `o + t·direction` meets the surface at `t = distance`
    /// where its normal is `normal`, and `d_direction` holds the derivatives of `direction`
    /// per pixel along the image's x and y axes.
    ///
    /// Each differential is `distance · (dD - (dD·n)/(D·n) · D)`: the neighbouring ray moved
    /// along the surface's tangent plane. Neither `direction` nor `normal` needs unit length
    /// (the expression is invariant under scaling `n`, and `distance` is in units of
    /// `direction`). A ray parallel to the surface (`D·n = 0`) or non-finite input gives an
    /// infinite footprint.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Footprint;
    /// // Looking straight down at a floor 2 units away, one pixel spans 0.01 radians.
    /// let f = Footprint::transfer([0.0, -1.0, 0.0], [[0.01, 0.0, 0.0], [0.0, 0.0, 0.01]], 2.0,
    ///     [0.0, 1.0, 0.0]);
    /// assert!((f.log2_width() - 0.02f32.log2()).abs() < 1e-6);
    /// ```
    pub fn transfer(
        direction: [f32; 3],
        d_direction: [[f32; 3]; 2],
        distance: f32,
        normal: [f32; 3],
    ) -> Self {
        let dir = direction.map(f64::from);
        let n = normal.map(f64::from);
        let t = f64::from(distance);
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let facing = dot(dir, n);
        let finite = dir.iter().chain(&n).all(|c| c.is_finite()) && t.is_finite();
        if !finite || facing == 0.0 || !facing.is_finite() {
            return Footprint::Width(f32::INFINITY);
        }
        let per_facing = 1.0 / facing;
        let moved = |dd: [f32; 3]| {
            let dd = dd.map(f64::from);
            let along = dot(dd, n) * per_facing;
            [0, 1, 2].map(|i| (t * (dd[i] - along * dir[i])) as f32)
        };
        Footprint::Differentials {
            dx: moved(d_direction[0]),
            dy: moved(d_direction[1]),
        }
    }
}

/// Where the last visible band fades out, in terms of `j = s + first_band + b` (the paper's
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
    /// The paper's rule, `fade = clamp(-j, 0, 1)`: what [`Bands::fade`] and
    /// [`Tile::multiband`] use.
    pub const PAPER: FadeWindow = FadeWindow {
        start: -1.0,
        end: 0.0,
    };

    /// The paper's window moved up by half a band, `-0.5..0.5` (the alternative the issue
    /// tracker proposed): a band is at half weight where its upper edge is the pixel's
    /// sampling frequency.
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
    /// A NaN `j` keeps the whole band, as [`Bands::fade`] does for a NaN `s`. Inside the ramp
    /// the weight is never 0: where `(end - j) / (end - start)` is below the smallest `f32`
    /// (ramps wider than about 2^100) it is that smallest positive value, so that "`j < end`"
    /// and "a non-zero weight" stay the same thing.
    #[inline]
    pub fn fade(&self, j: f64) -> f32 {
        let (start, end) = (f64::from(self.start), f64::from(self.end));
        if j.is_nan() {
            1.0
        } else if j >= end {
            0.0
        } else if j <= start {
            1.0
        } else {
            (((end - j) / (end - start)) as f32).max(f32::from_bits(1))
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
/// footprint-driven entry points ([`Tile::sample_footprint`] and friends) take.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, FadeWindow, FootprintBands};
/// let bands = FootprintBands::new(Bands::new(-2, [1.0; 8])?);
/// assert_eq!(bands.window(), FadeWindow::WIDE);
/// // At s = 0 bands b with j = s - 2 + b < 1 are visible: 0, 1 and 2.
/// assert_eq!(bands.visible(0.0), 0..3);
/// assert_eq!(bands.visible(f32::NEG_INFINITY), 0..8);
/// assert_eq!(bands.visible(9.0), 0..0);
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintBands<const K: usize> {
    bands: Bands<K>,
    window: FadeWindow,
}

impl<const K: usize> FootprintBands<K> {
    /// `bands` with the default window, [`FadeWindow::WIDE`].
    pub fn new(bands: Bands<K>) -> Self {
        Self::with_window(bands, FadeWindow::default())
    }

    /// `bands` with `window`; [`FadeWindow::PAPER`] reproduces [`Tile::multiband`] bit for bit.
    pub fn with_window(bands: Bands<K>, window: FadeWindow) -> Self {
        FootprintBands { bands, window }
    }

    /// The bands.
    pub fn bands(&self) -> &Bands<K> {
        &self.bands
    }

    /// The fade window.
    pub fn window(&self) -> FadeWindow {
        self.window
    }

    /// How much of band `b` a pixel of footprint `2^s` keeps: the window's fade at
    /// `j = s + first_band + b`.
    #[inline]
    pub fn fade(&self, b: usize, s: f32) -> f32 {
        let j = f64::from(s) + f64::from(self.bands.first_band()) + b as f64;
        self.window.fade(j)
    }

    /// The bands a pixel of footprint `2^s` can show, `0..k`: exactly those with a non-zero
    /// [`fade`](Self::fade) (`j < end`). Lower bands are never culled, so the visible set is
    /// always a prefix. A NaN `s` shows every band.
    ///
    /// This range is what the footprint-driven evaluations iterate over, so their cost is its
    /// length times the cost of one band.
    #[inline]
    pub fn visible(&self, s: f32) -> Range<usize> {
        if s.is_nan() {
            return 0..K;
        }
        // Band b shows while its j = (s + first_band) + b, computed as `fade` computes it, is
        // below `end`. j grows with b (rounding is monotone), so the bands that show are a
        // prefix; `b < end - s - first_band` finds its length up to the rounding of the two
        // sums (s + first_band is inexact for an s far below one ulp of first_band), which the
        // loops settle with `fade`'s own j.
        let base = f64::from(s) + f64::from(self.bands.first_band());
        let end = f64::from(self.window.end);
        let shows = |b: usize| (base + b as f64) < end;
        let limit = end - base;
        let mut count = if limit <= 0.0 {
            0
        } else if limit >= K as f64 {
            K
        } else {
            libm::ceil(limit) as usize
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

/// `Σ_b w_b · fade_b(s) · value(exponent_b, band point b)` over the visible bands, in band
/// order (the order and the arithmetic of `Tile::multiband`).
#[inline]
pub(crate) fn faded_sum<const N: usize, const D: usize, const K: usize>(
    p: [f64; D],
    s: f32,
    bands: &FootprintBands<K>,
    mut value: impl FnMut(i32, [f64; D]) -> f32,
) -> f64 {
    let weights = bands.bands.unit_weights();
    let mut sum = 0.0f64;
    for b in bands.visible(s) {
        let weight = weights[b] * bands.fade(b, s);
        if weight == 0.0 {
            continue;
        }
        let exponent = bands.bands.exponent(b);
        let r = Tile::<(), N, D>::band_point(p, exponent, bands.bands.decorrelation());
        sum += f64::from(weight) * f64::from(value(exponent, r));
    }
    sum
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Multiband noise filtered by a pixel's footprint: [`Tile::multiband`] with `s` taken
    /// from `footprint` ([`Footprint::log2_width`]) and the bands faded by `bands`' window.
    /// Only the [`visible`](FootprintBands::visible) bands are evaluated.
    ///
    /// A NaN or infinite coordinate gives `0.0`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.7, 0.5, 0.35])?);
    /// let near = tile.sample_footprint([10.3f32, -4.2], &Footprint::Width(0.01), &bands);
    /// let far = tile.sample_footprint([10.3f32, -4.2], &Footprint::Width(100.0), &bands);
    /// assert!(near != 0.0);
    /// assert_eq!(far, 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn sample_footprint<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        footprint: &Footprint<D>,
        bands: &FootprintBands<K>,
    ) -> f32 {
        let p = p.map(Coord::to_f64);
        if p.iter().any(|x| !x.is_finite()) {
            return 0.0;
        }
        let c = self.coefficients();
        let s = footprint.log2_width();
        let sum = faded_sum::<N, D, K>(p, s, bands, |_, r| Stencil::at(r, N).value(c));
        (sum * self.inv_std()) as f32
    }
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 3> {
    /// Footprint-filtered noise on a surface with normal `normal`: the projected multiband
    /// noise ([`Tile::multiband_projected`]), with `s` taken from the footprint as it lies in
    /// the surface's plane ([`Footprint::in_plane`]) and the bands faded by `bands`' window.
    /// Only the visible bands are evaluated.
    ///
    /// A zero or NaN normal, or a NaN or infinite coordinate, gives `0.0` (as
    /// [`Tile::sample_projected`] does).
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 5)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.5, 0.25])?);
    /// let pixel = Footprint::Differentials { dx: [0.01f32, 0.0, 0.0], dy: [0.0, 0.02, 0.0] };
    /// let v = tile.sample_footprint_on_surface([1.2f32, 3.4, 5.6], &pixel, [0.0, 0.0, 1.0], &bands);
    /// assert!(v.is_finite() && v != 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn sample_footprint_on_surface<T: Coord, const K: usize>(
        &self,
        p: [T; 3],
        footprint: &Footprint<3>,
        normal: [f32; 3],
        bands: &FootprintBands<K>,
    ) -> f32 {
        let p = p.map(Coord::to_f64);
        let n = match unit_normal(normal) {
            Some(n) if p.iter().all(|x| x.is_finite()) => n,
            _ => return 0.0,
        };
        let c = self.coefficients();
        let s = footprint.in_plane(n).log2_width();
        let dec = bands.bands.decorrelation();
        let sum = faded_sum::<N, 3, K>(p, s, bands, |e, r| {
            projected_value(c, N, r, band_normal(n, e, dec))
        });
        (sum * self.inv_std_projected()) as f32
    }
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 4> {
    /// Time-varying footprint-filtered noise: the 4D multiband noise at `(p, time)`, with `s`
    /// taken from the spatial footprint alone (a pixel's footprint says nothing about time).
    ///
    /// Every band scales time as it scales space (band `b` is evaluated at
    /// `(p, time) · 2^(first_band + b + 1)`), so finer bands change faster, as small eddies
    /// do; scale `time` to set the overall rate. It costs what a 3D evaluation of the same
    /// visible bands costs times three (81 coefficients per band instead of 27).
    ///
    /// A NaN or infinite coordinate or time gives `0.0`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 5)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.5, 0.25])?);
    /// let pixel = Footprint::Width(0.05);
    /// let now = tile.sample_footprint_at_time([1.2f32, 3.4, 5.6], 0.0, &pixel, &bands);
    /// let later = tile.sample_footprint_at_time([1.2f32, 3.4, 5.6], 0.5, &pixel, &bands);
    /// assert!(now != later);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn sample_footprint_at_time<T: Coord, const K: usize>(
        &self,
        p: [T; 3],
        time: T,
        footprint: &Footprint<3>,
        bands: &FootprintBands<K>,
    ) -> f32 {
        let q = [p[0].to_f64(), p[1].to_f64(), p[2].to_f64(), time.to_f64()];
        if q.iter().any(|x| !x.is_finite()) {
            return 0.0;
        }
        let c = self.coefficients();
        let s = footprint.log2_width();
        let sum = faded_sum::<N, 4, K>(q, s, bands, |_, r| Stencil::at(r, N).value(c));
        (sum * self.inv_std()) as f32
    }
}
