//! The lattice split of an `f32` point rounds `t = mid - (x - 1/2)` once, to nearest: checked
//! against `t` computed in exact integer arithmetic, including the negative coordinates within
//! `N * 2^-29` of zero where the `f64` remainder `x + N` rounds first (an `f64` point keeps
//! that remainder's rounding there).

use wavelet_noise::bspline::weights;
use wavelet_noise::Tile;
use wavelet_noise_testkit::rng::Points;

/// Fixed-point scale of the exact arithmetic: values are integers times `2^-SCALE`.
const SCALE: u32 = 100;

/// `x * 2^SCALE` exactly, for an `f32` whose last bit is at least `2^-SCALE` and `|x| < 2^26`.
fn fixed(x: f32) -> i128 {
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32;
    assert!(exponent > 0, "normal numbers only");
    let significand = i128::from((bits & 0x7f_ffff) | 0x80_0000);
    let shift = exponent - 150 + SCALE as i32; // x = significand * 2^(exponent - 150)
    assert!(
        (0..=100).contains(&shift),
        "x = {x:e} out of the exact range"
    );
    let v = significand << shift;
    if x < 0.0 {
        -v
    } else {
        v
    }
}

/// The `f32` nearest to `v * 2^-SCALE` (ties to even), for `0 <= v <= 2^SCALE`.
fn nearest_f32(v: i128) -> f32 {
    assert!((0..=1i128 << SCALE).contains(&v));
    if v == 0 {
        return 0.0;
    }
    let top = 127 - v.leading_zeros() as i32; // v in [2^top, 2^(top+1))
    let drop = top - 23; // keep 24 significant bits
    if drop <= 0 {
        return (v as f64 * 2f64.powi(-(SCALE as i32))) as f32; // exact
    }
    let (mut q, rem, half) = (v >> drop, v & ((1i128 << drop) - 1), 1i128 << (drop - 1));
    if rem > half || (rem == half && q & 1 == 1) {
        q += 1;
    }
    // q < 2^25 and the scaling is by a power of two: exact.
    (q as f64 * 2f64.powi(drop - SCALE as i32)) as f32
}

/// The middle index modulo `n` and the correctly rounded `t` of `x`, exactly:
/// `mid = ceil(x - 1/2)`, `t = mid - (x - 1/2)`.
fn exact_split(x: f32, n: usize) -> (usize, f32) {
    let one = 1i128 << SCALE;
    let v = fixed(x);
    let cell = v.div_euclid(one);
    let frac = v - cell * one;
    let mid = if frac > one / 2 { cell + 1 } else { cell };
    let t = mid * one + one / 2 - v;
    (mid.rem_euclid(n as i128) as usize, nearest_f32(t))
}

/// The value of a 1D tile at a split, in the canonical order.
fn value_at(c: &[f32], mid: usize, t: f32) -> f32 {
    let n = c.len();
    let w = weights(t);
    w[0] * c[(mid + n - 1) % n] + w[1] * c[mid] + w[2] * c[(mid + 1) % n]
}

/// A random tile, except around 0: `c[N-1] = 1` and `c[0] = c[1] = 0`, so that near 0 (where
/// the f64 remainder rounds) the value is the weight `t^2 / 2` and tells neighbouring `t` apart.
fn tile<const N: usize>(seed: u64) -> Tile<Vec<f32>, N, 1> {
    let mut rng = Points(seed | 1);
    let mut coefficients: Vec<f32> = (0..N)
        .map(|_| (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0)
        .collect();
    coefficients[N - 1] = 1.0;
    coefficients[0] = 0.0;
    coefficients[1] = 0.0;
    Tile::from_coefficients(coefficients).unwrap()
}

#[test]
fn a_tiny_negative_f32_point_gets_the_correctly_rounded_t() {
    // x = -(2^-25 + 2^-48) on a 64-wide tile: t = 0.5 + 2^-25 + 2^-48 exactly, just above the
    // midpoint of the f32 neighbours 0.5 and 0.5 + 2^-24, so it rounds to 0.5 + 2^-24. The f64
    // remainder 64 + x rounds to the grid of 2^-47 (to 64 - 2^-25), and its t = 0.5 + 2^-25 is
    // a tie that rounds (to even) to 0.5.
    let x = -f32::from_bits(2f32.powi(-25).to_bits() + 1);
    assert_eq!(f64::from(x), -(2f64.powi(-25) + 2f64.powi(-48)));
    let correct = 0.5 + 2f32.powi(-24);
    assert_eq!(exact_split(x, 64), (0, correct));
    // A tile whose value at this point is the weight of c[63], t^2 / 2, which tells the two
    // values of t apart.
    let mut spike = vec![0.0f32; 64];
    spike[63] = 1.0;
    let t = Tile::<_, 64, 1>::from_coefficients(spike).unwrap();
    let c = t.coefficients();
    assert_ne!(value_at(c, 0, correct), value_at(c, 0, 0.5));
    assert_eq!(t.sample([x]).to_bits(), value_at(c, 0, correct).to_bits());
    let mut out = [0.0f32; 1];
    t.sample_points(&[[x]], &mut out).unwrap();
    assert_eq!(out[0].to_bits(), value_at(c, 0, correct).to_bits());
    assert_eq!(
        t.sample_with_gradient([x]).0.to_bits(),
        value_at(c, 0, correct).to_bits()
    );
    // The same point carried by an f64 keeps the remainder's rounding.
    assert_eq!(
        t.sample([f64::from(x)]).to_bits(),
        value_at(c, 0, 0.5).to_bits()
    );

    // On a 4096-wide tile the f64 grid at N is 2^-41: x = -(2^-25 + 2^-45) again has its t
    // just above the midpoint.
    let x = -(2f32.powi(-25) + 2f32.powi(-45));
    let correct = 0.5 + 2f32.powi(-24);
    assert_eq!(exact_split(x, 4096), (0, correct));
    let t = tile::<4096>(2);
    let c = t.coefficients();
    assert_ne!(value_at(c, 0, correct), value_at(c, 0, 0.5));
    assert_eq!(t.sample([x]).to_bits(), value_at(c, 0, correct).to_bits());
    assert_eq!(
        t.sample([f64::from(x)]).to_bits(),
        value_at(c, 0, 0.5).to_bits()
    );
}

/// `sample` (and `sample_points`) of `f32` points equals the value at the exact split, at
/// random points of every magnitude the exact arithmetic covers and densely among the tiny
/// negative ones; returns how many of them an `f64` carrier of the same point evaluates
/// differently.
fn check_against_exact<const N: usize>(count: usize) -> usize {
    let t = tile::<N>(N as u64);
    let c = t.coefficients();
    let mut bits = Points(0x7e57 + N as u64);
    let mut xs = Vec::with_capacity(count);
    for i in 0..count {
        let r = bits.next_u64();
        let x = match i % 3 {
            0 => {
                // Exponents 2^-77 ..= 2^23 (every f32 there is exact on the 2^-100 grid).
                let exponent = 50 + (r >> 32) % 101;
                f32::from_bits(((exponent as u32) << 23) | (r as u32 & 0x7f_ffff))
            }
            1 => {
                // Within N * 2^-29 of zero, in the eight binades below that bound.
                let top = 127 - 30 + N.ilog2() as u64; // biased exponent of the top binade
                let exponent = top - (r >> 32) % 8;
                f32::from_bits(((exponent as u32) << 23) | (r as u32 & 0x7f_ffff))
            }
            _ => {
                // A few f32 steps from a midpoint (2k + 1) * 2^-25 of the f32 neighbours of
                // t = 1/2 + |x| below N * 2^-29, where a rounded remainder can tip t over.
                let midpoints = (N as u64 / 16).div_ceil(2).max(1);
                let m = (2 * ((r >> 32) % midpoints) + 1) as f32 * 2f32.powi(-25);
                let steps = (r >> 8) as u8 as i32 - 128;
                f32::from_bits((m.to_bits() as i32 + steps) as u32)
            }
        };
        xs.push(if (r >> 31) & 1 == 0 { x } else { -x });
    }
    let points: Vec<[f32; 1]> = xs.iter().map(|&x| [x]).collect();
    let mut batched = vec![0.0f32; count];
    t.sample_points(&points, &mut batched).unwrap();
    let mut differ = 0;
    for (&x, b) in xs.iter().zip(&batched) {
        let (mid, tt) = exact_split(x, N);
        let want = value_at(c, mid, tt);
        assert_eq!(
            t.sample([x]).to_bits(),
            want.to_bits(),
            "N = {N}, x = {x:e}"
        );
        assert_eq!(b.to_bits(), want.to_bits(), "N = {N}, x = {x:e}");
        if t.sample([f64::from(x)]).to_bits() != want.to_bits() {
            // Only where the f64 remainder rounds.
            assert!(
                x < 0.0 && f64::from(x) > -(N as f64) * 2f64.powi(-29),
                "x = {x:e}"
            );
            differ += 1;
        }
    }
    differ
}

#[test]
fn f32_points_get_the_exactly_computed_split() {
    // Up to N = 32 the f64 grid at N (N * 2^-53) is no coarser than the last bit of an f32
    // near the only midpoint of t in reach (0.5 + 2^-25), so f32 and f64 carriers agree.
    assert_eq!(check_against_exact::<8>(200_000), 0);
    assert_eq!(check_against_exact::<32>(200_000), 0);
    assert_eq!(check_against_exact::<30>(100_000), 0);
    // Above, the correctly rounded t of some tiny negative points differs from the f64's.
    assert!(check_against_exact::<64>(200_000) > 0);
    assert!(check_against_exact::<4096>(200_000) > 0);
}
