//! Projected 3D evaluation: Cook & DeRose 2005, section 3.3 and appendix 1
//! (`WProjectedNoise`), with a float absolute value in the support bound.
//!
//! Noise on a surface with unit normal `n`: every coefficient `c` near `p` is weighted by the
//! 3D B-spline evaluated at `c` moved halfway to `p`'s tangent plane along `n`, which integrates
//! the 3D noise along the normal and keeps a 2D slice band-limited.

use crate::bspline::basis;

/// The normal scaled to unit length, or `None` when it has no direction (all components zero,
/// or any NaN). Infinite components dominate: `(inf, 1, 0)` points along `+x`.
///
/// The vector is first divided by its largest component, so tiny (even subnormal) and huge
/// normals give the same direction as their unit-length twin and nothing over- or underflows.
#[inline]
pub(crate) fn unit_normal(n: [f32; 3]) -> Option<[f32; 3]> {
    if n.iter().any(|c| c.is_nan()) {
        return None;
    }
    let v = if n.iter().any(|c| c.is_infinite()) {
        n.map(|c| if c.is_infinite() { c.signum() } else { 0.0 })
    } else {
        n
    };
    let largest = v.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    if largest == 0.0 {
        return None;
    }
    let s = v.map(|c| f64::from(c) / f64::from(largest));
    let len = libm::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    Some(s.map(|c| (c / len) as f32))
}

/// Projected noise at a point `r` already reduced into `[0, n)^3`, for a unit normal.
///
/// Coefficients are addressed relative to the cell `floor(r)`, so all arithmetic runs on small
/// numbers (the fraction and offsets of at most a few cells) whatever the point was.
pub(crate) fn projected_value(coeffs: &[f32], n: usize, r: [f64; 3], normal: [f32; 3]) -> f32 {
    let cell = r.map(|x| x as usize);
    let frac = [0, 1, 2].map(|i| (r[i] - cell[i] as f64) as f32);
    let mut lo = [0i32; 3];
    let mut hi = [0i32; 3];
    for i in 0..3 {
        let ni = normal[i];
        // The support of the weight along axis i: 3|n_i| + 3 sqrt((1 - n_i^2) / 2).
        let support = 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5);
        lo[i] = libm::ceilf(frac[i] - support) as i32;
        hi[i] = libm::floorf(frac[i] + support) as i32;
    }
    let ni = n as i64;
    let wrap = |axis: usize, k: i32| -> usize {
        (cell[axis] as i64 + i64::from(k)).rem_euclid(ni) as usize
    };
    let mut sum = 0.0f32;
    for k2 in lo[2]..=hi[2] {
        let d2 = frac[2] - k2 as f32;
        let z = wrap(2, k2) * n * n;
        for k1 in lo[1]..=hi[1] {
            let d1 = frac[1] - k1 as f32;
            let zy = z + wrap(1, k1) * n;
            let (first, last) = row_support(frac[0], d1, d2, normal, lo[0], hi[0]);
            for k0 in first..=last {
                let d0 = frac[0] - k0 as f32;
                let dot = normal[0] * d0 + normal[1] * d1 + normal[2] * d2;
                let half = dot * 0.5;
                let w0 = basis(1.5 - d0 + normal[0] * half);
                if w0 == 0.0 {
                    continue;
                }
                let w1 = basis(1.5 - d1 + normal[1] * half);
                if w1 == 0.0 {
                    continue;
                }
                let w2 = basis(1.5 - d2 + normal[2] * half);
                if w2 == 0.0 {
                    continue;
                }
                sum += w0 * w1 * w2 * coeffs[zy + wrap(0, k0)];
            }
        }
    }
    sum
}

/// The range of `k0` in `lo..=hi` outside of which every weight of the row `(k1, k2)` is zero.
///
/// Along a row each `t_i` is linear in `k0` (`t_0` with slope `1 - n_0²/2 >= 1/2`, `t_1` and
/// `t_2` with slope `n_0 n_i / 2`), so `0 < t_i < 3` is an interval of `k0`. The intervals are
/// widened by one on each side to absorb rounding; the loop still tests every weight, so the
/// terms summed, and their order, are exactly those of the full box.
#[inline]
fn row_support(f0: f32, d1: f32, d2: f32, normal: [f32; 3], lo: i32, hi: i32) -> (i32, i32) {
    let [n0, n1, n2] = normal;
    let c = n1 * d1 + n2 * d2;
    // t_i(k0) = base_i + slope_i * k0
    let a0 = 1.0 - n0 * n0 * 0.5;
    let lines = [
        (1.5 - f0 * a0 + n0 * c * 0.5, a0),
        (1.5 - d1 + n1 * (n0 * f0 + c) * 0.5, -n1 * n0 * 0.5),
        (1.5 - d2 + n2 * (n0 * f0 + c) * 0.5, -n2 * n0 * 0.5),
    ];
    let (mut first, mut last) = (lo as f32, hi as f32);
    for (base, slope) in lines {
        if slope.abs() < 1e-6 {
            // Nearly constant along the row: decide by the value, conservatively.
            if base <= -1e-3 || base >= 3.0 + 1e-3 {
                return (0, -1);
            }
            continue;
        }
        let (a, b) = ((0.0 - base) / slope, (3.0 - base) / slope);
        let (from, to) = if a < b { (a, b) } else { (b, a) };
        first = first.max(from - 1.0);
        last = last.min(to + 1.0);
    }
    if first > last {
        return (0, -1);
    }
    (libm::floorf(first) as i32, libm::ceilf(last) as i32)
}
