//! The independent `f64` reference: coordinates reduced exactly with integer arithmetic, and
//! the paper's plain and projected formulas evaluated in `f64` at the reduced point, with the
//! sum of the magnitudes of their terms (the scale of every rounding bound).

pub(crate) fn pow_mod(mut base: u128, mut exp: u32, m: u128) -> u128 {
    let mut acc = 1 % m;
    base %= m;
    while exp > 0 {
        if exp & 1 == 1 {
            acc = acc * base % m;
        }
        base = base * base % m;
        exp >>= 1;
    }
    acc
}

/// `x mod period` in `[0, period)` computed with integer arithmetic, or `None` if that exact
/// remainder is not representable as `f64` (a tiny negative `x` whose remainder rounds).
/// `period` is an integer below 2^40.
pub(crate) fn exact_rem(x: f64, period: u64) -> Option<f64> {
    assert!(x.is_finite());
    let a = x.abs();
    let p = period as f64;
    let r_abs = if a < p {
        a
    } else {
        // a >= 2 is normal: a = m * 2^e with a 53-bit integer m.
        let bits = a.to_bits();
        let m = u128::from((bits & ((1u64 << 52) - 1)) | (1u64 << 52));
        let e = ((bits >> 52) & 0x7ff) as i32 - 1075;
        if e >= 0 {
            let r = m % u128::from(period) * pow_mod(2, e as u32, u128::from(period))
                % u128::from(period);
            r as f64
        } else {
            let s = (-e) as u32;
            let r = m % (u128::from(period) << s);
            // r < 2^53: exact, and so is the power-of-two division.
            r as f64 / (1u64 << s) as f64
        }
    };
    if x > 0.0 || r_abs == 0.0 {
        return Some(r_abs);
    }
    // period - r_abs, kept only if the subtraction is exact (TwoSum error zero).
    let s = p - r_abs;
    let bv = s - p;
    let av = s - bv;
    let err = (p - av) + (-r_abs - bv);
    (err == 0.0 && s < p).then_some(s)
}

/// The quadratic B-spline weights of the paper in `f64`: `t = mid - (r - 0.5)`.
pub(crate) fn weights64(r: f64) -> (i64, [f64; 3], [f64; 3]) {
    let mid = (r - 0.5).ceil();
    let t = mid - (r - 0.5);
    let w = [
        t * t / 2.0,
        1.0 - t * t / 2.0 - (1.0 - t) * (1.0 - t) / 2.0,
        (1.0 - t) * (1.0 - t) / 2.0,
    ];
    let dw = [-t, 2.0 * t - 1.0, 1.0 - t];
    (mid as i64, w, dw)
}

/// Reference plain value and gradient at a point `r` (any real point; the lattice is wrapped
/// with integer arithmetic).
pub(crate) fn reference_plain<const D: usize>(c: &[f32], n: usize, r: [f64; D]) -> (f64, [f64; D]) {
    reference_plain_impl(c, n, r, true)
}

/// [`reference_plain`] without the gradient.
pub(crate) fn reference_value<const D: usize>(c: &[f32], n: usize, r: [f64; D]) -> f64 {
    reference_plain_impl(c, n, r, false).0
}

pub(crate) fn reference_plain_impl<const D: usize>(
    c: &[f32],
    n: usize,
    r: [f64; D],
    with_gradient: bool,
) -> (f64, [f64; D]) {
    let axes: [(i64, [f64; 3], [f64; 3]); D] = core::array::from_fn(|a| weights64(r[a]));
    let (mut value, mut grad) = (0.0, [0.0; D]);
    for combo in 0..3usize.pow(D as u32) {
        let (mut index, mut stride, mut w) = (0usize, 1usize, 1.0f64);
        let mut j = [0usize; D];
        let mut rest = combo;
        for a in 0..D {
            j[a] = rest % 3;
            rest /= 3;
            let i = (axes[a].0 - 1 + j[a] as i64).rem_euclid(n as i64) as usize;
            index += i * stride;
            stride *= n;
            w *= axes[a].1[j[a]];
        }
        let cv = f64::from(c[index]);
        value += w * cv;
        if !with_gradient {
            continue;
        }
        for (g, ga) in grad.iter_mut().enumerate() {
            let mut dw = 1.0;
            for a in 0..D {
                dw *= if a == g {
                    axes[a].2[j[a]]
                } else {
                    axes[a].1[j[a]]
                };
            }
            *ga += dw * cv;
        }
    }
    (value, grad)
}

/// The quadratic B-spline `B(t)` on `(0, 3)` in `f64`.
pub(crate) fn basis64(t: f64) -> f64 {
    if t > 0.0 && t < 1.0 {
        t * t / 2.0
    } else if (1.0..2.0).contains(&t) {
        1.0 - ((t - 1.0) * (t - 1.0) + (2.0 - t) * (2.0 - t)) / 2.0
    } else if (2.0..3.0).contains(&t) {
        (3.0 - t) * (3.0 - t) / 2.0
    } else {
        0.0
    }
}

/// `n / |n|` in `f64`.
pub(crate) fn unit64(n: [f64; 3]) -> [f64; 3] {
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / len)
}

/// Reference projected value and weight sum `Σ w`: every coefficient of a box of radius 5 (wider than
/// any support, which is at most 3.5), weighted by the paper's formula in `f64`.
pub(crate) fn reference_projected(
    c: &[f32],
    n: usize,
    r: [f64; 3],
    normal: [f64; 3],
) -> (f64, f64) {
    let base = r.map(|x| x.floor() as i64);
    let (mut value, mut abs) = (0.0, 0.0);
    for k2 in -5..=5i64 {
        for k1 in -5..=5i64 {
            for k0 in -5..=5i64 {
                let k = [k0, k1, k2];
                let cpos: [f64; 3] = core::array::from_fn(|i| (base[i] + k[i]) as f64);
                let d: [f64; 3] = core::array::from_fn(|i| r[i] - cpos[i]);
                let dot = normal[0] * d[0] + normal[1] * d[1] + normal[2] * d[2];
                let mut w = 1.0;
                for i in 0..3 {
                    w *= basis64(1.5 - d[i] + normal[i] * dot / 2.0);
                }
                if w == 0.0 {
                    continue;
                }
                let idx: [usize; 3] =
                    core::array::from_fn(|i| (base[i] + k[i]).rem_euclid(n as i64) as usize);
                let cv = f64::from(c[idx[0] + n * (idx[1] + n * idx[2])]);
                value += w * cv;
                abs += w;
            }
        }
    }
    (value, abs)
}
