//! The single-band variance of a tile, computed from its coefficients, which is what
//! normalises multiband noise (the paper hard-codes 0.210 and 0.296, right only for its N = 128
//! tiles).

use crate::coord::wrapped_neighbours;
use crate::sample::tile_sum;

/// A three-tap spectral factor `h` of the quadratic B-spline's autocorrelation
/// `g = (1/120, 13/60, 11/20, 13/60, 1/120)`: `Σ_k h_k h_{k+d} = g_d`. It is the scaled
/// minimum-phase root pair of the quintic Euler–Frobenius polynomial
/// `z^4 + 26z^3 + 66z^2 + 26z + 1`, rounded to `f32`, and turns the exact mean of the squared
/// noise into a sum of squares of a 3^D stencil.
pub(crate) const AUTOCORRELATION_FACTOR: [f32; 3] = [0.670_138_96, 0.317_425_82, 0.012_435_232];

/// The mean over all positions of the squared plain noise, exactly: with `x` the coefficients
/// and `G` the B-spline autocorrelation, the mean is `<x, G x> / N^D`, and `G = HᵀH` with the
/// separable three-tap `H` above, so it is `|H x|² / N^D`. 0 for a slice of another length
/// than `N^D` (not a tile's: the tile checks it).
pub(crate) fn plain_variance<const N: usize, const D: usize>(coeffs: &[f32]) -> f64 {
    if coeffs.len() != N.pow(D as u32) {
        return 0.0;
    }
    // Up to 36 N bytes of stack for the row ring.
    if uses_rows::<N, D>() {
        return plain_variance_by_rows::<N, D>(coeffs);
    }
    plain_variance_by_points::<N, D>(coeffs)
}

/// Whether [`plain_variance`] goes through [`stencil_values_by_rows`].
pub(crate) const fn uses_rows<const N: usize, const D: usize>() -> bool {
    N <= 1024 && (D == 2 || D == 3)
}

/// [`plain_variance`] point by point, through the generic stencil (with `n = N`, which the
/// compiler sees).
fn plain_variance_by_points<const N: usize, const D: usize>(coeffs: &[f32]) -> f64 {
    // A tile's coefficients, `N^D` of them; `get` says so without a panic path.
    let Some(coeffs) = coeffs.get(..N.pow(D as u32)) else {
        return 0.0;
    };
    let n = N;
    let weights = [AUTOCORRELATION_FACTOR; D];
    let mut sum = 0.0f64;
    let mut point = [0usize; D];
    for _ in 0..coeffs.len() {
        let mut offsets = [[0usize; 3]; D];
        let mut stride = 1;
        for axis in 0..D {
            // Neighbours point, point + 1, point + 2 (mod n).
            // Below `n^D` (wrapping only drops the overflow paths).
            offsets[axis] =
                wrapped_neighbours(point[axis].wrapping_add(1), n).map(|i| i.wrapping_mul(stride));
            stride = stride.wrapping_mul(n);
        }
        let v = f64::from(tile_sum::<N, D>(coeffs, &offsets, &weights));
        sum += v * v;
        // Advance the odometer, axis 0 fastest.
        for p in point.iter_mut() {
            // Below n (the odometer wraps at n).
            *p = p.wrapping_add(1);
            if *p < n {
                break;
            }
            *p = 0;
        }
    }
    sum / coeffs.len() as f64
}

/// The projected noise's autocorrelation kernel averaged over uniformly distributed normals,
/// `K(δ) = 2 E_n[Π_i B5((δ - n (n·δ)/2)_i)]`, for each lag class `(a, b, c)` (the sorted
/// absolute lag components; the kernel has the cube's symmetries). Derived by
/// `tools/projected_kernel.py`, converged to about 1e-12. Lags with a component of 5 (at most
/// 2.3e-6, against 0.333 at the origin) are left out; the kernel vanishes from 6 on.
const PROJECTED_AUTOCORRELATION: [(usize, usize, usize, f64); 35] = [
    (0, 0, 0, 0.3327500000000008),
    (0, 0, 1, 0.17019208628509666),
    (0, 0, 2, 0.027216807335856796),
    (0, 0, 3, 0.002768218703879044),
    (0, 0, 4, 0.00017546382918680033),
    (0, 1, 1, 0.09107154370457313),
    (0, 1, 2, 0.017006237954590844),
    (0, 1, 3, 0.00198570239655329),
    (0, 1, 4, 0.00013320507159948362),
    (0, 2, 2, 0.004734974324627279),
    (0, 2, 3, 0.0007339987772738313),
    (0, 2, 4, 5.602666694505597e-05),
    (0, 3, 3, 0.00013930630802006845),
    (0, 3, 4, 1.191713704254451e-05),
    (0, 4, 4, 1.0691850398243474e-06),
    (1, 1, 1, 0.0510883360320183),
    (1, 1, 2, 0.010986301153908789),
    (1, 1, 3, 0.0014339317920919778),
    (1, 1, 4, 0.00010111009821750219),
    (1, 2, 2, 0.0032956507580211053),
    (1, 2, 3, 0.0005398657960200231),
    (1, 2, 4, 4.26434921676077e-05),
    (1, 3, 3, 0.00010470396065295434),
    (1, 3, 4, 9.144292479265504e-06),
    (1, 4, 4, 8.313613547925422e-07),
    (2, 2, 2, 0.0011554271870653915),
    (2, 2, 3, 0.00021308946437371943),
    (2, 2, 4, 1.8211348764511878e-05),
    (2, 3, 3, 4.3590484689614495e-05),
    (2, 3, 4, 3.999346474110813e-06),
    (2, 4, 4, 3.7596024711163437e-07),
    (3, 3, 3, 9.445485205819396e-06),
    (3, 3, 4, 9.07726825749222e-07),
    (3, 4, 4, 8.832649664106196e-08),
    (4, 4, 4, 8.685697724740824e-09),
];

/// The axis-0 lags `-LAG_RADIUS..=LAG_RADIUS`, side by side.
const LAGS: usize = 2 * LAG_RADIUS + 1;

/// [`PROJECTED_AUTOCORRELATION`] at every lag of `[-4, 4]^3`, indexed `[dz + 4][dy + 4][dx + 4]`
/// (built at compile time, so the loops over lags index nothing at run time).
const PROJECTED_KERNEL: [[[f64; LAGS]; LAGS]; LAGS] = projected_kernel();

const fn projected_kernel() -> [[[f64; LAGS]; LAGS]; LAGS] {
    let mut kernel = [[[0.0f64; LAGS]; LAGS]; LAGS];
    let mut i = 0;
    while i < LAGS * LAGS * LAGS {
        let (z, y, x) = (i / (LAGS * LAGS), i / LAGS % LAGS, i % LAGS);
        // The lag class: the sorted absolute components.
        let mut v = [
            z.abs_diff(LAG_RADIUS),
            y.abs_diff(LAG_RADIUS),
            x.abs_diff(LAG_RADIUS),
        ];
        let mut pass = 0;
        while pass < 3 {
            let mut k = 0;
            while k + 1 < 3 {
                if v[k] > v[k + 1] {
                    (v[k], v[k + 1]) = (v[k + 1], v[k]);
                }
                k += 1;
            }
            pass += 1;
        }
        let mut e = 0;
        while e < PROJECTED_AUTOCORRELATION.len() {
            let (a, b, c, k) = PROJECTED_AUTOCORRELATION[e];
            if a == v[0] && b == v[1] && c == v[2] {
                kernel[z][y][x] = k;
            }
            e += 1;
        }
        i += 1;
    }
    kernel
}

/// [`plain_variance`] for `D` = 2 or 3 with the same bits: the three-tap sums along axis 0
/// (the innermost level of the stencil) of each coefficient row are computed once into a
/// ring of rows and shared by the 3 (2D) or 9 (3D) output rows that use them; the squares
/// are still added point by point, axis 0 fastest.
fn plain_variance_by_rows<const N: usize, const D: usize>(c: &[f32]) -> f64 {
    let planes = if D == 3 { N } else { 1 };
    let mut sum = 0.0f64;
    stencil_values_by_rows::<N, D>(c, 0..planes, |v| {
        let v = f64::from(v);
        sum += v * v;
    });
    sum / (N.pow(D as u32)) as f64
}

/// The spectral-factor stencil at every point of the planes `planes` (axis-2 coordinates;
/// `0..1` in 2D), in point order, into `sink`. Planes are independent, which is what lets the
/// `rayon` build compute them in parallel and still add the squares in order. `c` holds the
/// `N^D` coefficients (the rows of a shorter slice are missing, and the values stop there).
pub(crate) fn stencil_values_by_rows<const N: usize, const D: usize>(
    c: &[f32],
    planes: core::ops::Range<usize>,
    mut sink: impl FnMut(f32),
) {
    let h = AUTOCORRELATION_FACTOR;
    // Row (y', z') of the unwrapped neighbour indices lives in slot y' % 3 + 3 (z' % 3).
    let mut ring = [[0.0f32; N]; 9];
    let rows = c.as_chunks::<N>().0;
    let depth = if D == 3 { 3 } else { 1 };
    for z in planes {
        for y in 0..N {
            let first_new = if y == 0 { 0 } else { 2 };
            for ky in first_new..3 {
                for kz in 0..depth {
                    let (yy, zz) = (y + ky, z + kz);
                    let Some(row) = rows.get(yy % N + N * (zz % N)) else {
                        return;
                    };
                    three_tap_sums::<N>(row, &mut ring[yy % 3 + 3 * (zz % 3)]);
                }
            }
            let slot = |ky: usize, kz: usize| &ring[(y + ky) % 3 + 3 * ((z + kz) % 3)];
            let [r00, r10, r20] = [0, 1, 2].map(|ky| slot(ky, 0));
            if D == 2 {
                for x in 0..N {
                    sink(h[0] * r00[x] + h[1] * r10[x] + h[2] * r20[x]);
                }
                continue;
            }
            let [r01, r11, r21] = [0, 1, 2].map(|ky| slot(ky, 1));
            let [r02, r12, r22] = [0, 1, 2].map(|ky| slot(ky, 2));
            // The row's values first (vector arithmetic), then handed out in order.
            let mut values = [0.0f32; N];
            for (x, v) in values.iter_mut().enumerate() {
                let p0 = h[0] * r00[x] + h[1] * r10[x] + h[2] * r20[x];
                let p1 = h[0] * r01[x] + h[1] * r11[x] + h[2] * r21[x];
                let p2 = h[0] * r02[x] + h[1] * r12[x] + h[2] * r22[x];
                *v = h[0] * p0 + h[1] * p1 + h[2] * p2;
            }
            values.iter().for_each(|&v| sink(v));
        }
    }
}

/// `h0 row[x] + h1 row[x + 1] + h2 row[x + 2]` (indices mod N) for every `x`.
#[inline]
fn three_tap_sums<const N: usize>(row: &[f32; N], out: &mut [f32; N]) {
    let h = AUTOCORRELATION_FACTOR;
    for x in 0..N {
        let (x1, x2) = ((x + 1) % N, (x + 2) % N);
        out[x] = h[0] * row[x] + h[1] * row[x1] + h[2] * row[x2];
    }
}

/// Lag radius of [`PROJECTED_AUTOCORRELATION`].
const LAG_RADIUS: usize = 4;

/// Positions per axis over which the autocorrelation of a large tile is averaged.
const AUTOCORRELATION_BOX: usize = 32;

/// The quadratic B-spline's autocorrelation at integer lags 0, 1, 2 (the quintic B-spline).
const PLAIN_AUTOCORRELATION: [f64; 3] = [11.0 / 20.0, 13.0 / 60.0, 1.0 / 120.0];

/// The mean squared projected noise over positions and uniformly distributed normals:
/// `Σ_δ R(δ) K(δ)`, with `R(δ)` the tile's autocorrelation at lag `δ` in `[-4, 4]^3`.
///
/// `R` is averaged over the positions of the tile's `32^3` corner box (all of it for `N <= 32`)
/// with lags wrapping round the whole tile, which bounds the cost at about 12 M multiply-adds.
/// The box's local energy is then divided out with the plain kernel on the same box:
/// `plain * Σ R K / Σ R G`, where `Σ R G` over the whole tile is `plain` exactly. For tiles up
/// to `32^3` the result is exact up to the kernel's truncation. 0 if `coeffs` is not `n^3`
/// values (not a tile's: the tile checks it).
///
/// The products and the sums of a plane run in `f32` (a single-precision FPU's own arithmetic:
/// this is most of the work of generating a 3D tile), on the coefficients scaled by a power of
/// two that brings the largest to at most 1 (exact, and a factor that cancels in the ratio, so
/// coefficients up to [`MAX_COEFFICIENT`](crate::MAX_COEFFICIENT) neither overflow nor lose
/// precision). Each lag's sum over a row (at most 32 products) and each plane's sum of rows (at
/// most 32) are `f32`; the planes and the kernel weights are added in `f64`. Every lag sum is
/// then within `(2 + 2 · 31) u Σ|a b|` of its exact value (`u = 2^-24`), which the unit tests
/// hold the result to.
pub(crate) fn projected_variance(coeffs: &[f32], n: usize, plain: f64) -> f64 {
    // Any other length is not a tile's (the tile checks it): 0, as for a flat tile.
    if n == 0 || n.checked_pow(3) != Some(coeffs.len()) {
        return 0.0;
    }
    let span = n.min(AUTOCORRELATION_BOX);
    let r = LAG_RADIUS as isize;
    // For each lag along an axis, where each box position lands (wrapped).
    let mut shifted = [[0usize; AUTOCORRELATION_BOX]; LAGS];
    for (j, row) in shifted.iter_mut().enumerate() {
        for (x, slot) in row.iter_mut().enumerate().take(span) {
            *slot = (x as isize + j as isize - r).rem_euclid(n as isize) as usize;
        }
    }
    let (mut projected, mut flat) = (0.0f64, 0.0f64);
    let scale = unit_scale(coeffs);
    // Where the lagged row starts: position -LAG_RADIUS, wrapped.
    let first_lagged = shifted[0][0];
    // The lagged row's length: the box row and the lags on either side.
    let lagged_len = span + 2 * LAG_RADIUS;
    for ((dz, kernel_z), shift_z) in (-r..=r).zip(&PROJECTED_KERNEL).zip(&shifted) {
        for ((dy, kernel_zy), shift_y) in (-r..=r).zip(kernel_z).zip(&shifted) {
            // R(δ) = R(-δ): visit one of each pair and count it twice.
            if (dz, dy) < (0, 0) {
                continue;
            }
            // The nine sums of the axis-0 lags side by side: each is still added in its own
            // (z, y, x) order, but nine independent sums run at the adder's throughput, where
            // one waits for its previous addition at every term.
            let mut sums = [0.0f64; LAGS];
            // The lagged row, scaled and unwrapped: lag dx of position x is at x + dx + r, so
            // the nine terms of a position are contiguous (vector loads).
            let mut lagged = [0.0f32; AUTOCORRELATION_BOX + 2 * LAG_RADIUS];
            for (z, &z2) in shift_z.iter().enumerate().take(span) {
                let mut plane = [0.0f32; LAGS];
                for (y, &y2) in shift_y.iter().enumerate().take(span) {
                    // Both rows are in the tile (positions and wrapped lags are below n).
                    // Wrapped starts would be out of range too (no wrap for a tile's indices).
                    let at = |z: usize, y: usize| z.wrapping_mul(n).wrapping_add(y).wrapping_mul(n);
                    let row = coeffs.get(at(z, y)..).and_then(|c| c.get(..span));
                    let row2 = coeffs.get(at(z2, y2)..).and_then(|c| c.get(..n));
                    let (Some(row), Some(row2)) = (row, row2) else {
                        return 0.0;
                    };
                    // In runs of contiguous coefficients (one wrap for a large tile).
                    let (mut filled, mut at) = (0, first_lagged);
                    while filled < lagged_len {
                        let slots = lagged.get_mut(filled..lagged_len);
                        let (Some(slots), Some(run)) = (slots, row2.get(at..)) else {
                            return 0.0;
                        };
                        if run.is_empty() {
                            return 0.0;
                        }
                        let copied = slots.len().min(run.len());
                        for (slot, &v) in slots.iter_mut().zip(run) {
                            *slot = v * scale;
                        }
                        (filled, at) = (filled + copied, 0);
                    }
                    let mut line = [0.0f32; LAGS];
                    for (&c, terms) in row.iter().zip(lagged.windows(LAGS)) {
                        // Scaled products are at most 1: no overflow.
                        let c = c * scale;
                        for (sum, &b) in line.iter_mut().zip(terms) {
                            *sum += c * b;
                        }
                    }
                    for (sum, &l) in plane.iter_mut().zip(&line) {
                        *sum += l;
                    }
                }
                for (sum, &l) in sums.iter_mut().zip(&plane) {
                    *sum += f64::from(l);
                }
            }
            for ((dx, &sum), &k) in (-r..=r).zip(&sums).zip(kernel_zy) {
                let lag = (dz, dy, dx);
                if lag < (0, 0, 0) {
                    continue;
                }
                let (ax, ay, az) = (dx.unsigned_abs(), dy.unsigned_abs(), dz.unsigned_abs());
                let pairs = if lag == (0, 0, 0) { 1.0 } else { 2.0 };
                projected += pairs * k * sum;
                if ax <= 2 && ay <= 2 && az <= 2 {
                    let g = PLAIN_AUTOCORRELATION;
                    flat += pairs * g[ax] * g[ay] * g[az] * sum;
                }
            }
        }
    }
    if flat > 0.0 {
        plain * projected / flat
    } else {
        0.0
    }
}

/// The power of two that brings the largest magnitude of `coeffs` to `[1/2, 1]` (1 for an
/// all-zero or empty slice, and never a value that overflows or underflows `f32`).
fn unit_scale(coeffs: &[f32]) -> f32 {
    let largest = coeffs.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    if !(largest > 0.0 && largest.is_finite()) {
        return 1.0;
    }
    // The exponent of the largest: 2^e <= largest < 2^(e + 1); scale by 2^-(e + 1).
    let e = ((largest.to_bits() >> 23) as i32 - 127).max(-126);
    let k = (-(e + 1)).clamp(-126, 127);
    f32::from_bits(((127 + k) as u32) << 23)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lag sums one lag at a time, in lag order: what [`projected_variance`] computes with
    /// its axis-0 lags summed side by side.
    /// The projected variance from every lag's sum of products in `f64` (the reference), and
    /// the bound on how far the `f32` sums of [`projected_variance`] may move it: each lag sum
    /// within `64 u Σ|a b|`, so the two kernel sums within `Σ pairs |k| 64 u Σ|a b|`, and
    /// the ratio by the sum of their relative errors (plus the `f64` rounding of the sums).
    fn projected_variance_lag_by_lag(coeffs: &[f32], n: usize, plain: f64) -> (f64, f64) {
        let mut kernel = [0.0f64; (LAG_RADIUS + 1) * (LAG_RADIUS + 1) * (LAG_RADIUS + 1)];
        let class = |a: usize, b: usize, c: usize| {
            let mut v = [a, b, c];
            v.sort_unstable();
            (v[0] * (LAG_RADIUS + 1) + v[1]) * (LAG_RADIUS + 1) + v[2]
        };
        for &(a, b, c, k) in &PROJECTED_AUTOCORRELATION {
            kernel[class(a, b, c)] = k;
        }
        let span = n.min(AUTOCORRELATION_BOX);
        let r = LAG_RADIUS as isize;
        let wrap = |x: usize, d: isize| (x as isize + d).rem_euclid(n as isize) as usize;
        let (mut projected, mut flat) = (0.0f64, 0.0f64);
        let (mut projected_error, mut flat_error) = (0.0f64, 0.0f64);
        let (mut projected_abs, mut flat_abs) = (0.0f64, 0.0f64);
        let u = f64::from(f32::EPSILON) / 2.0;
        for dz in -r..=r {
            for dy in -r..=r {
                for dx in -r..=r {
                    let lag = (dz, dy, dx);
                    if lag < (0, 0, 0) {
                        continue;
                    }
                    let (mut sum, mut magnitude) = (0.0f64, 0.0f64);
                    for z in 0..span {
                        for y in 0..span {
                            for x in 0..span {
                                let a = coeffs[(z * n + y) * n + x];
                                let b = coeffs[(wrap(z, dz) * n + wrap(y, dy)) * n + wrap(x, dx)];
                                let product = f64::from(a) * f64::from(b);
                                sum += product;
                                magnitude += product.abs();
                            }
                        }
                    }
                    let (ax, ay, az) = (dx.unsigned_abs(), dy.unsigned_abs(), dz.unsigned_abs());
                    let pairs = if lag == (0, 0, 0) { 1.0 } else { 2.0 };
                    let k = pairs * kernel[class(ax, ay, az)];
                    projected += k * sum;
                    projected_error += k.abs() * 64.0 * u * magnitude;
                    projected_abs += (k * sum).abs();
                    if ax <= 2 && ay <= 2 && az <= 2 {
                        let g = PLAIN_AUTOCORRELATION;
                        let k = pairs * g[ax] * g[ay] * g[az];
                        flat += k * sum;
                        flat_error += k.abs() * 64.0 * u * magnitude;
                        flat_abs += (k * sum).abs();
                    }
                }
            }
        }
        if flat > 0.0 {
            let value = plain * projected / flat;
            // The f64 sums of either computation: far below the f32 terms, but stated.
            let wide = 1e-12 * (projected_abs / projected.abs() + flat_abs / flat.abs());
            let relative = projected_error / projected.abs() + flat_error / flat.abs() + wide;
            (value, 1.01 * value.abs() * relative)
        } else {
            (0.0, 0.0)
        }
    }

    #[test]
    fn projected_variance_is_within_its_bound_of_the_f64_lag_by_lag_sums() {
        let mut rng = wavelet_noise_testkit::rng::Points(0x2545_f491_4f6c_dd1d);
        let mut values = [0.0f32; 40 * 40 * 40];
        for v in values.iter_mut() {
            *v = (rng.next_u64() >> 40) as f32 / 8_388_608.0 - 1.0;
        }
        let mut scaled = [0.0f32; 40 * 40 * 40];
        for n in [3, 8, 9, 32, 33, 40] {
            // Unit coefficients, tiny ones and ones near MAX_COEFFICIENT (whose f32 squares
            // overflow without the scaling).
            for scale in [1.0f32, 3.0e-20, 1.0e30] {
                let c = &mut scaled[..n * n * n];
                for (s, &v) in c.iter_mut().zip(&values) {
                    *s = v * scale;
                }
                let (want, bound) = projected_variance_lag_by_lag(c, n, 0.25);
                let got = projected_variance(c, n, 0.25);
                assert!(
                    (got - want).abs() <= bound && bound < 1e-3 * want,
                    "n = {n}, scale {scale:e}: {got} vs {want}, bound {bound:e}"
                );
            }
        }
    }
}
