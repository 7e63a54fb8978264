//! The noise tile: Cook & DeRose 2005, section 3.2 and appendix 1 (`GenerateNoiseTile`),
//! built in the caller's buffer with O(N) stack and nothing else.

use rand_core::Rng;
use rand_pcg::Pcg32;

use crate::bands::{band_offset, band_rotation, BandRotation, Bands, Decorrelation};
use crate::coord::{reduce, reduce_scaled, Coord};
use crate::filter::{downsample_lanes, upsample_lanes, LANES};
use crate::gaussian::{Gaussians, SEED_STREAM};
use crate::projected::{projected_value, unit_normal};
use crate::sample::Stencil;
use crate::{variance, Error, GenerateOptions};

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
#[derive(Clone, Debug)]
pub struct Tile<S, const N: usize, const D: usize> {
    storage: S,
    variance: f32,
    projected_variance: f32,
    inv_std: f64,
    inv_std_projected: f64,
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

impl<S: AsRef<[f32]> + AsMut<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// Fill `buffer` with the tile for `seed`.
    ///
    /// The tile is the paper's: `N^D` standard normal values `R`, minus what the
    /// half-resolution grid represents of them (downsample and upsample along every axis), plus
    /// a copy of itself shifted by an odd offset on every axis: `N/2 + 1` if `N/2` is even (the
    /// paper's rule), `N/2 + 2` if `N/2` is odd and `N > 2` (a shift by exactly half the period
    /// would make the tile invariant under it). The same
    /// `(N, D, seed)` gives the same bits on every platform and build, whatever `buffer` held.
    ///
    /// The random stream is PCG32 with state `seed` and stream [`SEED_STREAM`]; this is
    /// [`generate_with_rng`](Self::generate_with_rng) with that generator.
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values.
    ///
    /// `N = 2` in 1D does not compile (there is no band to build):
    /// ```compile_fail
    /// let tile = wavelet_noise::Tile::<_, 2, 1>::generate([0.0f32; 2], 1);
    /// ```
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::Tile;
    /// let mut storage = vec![0.0f32; 32 * 32 * 32];
    /// let tile = Tile::<_, 32, 3>::generate(&mut storage[..], 1)?;
    /// assert!((tile.variance() - 0.19).abs() < 0.02);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn generate(buffer: S, seed: u64) -> Result<Self, Error> {
        Self::generate_with_rng(buffer, &mut Pcg32::new(seed, SEED_STREAM))
    }

    /// Fill `buffer` with a tile whose Gaussian values come from `rng`.
    ///
    /// The generator is cloned once: the copy replays the same values after the coarse part
    /// has been computed in place, which is what lets the tile be built in the caller's buffer
    /// alone (the published code needs three buffers). `rng` advances past the `N^D` normal
    /// values it supplied (`N^D` 64-bit words).
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values; `rng` is untouched
    /// then.
    pub fn generate_with_rng<R: Rng + Clone>(buffer: S, rng: &mut R) -> Result<Self, Error> {
        Self::generate_with_rng_options(buffer, rng, &GenerateOptions::new())
    }

    /// [`generate`](Self::generate) with the construction `options` asks for (the analysis
    /// filter). The default options give the same bits as `generate`.
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::filter::{AnalysisFilter, Truncation};
    /// use wavelet_noise::{GenerateOptions, Tile};
    /// let a = Tile::<_, 16, 2>::generate_with([0.0f32; 256], 9, &GenerateOptions::new())?;
    /// let b = Tile::<_, 16, 2>::generate([0.0f32; 256], 9)?;
    /// assert_eq!(a.coefficients(), b.coefficients());
    /// let short = GenerateOptions::new().with_filter(AnalysisFilter::exact(8, Truncation::Rescale)?);
    /// let c = Tile::<_, 16, 2>::generate_with([0.0f32; 256], 9, &short)?;
    /// assert_ne!(a.coefficients(), c.coefficients());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn generate_with(buffer: S, seed: u64, options: &GenerateOptions) -> Result<Self, Error> {
        Self::generate_with_rng_options(buffer, &mut Pcg32::new(seed, SEED_STREAM), options)
    }

    /// [`generate_with_rng`](Self::generate_with_rng) with the construction `options` asks for.
    ///
    /// # Errors
    /// [`Error::BufferLength`] unless `buffer` holds exactly `N^D` values; `rng` is untouched
    /// then.
    pub fn generate_with_rng_options<R: Rng + Clone>(
        mut buffer: S,
        rng: &mut R,
        options: &GenerateOptions,
    ) -> Result<Self, Error> {
        let () = Self::HAS_BAND;
        Self::check_len(buffer.as_ref().len())?;
        let coeffs = buffer.as_mut();
        let mut replay = rng.clone();
        // Step 1: the random values.
        let mut gauss = Gaussians::new(rng);
        for c in coeffs.iter_mut() {
            *c = gauss.next_value();
        }
        // Steps 2 and 3: the coarse part, in place, axis by axis.
        for axis in 0..D {
            project_to_coarse_along::<N>(coeffs, axis, options.filter.taps());
        }
        // Step 4: noise = R - coarse, with R replayed from the cloned generator.
        let mut gauss = Gaussians::new(&mut replay);
        for c in coeffs.iter_mut() {
            *c = gauss.next_value() - *c;
        }
        add_odd_offset_copy::<N, D>(coeffs);
        Ok(Self::with_statistics(buffer, options.projected_variance))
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
        let coeffs = storage.as_ref();
        let plain = variance::plain_variance::<N, D>(coeffs);
        let projected = if D == 3 && with_projected {
            variance::projected_variance(coeffs, N, plain)
        } else {
            0.0
        };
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

    /// Multiband noise: `Σ_b w_b · fade_b(s) · noise(p · 2^(first_band + b + 1) + o_b)`,
    /// divided by the tile's single-band standard deviation.
    ///
    /// `s` is log2 of the pixel's footprint in units of `p`: band `b` keeps the fraction
    /// [`Bands::fade`] of its weight, and bands that are culled completely are not evaluated.
    /// `s = f32::NEG_INFINITY` keeps every band; a NaN `s` does too. With nothing culled the
    /// output has variance 1; culled bands still count in the normalisation, so distant
    /// surfaces fade towards the mean as a filtered texture would. `o_b` is a fixed
    /// pseudo-random offset per band that keeps the bands off each other's lattice; with
    /// [`Decorrelation::Rotations`](crate::Decorrelation) each band's point is also rotated.
    ///
    /// A NaN or infinite coordinate gives `0.0`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = Bands::new(-4, [1.0, 0.7, 0.5, 0.35])?;
    /// let all = tile.multiband([10.3f32, -4.2], &bands, f32::NEG_INFINITY);
    /// // Band b is kept while s + first_band + b < 0: at a footprint of 2^4 units none is.
    /// assert_eq!(tile.multiband([10.3f32, -4.2], &bands, 4.0), 0.0);
    /// assert!(all != 0.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband<T: Coord, const K: usize>(&self, p: [T; D], bands: &Bands<K>, s: f32) -> f32 {
        let p = p.map(Coord::to_f64);
        if p.iter().any(|x| !x.is_finite()) {
            return 0.0;
        }
        let c = self.coefficients_exact();
        let mut sum = 0.0f64;
        for (b, &w) in bands.unit_weights().iter().enumerate() {
            let weight = w * bands.fade(b, s);
            if weight == 0.0 {
                continue;
            }
            let r = band_point::<N, D>(p, bands.exponent(b), bands.decorrelation());
            sum += f64::from(weight) * f64::from(Stencil::at(r, N).value(c));
        }
        (sum * self.inv_std) as f32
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
        match (reduced::<T, N, 3>(p), unit_normal(normal)) {
            (Some(r), Some(n)) => projected_value(self.coefficients(), N, r, n),
            _ => 0.0,
        }
    }

    /// Multiband projected noise: [`multiband`](Self::multiband) with each band evaluated by
    /// [`sample_projected`](Self::sample_projected), normalised by the projected variance.
    pub fn multiband_projected<T: Coord, const K: usize>(
        &self,
        p: [T; 3],
        normal: [f32; 3],
        bands: &Bands<K>,
        s: f32,
    ) -> f32 {
        let p = p.map(Coord::to_f64);
        let normal = match unit_normal(normal) {
            Some(n) if p.iter().all(|x| x.is_finite()) => n,
            _ => return 0.0,
        };
        let c = self.coefficients();
        let mut sum = 0.0f64;
        for (b, &w) in bands.unit_weights().iter().enumerate() {
            let weight = w * bands.fade(b, s);
            if weight == 0.0 {
                continue;
            }
            let (exponent, decorrelation) = (bands.exponent(b), bands.decorrelation());
            let r = band_point::<N, 3>(p, exponent, decorrelation);
            let n = band_normal(normal, exponent, decorrelation);
            sum += f64::from(weight) * f64::from(projected_value(c, N, r, n));
        }
        (sum * self.inv_std_projected) as f32
    }
}

/// `p` reduced into `[0, N)^D`, or `None` if a coordinate is not finite.
#[inline]
fn reduced<T: Coord, const N: usize, const D: usize>(p: [T; D]) -> Option<[f64; D]> {
    // Loops rather than `array::map`, which the compiler leaves out of line here.
    let mut r = [0.0f64; D];
    for (r, x) in r.iter_mut().zip(p) {
        *r = x.to_f64();
        if !r.is_finite() {
            return None;
        }
    }
    for r in r.iter_mut() {
        *r = reduce(*r, N as f64);
    }
    Some(r)
}

/// The reduced point at which band `exponent` is evaluated: `p · 2^exponent`, reduced, plus
/// the band's offset, reduced again. The sum rounds at most once, at the ulp of `2N` (below
/// 1e-12 for every supported N), far under what the `f32` weights resolve.
///
/// With a band rotation `A / m` the scaled point is reduced modulo `m N` (exactly), rotated
/// and reduced modulo `N`: the rotation maps `(m N)Z^D` into `N Z^D`, so this is the rotated
/// point modulo `N`, without seams.
#[inline]
fn band_point<const N: usize, const D: usize>(
    p: [f64; D],
    exponent: i32,
    decorrelation: Decorrelation,
) -> [f64; D] {
    match band_rotation(decorrelation, exponent, D) {
        Some(rotation) => rotated_band_point::<N, D>(p, exponent, &rotation),
        None => core::array::from_fn(|axis| band_coordinate::<N>(p[axis], exponent, axis)),
    }
}

/// [`band_point`] for a band whose rotation the caller already has (curl noise needs it again
/// to turn its gradients back).
#[inline]
pub(crate) fn rotated_band_point<const N: usize, const D: usize>(
    p: [f64; D],
    exponent: i32,
    rotation: &BandRotation,
) -> [f64; D] {
    let period = rotation.denominator() * N as f64;
    let scaled = p.map(|x| reduce_scaled(x, exponent, period));
    let mut r = rotation.rotate(scaled).map(|x| reduce(x, N as f64));
    for (axis, x) in r.iter_mut().enumerate() {
        *x = reduce(*x + band_offset(exponent, axis, N), N as f64);
    }
    r
}

/// The normal of projected band `exponent`: `normal` turned by the band's rotation, if any.
#[inline]
pub(crate) fn band_normal(
    normal: [f32; 3],
    exponent: i32,
    decorrelation: Decorrelation,
) -> [f32; 3] {
    match band_rotation(decorrelation, exponent, 3) {
        Some(rotation) => rotation.rotate(normal.map(f64::from)).map(|x| x as f32),
        None => normal,
    }
}

/// One coordinate of [`band_point`]: each axis is reduced on its own, which is what lets a
/// batched fill share the work of an axis between the points that have the same coordinate.
#[inline]
pub(crate) fn band_coordinate<const N: usize>(x: f64, exponent: i32, axis: usize) -> f64 {
    let x = reduce_scaled(x, exponent, N as f64);
    reduce(x + band_offset(exponent, axis, N), N as f64)
}

/// Replace every row along `axis` by its coarse part, `upsample(downsample(row))`.
///
/// Rows are independent, so [`LANES`] of them are filtered side by side: along axis 0 that
/// many consecutive rows (gathered across), along the strided axes that many neighbouring
/// columns, which turns the cache-hostile stride-`N^axis` walk into reads of whole lines.
/// Every row gets exactly the arithmetic of the one-row filters (`64 N` bytes of stack).
pub(crate) fn project_to_coarse_along<const N: usize>(
    coeffs: &mut [f32],
    axis: usize,
    taps: &[f32],
) {
    let stride = N.pow(axis as u32);
    let span = stride * N;
    let mut rows = [[0.0f32; LANES]; N];
    let mut half = [[0.0f32; LANES]; N];
    let mut filter =
        |rows: &mut [[f32; LANES]; N]| coarse_part_of_lanes::<N>(rows, &mut half, taps);
    if axis == 0 {
        for first in (0..coeffs.len()).step_by(N * LANES) {
            let lanes = LANES.min((coeffs.len() - first) / N);
            for (j, lane_values) in rows.iter_mut().enumerate() {
                for (l, v) in lane_values.iter_mut().enumerate().take(lanes) {
                    *v = coeffs[first + l * N + j];
                }
            }
            filter(&mut rows);
            for (j, lane_values) in rows.iter().enumerate() {
                for (l, v) in lane_values.iter().enumerate().take(lanes) {
                    coeffs[first + l * N + j] = *v;
                }
            }
        }
        return;
    }
    for outer in (0..coeffs.len()).step_by(span) {
        for inner in (0..stride).step_by(LANES) {
            let lanes = LANES.min(stride - inner);
            let start = outer + inner;
            for (j, lane_values) in rows.iter_mut().enumerate() {
                let at = start + j * stride;
                lane_values[..lanes].copy_from_slice(&coeffs[at..at + lanes]);
            }
            filter(&mut rows);
            for (j, lane_values) in rows.iter().enumerate() {
                let at = start + j * stride;
                coeffs[at..at + lanes].copy_from_slice(&lane_values[..lanes]);
            }
        }
    }
}

/// `upsample(downsample(row))` of the [`LANES`] rows held lane-wise in `rows`, in place.
#[inline]
pub(crate) fn coarse_part_of_lanes<const N: usize>(
    rows: &mut [[f32; LANES]; N],
    half: &mut [[f32; LANES]; N],
    taps: &[f32],
) {
    downsample_lanes(taps, &rows[..], &mut half[..N / 2]);
    upsample_lanes(&half[..N / 2], &mut rows[..]);
}

/// The odd offset: `N/2 + 1` if `N/2` is even (the paper's rule), `N/2 + 2` if it is odd.
///
/// The paper keeps an odd `N/2` as it is, but a copy shifted by exactly half the period makes
/// the sum invariant under that shift (`x` and `x + N/2` get the same two terms), so a tile of
/// size `N = 2 (mod 4)` would repeat itself along the diagonal. `N = 2` has no other odd
/// offset.
pub(crate) const fn odd_offset(n: usize) -> usize {
    let o = n / 2;
    if o.is_multiple_of(2) {
        o + 1
    } else if n > 2 {
        o + 2
    } else {
        o
    }
}

const fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// `noise[x] += noise[(x + o) mod N]` on every axis at once, in place.
///
/// Adding a copy shifted by an odd amount evens out the variance difference between even and
/// odd coefficient positions that the downsample/upsample pair leaves. The shift permutes the
/// rows along axis 0 (each row moves by `o` on axes 1.. and rotates by `o` within itself), so
/// the add walks the cycles of that permutation and keeps one row of the cycle on the stack:
/// no second buffer is needed.
pub(crate) fn add_odd_offset_copy<const N: usize, const D: usize>(coeffs: &mut [f32]) {
    let o = odd_offset(N);
    let rows = coeffs.len() / N;
    // Every cycle of the row shift passes exactly once through a row whose axis-1 coordinate
    // is below gcd(o, N) (for D = 1 the single row is its own cycle).
    let cycle_starts = if D == 1 { 1 } else { gcd(o, N) };
    let shift_row = |r: usize| -> usize {
        let (mut r, mut out, mut stride) = (r, 0, 1);
        for _ in 1..D {
            out += ((r % N + o) % N) * stride;
            r /= N;
            stride *= N;
        }
        out
    };
    let mut first = [0.0f32; N];
    for start in 0..rows {
        if D > 1 && start % N >= cycle_starts {
            continue;
        }
        first.copy_from_slice(&coeffs[start * N..start * N + N]);
        let mut cur = start;
        loop {
            let next = shift_row(cur);
            for x in 0..N {
                let src = if next == start {
                    first[(x + o) % N]
                } else {
                    coeffs[next * N + (x + o) % N]
                };
                coeffs[cur * N + x] += src;
            }
            if next == start {
                break;
            }
            cur = next;
        }
    }
}

// Crate-internal access for the footprint-driven kernels (src/footprint.rs, src/curl.rs), which
// evaluate bands one by one as `multiband` does.
impl<S, const N: usize, const D: usize> Tile<S, N, D> {
    /// The reduced point at which band `exponent` is evaluated, as in `multiband`.
    #[inline]
    pub(crate) fn band_point(p: [f64; D], exponent: i32, decorrelation: Decorrelation) -> [f64; D] {
        band_point::<N, D>(p, exponent, decorrelation)
    }
}
