//! Filters at the edges: short rows, strides and the largest magnitudes the downsample and
//! upsample filters can take.

use super::*;

/// The downsample and upsample filters on rows so short that the 32 taps wrap around them many
/// times (n = 2, 4, 6), at strides, and at the largest magnitude they can take: every output is
/// within `32u·Σ|a_k·x_k|` (recursive summation of 32 products) of the exact `f64` sum
/// (upsample: `2u·Σ|p_k·x_k|`); rows with `max|x| <= f32::MAX / Σ|a_k|` stay finite whatever
/// their signs; bad shapes give their errors.
#[test]
fn filters_short_rows_strides_and_extremes() {
    use wavelet_noise::filter::{downsample, upsample, ANALYSIS_COEFFS, REFINEMENT_COEFFS};
    let a: Vec<f64> = ANALYSIS_COEFFS.iter().map(|&x| f64::from(x)).collect();
    let abs_sum: f64 = a.iter().map(|x| x.abs()).sum();
    let mut rng = SplitMix(191);
    let (mut worst_down, mut worst_up) = (0.0f64, 0.0f64);
    for n in [2usize, 4, 6, 10, 32, 34, 64] {
        for stride in [1usize, 3] {
            for magnitude in [1.0f64, 1e-38, 1e30, f64::from(f32::MAX) / abs_sum] {
                let row: Vec<f32> = (0..n)
                    .map(|_| ((rng.unit() * 2.0 - 1.0) * magnitude) as f32)
                    .collect();
                let mut from = vec![0.0f32; (n - 1) * stride + 1];
                for (j, &v) in row.iter().enumerate() {
                    from[j * stride] = v;
                }
                let mut to = vec![f32::NAN; (n / 2 - 1) * stride + 1];
                downsample(&from, &mut to, n, stride).unwrap();
                for i in 0..n / 2 {
                    let (mut exact, mut scale) = (0.0f64, 0.0f64);
                    for (j, &aj) in a.iter().enumerate() {
                        let k = (2 * i as i64 - 16 + j as i64).rem_euclid(n as i64) as usize;
                        exact += aj * f64::from(row[k]);
                        scale += (aj * f64::from(row[k])).abs();
                    }
                    let got = to[i * stride];
                    assert!(
                        got.is_finite(),
                        "n={n} stride={stride} |x|<={magnitude:e}: {got}"
                    );
                    // Below 2^-126 the products are subnormal: allow their spacing too.
                    let allowed = 32.0 * U * scale + 32.0 * 2f64.powi(-149);
                    worst_down = worst_down.max((f64::from(got) - exact).abs() / allowed * 32.0);
                }
                // Upsample the half row back.
                let half: Vec<f32> = row[..n / 2].to_vec();
                let mut hfrom = vec![0.0f32; (n / 2 - 1) * stride + 1];
                for (j, &v) in half.iter().enumerate() {
                    hfrom[j * stride] = v;
                }
                let mut up = vec![f32::NAN; (n - 1) * stride + 1];
                upsample(&hfrom, &mut up, n, stride).unwrap();
                for i in 0..n {
                    let (k0, k1) = ((i / 2) % (n / 2), (i / 2 + 1) % (n / 2));
                    let (p0, p1) = if i % 2 == 0 {
                        (REFINEMENT_COEFFS[2], REFINEMENT_COEFFS[0])
                    } else {
                        (REFINEMENT_COEFFS[3], REFINEMENT_COEFFS[1])
                    };
                    let (t0, t1) = (
                        f64::from(p0) * f64::from(half[k0]),
                        f64::from(p1) * f64::from(half[k1]),
                    );
                    let got = up[i * stride];
                    assert!(got.is_finite());
                    let allowed = 2.0 * U * (t0.abs() + t1.abs()) + 2.0 * 2f64.powi(-149);
                    worst_up = worst_up.max((f64::from(got) - (t0 + t1)).abs() / allowed * 2.0);
                }
            }
        }
    }
    report(
        "filters: downsample vs exact, n = 2..64, strides 1, 3 [u·Σ|a·x|]",
        worst_down,
        32.0,
    );
    report("filters: upsample vs exact [u·Σ|p·x|]", worst_up, 2.0);

    // Signs aligned with the taps at the largest safe magnitude: the extreme partial sums.
    let m = (f64::from(f32::MAX) / abs_sum) as f32;
    let aligned: Vec<f32> = ANALYSIS_COEFFS
        .iter()
        .map(|&x| if x >= 0.0 { m } else { -m })
        .collect();
    let mut to = [0.0f32; 16];
    downsample(&aligned, &mut to, 32, 1).unwrap();
    assert!(to.iter().all(|v| v.is_finite()), "{to:?}");

    // Shapes.
    let mut out = [0.0f32; 8];
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 0, 1),
        Err(Error::RowLength { n: 0 })
    );
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 7, 1),
        Err(Error::RowLength { n: 7 })
    );
    assert_eq!(upsample(&[0.0; 8], &mut out, 8, 0), Err(Error::ZeroStride));
    assert_eq!(
        downsample(&[0.0; 8], &mut out, 2, usize::MAX),
        Err(Error::Overflow)
    );
    assert_eq!(
        upsample(&[0.0; 8], &mut out, usize::MAX - 1, 3),
        Err(Error::Overflow)
    );
    assert_eq!(
        downsample(&[0.0; 14], &mut out, 8, 2),
        Err(Error::SliceTooShort {
            which: "from",
            needed: 15,
            actual: 14
        })
    );
    assert_eq!(
        upsample(&[0.0; 4], &mut out[..6], 4, 2),
        Err(Error::SliceTooShort {
            which: "to",
            needed: 7,
            actual: 6
        })
    );
}
