//! Distribution control: normalised noise is close to a standard normal variable at every
//! point, so the normal CDF makes it uniform, its inverse gives coverage thresholds, and a
//! quantile table remaps it to any distribution (Cook & DeRose 2005, section 3: the tile is
//! built from Gaussian values by linear filters). Everything here is allocation-free and goes
//! through `libm`, so it is as deterministic as the noise itself.
//!
//! # What culling does to the distribution
//! [`Tile::multiband`](crate::Tile::multiband) and
//! [`Tile::multiband_projected`](crate::Tile::multiband_projected) have variance 1 only when
//! nothing is culled (`log2_width = f32::NEG_INFINITY`). Culled and fading bands still count in the
//! normalisation, by design: a distant surface fades towards the mean, as a filtered texture would,
//! and its values follow `N(0, σ²)` with `σ =` [`retained_std_dev`]`(bands, log2_width) < 1`.
//! [`to_uniform`] then gathers them around 0.5 and a mask `noise > t` with `t =
//! threshold_for_coverage(c)` covers less than `c` (more for `c > 0.5`): distant clouds thin out
//! instead of aliasing. To keep the coverage (or the uniform distribution) at every distance
//! instead, compare against `σ · t` (or remap `noise / σ`), guarding `σ = 0`, where every band is
//! culled and the noise is the constant 0.
//!
//! # Projected noise and one fixed normal
//! Projected noise is normalised by its variance averaged over positions *and* normal directions,
//! so it is `N(0, 1)` over a surface whose normals vary. Along one fixed normal the variance
//! depends a little on the direction, because the B-spline lattice is axis-aligned: measured for `N
//! = 32` tiles, about 3-5% above 1 for axis-aligned normals and 1-3% below along diagonals (`cargo
//! run --release -p wavelet-noise-bench --bin histogram` prints the figures). A flat, axis-aligned
//! plane therefore gets slightly more contrast than average; if that matters, measure the variance
//! along your normal and divide by its square root.

#[cfg(doc)]
use crate::Bands;
use crate::{BandSet, Error};

/// The standard normal CDF `Φ(x) = P(Z <= x)` in `f64`, through `libm::erfc`.
///
/// The lower tail is `erfc(-x/√2)/2` directly, so small probabilities keep their relative
/// precision down to `Φ(-38) ≈ 3e-316`; the upper half is `1 - erfc(x/√2)/2`. A NaN gives 0.5
/// (the image of the mean, as NaN coordinates give the mean 0); `±∞` give 1 and 0.
///
/// # Examples
/// ```
/// use wavelet_noise::distribution::normal_cdf;
/// assert_eq!(normal_cdf(0.0), 0.5);
/// assert!((normal_cdf(1.0) - 0.841_344_746_068_542_9).abs() < 1e-15);
/// assert!((normal_cdf(-10.0) / 7.619_853_024_160_527e-24 - 1.0).abs() < 1e-13);
/// ```
pub fn normal_cdf(x: f64) -> f64 {
    if x.is_nan() {
        0.5
    } else if x < 0.0 {
        0.5 * libm::erfc(-x * core::f64::consts::FRAC_1_SQRT_2)
    } else {
        1.0 - 0.5 * libm::erfc(x * core::f64::consts::FRAC_1_SQRT_2)
    }
}

/// Normalised noise made uniform on `[0, 1]`: the standard normal CDF, [`normal_cdf`] rounded
/// to `f32`.
///
/// Monotone non-decreasing in `v` and always in `[0, 1]`. A NaN gives 0.5. Values below about
/// -14 (and above about 5.4, where `1 - Φ(v)` is below half an `f32` ulp of 1) reach the ends.
///
/// Multiband noise with nothing culled is close to `N(0, 1)`, so `to_uniform` of it is close
/// to `U(0, 1)`; see the [module docs](self) for culled noise.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Tile};
/// use wavelet_noise::distribution::to_uniform;
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 4)?;
/// let bands = Bands::new(-2, [1.0, 0.7, 0.5, 0.35])?;
/// let u = to_uniform(tile.multiband([3.7f32, -1.2], &bands, f32::NEG_INFINITY));
/// assert!((0.0..=1.0).contains(&u));
/// assert_eq!(to_uniform(0.0), 0.5);
/// assert!(to_uniform(-1.0) < to_uniform(-0.5));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn to_uniform(v: f32) -> f32 {
    normal_cdf(f64::from(v)) as f32
}

/// Wichura's AS241 (`PPND16`) numerator and denominator for `|p - 0.5| <= 0.425`, in the
/// variable `0.180625 - (p - 0.5)²`, lowest degree first. The coefficients of all three
/// pieces are the published 20 digits, verbatim, so they can be checked against the paper.
#[allow(clippy::excessive_precision)]
const CENTRAL: ([f64; 8], [f64; 8]) = (
    [
        3.387_132_872_796_366_608_0,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ],
    [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083_0e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061_0e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561_0e3,
    ],
);

/// AS241 for `sqrt(-ln(min(p, 1 - p))) <= 5`, in the variable `r - 1.6`.
#[allow(clippy::excessive_precision)]
const INTERMEDIATE: ([f64; 8], [f64; 8]) = (
    [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_90,
        5.769_497_221_460_691_405_50,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_70e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_40e-4,
    ],
    [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_40,
        6.897_673_349_851_000_045_50e-1,
        1.481_039_764_274_800_745_90e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946_00e-4,
        1.050_750_071_644_416_843_24e-9,
    ],
);

/// AS241 for `sqrt(-ln(min(p, 1 - p))) > 5` (tails beyond about `1.4e-11`), in `r - 5`.
#[allow(clippy::excessive_precision)]
const FAR_TAIL: ([f64; 8], [f64; 8]) = (
    [
        6.657_904_643_501_103_777_20,
        5.463_784_911_164_114_369_90,
        1.784_826_539_917_291_335_80,
        2.965_605_718_285_048_912_30e-1,
        2.653_218_952_657_612_309_30e-2,
        1.242_660_947_388_078_438_60e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ],
    [
        1.0,
        5.998_322_065_558_879_376_90e-1,
        1.369_298_809_227_358_053_10e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591_00e-4,
        1.846_318_317_510_054_681_80e-5,
        1.421_511_758_316_445_888_70e-7,
        2.044_263_103_389_939_785_64e-15,
    ],
);

/// `num(x) / den(x)`, both by Horner's rule from the highest degree (plain multiply and add:
/// no fused multiply-add, so every platform rounds alike).
fn rational(coeffs: &([f64; 8], [f64; 8]), x: f64) -> f64 {
    let horner = |c: &[f64; 8]| c.iter().rev().fold(0.0, |acc, &k| acc * x + k);
    horner(&coeffs.0) / horner(&coeffs.1)
}

/// The inverse standard normal CDF `Φ⁻¹(p)`: the `x` with `P(Z <= x) = p`.
///
/// Wichura's algorithm AS241 (`PPND16`, Applied Statistics 37, 1988), a piecewise rational
/// approximation with relative error about `1e-16` over the whole of `(0, 1)`, down to the
/// smallest subnormal `p`. The lower tail is computed from `p` itself, so small probabilities
/// keep their precision; the upper tail from `1 - p`, which is exact in `f64`.
///
/// The result is always finite: `p <= 0` gives `-f64::MAX` and `p >= 1` gives `f64::MAX` (the
/// stand-ins for `∓∞`), and a NaN gives 0 (the median).
///
/// # Examples
/// ```
/// use wavelet_noise::distribution::inverse_normal_cdf;
/// assert_eq!(inverse_normal_cdf(0.5), 0.0);
/// assert!((inverse_normal_cdf(0.975) - 1.959_963_984_540_054).abs() < 1e-15);
/// assert!((inverse_normal_cdf(1e-300) + 37.047_096_299_361_2).abs() < 1e-13);
/// assert_eq!(inverse_normal_cdf(0.0), -f64::MAX);
/// ```
pub fn inverse_normal_cdf(p: f64) -> f64 {
    if p.is_nan() {
        return 0.0;
    }
    if p <= 0.0 {
        return -f64::MAX;
    }
    if p >= 1.0 {
        return f64::MAX;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        return q * rational(&CENTRAL, 0.180_625 - q * q);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = libm::sqrt(-libm::log(tail));
    let x = if r <= 5.0 {
        rational(&INTERMEDIATE, r - 1.6)
    } else {
        rational(&FAR_TAIL, r - 5.0)
    };
    if q < 0.0 {
        -x
    } else {
        x
    }
}

/// The threshold `t` with `P(Z > t) = c` for `Z ~ N(0, 1)`: the mask `noise > t` covers the
/// fraction `c` of a surface of normalised, unculled multiband noise (clouds, terrain masks,
/// dissolves).
///
/// `t = -Φ⁻¹(c)` through [`inverse_normal_cdf`] (from `c` itself, so small coverages keep
/// their precision), rounded to `f32`: within `1e-6` of the exact value for every `c` in
/// `(1e-6, 1 - 1e-6)`, and within half an `f32` ulp plus `1e-15` relative everywhere in
/// `(0, 1)`. The threshold decreases as `c` grows, from about 14.1 at the smallest positive
/// `f32` to about -5.3 at the largest `f32` below 1.
///
/// Outside `(0, 1)` the result is finite and means what the mask needs: `c <= 0` (and NaN)
/// give `f32::MAX`, which no noise value exceeds (the mask covers nothing); `c >= 1` gives
/// `-f32::MAX`, which every value the crate produces exceeds (the mask covers everything).
///
/// Culled bands lower the noise's variance and with it the coverage: see the
/// [module docs](self) for the compensation.
///
/// # Examples
/// ```
/// use wavelet_noise::distribution::{threshold_for_coverage, to_uniform};
/// let t = threshold_for_coverage(0.25);
/// assert!((t - 0.674_489_75).abs() < 1e-6);
/// // P(noise > t) = 1 - Φ(t) = 0.25.
/// assert!((1.0 - to_uniform(t) - 0.25).abs() < 1e-6);
/// assert_eq!(threshold_for_coverage(0.5), 0.0);
/// assert_eq!(threshold_for_coverage(0.0), f32::MAX);
/// ```
pub fn threshold_for_coverage(c: f32) -> f32 {
    if c.is_nan() || c <= 0.0 {
        return f32::MAX;
    }
    if c >= 1.0 {
        return -f32::MAX;
    }
    (-inverse_normal_cdf(f64::from(c))) as f32
}

/// The standard deviation of multiband noise at footprint `2^log2_width`: `sqrt(Σ_b
/// (w_b·fade_b(log2_width))²)` with the unit weights of `bands` and their fade: the paper's window
/// for [`Bands`] ([`Tile::multiband`](crate::Tile::multiband)), the set's own window for a
/// [`FootprintBands`](crate::FootprintBands)
/// ([`Tile::multiband_footprint`](crate::Tile::multiband_footprint)).
///
/// It is 1 with nothing culled and falls towards 0 as bands are culled (exactly 0 once all
/// are). Bands are nearly orthogonal, so the variance of the weighted sum is the sum of the
/// weighted variances to within their small cross-correlation. Divide the noise by it (if it
/// is not 0) to undo the fade of the distribution that culling causes.
///
/// # Examples
/// ```
/// use wavelet_noise::distribution::{retained_std_dev, threshold_for_coverage};
/// use wavelet_noise::Bands;
/// let bands = Bands::new(-1, [1.0, 0.5, 0.25, 0.125])?;
/// assert!((retained_std_dev(&bands, f32::NEG_INFINITY) - 1.0).abs() < 1e-6);
/// // A pixel of footprint 2^-1 keeps bands 0 and 1 only.
/// let sigma = retained_std_dev(&bands, -1.0);
/// let expected = ((1.0 + 0.25) / (1.0 + 0.25 + 0.0625 + 0.015625f32)).sqrt();
/// assert!((sigma - expected).abs() < 1e-6);
/// // The threshold that keeps 10% coverage at that distance.
/// let t = sigma * threshold_for_coverage(0.1);
/// assert!(t < threshold_for_coverage(0.1));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
pub fn retained_std_dev<const K: usize>(bands: &impl BandSet<K>, log2_width: f32) -> f32 {
    let bands = bands.footprint_bands();
    let weights = bands.bands().unit_weights();
    let mut sum = 0.0f64;
    for band in bands.shown::<f64>(log2_width) {
        let kept = f64::from(weights[band.index]) * f64::from(band.fade);
        sum += kept * kept;
    }
    libm::sqrt(sum) as f32
}

/// A table of `K` quantiles that remaps uniform values on `[0, 1]` to any target distribution
/// by linear interpolation: `values[i]` is the target's quantile at probability `i / (K - 1)`.
///
/// Feed it [`to_uniform`] of normalised noise ([`remap`](Self::remap) does both), and the
/// result follows the target distribution up to the table's resolution: its CDF is the target's
/// at every node and linear in between. Build it from an artist's sorted samples, a histogram,
/// an inverse CDF or the quantiles themselves; `K` must be at least 2 (a compile-time error
/// otherwise). The table is `[f32; K]` and lives wherever the caller puts it.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Tile};
/// use wavelet_noise::distribution::Quantiles;
/// // Terrain heights: mostly low ground, few peaks (an exponential distribution of mean 100).
/// let heights = Quantiles::<64>::from_inverse_cdf(|p| -100.0 * (1.0 - p.min(0.999)).ln())?;
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 9)?;
/// let bands = Bands::new(-3, [1.0, 0.6, 0.36, 0.2])?;
/// let noise = tile.multiband([12.5f32, 3.25], &bands, f32::NEG_INFINITY);
/// let h = heights.remap(noise);
/// assert!((0.0..=691.0).contains(&h));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantiles<const K: usize> {
    values: [f32; K],
}

impl<const K: usize> Quantiles<K> {
    /// Naming it checks `K >= 2` at compile time: interpolation needs two nodes.
    const NODES: usize = {
        assert!(K >= 2, "Quantiles: K must be at least 2");
        K
    };

    /// The table with quantiles `values` at probabilities `0, 1/(K-1), …, 1`.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a NaN or infinite value, [`Error::Unsorted`] if a value
    /// is smaller than the one before it (equal values are fine: they make an atom).
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// // Uniform on [-1, 3].
    /// let q = Quantiles::from_values([-1.0, 3.0])?;
    /// assert_eq!(q.apply(0.25), 0.0);
    /// assert!(Quantiles::from_values([0.0, 2.0, 1.0]).is_err());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    ///
    /// `K` below 2 does not compile:
    /// ```compile_fail,E0080
    /// let q = wavelet_noise::Quantiles::from_values([1.0]);
    /// ```
    pub fn from_values(values: [f32; K]) -> Result<Self, Error> {
        let _ = Self::NODES;
        check_sorted("values", &values)?;
        Ok(Quantiles { values })
    }

    /// The table of `inverse_cdf` at the `K` probabilities `i / (K - 1)`, `0` and `1` included.
    ///
    /// A distribution with unbounded support has infinite quantiles at 0 or 1: clamp `p` in the
    /// closure to the tail probability you want to keep (the output then reaches at most that
    /// quantile). The closure is called once per node, in increasing order of `p`.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] if a quantile is NaN, infinite or outside the `f32` range;
    /// [`Error::Unsorted`] if the quantiles decrease.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::{inverse_normal_cdf, Quantiles};
    /// // N(2, 0.5²), keeping the tails out to 1e-4.
    /// let q = Quantiles::<256>::from_inverse_cdf(|p| {
    ///     2.0 + 0.5 * inverse_normal_cdf(p.clamp(1e-4, 1.0 - 1e-4))
    /// })?;
    /// assert!((q.apply(0.5) - 2.0).abs() < 1e-6);
    /// assert!((q.remap(1.0) - 2.5).abs() < 1e-3);
    /// // Unbounded without the clamp:
    /// assert!(Quantiles::<8>::from_inverse_cdf(|p| -(1.0 - p).ln()).is_err());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn from_inverse_cdf<F: FnMut(f64) -> f64>(mut inverse_cdf: F) -> Result<Self, Error> {
        let nodes = Self::NODES;
        let mut values = [0.0f32; K];
        for (i, v) in values.iter_mut().enumerate() {
            let x = inverse_cdf(node_probability(i, nodes));
            if !(x.is_finite() && x.abs() <= f64::from(f32::MAX)) {
                return Err(Error::NonFiniteValue {
                    which: "inverse_cdf",
                    index: i,
                });
            }
            *v = x as f32;
        }
        Self::from_values(values)
    }

    /// The empirical quantiles of `samples`, which must be sorted in non-decreasing order
    /// (see [`from_samples`](Self::from_samples) to sort them in place).
    ///
    /// Node `i` interpolates linearly between the order statistics around position
    /// `i·(n-1)/(K-1)` (Hyndman and Fan's definition 7, the default of R and NumPy), computed
    /// in exact integer arithmetic; the ends are the smallest and largest sample. A single
    /// sample gives a constant table.
    ///
    /// # Errors
    /// [`Error::EmptyDistribution`] for no samples, [`Error::NonFiniteValue`] for a NaN or
    /// infinite one, [`Error::Unsorted`] if they are not in order.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// let q = Quantiles::<3>::from_sorted_samples(&[0.0, 1.0, 1.0, 2.0, 10.0])?;
    /// assert_eq!(q.values(), &[0.0, 1.0, 10.0]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn from_sorted_samples(samples: &[f32]) -> Result<Self, Error> {
        let nodes = Self::NODES;
        if samples.is_empty() {
            return Err(Error::EmptyDistribution);
        }
        check_sorted("samples", samples)?;
        let last = samples.len() - 1;
        let mut values = [0.0f32; K];
        for (i, v) in values.iter_mut().enumerate() {
            // Position i·last/(K-1) as whole part and remainder: exact for any length.
            let scaled = i as u128 * last as u128;
            let whole = (scaled / (nodes - 1) as u128) as usize;
            let rest = (scaled % (nodes - 1) as u128) as f64 / (nodes - 1) as f64;
            *v = if whole >= last {
                samples[last]
            } else {
                lerp(samples[whole], samples[whole + 1], rest)
            };
        }
        Ok(Quantiles { values })
    }

    /// [`from_sorted_samples`](Self::from_sorted_samples) after sorting `samples` in place
    /// (`sort_unstable_by` from `core`: no allocation).
    ///
    /// # Errors
    /// As [`from_sorted_samples`](Self::from_sorted_samples), except that order is never an
    /// error; NaN and infinite samples are reported at their position before sorting.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// let mut painted = [3.0, 0.5, 2.0, 0.5, 1.0];
    /// let q = Quantiles::<5>::from_samples(&mut painted)?;
    /// assert_eq!(q.values(), &[0.5, 0.5, 1.0, 2.0, 3.0]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn from_samples(samples: &mut [f32]) -> Result<Self, Error> {
        check_finite("samples", samples)?;
        samples.sort_unstable_by(f32::total_cmp);
        Self::from_sorted_samples(samples)
    }

    /// The quantiles of a histogram: bin `j` spans `edges[j]..edges[j + 1]` and holds the mass
    /// `weights[j]` (counts or any non-negative weights), spread uniformly over the bin.
    ///
    /// The CDF is then piecewise linear and node `i` is its exact inverse at `i / (K - 1)`
    /// (the smallest such value, so empty bins are skipped); the ends are the edges of the
    /// first and last bins with mass. Equal edges make a bin of zero width: an atom.
    ///
    /// # Errors
    /// [`Error::HistogramShape`] unless `edges.len() == weights.len() + 1`;
    /// [`Error::NonFiniteValue`] for a NaN or infinite edge or weight; [`Error::Unsorted`] for
    /// decreasing edges; [`Error::NegativeWeight`]; [`Error::EmptyDistribution`] for no bins or
    /// zero total weight.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// // Half of the mass in [0, 1], the other half in [1, 3].
    /// let q = Quantiles::<5>::from_histogram(&[0.0, 1.0, 3.0], &[10.0, 10.0])?;
    /// assert_eq!(q.values(), &[0.0, 0.5, 1.0, 2.0, 3.0]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn from_histogram(edges: &[f32], weights: &[f32]) -> Result<Self, Error> {
        let nodes = Self::NODES;
        if edges.len() != weights.len() + 1 {
            return Err(Error::HistogramShape {
                edges: edges.len(),
                weights: weights.len(),
            });
        }
        check_finite("edges", edges)?;
        check_sorted("edges", edges)?;
        check_finite("weights", weights)?;
        if let Some(index) = weights.iter().position(|&w| w < 0.0) {
            return Err(Error::NegativeWeight { index });
        }
        let total: f64 = weights.iter().map(|&w| f64::from(w)).sum();
        if total <= 0.0 {
            return Err(Error::EmptyDistribution);
        }
        let first = weights.iter().position(|&w| w > 0.0).unwrap_or(0);
        let last = weights.iter().rposition(|&w| w > 0.0).unwrap_or(0);
        let mut values = [0.0f32; K];
        values[0] = edges[first];
        values[nodes - 1] = edges[last + 1];
        // One walk over the bins: `below` is the mass of bins before `bin`.
        let (mut bin, mut below) = (first, 0.0f64);
        for (i, v) in values.iter_mut().enumerate().take(nodes - 1).skip(1) {
            let target = total * node_probability(i, nodes);
            while bin < last && below + f64::from(weights[bin]) < target {
                below += f64::from(weights[bin]);
                bin += 1;
            }
            let w = f64::from(weights[bin]);
            let fraction = if w > 0.0 {
                ((target - below) / w).clamp(0.0, 1.0)
            } else {
                0.0
            };
            *v = lerp(edges[bin], edges[bin + 1], fraction);
        }
        Ok(Quantiles { values })
    }

    /// The quantiles, at probabilities `i / (K - 1)`.
    pub fn values(&self) -> &[f32; K] {
        &self.values
    }

    /// The target value for the uniform value `u`: linear interpolation between the nodes
    /// around `u·(K-1)`.
    ///
    /// Monotone non-decreasing in `u`; `u` is clamped to `[0, 1]`, so the result always lies in
    /// `values()[0]..=values()[K-1]`. A NaN gives the median, `apply(0.5)`, as
    /// [`to_uniform`] maps NaN to 0.5.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// let q = Quantiles::from_values([0.0, 1.0, 4.0])?;
    /// assert_eq!(q.apply(0.75), 2.5);
    /// assert_eq!(q.apply(7.0), 4.0);
    /// assert_eq!(q.apply(f32::NAN), 1.0);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn apply(&self, u: f32) -> f32 {
        let nodes = Self::NODES;
        let u = if u.is_nan() { 0.5 } else { u.clamp(0.0, 1.0) };
        let x = f64::from(u) * (nodes - 1) as f64;
        let i = (x as usize).min(nodes - 2);
        lerp(self.values[i], self.values[i + 1], x - i as f64)
    }

    /// Normalised noise remapped to the target distribution: `apply(to_uniform(noise))`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::distribution::Quantiles;
    /// // Uniform on [10, 20]: the mean of the noise lands on the middle.
    /// let q = Quantiles::from_values([10.0, 20.0])?;
    /// assert_eq!(q.remap(0.0), 15.0);
    /// assert!(q.remap(-1.0) < q.remap(1.0));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn remap(&self, noise: f32) -> f32 {
        self.apply(to_uniform(noise))
    }
}

/// The probability of node `i` of `nodes`: `i / (nodes - 1)`, exactly 0 and 1 at the ends.
fn node_probability(i: usize, nodes: usize) -> f64 {
    i as f64 / (nodes - 1) as f64
}

/// `lo + t·(hi - lo)` in `f64` for `t` in `[0, 1]`, clamped to `[lo, hi]` so that rounding
/// can never leave the interval (which keeps tables and their interpolation monotone), and
/// exactly `hi` at `t = 1`: `hi - lo` is not exact in `f64` when the two are far apart in
/// magnitude (`-3e38` and `1`), and `lo + (hi - lo)` would then miss `hi`.
fn lerp(lo: f32, hi: f32, t: f64) -> f32 {
    if t >= 1.0 {
        return hi;
    }
    let (a, b) = (f64::from(lo), f64::from(hi));
    let v = (a + t * (b - a)) as f32;
    // `f32::clamp` without its assertion `lo <= hi` (a panic path the optimiser cannot remove
    // for a table it cannot see is sorted): the same comparisons, the same value.
    if v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

fn check_finite(which: &'static str, values: &[f32]) -> Result<(), Error> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFiniteValue { which, index }),
        None => Ok(()),
    }
}

fn check_sorted(which: &'static str, values: &[f32]) -> Result<(), Error> {
    check_finite(which, values)?;
    match values.windows(2).position(|w| w[1] < w[0]) {
        Some(i) => Err(Error::Unsorted {
            which,
            index: i + 1,
        }),
        None => Ok(()),
    }
}
