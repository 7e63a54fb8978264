//! The noise tile: its storage and statistics, and the per-point evaluations (Cook & DeRose
//! 2005, appendix 1: `WNoise`, `WProjectedNoise`, `WMultibandNoise`). Generation is in
//! `generate.rs`, batches in `fill/`.

use crate::bands::{band_normal, band_sum, BandSet, ShownPoints};
use crate::coord::{as_3d, finite, Coord};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::projected::{projected_value, unit_normal};
use crate::sample::value_reduced;
use crate::{generate, Error, FootprintBands};
#[cfg(doc)]
use crate::{Bands, GenerateOptions};

/// The largest tile size supported (rows of `N` values live on the stack during generation).
pub const MAX_N: usize = 4096;

/// The largest coefficient magnitude [`Tile::from_coefficients`] accepts. Every evaluation is a
/// weighted sum with weights of magnitude at most a few units, so this keeps all of them
/// (plain, gradient, projected and multiband) finite.
pub const MAX_COEFFICIENT: f32 = 1e30;

/// The number of coefficients of a tile of size `n` in `d` dimensions, `n^d`, or `None` on
/// overflow. Handy for sizing arrays: `[0.0; wavelet_noise::tile_len(16, 3).unwrap()]`.
///
/// # Examples
/// ```
/// assert_eq!(wavelet_noise::tile_len(16, 3), Some(4096));
/// let buffer = [0.0f32; match wavelet_noise::tile_len(8, 2) { Some(l) => l, None => 0 }];
/// assert_eq!(buffer.len(), 64);
/// ```
pub const fn tile_len(n: usize, d: usize) -> Option<usize> {
    n.checked_pow(d as u32)
}

/// A periodic wavelet noise tile of `N^D` coefficients in storage `S`.
///
/// The coefficient of the integer point `(x0, x1, …)` is at index `x0 + N*(x1 + N*(x2 + …))`
/// (axis 0 fastest). `N` must be even, at least 2 and at most [`MAX_N`]; `D` must be 1 to 4;
/// anything else is a compile-time error. [`generate`](Self::generate) also rejects `N = 2` in
/// 1D at compile time: a 2-periodic row holds nothing above the half-resolution grid but the
/// alternating pattern, which the odd-offset copy cancels, so the tile would be zero (bar the
/// 1e-6 residue of the published taps).
///
/// Storage is anything that derefs to a slice: `&mut [f32]`, `[f32; K]`, `heapless::Vec`,
/// `Vec<f32>`, `Box<[f32]>`. The tile never allocates.
///
/// # Examples
/// ```
/// use wavelet_noise::Tile;
/// let tile = Tile::<_, 16, 2>::generate([0.0f32; 256], 7)?;
/// let v = tile.sample([3.25f32, 9.5]);
/// assert!(v.is_finite());
/// // Periodic with period N on every axis.
/// assert_eq!(v, tile.sample([3.25f32 + 16.0, 9.5 - 32.0]));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone)]
pub struct Tile<S, const N: usize, const D: usize> {
    storage: S,
    variance: f32,
    projected_variance: f32,
    inv_std: f64,
    inv_std_projected: f64,
    /// The normalisations for `f32` points, as two `f32` factors (see [`f32_factors`]).
    inv_std_f32: [f32; 2],
    inv_std_projected_f32: [f32; 2],
}

impl<S, const N: usize, const D: usize> Tile<S, N, D> {
    /// `N^D`, the number of coefficients. Naming it checks `N` and `D` at compile time.
    pub const LEN: usize = {
        assert!(
            N >= 2 && N.is_multiple_of(2),
            "Tile: N must be even and at least 2"
        );
        assert!(N <= MAX_N, "Tile: N must be at most MAX_N");
        assert!(D >= 1 && D <= 4, "Tile: D must be 1, 2, 3 or 4");
        match tile_len(N, D) {
            Some(len) => len,
            None => panic!("Tile: N^D overflows usize"),
        }
    };

    /// Naming it checks at compile time that [`generate`](Self::generate) has a band to build.
    pub(crate) const HAS_BAND: () = assert!(
        !(N == 2 && D == 1),
        "Tile::generate: N = 2 in 1D has no band (the tile would be zero)"
    );
}

impl<S, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`Error::BufferLength`] unless `len` is `N^D`.
    pub(crate) fn check_len(len: usize) -> Result<(), Error> {
        if len == Self::LEN {
            Ok(())
        } else {
            Err(Error::BufferLength {
                expected: Self::LEN,
                actual: len,
            })
        }
    }
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Wrap existing coefficients (a tile loaded from disk or flash) as a tile.
    ///
    /// The single-band variances that normalise multiband noise are computed from the data
    /// (one pass over the tile, plus the projected variance in 3D from the tile's autocorrelation).
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values;
    /// [`Error::InvalidCoefficient`] for a NaN, infinite or larger than [`MAX_COEFFICIENT`]
    /// value.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let tile = Tile::<_, 4, 1>::from_coefficients([1.0f32, -1.0, 1.0, -1.0])?;
    /// assert_eq!(tile.sample([0.0f32]), 1.0 * 0.75 - 2.0 * 0.125);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn from_coefficients(buffer: S) -> Result<Self, Error> {
        let coeffs = buffer.as_ref();
        Self::check_len(coeffs.len())?;
        if let Some(index) = coeffs
            .iter()
            .position(|c| !c.is_finite() || c.abs() > MAX_COEFFICIENT)
        {
            return Err(Error::InvalidCoefficient { index });
        }
        Ok(Self::with_statistics(buffer, true))
    }

    fn with_statistics(storage: S, with_projected: bool) -> Self {
        let (plain, projected) = generate::variances::<N, D>(storage.as_ref(), with_projected);
        Self::with_variances(storage, plain, projected)
    }

    /// The tile over `storage` with its single-band variances already computed.
    pub(crate) fn with_variances(storage: S, plain: f64, projected: f64) -> Self {
        let inv = |v: f64| if v > 0.0 { 1.0 / libm::sqrt(v) } else { 0.0 };
        Tile {
            variance: plain as f32,
            projected_variance: projected as f32,
            inv_std: inv(plain),
            inv_std_projected: inv(projected),
            inv_std_f32: f32_factors(inv(plain)),
            inv_std_projected_f32: f32_factors(inv(projected)),
            storage,
        }
    }

    /// The coefficients, `N^D` of them, axis 0 fastest.
    pub fn coefficients(&self) -> &[f32] {
        self.storage.as_ref()
    }

    /// `1 / sqrt(variance)` (0 for a flat tile): the multiband normalisation.
    #[inline]
    pub(crate) fn inv_std(&self) -> f64 {
        self.inv_std
    }

    /// `x` times [`inv_std`](Self::inv_std) in `F`: one product for `f64`, two for `f32`
    /// (the factors of [`f32_factors`]; the second is 1 unless `1/std` leaves the `f32` range).
    #[inline]
    pub(crate) fn normalised_in<F: Real>(&self, x: F) -> F {
        let [a, b] = self.inv_std_f32;
        x * F::pick(self.inv_std, a) * F::pick(1.0, b)
    }

    /// `x` times [`inv_std_projected`](Self::inv_std_projected) in `F`, as
    /// [`normalised_in`](Self::normalised_in).
    #[inline]
    pub(crate) fn normalised_projected_in<F: Real>(&self, x: F) -> F {
        let [a, b] = self.inv_std_projected_f32;
        x * F::pick(self.inv_std_projected, a) * F::pick(1.0, b)
    }

    /// `1 / sqrt(projected_variance)` (0 for a flat tile or `D != 3`).
    #[inline]
    pub(crate) fn inv_std_projected(&self) -> f64 {
        self.inv_std_projected
    }

    /// The coefficients as a slice whose length the compiler knows is `N^D` (the
    /// constructors checked it).
    #[inline]
    pub(crate) fn coefficients_exact(&self) -> &[f32] {
        &self.storage.as_ref()[..Self::LEN]
    }

    /// The storage back.
    pub fn into_inner(self) -> S {
        self.storage
    }

    /// The mean of the squared plain noise over all positions (exact for this tile's data;
    /// about 0.19 for N = 32 in 3D). Multiband noise divides by its square root.
    ///
    /// A mean of squares overflows `f32` for coefficients beyond about `1.8e19` (which
    /// [`from_coefficients`](Self::from_coefficients) accepts up to [`MAX_COEFFICIENT`]): the
    /// value is then `f32::INFINITY`. Evaluation is unaffected, because the normalisation is
    /// kept in `f64`; multiband noise stays finite.
    pub fn variance(&self) -> f32 {
        self.variance
    }

    /// The mean of the squared projected noise over positions and normal directions (3D tiles
    /// only, and 0 if [`GenerateOptions::with_projected_variance`] turned it off; 0 otherwise),
    /// from the tile's autocorrelation: about 0.29 for N = 32.
    ///
    /// Like [`variance`](Self::variance), `f32::INFINITY` when the mean square overflows `f32`.
    pub fn projected_variance(&self) -> f32 {
        self.projected_variance
    }

    /// The noise at `p`: the quadratic B-spline through the coefficients.
    ///
    /// `p` is reduced modulo `N` exactly before anything else, so `sample(p)` equals
    /// `sample(p + k·N)` whenever both are representable, and points far from the origin keep
    /// the precision their type carries. A NaN or infinite coordinate gives `0.0` (the mean).
    ///
    /// The noise repeats every `N` units. For the same band without repetition, use a one-band
    /// [`Bands`] with [`Decorrelation::Aperiodic`](crate::Decorrelation::Aperiodic) and
    /// [`multiband`](Self::multiband) (normalised to variance 1: divide by nothing, or multiply
    /// by `variance().sqrt()` for the scale of `sample`); it costs up to `D + 1` lookups.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let tile = Tile::<_, 8, 3>::generate([0.0f32; 512], 3)?;
    /// let near = tile.sample([1.5f64, 2.25, 0.125]);
    /// let far = tile.sample([1.5f64 + 8.0e12, 2.25, 0.125]);
    /// assert_eq!(near, far);
    /// assert_eq!(tile.sample([f32::NAN, 0.0, 0.0]), 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    ///
    /// The same band, aperiodic:
    /// ```
    /// use wavelet_noise::{Bands, Decorrelation, Tile};
    /// let tile = Tile::<_, 8, 3>::generate([0.0f32; 512], 3)?;
    /// // Band exponent first_band + 1 = 0: the tile at unit scale, as `sample` sees it.
    /// let band = Bands::new(-1, [1.0])?.with_decorrelation(Decorrelation::Aperiodic);
    /// let all = f32::NEG_INFINITY;
    /// let near = tile.multiband([1.5f64, 2.25, 0.125], &band, all);
    /// let far = tile.multiband([1.5f64 + 8.0, 2.25, 0.125], &band, all);
    /// assert!(near != far);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    #[inline]
    pub fn sample<T: Coord>(&self, p: [T; D]) -> f32 {
        crate::sample::sample_point::<T, N, D>(self.coefficients_exact(), p)
    }

    /// The noise at `p` and its analytic gradient (per unit of `p`).
    ///
    /// A NaN or infinite coordinate gives `(0.0, [0.0; D])`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let tile = Tile::<_, 8, 2>::generate([0.0f32; 64], 3)?;
    /// let (v, g) = tile.sample_with_gradient([2.3f64, 4.1]);
    /// let h = 1e-4;
    /// let dx = (tile.sample([2.3 + h, 4.1]) - tile.sample([2.3 - h, 4.1])) / (2.0 * h as f32);
    /// assert_eq!(v, tile.sample([2.3f64, 4.1]));
    /// assert!((g[0] - dx).abs() < 1e-2);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    #[inline]
    pub fn sample_with_gradient<T: Coord>(&self, p: [T; D]) -> (f32, [f32; D]) {
        crate::sample::sample_point_with_gradient::<T, N, D>(self.coefficients_exact(), p)
    }

    /// Multiband noise: `Σ_b w_b · fade_b(log2_width) · noise(p · 2^(first_band + b + 1) + o_b)`,
    /// divided by the tile's single-band standard deviation.
    ///
    /// `log2_width` is the log2 of the width of the pixel's footprint in units of `p` (what
    /// [`Footprint::log2_width`] gives; `-3.0` for a pixel 1/8 unit wide), the variable the bands
    /// are culled by. `bands` is a [`Bands`] (faded by the paper's window,
    /// [`FadeWindow::PAPER`](crate::FadeWindow::PAPER)) or a [`FootprintBands`] (faded by its own
    /// window): band `b` keeps the fraction [`FootprintBands::fade`] of its weight, and bands that
    /// are culled completely are not evaluated. `log2_width = f32::NEG_INFINITY` keeps every band;
    /// a NaN `log2_width` does too. With nothing culled the output has variance 1; culled bands
    /// still count in the normalisation, so distant surfaces fade towards the mean as a filtered
    /// texture would. `o_b` is a fixed pseudo-random offset per band that keeps the bands off each
    /// other's lattice; with [`Decorrelation::Rotations`](crate::Decorrelation) each band's point
    /// is also rotated.
    ///
    /// A NaN or infinite coordinate gives `0.0`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = Bands::new(-4, [1.0, 0.7, 0.5, 0.35])?;
    /// let all = tile.multiband([10.3f32, -4.2], &bands, f32::NEG_INFINITY);
    /// // Band b is kept while log2_width + first_band + b < 0: at a footprint of 2^4 units none is.
    /// assert_eq!(tile.multiband([10.3f32, -4.2], &bands, 4.0), 0.0);
    /// assert!(all != 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    ///
    /// Time-varying noise is a 4D tile with time as the last coordinate: every band scales
    /// time as it scales space, so finer bands change faster, as small eddies do. A pixel's
    /// footprint says nothing about time, so `log2_width` comes from the spatial footprint:
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 5)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.5, 0.25])?);
    /// let log2_width = Footprint::<3>::Width(0.05).log2_width();
    /// let now = tile.multiband([1.2f32, 3.4, 5.6, 0.0], &bands, log2_width);
    /// let later = tile.multiband([1.2f32, 3.4, 5.6, 0.5], &bands, log2_width);
    /// assert!(now != later);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband<T: Coord, B: BandSet<K>, const K: usize>(
        &self,
        p: [T; D],
        bands: &B,
        log2_width: f32,
    ) -> f32 {
        let Some(p) = finite(p) else { return 0.0 };
        let c = self.coefficients_exact();
        let bands = bands.footprint_bands();
        let sum = match ShownPoints::<D, K, T::Float>::of::<N>(p, log2_width, &bands) {
            // band_sum's terms, with every band's point split lane-wise first.
            Some(shown) => shown.value_sum::<N>(c),
            None => band_sum::<N, D, K, _>(p, log2_width, &bands, |band| {
                value_reduced::<N, D, _>(c, band.point)
            }),
        };
        self.normalised_in(sum).to_f32()
    }

    /// Multiband noise filtered by a pixel's footprint: [`multiband`](Self::multiband) with
    /// `log2_width` taken from `footprint` ([`Footprint::log2_width`]) and the bands faded by
    /// `bands`' window. Only the [`visible`](FootprintBands::visible) bands are evaluated.
    ///
    /// With [`FootprintBands::with_max_anisotropy`] above 1, an anisotropic footprint is
    /// filtered band by band: each band is the mean of its lookups along the longer axis (one
    /// for the coarse bands, more for the finer ones), every band culled by the shorter axis
    /// ([`FootprintBands::lookups`]); a probe that leaves the finite numbers (a point near
    /// `f64::MAX`) counts as the mean, 0.
    /// A width, and zero or non-finite differentials, are one lookup as without the setting:
    /// zero differentials show every band, infinite and NaN ones none.
    ///
    /// A NaN or infinite coordinate gives `0.0`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.7, 0.5, 0.35])?);
    /// let near = tile.multiband_footprint([10.3f32, -4.2], &Footprint::Width(0.01), &bands);
    /// let far = tile.multiband_footprint([10.3f32, -4.2], &Footprint::Width(100.0), &bands);
    /// assert!(near != 0.0);
    /// assert_eq!(far, 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband_footprint<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        footprint: &Footprint<D>,
        bands: &FootprintBands<K>,
    ) -> f32 {
        match Probes::<D, T::Float>::of(footprint, bands) {
            None => self.multiband(p, bands, footprint.log2_width_in::<T::Float>()),
            Some(probes) => {
                let Some(p) = finite(p) else { return 0.0 };
                let c = self.coefficients_exact();
                let [mean] = probes.mean(p, bands, |q, log2_width, group| {
                    [band_sum::<N, D, K, _>(q, log2_width, group, |band| {
                        value_reduced::<N, D, _>(c, band.point)
                    })]
                });
                self.normalised_in(mean).to_f32()
            }
        }
    }
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 3> {
    /// Projected noise: the 3D noise as seen on a surface through `p` with normal `normal`
    /// (the paper's remedy for 2D slices of 3D noise, which are not band-limited).
    ///
    /// The normal need not have unit length: it is normalised (after dividing by its largest
    /// component, so `1e-30` and `1e30` times a vector give the same direction). Infinite
    /// components dominate the direction. A zero or NaN normal has no direction and gives
    /// `0.0`, as does a NaN or infinite coordinate.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 5)?;
    /// let a = tile.sample_projected([1.2f32, 3.4, 5.6], [0.0, 0.0, 1.0]);
    /// let b = tile.sample_projected([1.2f32, 3.4, 5.6], [0.0, 0.0, 1e-20]);
    /// assert_eq!(a, b);
    /// assert_eq!(tile.sample_projected([1.2f32, 3.4, 5.6], [0.0; 3]), 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn sample_projected<T: Coord>(&self, p: [T; 3], normal: [f32; 3]) -> f32 {
        // The projection splits the point into cell and offset itself (exactly, in f32).
        match (finite(p), unit_normal::<T::Float>(normal)) {
            (Some(r), Some(n)) => projected_value(self.coefficients(), N, r, n),
            _ => 0.0,
        }
    }

    /// Multiband projected noise: [`multiband`](Self::multiband) with each band evaluated by
    /// [`sample_projected`](Self::sample_projected) (its normal turned with a rotated band),
    /// normalised by the projected variance. `bands` is a [`Bands`] or a [`FootprintBands`],
    /// as for `multiband`.
    ///
    /// On a surface seen through a pixel, take `log2_width` from the footprint as it lies in the
    /// surface's plane, [`Footprint::in_plane`]:
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 5)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.5, 0.25])?);
    /// let pixel = Footprint::Differentials { dx: [0.01f32, 0.0, 0.0], dy: [0.0, 0.02, 0.0] };
    /// let normal = [0.0, 0.0, 1.0];
    /// let log2_width = pixel.in_plane(normal).log2_width();
    /// let v = tile.multiband_projected([1.2f32, 3.4, 5.6], normal, &bands, log2_width);
    /// assert!(v.is_finite() && v != 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband_projected<T: Coord, B: BandSet<K>, const K: usize>(
        &self,
        p: [T; 3],
        normal: [f32; 3],
        bands: &B,
        log2_width: f32,
    ) -> f32 {
        match unit_normal::<T::Float>(normal) {
            Some(unit) => {
                self.multiband_projected_unit(p, unit, &bands.footprint_bands(), log2_width)
            }
            None => 0.0,
        }
    }
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// [`multiband_projected`](Self::multiband_projected) for a normal that is already of unit
    /// length, at the first three coordinates of `p` (the projected modes run on 3D tiles only,
    /// which [`Eval::check`](crate::Eval) ensures).
    #[inline]
    pub(crate) fn multiband_projected_unit<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        unit_normal: [f32; 3],
        bands: &FootprintBands<K>,
        log2_width: f32,
    ) -> f32 {
        let Some(p) = finite(p) else { return 0.0 };
        let sum = self.projected_band_sum(as_3d(p), unit_normal, bands, log2_width);
        self.normalised_projected_in(sum).to_f32()
    }

    /// The un-normalised multiband projected sum at the finite point `p` with a unit normal
    /// (turned with each rotated band).
    #[inline]
    pub(crate) fn projected_band_sum<F: Real, const K: usize>(
        &self,
        p: [F; 3],
        unit_normal: [f32; 3],
        bands: &FootprintBands<K>,
        log2_width: f32,
    ) -> F {
        let c = self.coefficients();
        band_sum::<N, 3, K, F>(p, log2_width, bands, |band| {
            let normal = band_normal::<F>(unit_normal, band.rotation.as_ref());
            projected_value(c, N, band.point, normal)
        })
    }
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> core::fmt::Debug for Tile<S, N, D> {
    /// The size and the statistics; not the `N^D` coefficients.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Tile")
            .field("n", &N)
            .field("d", &D)
            .field("variance", &self.variance)
            .field("projected_variance", &self.projected_variance)
            .finish_non_exhaustive()
    }
}

/// `1/std` for `f32` points as two `f32` factors whose product is it: the value rounded to
/// `f32` and 1 where it fits, else its square root twice over. A tile of subnormal coefficients
/// has a standard deviation below `1 / f32::MAX`; one rounded factor would be infinite and turn
/// its finite values into infinities. With a second factor of 1 the product is the one
/// rounding of the first.
fn f32_factors(inv: f64) -> [f32; 2] {
    let single = inv as f32;
    if single.is_finite() {
        return [single, 1.0];
    }
    let root = libm::sqrt(inv) as f32;
    [root, (inv / f64::from(root)) as f32]
}
