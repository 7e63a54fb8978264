//! Multiband noise: Cook & DeRose 2005, section 3.4 (`WMultibandNoise`), with a continuous
//! fade instead of integer band culling and with per-band decorrelating offsets.

use crate::Error;

/// The smallest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
pub const MIN_BAND: i32 = -1000;
/// The largest band frequency exponent `first_band + b + 1` a [`Bands`] may use.
///
/// The limits keep `N * 2^-exponent` a normal `f64`, which is what makes the coordinate
/// reduction of every band exact.
pub const MAX_BAND: i32 = 1000;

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
        let largest = weights.iter().fold(0.0f64, |m, w| m.max(f64::from(w.abs())));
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
        })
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

    /// How much of band `b` a pixel of footprint `2^s` keeps: `clamp(-(s + first_band + b), 0,
    /// 1)`. Equal to the paper's culling rule at integer `s` and continuous in between, so a
    /// band fades out instead of popping. `s = -inf` keeps every band, `s = +inf` none; a NaN
    /// `s` is treated as `-inf` (nothing culled), the footprint of an unfiltered lookup.
    #[inline]
    pub fn fade(&self, b: usize, s: f32) -> f32 {
        if s.is_nan() {
            return 1.0;
        }
        let j = f64::from(s) + f64::from(self.first_band) + b as f64;
        (-j).clamp(0.0, 1.0) as f32
    }
}

/// The decorrelating offset of the band with frequency exponent `exponent` along `axis`, in
/// `[0, n)` with a fraction of at most 8 bits (so adding it to a reduced coordinate is exact).
///
/// The offsets move each band off the lattice of the others (the paper's remedy for bands that
/// share the tile's grid); they depend only on the exponent, so a band looks the same in every
/// `Bands` that contains it.
#[inline]
pub(crate) fn band_offset(exponent: i32, axis: usize, n: usize) -> f64 {
    let mut z = (exponent as u32 as u64) << 8 | axis as u64;
    // splitmix64 finaliser
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    let steps = (n as u64) * 256;
    (z % steps) as f64 / 256.0
}
