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
/// `[0, n)` in steps of 1/256.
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
    pub(crate) fn denominator(&self) -> f64 {
        f64::from(self.denominator)
    }

    /// `A x / m` for the first `D <= 3` axes, summed in axis order.
    #[inline]
    pub(crate) fn rotate<const D: usize>(&self, x: [f64; D]) -> [f64; D] {
        let m = self.denominator();
        let mut y = [0.0f64; D];
        for (row, out) in self.matrix.iter().zip(y.iter_mut()) {
            let mut sum = 0.0f64;
            for (&a, &v) in row.iter().zip(&x) {
                sum += f64::from(a) * v;
            }
            *out = sum / m;
        }
        y
    }

    /// The inverse rotation, `Aᵀ x / m` (the transpose, as the rotation is orthogonal), summed
    /// in axis order: turns a gradient taken in band coordinates back to the input's axes.
    #[inline]
    pub(crate) fn rotate_back(&self, x: [f64; 3]) -> [f64; 3] {
        let m = self.denominator();
        core::array::from_fn(|column| {
            let mut sum = 0.0f64;
            for (row, &v) in self.matrix.iter().zip(&x) {
                sum += f64::from(row[column]) * v;
            }
            sum / m
        })
    }
}
