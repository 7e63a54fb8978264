//! The single-band variance of a tile, computed from its coefficients, which is what
//! normalises multiband noise (the paper hard-codes 0.210 and 0.296, right only for its N = 128
//! tiles).

use crate::projected::{projected_value, unit_normal};
use crate::sample::{weighted_sum, wrapped_neighbours, Stencil};

/// A three-tap spectral factor `h` of the quadratic B-spline's autocorrelation
/// `g = (1/120, 13/60, 11/20, 13/60, 1/120)`: `Σ_k h_k h_{k+d} = g_d`. It turns the exact mean
/// of the squared noise into a sum of squares of a 3^D stencil.
// The digits are those of the exact factor; the f32 rounding of them is what is used.
#[allow(clippy::excessive_precision)]
pub(crate) const AUTOCORRELATION_FACTOR: [f32; 3] = [
    0.670_138_953_880_429_7,
    0.317_425_814_164_944_6,
    0.012_435_231_954_625_664,
];

/// The mean over all positions of the squared plain noise, exactly: with `x` the coefficients
/// and `G` the B-spline autocorrelation, the mean is `<x, G x> / N^D`, and `G = HᵀH` with the
/// separable three-tap `H` above, so it is `|H x|² / N^D`.
pub(crate) fn plain_variance<const N: usize, const D: usize>(coeffs: &[f32]) -> f64 {
    // Up to 36 N bytes of stack for the row ring.
    if uses_rows::<N, D>() {
        return plain_variance_by_rows::<N, D>(coeffs);
    }
    plain_variance_by_points::<D>(coeffs, N)
}

/// Whether [`plain_variance`] goes through [`stencil_values_by_rows`].
pub(crate) const fn uses_rows<const N: usize, const D: usize>() -> bool {
    N <= 1024 && (D == 2 || D == 3)
}

/// [`plain_variance`] point by point, through the generic stencil.
fn plain_variance_by_points<const D: usize>(coeffs: &[f32], n: usize) -> f64 {
    let weights = [AUTOCORRELATION_FACTOR; D];
    let mut sum = 0.0f64;
    let mut point = [0usize; D];
    for _ in 0..coeffs.len() {
        let mut offsets = [[0usize; 3]; D];
        let mut stride = 1;
        for axis in 0..D {
            // Neighbours point, point + 1, point + 2 (mod n).
            offsets[axis] = wrapped_neighbours(point[axis] + 1, n).map(|i| i * stride);
            stride *= n;
        }
        let v = f64::from(weighted_sum(coeffs, n, &offsets, &weights));
        sum += v * v;
        // Advance the odometer, axis 0 fastest.
        for p in point.iter_mut() {
            *p += 1;
            if *p < n {
                break;
            }
            *p = 0;
        }
    }
    sum / coeffs.len() as f64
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
/// `rayon` build compute them in parallel and still add the squares in order.
pub(crate) fn stencil_values_by_rows<const N: usize, const D: usize>(
    c: &[f32],
    planes: core::ops::Range<usize>,
    mut sink: impl FnMut(f32),
) {
    let h = AUTOCORRELATION_FACTOR;
    // Row (y', z') of the unwrapped neighbour indices lives in slot y' % 3 + 3 (z' % 3).
    let mut ring = [[0.0f32; N]; 9];
    let depth = if D == 3 { 3 } else { 1 };
    for z in planes {
        for y in 0..N {
            let first_new = if y == 0 { 0 } else { 2 };
            for ky in first_new..3 {
                for kz in 0..depth {
                    let (yy, zz) = (y + ky, z + kz);
                    let start = (yy % N + N * (zz % N)) * N;
                    three_tap_sums::<N>(&c[start..start + N], &mut ring[yy % 3 + 3 * (zz % 3)]);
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
            for x in 0..N {
                let p0 = h[0] * r00[x] + h[1] * r10[x] + h[2] * r20[x];
                let p1 = h[0] * r01[x] + h[1] * r11[x] + h[2] * r21[x];
                let p2 = h[0] * r02[x] + h[1] * r12[x] + h[2] * r22[x];
                sink(h[0] * p0 + h[1] * p1 + h[2] * p2);
            }
        }
    }
}

/// `h0 row[x] + h1 row[x + 1] + h2 row[x + 2]` (indices mod N) for every `x`.
#[inline]
fn three_tap_sums<const N: usize>(row: &[f32], out: &mut [f32; N]) {
    let h = AUTOCORRELATION_FACTOR;
    let row = &row[..N];
    for x in 0..N {
        let (x1, x2) = ((x + 1) % N, (x + 2) % N);
        out[x] = h[0] * row[x] + h[1] * row[x1] + h[2] * row[x2];
    }
}

/// Points of the quasi-random sequence that estimates the projected variance.
pub(crate) const PROJECTED_SAMPLES: usize = 16384;

/// The mean squared projected noise over positions and uniformly distributed normal directions.
///
/// No closed form as cheap as [`plain_variance`] exists (the weight depends on the normal), so
/// it is estimated at a fixed low-discrepancy set of points and normals, as a ratio to the plain
/// noise at the same points: local fluctuations of the tile's energy cancel in the ratio, and
/// the exact plain variance carries the rest.
pub(crate) fn projected_variance(coeffs: &[f32], n: usize, plain: f64) -> f64 {
    let (mut proj, mut flat) = (0.0f64, 0.0f64);
    for i in 0..PROJECTED_SAMPLES {
        let (p, v) = projected_sample(coeffs, n, i);
        proj += p * p;
        flat += v * v;
    }
    projected_ratio(plain, proj, flat)
}

/// The variance estimate from the sums of squares of [`projected_sample`].
pub(crate) fn projected_ratio(plain: f64, proj: f64, flat: f64) -> f64 {
    if flat > 0.0 {
        plain * proj / flat
    } else {
        0.0
    }
}

/// Sample `i` of the estimate: the projected and the plain noise at the same point.
pub(crate) fn projected_sample(coeffs: &[f32], n: usize, i: usize) -> (f64, f64) {
    // A five-dimensional Kronecker sequence (inverse powers of the root of x^6 = x + 1):
    // three coordinates for the point, two for a uniformly distributed normal.
    const G: f64 = 1.134_724_138_401_519_5;
    let mut alpha = [0.0f64; 5];
    let mut g = 1.0;
    for a in alpha.iter_mut() {
        g *= G;
        *a = 1.0 / g;
    }
    let nf = n as f64;
    let u = alpha.map(|a| {
        let v = 0.5 + a * (i as f64 + 1.0);
        v - libm::floor(v)
    });
    let r = [u[0] * nf, u[1] * nf, u[2] * nf];
    let z = 2.0 * u[3] - 1.0;
    let rho = libm::sqrt((1.0 - z * z).max(0.0));
    let (s, c) = libm::sincos(core::f64::consts::TAU * u[4]);
    let normal =
        unit_normal([(rho * c) as f32, (rho * s) as f32, z as f32]).unwrap_or([0.0, 0.0, 1.0]);
    let p = f64::from(projected_value(coeffs, n, r, normal));
    let v = f64::from(Stencil::at(r, n).value(coeffs));
    (p, v)
}
