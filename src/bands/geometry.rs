//! Where a band is evaluated: the band's point (the input scaled by `2^exponent`, reduced
//! exactly and offset), and with [`Decorrelation::Rotations`] its rotation.

use super::{Band, Decorrelation};
use crate::coord::{exact_reciprocal, reduce, reduce_lane, reduce_scaled};
use crate::float::Real;

/// A shown band at a point: the reduced point at which it is evaluated, and its rotation
/// (with [`Decorrelation::Rotations`] in 2D and 3D).
pub(crate) struct BandAt<const D: usize, F> {
    pub(crate) point: [F; D],
    pub(crate) rotation: Option<BandRotation>,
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
pub(super) fn band_points<const N: usize, const D: usize, const K: usize, F: Real>(
    p: [F; D],
    exponents: &[i32; K],
    count: usize,
) -> Option<[[F; K]; D]> {
    let mut points = [[F::ZERO; K]; D];
    let mut near = true;
    for (axis, (&x, points)) in crate::indexed(p.iter().zip(&mut points)) {
        // The lanes of shown bands only: culled bands cost nothing.
        for (&e, point) in exponents.iter().zip(points.iter_mut()).take(count) {
            let (w, w_near) = band_lane::<N, F>(x, e, band_offset::<F>(e, axis, N));
            near &= w_near;
            *point = w;
        }
    }
    near.then_some(points)
}

/// `band` at the (finite) point `p`: the reduced point at which it is evaluated, `p · 2^exponent`,
/// reduced, plus the band's offset, reduced again. In `f64` the point rounds at most twice (the
/// reduction of a negative coordinate, at the ulp of `N`, and the offset's sum, at the ulp of
/// `2N`: below 1e-12 for every supported N), far under what the `f32` weights resolve; in `f32`
/// these are the roundings docs/numerical-guarantees.md bounds.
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
            for ((r, &x), axis) in point.iter_mut().zip(&p).zip(0..D) {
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

/// One coordinate of a band point without a rotation (see [`band_at`]): each axis is reduced on its
/// own, which is what lets a batched fill share the work of an axis between the points that have
/// the same coordinate.
#[inline(always)]
pub(crate) fn band_coordinate<const N: usize, F: Real>(x: F, exponent: i32, axis: usize) -> F {
    let offset = band_offset::<F>(exponent, axis, N);
    match band_lane::<N, F>(x, exponent, offset) {
        (w, true) => w,
        _ => {
            let n = F::from_usize(N);
            let x = reduce_scaled(x, exponent, n);
            reduce(x + offset, n)
        }
    }
}

/// [`band_coordinate`] without a branch on `x` (see [`reduce_lane`]), given the band's `offset`
/// along the axis ([`band_offset`]), and whether it has its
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
fn band_lane<const N: usize, F: Real>(x: F, exponent: i32, offset: F) -> (F, bool) {
    let ([w], near) = band_lanes::<N, 1, F>(&[x], exponent, offset);
    (w, near)
}

/// [`band_lane`] of `L` coordinates of one axis in one band, written lane-wise (the branches
/// are on the band only) so that it runs as vector arithmetic; the second value is whether
/// every lane has its bits.
#[inline(always)]
pub(crate) fn band_lanes<const N: usize, const L: usize, F: Real>(
    x: &[F; L],
    exponent: i32,
    offset: F,
) -> ([F; L], bool) {
    let n = F::from_usize(N);
    let (lowest, highest) = F::LANE_EXPONENTS;
    if exponent < lowest || exponent > highest {
        return ([F::ZERO; L], false);
    }
    let mut w = [F::ZERO; L];
    let mut near = true;
    // A branch on the band, not the point: the same way for every point in a band loop.
    let first =
        (exponent >= 0).then(|| (n * F::pow2(-exponent), exact_reciprocal::<N, F>(exponent)));
    let scale = F::pow2(exponent);
    let reciprocal = exact_reciprocal::<N, F>(0);
    for (&x, w) in x.iter().zip(&mut w) {
        let (base, first_near) = match first {
            Some((period, reciprocal)) => reduce_lane(x, period, reciprocal),
            None => (x, true),
        };
        let (r, r_near) = reduce_lane(base * scale, n, reciprocal);
        // reduce(r + offset, N) for r + offset in [0, 2N): its quotient is in [1, 2) or rounds
        // up to 2, and either way it leaves the exact r + offset - N.
        let z = r + offset;
        *w = if z < n { z } else { z - n };
        near &= first_near & r_near & (*w < n);
    }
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
        2 => PLANE_MATRICES.get(index).copied(),
        3 => SPACE_MATRICES.get(index).copied(),
        _ => None,
    }
}

/// The matrices of [`PLANE_ROTATIONS`] and [`SPACE_ROTATIONS`], computed at compile time
/// (so no integer arithmetic is left at run time to overflow).
const PLANE_MATRICES: [BandRotation; 8] = {
    let mut out = [BandRotation {
        matrix: [[0; 3]; 3],
        denominator: 1,
    }; 8];
    let mut i = 0;
    while i < 8 {
        let (a, b, c) = PLANE_ROTATIONS[i];
        out[i] = BandRotation {
            matrix: [[a, -b, 0], [b, a, 0], [0, 0, c]],
            denominator: c,
        };
        i += 1;
    }
    out
};

/// See [`PLANE_MATRICES`]: the rotation matrix of the quaternion `(w, x, y, z)`, scaled by
/// its squared norm.
const SPACE_MATRICES: [BandRotation; 8] = {
    let mut out = [BandRotation {
        matrix: [[0; 3]; 3],
        denominator: 1,
    }; 8];
    let mut i = 0;
    while i < 8 {
        let [w, x, y, z] = SPACE_ROTATIONS[i];
        out[i] = BandRotation {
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
        };
        i += 1;
    }
    out
};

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

    /// [`rotate_back`](Self::rotate_back) for the first `D <= 3` axes (a plane rotation's third
    /// row and column are zero off the diagonal, so its 2D inverse is the 2x2 block's transpose).
    #[inline]
    pub(crate) fn rotate_back_axes<const D: usize, F: Real>(&self, x: [F; D]) -> [F; D] {
        let m = self.denominator::<F>();
        let mut y = [F::ZERO; D];
        for (column, out) in y.iter_mut().enumerate() {
            let mut sum = F::ZERO;
            for (row, &v) in self.matrix.iter().zip(&x) {
                sum += F::from_small(row.get(column).copied().unwrap_or(0)) * v;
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
