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
