//! Plain evaluation of a tile, any dimension: Cook & DeRose 2005, appendix 1 (`WNoise`).
//!
//! A point's value is the tensor-product quadratic B-spline through the tile's coefficients.
//! The 3^D-term sum is evaluated axis by axis, innermost along axis 0: three taps per row, then
//! each level weights the three sums below it. That order is the definition of the value (it is
//! what every fast path must reproduce bit for bit).

use crate::bspline;
use crate::coord::{wrap_mid, Coord};
use crate::float::Real;

/// The per-axis part of a plain evaluation: for each axis the three coefficient offsets
/// (already multiplied by that axis's stride `N^axis`) and their weights.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stencil<const D: usize> {
    pub(crate) offsets: [[usize; 3]; D],
    pub(crate) weights: [[f32; 3]; D],
    /// The `t` of each axis, kept for gradients.
    pub(crate) t: [f32; D],
}

impl<const D: usize> Stencil<D> {
    /// The stencil of a point already reduced into `[0, N)^D`: the canonical definition, with
    /// a run-time `n`, that the unit tests hold the const-`N` kernels (`Split::stencil`) to.
    #[cfg(test)]
    #[inline]
    pub(crate) fn at(reduced: [f64; D], n: usize) -> Self {
        let mut offsets = [[0usize; 3]; D];
        let mut weights = [[0.0f32; 3]; D];
        let mut t = [0.0f32; D];
        let mut stride = 1usize;
        for axis in 0..D {
            let (mid, ta) = crate::coord::lattice(reduced[axis]);
            offsets[axis] = crate::coord::wrapped_neighbours(mid, n).map(|i| i * stride);
            weights[axis] = bspline::weights(ta);
            t[axis] = ta;
            stride *= n;
        }
        Stencil {
            offsets,
            weights,
            t,
        }
    }
}

// The per-point kernel with the tile size known at compile time. It builds what `Stencil::at`
// builds, operation for operation, but splits each coordinate without a division or a
// data-dependent branch, and checks the whole stencil against the `N^D` coefficients once.

/// Where a point falls on the lattice, per axis: the middle coefficient index in `0..N` and
/// `t = mid - (x - 1/2)` of [`lattice`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split<const D: usize> {
    pub(crate) mid: [usize; D],
    pub(crate) t: [f32; D],
}

impl<const D: usize> Split<D> {
    /// The split of `p`, or `None` if a coordinate is NaN or infinite.
    #[inline(always)]
    pub(crate) fn of_point<T: Coord, const N: usize>(p: [T; D]) -> Option<Self> {
        let mut split = Split {
            mid: [0; D],
            t: [0.0; D],
        };
        for (axis, &x) in p.iter().enumerate() {
            (split.mid[axis], split.t[axis]) = x.split_checked::<N>()?;
        }
        Some(split)
    }

    /// The split of a point already reduced into `[0, N)^D` (what `band_point` returns).
    #[inline(always)]
    pub(crate) fn of_reduced<const N: usize, F: Real>(r: [F; D]) -> Self {
        // On [0, N) `floor` and the fraction are those `lattice` takes from the remainder.
        let mut split = Split {
            mid: [0; D],
            t: [0.0; D],
        };
        for (axis, &x) in r.iter().enumerate() {
            (split.mid[axis], split.t[axis]) = x.split_point::<N>();
        }
        split
    }

    /// The stencil of the split: the neighbours' offsets (times the axis strides) and weights,
    /// as [`Stencil::at`] builds them.
    #[inline(always)]
    pub(crate) fn stencil<const N: usize>(&self) -> Stencil<D> {
        let mut offsets = [[0usize; 3]; D];
        let mut weights = [[0.0f32; 3]; D];
        let mut stride = 1usize;
        for axis in 0..D {
            let m = self.mid[axis];
            // `m` is below N; the mask (or clamp) tells the compiler so, which is what lets it
            // drop the bounds checks of the taps.
            let below = |i: usize| {
                if N.is_power_of_two() {
                    i & (N - 1)
                } else {
                    i.min(N - 1)
                }
            };
            let m = below(m);
            let lo = below(wrap_mid::<N>(m + N - 1));
            let hi = below(wrap_mid::<N>(m + 1));
            offsets[axis] = [lo * stride, m * stride, hi * stride];
            weights[axis] = bspline::weights(self.t[axis]);
            stride *= N;
        }
        Stencil {
            offsets,
            weights,
            t: self.t,
        }
    }
}

impl<const D: usize> Stencil<D> {
    /// The value of the stencil of an `N`-tile over its `N^D` coefficients: [`tile_sum`].
    #[inline(always)]
    pub(crate) fn value_exact<const N: usize>(&self, coeffs: &[f32]) -> f32 {
        tile_sum::<N, D>(coeffs, &self.offsets, &self.weights)
    }

    /// The gradient: one [`tile_sum`] per axis with that axis's weights replaced by their
    /// derivatives.
    #[inline(always)]
    pub(crate) fn gradient_exact<const N: usize>(&self, coeffs: &[f32]) -> [f32; D] {
        let mut grad = [0.0f32; D];
        for (axis, g) in grad.iter_mut().enumerate() {
            let mut w = self.weights;
            w[axis] = bspline::derivative_weights(self.t[axis]);
            *g = tile_sum::<N, D>(coeffs, &self.offsets, &w);
        }
        grad
    }
}

/// `Tile::sample`: the value at `p` over the tile's `N^D` coefficients, `0.0` if a coordinate
/// is not finite.
#[inline(always)]
pub(crate) fn sample_point<T: Coord, const N: usize, const D: usize>(
    coeffs: &[f32],
    p: [T; D],
) -> f32 {
    match Split::<D>::of_point::<T, N>(p) {
        Some(split) => split.stencil::<N>().value_exact::<N>(coeffs),
        None => 0.0,
    }
}

/// `Tile::sample_with_gradient`: the value and the gradient at `p`, zero if a coordinate is
/// not finite.
#[inline(always)]
pub(crate) fn sample_point_with_gradient<T: Coord, const N: usize, const D: usize>(
    coeffs: &[f32],
    p: [T; D],
) -> (f32, [f32; D]) {
    match Split::<D>::of_point::<T, N>(p) {
        Some(split) => {
            let stencil = split.stencil::<N>();
            (
                stencil.value_exact::<N>(coeffs),
                stencil.gradient_exact::<N>(coeffs),
            )
        }
        None => (0.0, [0.0; D]),
    }
}

/// The value at a point already reduced into `[0, N)^D` (a band's point, from `band_point`),
/// bit for bit `Stencil::at(r, N).value_exact::<N>(coeffs)`.
#[inline(always)]
pub(crate) fn value_reduced<const N: usize, const D: usize, F: Real>(
    coeffs: &[f32],
    r: [F; D],
) -> f32 {
    Split::<D>::of_reduced::<N, F>(r)
        .stencil::<N>()
        .value_exact::<N>(coeffs)
}

/// The value and gradient at a point already reduced into `[0, N)^D`, bit for bit `Stencil::at(r,
/// N)`'s `value_exact` and `gradient_exact` (curl noise needs the gradient of every band).
#[inline(always)]
pub(crate) fn value_and_gradient_reduced<const N: usize, const D: usize, F: Real>(
    coeffs: &[f32],
    r: [F; D],
) -> (f32, [f32; D]) {
    let stencil = Split::<D>::of_reduced::<N, F>(r).stencil::<N>();
    (
        stencil.value_exact::<N>(coeffs),
        stencil.gradient_exact::<N>(coeffs),
    )
}

/// One coefficient of the `N^D` of `c`, at an index the caller keeps below `N^D`: the mask (a
/// power-of-two `N`) or the clamp is a no-op that lets the compiler see the index in range.
#[inline(always)]
pub(crate) fn tap<const N: usize>(c: &[f32], i: usize) -> f32 {
    let last = c.len() - 1;
    if N.is_power_of_two() {
        c[i & last]
    } else {
        c[i.min(last)]
    }
}

#[inline(always)]
fn tile_row<const N: usize>(c: &[f32], base: usize, o: &[usize; 3], w: &[f32; 3]) -> f32 {
    w[0] * tap::<N>(c, base.wrapping_add(o[0]))
        + w[1] * tap::<N>(c, base.wrapping_add(o[1]))
        + w[2] * tap::<N>(c, base.wrapping_add(o[2]))
}

#[inline(always)]
fn tile_plane<const N: usize>(c: &[f32], base: usize, off: &[[usize; 3]], w: &[[f32; 3]]) -> f32 {
    let (o, wa) = (&off[1], &w[1]);
    wa[0] * tile_row::<N>(c, base.wrapping_add(o[0]), &off[0], &w[0])
        + wa[1] * tile_row::<N>(c, base.wrapping_add(o[1]), &off[0], &w[0])
        + wa[2] * tile_row::<N>(c, base.wrapping_add(o[2]), &off[0], &w[0])
}

#[inline(always)]
fn tile_volume<const N: usize>(c: &[f32], base: usize, off: &[[usize; 3]], w: &[[f32; 3]]) -> f32 {
    let (o, wa) = (&off[2], &w[2]);
    wa[0] * tile_plane::<N>(c, base.wrapping_add(o[0]), off, w)
        + wa[1] * tile_plane::<N>(c, base.wrapping_add(o[1]), off, w)
        + wa[2] * tile_plane::<N>(c, base.wrapping_add(o[2]), off, w)
}

/// `Σ Π_axis w[axis][j_axis] · c[Σ off[axis][j_axis]]` over exactly `N^D` coefficients,
/// nested with axis 0 innermost: `((w0·a + w1·b) + w2·c)` at every level. This order is the
/// definition of a value. `off` are the coefficient offsets times the axis strides (each
/// stencil's within the tile); `c` is cut to `N^D` once, so one check covers all the taps.
#[inline(always)]
pub(crate) fn tile_sum<const N: usize, const D: usize>(
    c: &[f32],
    off: &[[usize; 3]; D],
    w: &[[f32; 3]; D],
) -> f32 {
    let c = &c[..N.pow(D as u32)];
    match D {
        1 => tile_row::<N>(c, 0, &off[0], &w[0]),
        2 => tile_plane::<N>(c, 0, off, w),
        3 => tile_volume::<N>(c, 0, off, w),
        _ => {
            let (o, wa) = (&off[3], &w[3]);
            wa[0] * tile_volume::<N>(c, o[0], off, w)
                + wa[1] * tile_volume::<N>(c, o[1], off, w)
                + wa[2] * tile_volume::<N>(c, o[2], off, w)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coord::reduce;

    use wavelet_noise_testkit::rng::Points as Uniform;

    /// Reduced points: uniform in [0, N), lattice and half-lattice points and their
    /// neighbouring floats, the ends of the range, and remainders of tiny negative values.
    fn reduced_coordinate(u: &mut Uniform, n: usize) -> f64 {
        let nf = n as f64;
        match (u.unit() * 6.0) as u32 {
            0 | 1 => u.unit() * nf,
            2 => {
                let x = ((u.unit() * 2.0 * nf) as u64 as f64 * 0.5).min(nf - 0.5);
                let steps = (u.unit() * 7.0) as i64 - 3;
                let y = f64::from_bits((x.to_bits() as i64 + steps).max(0) as u64);
                if y < nf {
                    y
                } else {
                    0.0
                }
            }
            3 => [
                0.0,
                -0.0,
                nf - nf * f64::EPSILON / 2.0,
                0.5,
                f64::MIN_POSITIVE,
            ][(u.unit() * 5.0) as usize],
            4 => reduce(-u.unit() * 2f64.powi(-(u.unit() * 60.0) as i32), nf),
            _ => reduce(u.unit() * 1e9, nf),
        }
    }

    fn check<const N: usize, const D: usize>(count: usize) {
        let mut u = Uniform(0x1234_5678 + N as u64 * 11 + D as u64);
        let coeffs: alloc_free::Coeffs = alloc_free::Coeffs::new(N.pow(D as u32), &mut u);
        let c = coeffs.as_slice();
        for _ in 0..count {
            let r: [f64; D] = core::array::from_fn(|_| reduced_coordinate(&mut u, N));
            let stencil = Stencil::at(r, N);
            let (v, g) = value_and_gradient_reduced::<N, D, f64>(c, r);
            let want = stencil.value_exact::<N>(c);
            assert_eq!(
                value_reduced::<N, D, f64>(c, r).to_bits(),
                want.to_bits(),
                "r = {r:?}"
            );
            assert_eq!(v.to_bits(), want.to_bits(), "r = {r:?}");
            assert_eq!(
                g.map(f32::to_bits),
                stencil.gradient_exact::<N>(c).map(f32::to_bits),
                "r = {r:?}"
            );
        }
    }

    /// A fixed-size coefficient store (the unit tests build without `std`).
    mod alloc_free {
        use super::Uniform;

        pub struct Coeffs {
            values: [f32; 4096],
            len: usize,
        }

        impl Coeffs {
            pub fn new(len: usize, u: &mut Uniform) -> Self {
                let mut values = [0.0f32; 4096];
                for v in values.iter_mut().take(len) {
                    *v = (u.unit() * 2.0 - 1.0) as f32;
                }
                Coeffs { values, len }
            }

            pub fn as_slice(&self) -> &[f32] {
                &self.values[..self.len]
            }
        }
    }

    #[test]
    fn the_band_kernel_has_the_bits_of_the_stencil() {
        check::<4096, 1>(20_000);
        check::<6, 1>(20_000);
        check::<64, 2>(20_000);
        check::<10, 2>(20_000);
        check::<16, 3>(20_000);
        check::<6, 3>(20_000);
        check::<8, 4>(20_000);
        check::<6, 4>(20_000);
    }
}
