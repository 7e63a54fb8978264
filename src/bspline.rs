//! Quadratic B-spline weights, Cook & DeRose 2005, appendix 1 (`WNoise`, `WProjectedNoise`).

/// The three weights of the coefficients at `mid - 1`, `mid`, `mid + 1` for
/// `t = mid - (p - 0.5)` in `[0, 1]`: `t²/2`, `1 - t²/2 - (1-t)²/2`, `(1-t)²/2`.
///
/// They are non-negative and sum to one (a partition of unity), so a plain sample is a convex
/// combination of 3^D coefficients.
///
/// # Examples
/// ```
/// // At a lattice point (t = 1/2) the weights are 1/8, 3/4, 1/8.
/// assert_eq!(wavelet_noise::bspline::weights(0.5), [0.125, 0.75, 0.125]);
/// ```
#[inline]
pub fn weights(t: f32) -> [f32; 3] {
    let w0 = t * t * 0.5;
    let u = 1.0 - t;
    let w2 = u * u * 0.5;
    [w0, 1.0 - w0 - w2, w2]
}

/// The derivatives of [`weights`] with respect to the point `p` (`dt/dp = -1`):
/// `-t`, `2t - 1`, `1 - t`.
#[inline]
pub fn derivative_weights(t: f32) -> [f32; 3] {
    [-t, 2.0 * t - 1.0, 1.0 - t]
}

/// The quadratic B-spline `B(t)` with support `(0, 3)`: `t²/2` on `[0, 1)`,
/// `1 - ((t-1)² + (2-t)²)/2` on `[1, 2)`, `(3-t)²/2` on `[2, 3)`, and zero elsewhere
/// (including NaN).
///
/// # Examples
/// ```
/// use wavelet_noise::bspline::basis;
/// assert_eq!(basis(1.5), 0.75);
/// assert_eq!(basis(3.0), 0.0);
/// ```
#[inline]
pub fn basis(t: f32) -> f32 {
    if t > 0.0 && t < 1.0 {
        t * t * 0.5
    } else if (1.0..2.0).contains(&t) {
        let a = t - 1.0;
        let b = 2.0 - t;
        1.0 - (a * a + b * b) * 0.5
    } else if (2.0..3.0).contains(&t) {
        let c = 3.0 - t;
        c * c * 0.5
    } else {
        0.0
    }
}

/// [`basis`] without branches, bit for bit: `B(t) = B(3 - t)` holds exactly (for `t >= 1.5`,
/// `3 - t`, `u - 1` and `2 - u` are exact by Sterbenz's lemma and the middle piece only swaps
/// the two squares it adds), so the half `u = min(t, 3 - t)` picks the piece, and `u <= 0`
/// (or NaN) is exactly the outside of the support. Lane-wise code of this form vectorises.
#[inline(always)]
pub(crate) fn basis_branch_free(t: f32) -> f32 {
    let mirrored = 3.0 - t;
    // A select rather than `f32::min`: the same for every t, NaN included (both sides are NaN
    // then), and a single `minss` on x86.
    let u = if t < mirrored { t } else { mirrored };
    // Outside the support (u <= 0 or NaN) the half becomes +0, whose outer piece is +0: the
    // zero of `basis` without a last select (a `maxss` instead).
    let u = if u > 0.0 { u } else { 0.0 };
    let outer = u * u * 0.5;
    let a = u - 1.0;
    let b = 2.0 - u;
    let middle = 1.0 - (a * a + b * b) * 0.5;
    if u < 1.0 {
        outer
    } else {
        middle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_free_basis_has_the_bits_of_basis() {
        let specials = [
            0.0f32,
            -0.0,
            1.0,
            1.5,
            2.0,
            3.0,
            f32::MIN_POSITIVE,
            f32::EPSILON,
            3.0 - f32::EPSILON,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            1e30,
            -1e30,
        ];
        for t in specials {
            assert_eq!(
                basis_branch_free(t).to_bits(),
                basis(t).to_bits(),
                "t = {t}"
            );
        }
        // Every 29th f32 bit pattern in [-1, 4] and all of them near the piece boundaries.
        let (from, to) = ((-1.0f32).to_bits(), 4.0f32.to_bits());
        let mut checked = 0u32;
        for bits in (0..=to).step_by(29).chain((0x8000_0000..=from).step_by(29)) {
            let t = f32::from_bits(bits);
            assert_eq!(
                basis_branch_free(t).to_bits(),
                basis(t).to_bits(),
                "t = {t:e}"
            );
            checked += 1;
        }
        for centre in [0.0f32, 1.0, 1.5, 2.0, 3.0] {
            let c = centre.to_bits();
            for bits in c.saturating_sub(100_000)..c + 100_000 {
                let t = f32::from_bits(bits);
                assert_eq!(
                    basis_branch_free(t).to_bits(),
                    basis(t).to_bits(),
                    "t = {t:e}"
                );
            }
        }
        assert!(checked > 25_000_000);
    }
}
