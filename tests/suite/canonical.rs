//! The determinism promise for the fast paths: every evaluation gives the bits of a plain
//! transcription of the canonical arithmetic (the order `src/sample.rs` and
//! `src/projected.rs` define), checked bit for bit at many points, tile sizes and normals.

use crate::common;
use wavelet_noise_testkit::reference as projected_reference;

use common::Points;
use wavelet_noise::{bspline, Tile};

/// `x mod n` as documented for `Coord` reduction: the exact remainder in `[0, n)`, with a
/// negative remainder that rounds up to `n` mapped to its periodic twin `0`.
fn reduce(x: f64, n: f64) -> f64 {
    let r = libm::fmod(x, n);
    let r = if r < 0.0 { r + n } else { r };
    if r >= n {
        0.0
    } else {
        r
    }
}

/// The middle lattice index and `t` of a reduced coordinate, from its integer part and
/// fraction (`src/coord.rs`).
fn lattice(r: f64) -> (usize, f32) {
    let cell = libm::floor(r);
    let frac = r - cell;
    if frac > 0.5 {
        (cell as usize + 1, (1.5 - frac) as f32)
    } else {
        (cell as usize, (0.5 - frac) as f32)
    }
}

/// Plain evaluation in the canonical order: three taps per row along axis 0,
/// `(w0·a + w1·b) + w2·c`, then each higher axis weights the three sums below it the same way.
fn canonical_sample<const D: usize>(c: &[f32], n: usize, p: [f64; D]) -> f32 {
    if p.iter().any(|x| !x.is_finite()) {
        return 0.0;
    }
    let mut index = [[0usize; 3]; D];
    let mut weight = [[0.0f32; 3]; D];
    for axis in 0..D {
        let (mid, t) = lattice(reduce(p[axis], n as f64));
        index[axis] = [0, 1, 2].map(|j| (mid + n + j - 1) % n);
        weight[axis] = [
            t * t * 0.5,
            1.0 - t * t * 0.5 - (1.0 - t) * (1.0 - t) * 0.5,
            (1.0 - t) * (1.0 - t) * 0.5,
        ];
    }
    fn level<const D: usize>(
        c: &[f32],
        n: usize,
        axis: usize,
        base: usize,
        index: &[[usize; 3]; D],
        weight: &[[f32; 3]; D],
    ) -> f32 {
        let stride = n.pow(axis as u32);
        let v = |j: usize| {
            let at = base + index[axis][j] * stride;
            if axis == 0 {
                c[at]
            } else {
                level(c, n, axis - 1, at, index, weight)
            }
        };
        let w = weight[axis];
        w[0] * v(0) + w[1] * v(1) + w[2] * v(2)
    }
    level(c, n, D - 1, 0, &index, &weight)
}

/// `unit_normal` as documented: divide by the largest component, normalise in `f64`.
fn unit(n: [f32; 3]) -> Option<[f32; 3]> {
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

/// Projected evaluation in the canonical order: every coefficient of the paper's box (float
/// absolute value), `k2`, `k1`, `k0` ascending, the weight of each in `f32` exactly as
/// `src/projected.rs` writes it, terms with a zero weight skipped.
fn canonical_projected(c: &[f32], n: usize, p: [f64; 3], normal: [f32; 3]) -> f32 {
    let Some(nrm) = unit(normal) else {
        return 0.0;
    };
    if p.iter().any(|x| !x.is_finite()) {
        return 0.0;
    }
    let r = p.map(|x| reduce(x, n as f64));
    projected_reference::projected_reduced(c, n, r, nrm, bspline::basis)
}

/// Test coordinates: uniform over a wide range, near lattice and half-lattice points, huge.
fn coordinate(points: &mut Points, n: usize) -> f64 {
    let u = points.unit();
    let v = points.unit();
    match (u * 8.0) as u32 {
        0 => (v * 2.0 - 1.0) * 1e12,
        1 => ((v * 4.0 * n as f64) as i64 as f64) * 0.5 + (points.unit() - 0.5) * 1e-9,
        2 => (v * 2.0 - 1.0) * n as f64 * 0.01,
        3 => f64::from(((v * 2.0 - 1.0) * 1e4) as f32),
        _ => (v * 2.0 - 1.0) * 3.0 * n as f64,
    }
}

fn random_tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    let mut p = Points(seed | 1);
    let len = N.pow(D as u32);
    Tile::from_coefficients((0..len).map(|_| (p.unit() * 2.0 - 1.0) as f32).collect()).unwrap()
}

fn check_plain<const N: usize, const D: usize>(count: usize) {
    let tile = random_tile::<N, D>(N as u64 * 31 + D as u64);
    let mut points = Points(0x9e37_79b9 + N as u64 + D as u64);
    for _ in 0..count {
        let p: [f64; D] = core::array::from_fn(|_| coordinate(&mut points, N));
        let want = canonical_sample(tile.coefficients(), N, p);
        assert_eq!(
            tile.sample(p).to_bits(),
            want.to_bits(),
            "N={N} D={D} p={p:?}"
        );
        assert_eq!(tile.sample_with_gradient(p).0.to_bits(), want.to_bits());
        let pf = p.map(|x| x as f32);
        let want_f32 = canonical_sample(tile.coefficients(), N, pf.map(f64::from));
        assert_eq!(tile.sample(pf).to_bits(), want_f32.to_bits(), "p={pf:?}");
    }
}

#[test]
fn sample_has_the_bits_of_the_canonical_order() {
    check_plain::<6, 1>(2000);
    check_plain::<6, 1>(2000);
    check_plain::<128, 1>(2000);
    check_plain::<2, 2>(2000);
    check_plain::<10, 2>(2000);
    check_plain::<64, 2>(2000);
    check_plain::<2, 3>(2000);
    check_plain::<4, 3>(2000);
    check_plain::<6, 3>(2000);
    check_plain::<16, 3>(4000);
    check_plain::<24, 3>(2000);
    check_plain::<4, 4>(2000);
    check_plain::<6, 4>(2000);
}

fn normal(points: &mut Points) -> [f32; 3] {
    let mut v = [0.0f32; 3];
    let kind = (points.unit() * 6.0) as u32;
    for (i, c) in v.iter_mut().enumerate() {
        let u = (points.unit() * 2.0 - 1.0) as f32;
        *c = match kind {
            // Axis-aligned and nearly axis-aligned normals, where slopes vanish.
            0 => {
                if i == 2 {
                    1.0
                } else {
                    0.0
                }
            }
            1 => {
                if i == 0 {
                    u.signum()
                } else {
                    u * 1e-4
                }
            }
            2 => {
                if i == 1 {
                    0.0
                } else {
                    u
                }
            }
            3 => u * 1e-30,
            _ => u,
        };
    }
    v
}

fn check_projected<const N: usize>(count: usize) {
    let tile = random_tile::<N, 3>(N as u64 * 7 + 1);
    let mut points = Points(0x5eed + N as u64);
    for _ in 0..count {
        let p: [f64; 3] = core::array::from_fn(|_| coordinate(&mut points, N));
        let nrm = normal(&mut points);
        let want = canonical_projected(tile.coefficients(), N, p, nrm);
        assert_eq!(
            tile.sample_projected(p, nrm).to_bits(),
            want.to_bits(),
            "N={N} p={p:?} normal={nrm:?}: {} vs {want}",
            tile.sample_projected(p, nrm)
        );
    }
}

#[test]
fn projected_has_the_bits_of_the_full_box_loop() {
    check_projected::<2>(500);
    check_projected::<4>(1000);
    check_projected::<6>(1000);
    check_projected::<8>(1000);
    check_projected::<16>(20000);
    check_projected::<32>(2000);
}

/// The exact plain variance as documented in `src/variance.rs`: at every integer point, the
/// canonical three-level sum of the neighbours `p, p + 1, p + 2` weighted by the spectral
/// factor `h`, squared in `f64` and added point by point (axis 0 fastest), over `N^D`.
fn canonical_variance<const D: usize>(c: &[f32], n: usize) -> f64 {
    // The factor as `src/variance.rs` documents it, to its f32 rounding.
    #[allow(clippy::excessive_precision)]
    const H: [f32; 3] = [
        0.670_138_953_880_429_7,
        0.317_425_814_164_944_6,
        0.012_435_231_954_625_664,
    ];
    let mut sum = 0.0f64;
    for point in 0..c.len() {
        let mut coord = [0usize; D];
        let mut rest = point;
        for x in coord.iter_mut() {
            *x = rest % n;
            rest /= n;
        }
        fn level<const D: usize>(
            c: &[f32],
            n: usize,
            axis: usize,
            base: usize,
            p: &[usize; D],
        ) -> f32 {
            let stride = n.pow(axis as u32);
            let v = |j: usize| {
                let at = base + (p[axis] + j) % n * stride;
                if axis == 0 {
                    c[at]
                } else {
                    level(c, n, axis - 1, at, p)
                }
            };
            H[0] * v(0) + H[1] * v(1) + H[2] * v(2)
        }
        let v = f64::from(level(c, n, D - 1, 0, &coord));
        sum += v * v;
    }
    sum / c.len() as f64
}

fn check_variance<const N: usize, const D: usize>() {
    let tile = random_tile::<N, D>(N as u64 * 5 + D as u64);
    let want = canonical_variance::<D>(tile.coefficients(), N) as f32;
    assert_eq!(tile.variance().to_bits(), want.to_bits(), "N={N} D={D}");
}

#[test]
fn variance_has_the_bits_of_the_point_by_point_sum() {
    check_variance::<6, 1>();
    check_variance::<8, 1>();
    check_variance::<2, 2>();
    check_variance::<4, 2>();
    check_variance::<6, 2>();
    check_variance::<64, 2>();
    check_variance::<2, 3>();
    check_variance::<4, 3>();
    check_variance::<6, 3>();
    check_variance::<10, 3>();
    check_variance::<32, 3>();
    check_variance::<4, 4>();
}
