//! How large a pixel is where it meets the noise: Cook & DeRose 2005, section 3.4 (a renderer
//! knows how large each pixel is on the surface, so it evaluates only the bands the pixel can
//! show), with the footprint taken from ray differentials (Igehy 1999).
//!
//! A [`Footprint`] becomes `log2_width = log2(width)`, the culling variable of the band sum
//! (`bands/`), which then walks only the bands that `log2_width` leaves visible. An anisotropic
//! footprint may instead become probes along its longer axis, every band culled by the
//! shorter one and each band looked up as often as its wavelength asks ([`Probes`]): the
//! footprint-assembly idea of anisotropic texture filtering (Schilling, Knittel and Strasser
//! 1996) applied to the band sum, band by band.

use crate::float::Real;
use crate::projected::unit_normal;
use crate::FootprintBands;
#[cfg(doc)]
use crate::{Bands, FadeWindow};

/// How large a pixel is where it meets the noise, in units of the noise's input `p`.
///
/// [`log2_width`](Self::log2_width) turns it into the `log2_width` of [`Bands::fade`]. For
/// differentials that is the footprint's longer axis: one sample per pixel must not alias in
/// any direction, and the direction in which the pixel is longest has the lowest Nyquist
/// frequency; the price is blur along the shorter axis, which only more samples avoid:
/// [`FootprintBands::with_max_anisotropy`] lets the footprint entry points take several
/// probes along the longer axis, every band culled by the shorter one and looked up as often
/// as its wavelength asks.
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
    /// `log2_width`, the log2 of the footprint's width: `log2(|width|)`, or for differentials the
    /// log2 of the farthest `p` moves for a one-pixel step in any direction of the image: the
    /// largest singular value of the `D x 2` matrix `[dx dy]`, the longer semi-axis of the ellipse
    /// a unit circle of the image maps to. Unlike `max(|dx|, |dy|)` it does not change when the
    /// image is rotated.
    ///
    /// A zero footprint gives `-inf` (every band visible); an infinite or NaN one (a width or
    /// any component) gives `+inf`: every band culled, the value the mean, 0. A footprint that
    /// cannot be measured shows no detail rather than all of it.
    ///
    /// Computed in `f64`; the evaluations of `f32` points compute the same in `f32`.
    pub fn log2_width(&self) -> f32 {
        self.log2_width_in::<f64>()
    }

    /// [`log2_width`](Self::log2_width) in `F`, the precision of the point. In `f32` a
    /// differential whose square leaves the `f32` range (a component beyond about `1.8e19` or,
    /// for all components, below about `5e-20`) gives `+inf` or `-inf`: no band, or every band.
    pub(crate) fn log2_width_in<F: Real>(&self) -> f32 {
        match *self {
            Footprint::Width(w) if w.is_nan() => f32::INFINITY,
            Footprint::Width(w) => F::from_f32(w).abs().log2().to_f32(),
            Footprint::Differentials { dx, dy } => {
                if !dx.iter().chain(&dy).all(|c| c.is_finite()) {
                    return f32::INFINITY;
                }
                // f32 squares cannot overflow f64: the Gram matrix is exact enough as it is.
                let largest = gram::<F, D>(dx, dy).largest();
                (F::HALF * largest.log2()).to_f32()
            }
        }
    }
}

/// How wide the probes of an anisotropic footprint are across, in units of its shorter axis:
/// every band is culled (and faded) at least at this width, and no band's probes are closer
/// together along the longer axis. Measured on `examples/scene.rs` (docs/scene.md): against one
/// lookup on the scene's texture, 1.75 gives 0.26 times the RMS error for 5.6 times the band
/// evaluations (close to 4 times the time), 2 gives 0.29 times for 4.9, 1.5 0.24 times for 6.6;
/// 1.875, between them, keeps a margin on both the error and the time.
const PROBE_WIDTH: f32 = 1.875;

/// The log2 of the largest spacing of a band's probes along the longer axis, in units of its
/// wavelength `2^-(first_band + b)` (the shortest in the band; the default window fades it to
/// half weight where the width is this): a quarter of it. A power of two, so that the probe
/// counts are exact. Measured on `examples/scene.rs` (docs/scene.md), at the same width across:
/// probes spaced by the whole wavelength leave 0.59 times the RMS error of one lookup, by half
/// of it 0.35 times, by a quarter 0.27 times (for 1.4 times the evaluations of the whole).
const PROBE_SPACING_LOG2: i32 = -2;

/// The Gram matrix `[[a, c], [c, b]]` of the differentials `[dx dy]`, summed in axis order.
struct Gram<F> {
    a: F,
    b: F,
    c: F,
}

#[inline]
fn gram<F: Real, const D: usize>(dx: [f32; D], dy: [f32; D]) -> Gram<F> {
    let (mut a, mut b, mut c) = (F::ZERO, F::ZERO, F::ZERO);
    for i in 0..D {
        let (x, y) = (F::from_f32(dx[i]), F::from_f32(dy[i]));
        a += x * x;
        b += y * y;
        c += x * y;
    }
    Gram { a, b, c }
}

impl<F: Real> Gram<F> {
    /// The larger eigenvalue: the squared longer semi-axis of the footprint's ellipse.
    #[inline]
    fn largest(&self) -> F {
        let (a, b, c) = (self.a, self.b, self.c);
        let half_diff = F::HALF * (a - b);
        F::HALF * (a + b) + (half_diff * half_diff + c * c).sqrt()
    }
}

/// The lookups an anisotropic footprint is evaluated by, decided band by band. Every band is
/// culled across the footprint at `across = PROBE_WIDTH · shorter`; band `b` that this leaves
/// gets `n_b = min(max_anisotropy, ceil(longer / spacing_b))` probes, with `spacing_b =
/// max(across, 2^PROBE_SPACING_LOG2 · 2^-(first_band + b))` (a quarter of its wavelength, but
/// no closer than the width across): the midpoints of `n_b` equal parts of the segment from
/// `-major / 2` to `major / 2` (the pixel's extent along its longer axis), with weights `1 /
/// n_b` (the box filter of the pixel along that axis), each faded at `max(across, longer /
/// n_b)` (at the footprint's own `log2_width` for `n_b = 1`: one lookup at the centre, as
/// the isotropic lookup fades it). Bands with the same count share their probes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Probes<const D: usize, F> {
    /// `PROBE_WIDTH · shorter`, the width across.
    across: F,
    /// The longer axis (the length of `major`).
    longer: F,
    /// `log2(longer)` as [`Footprint::log2_width`] computes it: the culling of one lookup.
    longer_log2: f32,
    /// The longer semi-axis of the footprint (a vector in `p`'s space).
    major: [F; D],
    /// The most probes of a band.
    max: u32,
    /// The bands the width across shows: `0..visible`.
    visible: usize,
    /// The bands' `first_band`.
    first_band: i32,
}

impl<const D: usize, F: Real> Probes<D, F> {
    /// The probes of `footprint` under `bands`, or `None` where one isotropic lookup at
    /// [`Footprint::log2_width`] is what the footprint entry points evaluate: a width, a
    /// zero or non-finite footprint, one probe allowed, a pixel whose longer axis is at most
    /// twice its shorter one, and a pixel whose every band would get at most one probe (that
    /// is the single lookup) or none.
    pub(crate) fn of<const K: usize>(
        footprint: &Footprint<D>,
        bands: &FootprintBands<K>,
    ) -> Option<Self> {
        let max = bands.max_anisotropy();
        let Footprint::Differentials { dx, dy } = *footprint else {
            return None;
        };
        if max <= 1 || !dx.iter().chain(&dy).all(|c| c.is_finite()) {
            return None;
        }
        let gram = gram::<F, D>(dx, dy);
        let (a, b, c) = (gram.a, gram.b, gram.c);
        let largest = gram.largest();
        if largest <= F::ZERO || !largest.is_finite() {
            return None;
        }
        // The smaller eigenvalue from the determinant: the difference of the two halves
        // cancels for thin footprints.
        let smallest = ((a * b - c * c) / largest).max(F::ZERO);
        let (longer, shorter) = (largest.sqrt(), smallest.sqrt());
        let across = F::from_f32(PROBE_WIDTH) * shorter;
        if longer <= F::from_small(2) * shorter {
            return None;
        }
        let visible = bands.visible_in::<F>(across.log2().to_f32()).end;
        // The image direction the ellipse is longest in: an eigenvector of the Gram matrix
        // for `largest`, the better conditioned of its two forms.
        let (u, v) = if a >= b {
            (largest - b, c)
        } else {
            (c, largest - a)
        };
        let norm = (u * u + v * v).sqrt();
        let (u, v) = (u / norm, v / norm);
        let major = core::array::from_fn(|i| F::from_f32(dx[i]) * u + F::from_f32(dy[i]) * v);
        let probes = Probes {
            across,
            longer,
            longer_log2: (F::HALF * largest.log2()).to_f32(),
            major,
            max,
            visible,
            first_band: bands.bands().first_band(),
        };
        // The counts grow with the band, so the last visible band has the most.
        if visible == 0 || probes.count(visible.saturating_sub(1)) <= 1 {
            return None;
        }
        Some(probes)
    }

    /// `n_b`, the number of probes of visible band `b`: `ceil(longer / spacing_b)` capped at
    /// `max`, at least 1.
    #[inline]
    pub(crate) fn count(&self, b: usize) -> u32 {
        let exponent = i32::try_from(b)
            .unwrap_or(i32::MAX)
            .saturating_add(self.first_band)
            .saturating_sub(PROBE_SPACING_LOG2);
        // longer / spacing_b = longer · 2^exponent, correctly rounded (ldexp); an overflow is
        // infinite: the cap. No band is sampled more finely than the width across.
        let by_wavelength = self.longer.scale(exponent).ceil();
        let by_width = (self.longer / self.across).ceil();
        let wanted = if by_width < by_wavelength {
            by_width
        } else {
            by_wavelength
        };
        if wanted >= F::from_small(self.max as i32) {
            self.max
        } else if wanted >= F::ONE {
            wanted.to_u32()
        } else {
            1
        }
    }

    /// The culling variable of the bands that get `count` probes: `longer`'s for one, else the
    /// log2 of `max(across, longer / count)`.
    #[inline]
    pub(crate) fn log2_width(&self, count: u32) -> f32 {
        if count <= 1 {
            self.longer_log2
        } else {
            let spacing = self.longer / F::from_small(count as i32);
            spacing.max(self.across).log2().to_f32()
        }
    }

    /// The groups of bands that share their probes, in band order: `(count, first..end)`.
    pub(crate) fn groups(&self) -> impl Iterator<Item = (u32, core::ops::Range<usize>)> + '_ {
        let mut start = 0;
        core::iter::from_fn(move || {
            if start >= self.visible {
                return None;
            }
            let count = self.count(start);
            // Both below `visible`: the additions cannot overflow (saturating says so without
            // an overflow path).
            let mut end = start.saturating_add(1);
            while end < self.visible && self.count(end) == count {
                end = end.saturating_add(1);
            }
            let group = (count, start..end);
            start = end;
            Some(group)
        })
    }

    /// The `count` probe points around `p`, in order; `None` for one that leaves the finite
    /// numbers (it contributes the mean, 0).
    pub(crate) fn points(
        &self,
        p: [F; D],
        count: u32,
    ) -> impl Iterator<Item = Option<[F; D]>> + '_ {
        (0..count).map(move |i| {
            let t = Self::position(count, i);
            let q: [F; D] = core::array::from_fn(|a| p[a] + t * self.major[a]);
            q.iter().all(|x| x.is_finite()).then_some(q)
        })
    }

    /// Probe `i` of `count` at each of the [`LANES`](crate::float::LANES) points `x` (per axis
    /// and lane), as [`points`](Self::points) places it; not checked for finiteness.
    #[inline(always)]
    pub(crate) fn lanes(
        &self,
        x: &[[F; crate::float::LANES]; D],
        count: u32,
        i: u32,
    ) -> [[F; crate::float::LANES]; D] {
        let t = Self::position(count, i);
        let mut q = *x;
        for (q, &m) in q.iter_mut().zip(&self.major) {
            for q in q.iter_mut() {
                *q += t * m;
            }
        }
        q
    }

    /// Where probe `i` of `count` lies along the longer axis, in units of `major`.
    #[inline(always)]
    fn position(count: u32, i: u32) -> F {
        let n = F::from_small(count as i32);
        (F::from_small(i as i32) + F::HALF) / n - F::HALF
    }

    /// The filtered value at `p`: for each group of bands, in band order, the mean over its
    /// probes of `value(q, log2_width, bands)` (the un-normalised band sum, or the `M`
    /// components of one, of the bands `bands` shows at `log2_width` at `q`, where `bands` is
    /// `all` restricted to the group), summed in probe order, each component on its own; the
    /// groups' means are added in band order.
    #[inline]
    pub(crate) fn mean<const M: usize, const K: usize>(
        &self,
        p: [F; D],
        all: &FootprintBands<K>,
        mut value: impl FnMut([F; D], f32, &FootprintBands<K>) -> [F; M],
    ) -> [F; M] {
        let mut total = [F::ZERO; M];
        for (count, range) in self.groups() {
            let log2_width = self.log2_width(count);
            let group = all.only(range);
            let mut sum = [F::ZERO; M];
            for q in self.points(p, count).flatten() {
                for (acc, v) in sum.iter_mut().zip(value(q, log2_width, &group)) {
                    *acc += v;
                }
            }
            let n = F::from_small(count as i32);
            for (acc, s) in total.iter_mut().zip(sum) {
                *acc += s / n;
            }
        }
        total
    }
}

impl Footprint<3> {
    /// The footprint as it lies in the plane with normal `normal`: the differentials minus
    /// their components along the normal (a width is returned as it is).
    ///
    /// Differentials transferred to a surface ([`transfer`](Self::transfer)) already lie in
    /// its tangent plane, so this only removes rounding and curvature; it matters for
    /// differentials taken in another plane, where the part along the normal is a length
    /// that projected noise does not show. A zero or NaN normal returns `self` unchanged, and
    /// so does a differential with a NaN or infinite component (which culls every band).
    /// Finite differentials stay free of NaN however large they are (a part in the plane
    /// beyond `f32::MAX` becomes infinite, which culls every band).
    pub fn in_plane(&self, normal: [f32; 3]) -> Self {
        self.in_unit_plane(unit_normal::<f64>(normal))
    }

    /// [`in_plane`](Self::in_plane) for a normal already made a unit vector (`None`: no
    /// direction, `self` unchanged), so that the evaluations of `f32` points, which normalise
    /// in `f32`, reach no `f64` arithmetic.
    pub(crate) fn in_unit_plane(&self, unit: Option<[f32; 3]>) -> Self {
        match (*self, unit) {
            (Footprint::Differentials { dx, dy }, Some(n)) => {
                let remove = |v: [f32; 3]| {
                    let along = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
                    [0, 1, 2].map(|i| v[i] - along * n[i])
                };
                let flatten = |v: [f32; 3]| {
                    // A non-finite differential stays as it is (it culls every band either
                    // way): arithmetic on it would make NaNs whose sign and payload differ
                    // between CPUs.
                    if !v.iter().all(|c| c.is_finite()) {
                        return v;
                    }
                    let flat = remove(v);
                    if flat.iter().all(|c| c.is_finite()) {
                        return flat;
                    }
                    // Near f32::MAX the dot product overflows and `inf - inf` is NaN: again in
                    // units of 2^64, exact for components that large, then scaled back.
                    let up = 18_446_744_073_709_551_616.0f32;
                    let down = 1.0 / up;
                    remove(v.map(|c| c * down)).map(|c| c * up)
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
        let finite = dir.iter().chain(&n).all(|c| c.is_finite())
            && d_direction.iter().flatten().all(|c| c.is_finite())
            && t.is_finite();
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
