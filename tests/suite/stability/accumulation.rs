//! Accumulation: many bands keep `f32` precision in the weighted sum.

use super::*;

/// 24 bands keep `f32` precision in the sum: (a) 24 bands of which 23 have weight zero equal the
/// one band alone, bit for bit; (b) the sum equals the `f64` recomputation `Σ u_b·n_b` from the
/// 24 one-band values within `u·(Σ|u_b·n_b| + |M|)` (each one-band value is rounded once, the
/// sum once more), also with cancelling weights and at coordinates up to 1e15 and 3e12·N; (c)
/// the weights apply after the reduction, so `p` and `p + k·N·2^12` (the period of the lowest
/// band, exponent -12) give the same bits.
#[test]
fn accumulation_many_bands() {
    const K: usize = 24;
    let first = -13; // exponents -12 ..= 11
    let tile = generate::<8, 2>(151);
    let tile3 = generate::<8, 3>(152);
    let weight_sets: [[f32; K]; 3] = [
        core::array::from_fn(|b| 0.8f32.powi(b as i32)),
        core::array::from_fn(|b| if b % 2 == 0 { 1e4 } else { -1e4 } * (1.0 + b as f32 * 1e-3)),
        core::array::from_fn(|b| {
            if b == 11 {
                1e6
            } else {
                1e-3 * (b as f32 - 12.0)
            }
        }),
    ];
    let mut rng = SplitMix(153);
    let mut points: Vec<[f64; 3]> = (0..30)
        .map(|_| {
            [
                rng.unit() * 200.0 - 100.0,
                rng.unit() * 1e4,
                rng.unit() * 8.0,
            ]
        })
        .collect();
    points.extend([
        [1e15 + 0.375, -1e15 - 0.625, 2.5],
        [3e12 * 8.0 + 0.25, 7.0, -3e12 * 8.0],
        [f64::from(f32::MAX), 1e-40, -0.0],
    ]);
    let (mut worst_sum, mut worst_sum3) = (0.0f64, 0.0f64);
    for w in weight_sets {
        let bands = Bands::new(first, w).unwrap();
        let u = bands.unit_weights();
        for p in &points {
            let p2 = [p[0], p[1]];
            let single: [f64; K] = core::array::from_fn(|b| {
                f64::from(tile.multiband(
                    p2,
                    &Bands::new(first + b as i32, [1.0]).unwrap(),
                    f32::NEG_INFINITY,
                ))
            });
            let exact: f64 = (0..K).map(|b| f64::from(u[b]) * single[b]).sum();
            let scale: f64 = (0..K)
                .map(|b| (f64::from(u[b]) * single[b]).abs())
                .sum::<f64>()
                + exact.abs();
            let m = f64::from(tile.multiband(p2, &bands, f32::NEG_INFINITY));
            worst_sum = worst_sum.max((m - exact).abs() / (U * scale));
            // Projected, 3D.
            let n = [0.48f32, -0.6, 0.64];
            let single3: [f64; K] = core::array::from_fn(|b| {
                f64::from(tile3.multiband_projected(
                    *p,
                    n,
                    &Bands::new(first + b as i32, [1.0]).unwrap(),
                    f32::NEG_INFINITY,
                ))
            });
            let exact3: f64 = (0..K).map(|b| f64::from(u[b]) * single3[b]).sum();
            let scale3: f64 = (0..K)
                .map(|b| (f64::from(u[b]) * single3[b]).abs())
                .sum::<f64>()
                + exact3.abs();
            let m3 = f64::from(tile3.multiband_projected(*p, n, &bands, f32::NEG_INFINITY));
            worst_sum3 = worst_sum3.max((m3 - exact3).abs() / (U * scale3));
        }
    }
    report(
        "accumulation: 24 bands vs f64 sum of one-band values [u·(Σ|u_b·n_b| + |M|)]",
        worst_sum,
        1.0 + 1e-6,
    );
    report(
        "accumulation: 24 projected bands vs f64 sum [u·(Σ|u_b·n_b| + |M|)]",
        worst_sum3,
        1.0 + 1e-6,
    );

    // (a) One nonzero weight among 24.
    for j in [0, 5, 11, 23] {
        let mut w = [0.0f32; K];
        w[j] = -2.5;
        let many = Bands::new(first, w).unwrap();
        let one = Bands::new(first + j as i32, [-2.5f32]).unwrap();
        for p in &points {
            let p2 = [p[0], p[1]];
            assert_eq!(
                tile.multiband(p2, &many, -3.3).to_bits(),
                tile.multiband(p2, &one, -3.3 + j as f32 - j as f32)
                    .to_bits()
            );
            assert_eq!(
                tile.multiband(p2, &many, f32::NEG_INFINITY).to_bits(),
                tile.multiband(p2, &one, f32::NEG_INFINITY).to_bits(),
                "j={j} p={p2:?}"
            );
            assert_eq!(
                tile3
                    .multiband_projected(*p, [0.0, 0.6, 0.8], &many, f32::NEG_INFINITY)
                    .to_bits(),
                tile3
                    .multiband_projected(*p, [0.0, 0.6, 0.8], &one, f32::NEG_INFINITY)
                    .to_bits()
            );
        }
    }

    // (c) Reduction before weighting: the lowest band's period is N·2^12.
    let bands = Bands::new(first, weight_sets[0]).unwrap();
    let period = 8.0 * 4096.0;
    let mut tried = 0;
    for p in points.iter().take(30) {
        let p2 = [
            (p[0] * 256.0).round() / 256.0,
            (p[1] * 256.0).round() / 256.0,
        ];
        let at = tile.multiband(p2, &bands, -1.25);
        for k in [1.0, -1.0, 1e6, -3e7, 1e9] {
            let q = [p2[0] + k * period, p2[1] - k * period];
            if q[0] - k * period == p2[0] && q[1] + k * period == p2[1] {
                tried += 1;
                assert_eq!(
                    tile.multiband(q, &bands, -1.25).to_bits(),
                    at.to_bits(),
                    "{p2:?} + {k}·{period}"
                );
            }
        }
    }
    assert!(tried > 100);
    report(
        "accumulation: p vs p + k·N·2^12 with 24 bands [bit differences]",
        0.0,
        0.0,
    );
}
