//! [`Decorrelation::Aperiodic`](super::Decorrelation::Aperiodic): a band that does not repeat.
//!
//! The band's point `s = p · 2^exponent` (in lattice units of the tile) lies in a cell of a grid
//! of cubes of side `C` (the largest power of two at most `N / 2`), split into the `D!` simplices
//! of the Kuhn triangulation (sort the fractions of the point in its cell; the simplex's vertices
//! are the cell's corner and the corners reached by stepping along the axes in that order). Each
//! vertex draws an offset into the tile from a fixed integer hash of its integer cell
//! coordinates and the band exponent; the band's value is
//!
//! `Σ_j w_j · v(s + o_j) / sqrt(Σ_j w_j²)`
//!
//! over the `D + 1` vertices, the variance-preserving blend of Heitz and Neyret (2018): for
//! lookups that are uncorrelated (offsets far apart in the tile), the blend has the variance of
//! one lookup. The weights are the kernels of the vertices, `w_j = max(0, 1/2 − |y_j|²)²`, with
//! `y_j` the vector from the vertex to the point in the metric that makes the Kuhn simplices as
//! regular as they can be (`|y|² = |d|² − (Σ d)² / (D + 1)`, the unskewing of simplex noise, with
//! `d` in cell units). A vertex's kernel vanishes, with its gradient, on the faces of the
//! simplices around it (their distance from it is `1/2` in that metric in every dimension), so
//! only the `D + 1` vertices of the point's simplex contribute and the blend is continuously
//! differentiable everywhere. The point is at most `sqrt(0.4)` from the nearest vertex of its
//! simplex (4D; less in fewer dimensions), so `Σ w_j² > 0`.
//!
//! The cell coordinates come from the exact reduction of the band point (`coord::reduce_scaled`
//! of `|p|` modulo `2^23` cells, twice, for 46 bits, with the floor of a negative coordinate
//! taken as `−ceil`): they are exact for every finite point, so the cells repeat only after
//! `2^46 · C` lattice units (at least `2^45 N`), far beyond the `2^20 N` the correlation target
//! asks for even of the finest of many bands, and the wrap is seamless (the cell coordinates
//! wrap as integers modulo `2^46`). The lookup points are
//! the periodic band's exact band coordinate plus the vertex's offset, reduced modulo `N`.

use super::geometry::band_coordinate;
use super::BandAt;
use crate::coord::reduce_scaled;
use crate::float::Real;

/// The cell coordinates are taken in two halves of `CELL_HALF_LOG2` bits (each a reduction
/// modulo `2^23`, below `2^24`, the largest period the `f32` far reduction takes): the cells
/// repeat after `2^46` cells along each axis.
const CELL_HALF_LOG2: i32 = 23;
const CELL_HALF_MASK: u32 = (1 << CELL_HALF_LOG2) - 1;
const CELL_MASK: u64 = (1 << (2 * CELL_HALF_LOG2)) - 1;

/// The squared radius of a vertex's kernel: the distance from a vertex of a Kuhn simplex to its
/// opposite face, in the unskewed metric, in every dimension.
const KERNEL_RADIUS_SQ: f32 = 0.5;

/// `log2` of the cell side `C` in lattice units: the largest power of two at most `N / 2`, so a
/// shift by a multiple of `N` moves a point at least two cells along some axis and the two
/// points share no vertex.
#[inline(always)]
pub(crate) const fn cell_log2(n: usize) -> i32 {
    let half = if n / 2 == 0 { 1 } else { n / 2 };
    (usize::BITS - 1 - half.leading_zeros()) as i32
}

/// The cell coordinate (modulo `2^46`) and the fraction in `[0, 1]` of `x · 2^exponent` on the
/// grid of unit cells, exact for every finite `x`: the magnitude `u` is reduced exactly, modulo
/// `2^23` for the low bits of its floor and, scaled by `2^-23`, modulo `2^23` again for the high
/// bits (both reductions take periods below `2^24`, which the `f32` far reduction needs), and
/// a negative coordinate's floor is minus the ceiling of the magnitude. The fraction of a
/// negative coordinate, `ceil − r`, rounds only where `r` is below 1 and has bits below `2^-24`
/// (`F = f32`), where it may round to 1: the point then lies on the face it shares with the next
/// cell, where both cells' blends agree.
#[inline(always)]
fn cell_split<F: Real>(x: F, exponent: i32) -> (u64, F) {
    let period = F::pow2(CELL_HALF_LOG2);
    let magnitude = x.abs();
    // u = |x| · 2^exponent: exact (or, below the normal range, rounded as reduce_scaled rounds
    // it), and where it is below the period it is what reduce_scaled returns.
    let scaled = magnitude.scale(exponent);
    let (r, high) = if scaled < period {
        (scaled, 0)
    } else {
        // u · 2^-23 = (|x| · 2^-23) · 2^exponent: the first scaling is exact for every |x|
        // whose u reaches 2^23, and keeps the exponent in the band range.
        let high = reduce_scaled(magnitude.scale(-CELL_HALF_LOG2), exponent, period).to_u32();
        (
            reduce_scaled(magnitude, exponent, period),
            high & CELL_HALF_MASK,
        )
    };
    // r is in [0, 2^23): the conversion truncates, which is the floor.
    let low = r.to_u32() & CELL_HALF_MASK;
    let floor = F::from_usize(low as usize);
    let whole = u64::from(high) << CELL_HALF_LOG2 | u64::from(low);
    if x >= F::ZERO {
        (whole, r - floor)
    } else if r == floor {
        (0u64.wrapping_sub(whole) & CELL_MASK, F::ZERO)
    } else {
        (
            0u64.wrapping_sub(whole.wrapping_add(1)) & CELL_MASK,
            floor + F::ONE - r,
        )
    }
}

/// The splitmix64 finaliser (with its increment): a fixed integer hash, the same bits on every
/// target.
#[inline(always)]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The hash of a band exponent, the seed of its vertices' hashes (apart from the band offsets'
/// hash, which mixes the exponent with the axis the same way: the tag keeps them apart).
#[inline(always)]
fn band_seed(exponent: i32) -> u64 {
    mix(u64::from(exponent as u32) | 0xa5e1_0d1c_0000_0000)
}

/// The hash of a vertex: its cell coordinates, one after the other.
#[inline(always)]
fn vertex_hash<const D: usize>(seed: u64, cell: &[u64; D]) -> u64 {
    let mut z = seed;
    for &k in cell {
        z = mix(z ^ k);
    }
    z
}

/// The offset along `axis` (of at most 4) that the hash `h` gives, in `[0, n)` in steps of
/// 1/256: 16 bits of the hash per axis, scaled to `256 n` steps (below `2^20`, exact in `f32`).
#[inline(always)]
fn vertex_offset<F: Real>(h: u64, axis: usize, n: usize) -> F {
    let bits = (h >> (16 * (axis & 3))) & 0xffff;
    let steps = (bits * n as u64) >> 8;
    F::from_small(steps as i32) / F::from_usize(256)
}

/// A vertex of the point's simplex whose weight is not zero, as [`walk`] hands it on.
struct Vertex<'a, const D: usize, F> {
    /// The kernel `k = 1/2 − |y|²` (positive): the weight is `k²`.
    k: F,
    /// The vector `d` from the vertex to the point, in cell units.
    d: &'a [F; D],
    /// `Σ d`.
    sum: F,
    /// Where the vertex's lookup is made.
    at: BandAt<D, F>,
}

/// The vertex walk of the blend of the band with frequency exponent `exponent` at the finite
/// point `p`: `vertex` is called for each vertex of the point's simplex whose weight is not
/// zero, in path order (see the module documentation).
#[inline(always)]
fn walk<const N: usize, const D: usize, F: Real>(
    p: [F; D],
    exponent: i32,
    mut vertex: impl FnMut(Vertex<'_, D, F>),
) {
    let n = F::from_usize(N);
    let cell_exponent = exponent.saturating_sub(cell_log2(N));
    let mut base = [F::ZERO; D];
    let mut cell = [0u64; D];
    let mut frac = [F::ZERO; D];
    for (axis, &x) in p.iter().enumerate() {
        if let (Some(b), Some(k), Some(f)) =
            (base.get_mut(axis), cell.get_mut(axis), frac.get_mut(axis))
        {
            *b = band_coordinate::<N, F>(x, exponent, axis);
            (*k, *f) = cell_split(x, cell_exponent);
        }
    }
    // The axes by decreasing fraction (ties by axis): the path of the Kuhn simplex.
    let mut order = [0usize; D];
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    for i in 1..D {
        let mut j = i;
        while j > 0 {
            let (Some(&a), Some(&b)) = (order.get(j - 1), order.get(j)) else {
                break;
            };
            let (Some(&fa), Some(&fb)) = (frac.get(a), frac.get(b)) else {
                break;
            };
            if fb > fa {
                if let Some(o) = order.get_mut(j - 1) {
                    *o = b;
                }
                if let Some(o) = order.get_mut(j) {
                    *o = a;
                }
                j -= 1;
            } else {
                break;
            }
        }
    }
    let seed = band_seed(exponent);
    let radius_sq = F::from_f32(KERNEL_RADIUS_SQ);
    let dims = F::from_usize(D + 1);
    let mut d = frac;
    for j in 0..=D {
        if j > 0 {
            // Step to the next vertex along the j-th axis of the path.
            if let Some(&axis) = order.get(j - 1) {
                if let (Some(k), Some(x)) = (cell.get_mut(axis), d.get_mut(axis)) {
                    *k = k.wrapping_add(1) & CELL_MASK;
                    *x -= F::ONE;
                }
            }
        }
        let mut len_sq = F::ZERO;
        let mut sum = F::ZERO;
        for &x in &d {
            len_sq += x * x;
            sum += x;
        }
        let y_sq = len_sq - sum * sum / dims;
        let k = radius_sq - y_sq;
        if k <= F::ZERO || k.is_nan() {
            continue;
        }
        let h = vertex_hash(seed, &cell);
        let mut point = base;
        for (axis, x) in point.iter_mut().enumerate() {
            let z = *x + vertex_offset::<F>(h, axis, N);
            *x = if z < n { z } else { z - n };
            if *x >= n || x.is_nan() {
                *x = F::ZERO;
            }
        }
        vertex(Vertex {
            k,
            d: &d,
            sum,
            at: BandAt {
                point,
                rotation: None,
            },
        });
    }
}

/// The aperiodic value of the band with frequency exponent `exponent` at the finite point `p`:
/// the blend of the `D + 1` lookups `value` makes at the offset band points (see the module
/// documentation), in the point's precision. Vertices whose weight is exactly zero are not
/// looked up.
#[inline]
pub(crate) fn blend<const N: usize, const D: usize, F: Real>(
    p: [F; D],
    exponent: i32,
    value: &mut impl FnMut(&BandAt<D, F>) -> f32,
) -> F {
    let mut acc = F::ZERO;
    let mut weight_sq = F::ZERO;
    walk::<N, D, F>(p, exponent, |vertex| {
        let w = vertex.k * vertex.k;
        let v = value(&vertex.at);
        acc += w * F::from_f32(v);
        weight_sq += w * w;
    });
    if weight_sq > F::ZERO {
        acc / weight_sq.sqrt()
    } else {
        F::ZERO
    }
}

/// [`blend`] and its exact gradient with respect to the band point `s = p · 2^exponent` (per
/// lattice unit): `lookup` gives the value and the gradient (per lattice unit) of the lookup
/// at a vertex's point. For a value that is `F::from_f32` of what [`blend`]'s `value` returns,
/// the value has [`blend`]'s bits: the same terms, in the same order.
///
/// With `A = Σ w_j v_j` and `S = Σ w_j²`, the blend `A / √S` has the gradient
/// `(Σ_j ∇w_j v_j + w_j ∇v_j) / √S − (A / √S) (Σ_j w_j ∇w_j) / S`; the weight `w = k²`,
/// `k = 1/2 − |y|²`, `|y|² = |d|² − (Σ d)² / (D + 1)` with `d` in cell units (`∇_s d = I / C`)
/// has `∇w = −4 k (d − Σ d / (D + 1)) / C`.
#[inline]
pub(crate) fn blend_with_gradient<const N: usize, const D: usize, F: Real>(
    p: [F; D],
    exponent: i32,
    lookup: &mut impl FnMut(&BandAt<D, F>) -> (F, [F; D]),
) -> (F, [F; D]) {
    // 1 / C, exact: C is a power of two.
    let inv_cell = F::pow2(-cell_log2(N));
    let dims = F::from_usize(D + 1);
    let mut acc = F::ZERO;
    let mut weight_sq = F::ZERO;
    // Σ ∇w_j v_j + w_j ∇v_j and Σ w_j ∇w_j.
    let mut acc_grad = [F::ZERO; D];
    let mut weight_grad = [F::ZERO; D];
    walk::<N, D, F>(p, exponent, |vertex| {
        let w = vertex.k * vertex.k;
        let (v, g) = lookup(&vertex.at);
        acc += w * v;
        weight_sq += w * w;
        let mean = vertex.sum / dims;
        let factor = F::from_small(-4) * vertex.k * inv_cell;
        for (((a, s), &x), &gv) in acc_grad
            .iter_mut()
            .zip(weight_grad.iter_mut())
            .zip(vertex.d)
            .zip(&g)
        {
            let gw = factor * (x - mean);
            *a += gw * v + w * gv;
            *s += w * gw;
        }
    });
    if weight_sq > F::ZERO {
        let root = weight_sq.sqrt();
        let value = acc / root;
        let mut grad = [F::ZERO; D];
        for ((g, &a), &s) in grad.iter_mut().zip(&acc_grad).zip(&weight_grad) {
            *g = a / root - value * s / weight_sq;
        }
        (value, grad)
    } else {
        (F::ZERO, [F::ZERO; D])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_sizes_are_the_largest_powers_of_two_at_most_half_the_tile() {
        assert_eq!(cell_log2(2), 0);
        assert_eq!(cell_log2(6), 1);
        assert_eq!(cell_log2(16), 3);
        assert_eq!(cell_log2(24), 3);
        assert_eq!(cell_log2(4096), 11);
    }

    #[test]
    fn cells_of_negative_coordinates_are_floors() {
        for (x, cell, frac) in [
            (-8_388_607.5f64, CELL_MASK - 8_388_607, 0.5),
            (-0.25f64, CELL_MASK, 0.75),
            (-1.0, CELL_MASK, 0.0),
            (-1.5, CELL_MASK - 1, 0.5),
            (0.0, 0, 0.0),
            (2.5, 2, 0.5),
        ] {
            assert_eq!(cell_split(x, 0), (cell, frac), "{x}");
            assert_eq!(cell_split(x as f32, 0), (cell, frac as f32), "{x}");
        }
        // Beyond 2^23 cells (f64: not exact in f32).
        assert_eq!(
            cell_split(-25_165_825.5f64, 0),
            (CELL_MASK - 25_165_825, 0.5)
        );
        assert_eq!(cell_split(25_165_825.25f64, 0), (25_165_825, 0.25));
        // The cells wrap after 2^46: x and x + 5 · 2^46 are in the same cell.
        let far = 70_368_744_177_664.0f64 * 5.0 + 3.25;
        assert_eq!(cell_split(far, 0), (3, 0.25));
        assert_eq!(cell_split(-far, 0), (CELL_MASK - 3, 0.75));
        // f32: 2^40 + 2^20 (exact), and the same point at band exponent -3.
        let x = 1_099_512_676_352.0f32;
        assert_eq!(cell_split(x, 0), (1_099_512_676_352, 0.0));
        assert_eq!(cell_split(x, -3), (137_439_084_544, 0.0));
        // A band exponent scales first: 6 · 2^-2 = 1.5.
        assert_eq!(cell_split(6.0f32, -2), (1, 0.5));
    }

    /// A smooth lookup of period `N` on every axis, in `f64`, and its gradient:
    /// `Σ_a sin(τ m_a x_a / N + a) (1 + cos(τ x_(a+1) / N) / 2)`.
    fn smooth<const N: usize, const D: usize>(x: &[f64; D]) -> (f64, [f64; D]) {
        let tau = 2.0 * core::f64::consts::PI / N as f64;
        let mut v = 0.0;
        let mut g = [0.0; D];
        for a in 0..D {
            let b = (a + 1) % D;
            let m = (a + 1) as f64;
            let (s, c) = (libm::sin(tau * m * x[a] + a as f64), libm::cos(tau * x[b]));
            let ds = tau * m * libm::cos(tau * m * x[a] + a as f64);
            let dc = -tau * libm::sin(tau * x[b]);
            v += s * (1.0 + c / 2.0);
            g[a] += ds * (1.0 + c / 2.0);
            g[b] += s * dc / 2.0;
        }
        (v, g)
    }

    /// The gradient of the blend against central differences of its value, with a smooth `f64`
    /// lookup: the blend is `C²` away from the faces where a vertex's kernel reaches zero, so
    /// there the error of a central difference is `O(h²)` and shrinks about 4 times when `h`
    /// halves (`h` is large enough for the `f64` rounding, `~1e-16 / h`, to be far below it). A
    /// gradient with a wrong term (the weights' gradients dropped, the blend's normalisation
    /// differentiated wrongly) has an error that does not shrink with `h`, and fails. The few
    /// differences whose interval crosses such a face (an error `O(h)` from the jump of the
    /// second derivative) are allowed for: at least 95 % of them must converge. The value is
    /// `blend`'s, bit for bit, for a lookup whose values are `f32`.
    fn blend_gradient_converges<const N: usize, const D: usize>(exponent: i32) -> [f64; 3] {
        let mut z = 0x9e37_79b9_7f4a_7c15u64 ^ (D as u64) << 32 ^ exponent as u64;
        let mut next = || {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let at = |p: [f64; D]| {
            blend_with_gradient::<N, D, f64>(p, exponent, &mut |at| smooth::<N, D>(&at.point))
        };
        let h = 1e-2 * 2f64.powi(-exponent);
        let (mut converged, mut count, mut g2, mut worst) = (0usize, 0usize, 0.0f64, 0.0f64);
        for _ in 0..200 {
            let p: [f64; D] = core::array::from_fn(|_| (next() * 2.0 - 1.0) * 60.0);
            let (v, g) = at(p);
            let f32_lookup = |at: &BandAt<D, f64>| smooth::<N, D>(&at.point).0 as f32;
            let rounded = blend_with_gradient::<N, D, f64>(p, exponent, &mut |at| {
                (f64::from(f32_lookup(at)), smooth::<N, D>(&at.point).1)
            });
            assert_eq!(
                rounded.0.to_bits(),
                blend::<N, D, f64>(p, exponent, &mut |at| f32_lookup(at)).to_bits()
            );
            assert!((v - rounded.0).abs() < 1e-6);
            for a in 0..D {
                // Per unit of p: the blend's gradient is per unit of the band point p · 2^e.
                let want = g[a] * 2f64.powi(exponent);
                let error = |h: f64| {
                    let (mut hi, mut lo) = (p, p);
                    hi[a] += h;
                    lo[a] -= h;
                    ((at(hi).0 - at(lo).0) / (hi[a] - lo[a]) - want).abs()
                };
                let (e1, e2) = (error(h), error(h / 2.0));
                if e2 <= e1 / 3.0 {
                    converged += 1;
                }
                worst = worst.max(e2);
                g2 += want * want;
                count += 1;
            }
        }
        let rms = libm::sqrt(g2 / count as f64);
        assert!(rms > 0.01, "the gradients are not trivially small: {rms}");
        assert!(
            converged * 100 >= count * 95,
            "D={D} e={exponent}: {converged} of {count} differences converge"
        );
        [rms, worst, converged as f64 / count as f64]
    }

    #[test]
    fn the_blend_gradient_is_the_derivative_of_the_blend() {
        for e in [0, -1, 2] {
            let figures = [
                blend_gradient_converges::<64, 1>(e),
                blend_gradient_converges::<16, 2>(e),
                blend_gradient_converges::<16, 3>(e),
                blend_gradient_converges::<8, 4>(e),
            ];
            #[cfg(feature = "std")]
            for [rms, worst, converged] in figures {
                std::println!(
                    "exponent {e}: gradient RMS {rms:.2e}, worst error at h / 2 {worst:.2e}, \
                     converging {converged:.3}"
                );
            }
            let _ = figures;
        }
    }

    #[test]
    fn offsets_lie_in_the_tile() {
        for h in [0u64, u64::MAX, 0x1234_5678_9abc_def0] {
            for axis in 0..4 {
                let o: f64 = vertex_offset(h, axis, 4096);
                assert!((0.0..4096.0).contains(&o));
                let o: f32 = vertex_offset(h, axis, 2);
                assert!((0.0..2.0).contains(&o));
            }
        }
    }
}
