//! The canonical loop of projected noise, transcribed without any of the fast path's devices:
//! every coefficient of the box in `k2`, `k1`, `k0` order, the `f32` weight as documented in
//! `src/projected.rs`, terms of zero weight skipped. At a reduced point `r` and a unit normal
//! `nrm`; `basis` is the quadratic B-spline (`bspline::basis`). Shared by the unit tests of
//! `src/projected.rs` and `tests/canonical.rs`.

pub fn projected_reduced(
    c: &[f32],
    n: usize,
    r: [f64; 3],
    nrm: [f32; 3],
    basis: fn(f32) -> f32,
) -> f32 {
    let cell = r.map(libm::floor);
    let frac = [0, 1, 2].map(|i| (r[i] - cell[i]) as f32);
    let mut lo = [0i64; 3];
    let mut hi = [0i64; 3];
    for i in 0..3 {
        let ni = nrm[i];
        let support = 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5);
        lo[i] = libm::ceilf(frac[i] - support) as i64;
        hi[i] = libm::floorf(frac[i] + support) as i64;
    }
    let wrap = |axis: usize, k: i64| (cell[axis] as i64 + k).rem_euclid(n as i64) as usize;
    let mut sum = 0.0f32;
    for k2 in lo[2]..=hi[2] {
        for k1 in lo[1]..=hi[1] {
            for k0 in lo[0]..=hi[0] {
                let d = [
                    frac[0] - k0 as f32,
                    frac[1] - k1 as f32,
                    frac[2] - k2 as f32,
                ];
                let dot = nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2];
                let half = dot * 0.5;
                let w = [0, 1, 2].map(|i| basis(1.5 - d[i] + nrm[i] * half));
                if w.iter().all(|&x| x != 0.0) {
                    let idx = wrap(0, k0) + n * (wrap(1, k1) + n * wrap(2, k2));
                    sum += w[0] * w[1] * w[2] * c[idx];
                }
            }
        }
    }
    sum
}
