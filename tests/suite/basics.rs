//! Behaviour of the core kernel seen from outside: filters, tile construction, evaluation,
//! bands, errors, golden values.

use crate::common;

use common::*;
use proptest::prelude::*;
use rand_pcg::Pcg32;
use wavelet_noise::filter::{downsample, upsample};
use wavelet_noise::{bspline, Bands, Error, Tile, SEED_STREAM};

// ---------------------------------------------------------------------------------------------
// Filters

fn row_values(len: usize, seed: u64) -> Vec<f32> {
    let mut p = Points(seed | 1);
    (0..len).map(|_| (p.unit() * 2.0 - 1.0) as f32).collect()
}

proptest! {
    #[test]
    fn filters_equal_the_naive_formulas(half in 1usize..40, stride in 1usize..5, seed in any::<u64>()) {
        let n = 2 * half;
        let len = (n - 1) * stride + 1 + seed as usize % 3;
        let from = row_values(len, seed);
        let sentinel = -7.0f32;
        let mut to = vec![sentinel; len];
        let mut expected = vec![sentinel; len];
        downsample(&from, &mut to, n, stride).unwrap();
        naive_downsample(&from, &mut expected, n, stride);
        prop_assert_eq!(&to, &expected);

        let mut up = vec![sentinel; len];
        let mut up_expected = vec![sentinel; len];
        upsample(&from, &mut up, n, stride).unwrap();
        naive_upsample(&from, &mut up_expected, n, stride);
        prop_assert_eq!(&up, &up_expected);
    }
}

#[test]
fn filter_arguments_are_validated() {
    let from = [0.0f32; 8];
    let mut to = [0.0f32; 8];
    assert_eq!(
        downsample(&from, &mut to, 7, 1),
        Err(Error::RowLength { n: 7 })
    );
    assert_eq!(
        downsample(&from, &mut to, 0, 1),
        Err(Error::RowLength { n: 0 })
    );
    assert_eq!(downsample(&from, &mut to, 8, 0), Err(Error::ZeroStride));
    assert_eq!(
        downsample(&from, &mut to, 8, 2),
        Err(Error::SliceTooShort {
            which: "from",
            needed: 15,
            actual: 8
        })
    );
    assert_eq!(
        downsample(&from, &mut to[..3], 8, 1),
        Err(Error::SliceTooShort {
            which: "to",
            needed: 4,
            actual: 3
        })
    );
    assert_eq!(
        upsample(&from[..3], &mut to, 8, 1),
        Err(Error::SliceTooShort {
            which: "from",
            needed: 4,
            actual: 3
        })
    );
    assert_eq!(
        downsample(&from, &mut to, 8, usize::MAX),
        Err(Error::Overflow)
    );
    // The error says what was expected.
    let msg = Error::SliceTooShort {
        which: "to",
        needed: 4,
        actual: 3,
    }
    .to_string();
    assert!(
        msg.contains('4') && msg.contains('3') && msg.contains("to"),
        "{msg}"
    );
}

#[test]
fn published_taps_sum_to_one_and_mirror_but_for_the_typo() {
    let a = wavelet_noise::filter::ANALYSIS_COEFFS;
    let sum: f64 = a.iter().map(|&v| f64::from(v)).sum();
    assert!((sum - 0.999_999).abs() < 2e-6, "{sum}");
    let asymmetric: Vec<usize> = (0..16).filter(|&k| a[k] != a[31 - k]).collect();
    assert_eq!(
        asymmetric,
        vec![3],
        "only a[-13] vs a[12] differs (0.003545 vs 0.003546)"
    );
}

// ---------------------------------------------------------------------------------------------
// Tile construction

/// GenerateNoiseTile transcribed with three buffers (noise, temp1, temp2), the corrected filter
/// loop and a correct odd-offset add, for D dimensions.
fn naive_tile(n: usize, d: usize, seed: u64) -> Vec<f32> {
    let len = n.pow(d as u32);
    let mut g = Gaussians::new(Pcg32::new(seed, SEED_STREAM));
    let noise: Vec<f32> = (0..len).map(|_| g.next_value()).collect();
    let mut temp2 = noise.clone();
    let mut temp1 = vec![0.0f32; len];
    let mut stride = 1;
    for _ in 0..d {
        for start in 0..len {
            if (start / stride) % n != 0 {
                continue;
            }
            naive_downsample(&temp2[start..], &mut temp1[start..], n, stride);
            naive_upsample(&temp1[start..], &mut temp2[start..], n, stride);
        }
        stride *= n;
    }
    let residual: Vec<f32> = noise.iter().zip(&temp2).map(|(r, c)| r - c).collect();
    // The paper's odd offset (N/2, or N/2 + 1 if that is even), except that an odd N/2 becomes
    // N/2 + 2: a copy shifted by exactly half the period would make the tile repeat itself.
    let offset = if (n / 2).is_multiple_of(2) {
        n / 2 + 1
    } else if n > 2 {
        n / 2 + 2
    } else {
        1
    };
    let mut out = residual.clone();
    for (idx, v) in out.iter_mut().enumerate() {
        let (mut rest, mut shifted, mut s) = (idx, 0, 1);
        for _ in 0..d {
            shifted += ((rest % n + offset) % n) * s;
            rest /= n;
            s *= n;
        }
        *v += residual[shifted];
    }
    out
}

#[test]
fn generate_equals_the_three_buffer_transcription() {
    fn check<const N: usize, const D: usize>(seed: u64) {
        let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
        assert_eq!(
            tile.coefficients(),
            &naive_tile(N, D, seed)[..],
            "N={N} D={D}"
        );
    }
    check::<2, 2>(1);
    check::<4, 1>(2);
    check::<6, 2>(3);
    check::<8, 2>(4);
    check::<10, 3>(5);
    check::<16, 3>(6);
    check::<4, 4>(7);
    check::<6, 4>(8);
}

#[test]
fn tile_energy_below_its_band_is_small() {
    let t3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 1).unwrap();
    let e3 = energy_below_band(t3.coefficients(), 32, 3);
    let t2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 64 * 64], 1).unwrap();
    let e2 = energy_below_band(t2.coefficients(), 64, 2);
    // White noise, through the same measurement, for scale.
    let mut g = Gaussians::new(Pcg32::new(1, 1));
    let w3: Vec<f32> = (0..32 * 32 * 32).map(|_| g.next_value()).collect();
    let w2: Vec<f32> = (0..64 * 64).map(|_| g.next_value()).collect();
    let (we3, we2) = (energy_below_band(&w3, 32, 3), energy_below_band(&w2, 64, 2));
    println!(
        "energy below band: 3D N=32 {e3:.4} (white {we3:.4}), 2D N=64 {e2:.4} (white {we2:.4})"
    );
    assert!(e3 < 0.02, "3D: {e3}");
    assert!(e2 < 0.035, "2D: {e2}");
    assert!(
        (0.08..0.13).contains(&we3) && (0.20..0.28).contains(&we2),
        "{we3} {we2}"
    );
}

#[test]
fn wrong_buffer_lengths_are_errors_that_say_both_lengths() {
    let err = Tile::<_, 8, 2>::generate(vec![0.0f32; 63], 0).unwrap_err();
    assert_eq!(
        err,
        Error::BufferLength {
            expected: 64,
            actual: 63
        }
    );
    let msg = err.to_string();
    assert!(msg.contains("64") && msg.contains("63"), "{msg}");
    assert!(Tile::<_, 8, 2>::from_coefficients(vec![0.0f32; 65]).is_err());
    assert_eq!(
        Tile::<_, 2, 1>::from_coefficients([0.0f32, f32::NAN]).unwrap_err(),
        Error::InvalidCoefficient { index: 1 }
    );
    assert_eq!(
        Tile::<_, 2, 1>::from_coefficients([1e31f32, 0.0]).unwrap_err(),
        Error::InvalidCoefficient { index: 0 }
    );
}

#[test]
fn every_storage_type_gives_the_same_bits_whatever_it_held() {
    const LEN: usize = 8 * 8 * 8;
    let reference = Tile::<_, 8, 3>::generate(vec![0.0f32; LEN], 99)
        .unwrap()
        .into_inner();
    let mut slice_storage = vec![f32::NAN; LEN];
    let a = Tile::<_, 8, 3>::generate(&mut slice_storage[..], 99).unwrap();
    assert_eq!(a.coefficients(), &reference[..]);
    let b = Tile::<_, 8, 3>::generate([1e30f32; LEN], 99).unwrap();
    assert_eq!(b.coefficients(), &reference[..]);
    let mut hv = heapless::Vec::<f32, LEN>::new();
    hv.resize(LEN, -3.0).unwrap();
    let c = Tile::<_, 8, 3>::generate(hv, 99).unwrap();
    assert_eq!(c.coefficients(), &reference[..]);
    let d = Tile::<_, 8, 3>::generate(vec![7.0f32; LEN].into_boxed_slice(), 99).unwrap();
    assert_eq!(d.coefficients(), &reference[..]);
    // from_coefficients of the same data evaluates identically.
    let e = Tile::<_, 8, 3>::from_coefficients(&reference[..]).unwrap();
    assert_eq!(e.sample([1.3f32, 2.7, 5.1]), d.sample([1.3f32, 2.7, 5.1]));
    assert_eq!(e.variance(), d.variance());
    // A different seed gives a different tile.
    let other = Tile::<_, 8, 3>::generate(vec![0.0f32; LEN], 100).unwrap();
    assert_ne!(other.coefficients(), &reference[..]);
}

#[test]
fn generate_with_rng_uses_the_given_generator() {
    let mut rng = Pcg32::new(5, SEED_STREAM);
    let a = Tile::<_, 8, 2>::generate_with_rng(vec![0.0f32; 64], &mut rng).unwrap();
    let b = Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 5).unwrap();
    assert_eq!(a.coefficients(), b.coefficients());
    // The generator advanced by exactly the 64 words the tile consumed.
    let mut fresh = Pcg32::new(5, SEED_STREAM);
    for _ in 0..64 {
        rand_core::Rng::next_u64(&mut fresh);
    }
    assert_eq!(
        rand_core::Rng::next_u64(&mut rng),
        rand_core::Rng::next_u64(&mut fresh)
    );
}

/// Pinned tile hashes (`common/golden.rs`): a change here changes every user's tiles and is a
/// breaking change.
#[test]
fn golden_tile_hashes() {
    let got = golden_tiles(None);
    for (i, g) in got.iter().enumerate() {
        println!("golden hash {i}: {:#018x}", g.hash);
    }
    for (i, (got, want)) in got.iter().zip(&golden::TILE_HASHES).enumerate() {
        assert_eq!(got, want, "golden hash {i}: got {:#018x}", got.hash);
    }
}

/// Pinned evaluated values (bit patterns) of every evaluation mode (`common/golden.rs`).
#[test]
fn golden_sampled_values() {
    let g = golden::SAMPLED;
    assert_eq!((g.tile.n, g.tile.d), (16, 3));
    let tile = Tile::<_, 16, 3>::generate(vec![0.0; 4096], g.tile.seed).unwrap();
    let bands = Bands::new(g.first_band, g.weights).unwrap();
    let p = g.point;
    let got = [
        tile.sample(p),
        tile.sample_with_gradient(p).1[2],
        tile.sample_projected(p, g.normal),
        tile.multiband(p, &bands, g.s),
        tile.multiband_projected(p, g.normal, &bands, g.s),
        tile.variance(),
        tile.projected_variance(),
    ]
    .map(f32::to_bits);
    println!("golden values: {:#010x?}", got);
    assert_eq!(got, g.bits);
}

// ---------------------------------------------------------------------------------------------
// Evaluation

fn tile3() -> Tile<Vec<f32>, 16, 3> {
    Tile::generate(vec![0.0f32; 4096], 3).unwrap()
}

fn naive_sample<const N: usize, const D: usize>(c: &[f32], p: [f64; D]) -> f32 {
    // The paper's WNoise: product weights over the 3^D neighbours, any D.
    let mut mid = [0i64; D];
    let mut w = [[0.0f32; 3]; D];
    for i in 0..D {
        mid[i] = (p[i] - 0.5).ceil() as i64;
        let t = (mid[i] as f64 - (p[i] - 0.5)) as f32;
        w[i] = [
            t * t / 2.0,
            1.0 - t * t / 2.0 - (1.0 - t) * (1.0 - t) / 2.0,
            (1.0 - t) * (1.0 - t) / 2.0,
        ];
    }
    let mut sum = 0.0f64;
    for j in 0..3usize.pow(D as u32) {
        let (mut rest, mut idx, mut s, mut weight) = (j, 0usize, 1usize, 1.0f64);
        for i in 0..D {
            let f = rest % 3;
            rest /= 3;
            idx += (mid[i] + f as i64 - 1).rem_euclid(N as i64) as usize * s;
            s *= N;
            weight *= f64::from(w[i][f]);
        }
        sum += weight * f64::from(c[idx]);
    }
    sum as f32
}

#[test]
fn lattice_points_weigh_neighbours_one_eighth_three_quarters_one_eighth() {
    assert_eq!(bspline::weights(0.5), [0.125, 0.75, 0.125]);
    let tile = tile3();
    let c = tile.coefficients();
    let at = |x: i64, y: i64, z: i64| {
        c[(x.rem_euclid(16) + 16 * (y.rem_euclid(16) + 16 * z.rem_euclid(16))) as usize] as f64
    };
    for &(x, y, z) in &[(0i64, 0i64, 0i64), (15, 3, 7), (8, 15, 0), (1, 2, 3)] {
        let w = [0.125, 0.75, 0.125];
        let mut expected = 0.0;
        for (a, wa) in w.iter().enumerate() {
            for (b, wb) in w.iter().enumerate() {
                for (cc, wc) in w.iter().enumerate() {
                    expected +=
                        wa * wb * wc * at(x + a as i64 - 1, y + b as i64 - 1, z + cc as i64 - 1);
                }
            }
        }
        let got = tile.sample([x as f32, y as f32, z as f32]);
        assert!(
            (f64::from(got) - expected).abs() < 1e-6,
            "{got} vs {expected}"
        );
    }
}

proptest! {
    #[test]
    fn sample_equals_the_papers_product_form(x in -40.0f64..40.0, y in -40.0f64..40.0, z in -40.0f64..40.0) {
        let tile = tile3();
        let got = tile.sample([x, y, z]);
        let want = naive_sample::<16, 3>(tile.coefficients(), [x.rem_euclid(16.0), y.rem_euclid(16.0), z.rem_euclid(16.0)]);
        prop_assert!((got - want).abs() < 2e-6, "{} vs {}", got, want);
    }

    #[test]
    fn sample_is_periodic(x in -100.0f32..100.0, y in -100.0f32..100.0, k in -50i32..50) {
        let tile = Tile::<_, 8, 2>::generate([0.0f32; 64], 1).unwrap();
        let shift = 8.0 * k as f64;
        let p = [f64::from(x), f64::from(y)];
        let v = tile.sample(p);
        prop_assert_eq!(v, tile.sample([p[0] + shift, p[1]]));
        prop_assert_eq!(v, tile.sample([p[0], p[1] - shift]));
    }

    #[test]
    fn gradient_matches_central_differences(x in 0.0f64..16.0, y in 0.0f64..16.0, z in 0.0f64..16.0) {
        let tile = tile3();
        let (v, g) = tile.sample_with_gradient([x, y, z]);
        prop_assert_eq!(v, tile.sample([x, y, z]));
        let h = 1e-3;
        for axis in 0..3 {
            let mut a = [x, y, z];
            let mut b = [x, y, z];
            a[axis] += h;
            b[axis] -= h;
            let fd = (f64::from(tile.sample(a)) - f64::from(tile.sample(b))) / (2.0 * h);
            // The second derivative is bounded by a few coefficient magnitudes; the central
            // difference error is h^2/6 f''' (piecewise: a kink in f'' gives O(h)).
            prop_assert!((f64::from(g[axis]) - fd).abs() < 5e-3, "axis {}: {} vs {}", axis, g[axis], fd);
        }
    }

    #[test]
    fn projected_equals_the_papers_full_box_loop(
        x in 0.0f64..16.0, y in 0.0f64..16.0, z in 0.0f64..16.0,
        nx in -1.0f32..1.0, ny in -1.0f32..1.0, nz in -1.0f32..1.0,
    ) {
        let len = (nx * nx + ny * ny + nz * nz).sqrt();
        prop_assume!(len > 1e-3);
        let tile = tile3();
        let got = tile.sample_projected([x, y, z], [nx, ny, nz]);
        let want = naive_projected(tile.coefficients(), 16, [x, y, z], [nx / len, ny / len, nz / len]);
        prop_assert!((got - want).abs() < 1e-5, "{} vs {}", got, want);
    }
}

/// WProjectedNoise, transcribed with a float absolute value, in f64.
fn naive_projected(c: &[f32], n: usize, p: [f64; 3], normal: [f32; 3]) -> f32 {
    let nrm = normal.map(f64::from);
    let b = |t: f64| {
        if t <= 0.0 || t >= 3.0 {
            0.0
        } else if t < 1.0 {
            t * t / 2.0
        } else if t < 2.0 {
            1.0 - ((t - 1.0).powi(2) + (2.0 - t).powi(2)) / 2.0
        } else {
            (3.0 - t).powi(2) / 2.0
        }
    };
    let mut lo = [0i64; 3];
    let mut hi = [0i64; 3];
    for i in 0..3 {
        let support = 3.0 * nrm[i].abs() + 3.0 * ((1.0 - nrm[i] * nrm[i]) / 2.0).max(0.0).sqrt();
        lo[i] = (p[i] - support).ceil() as i64;
        hi[i] = (p[i] + support).floor() as i64;
    }
    let mut sum = 0.0;
    for c2 in lo[2]..=hi[2] {
        for c1 in lo[1]..=hi[1] {
            for c0 in lo[0]..=hi[0] {
                let cc = [c0 as f64, c1 as f64, c2 as f64];
                let dot: f64 = (0..3).map(|i| nrm[i] * (p[i] - cc[i])).sum();
                let w: f64 = (0..3)
                    .map(|i| b((cc[i] + nrm[i] * dot / 2.0) - (p[i] - 1.5)))
                    .product();
                let idx = c0.rem_euclid(n as i64)
                    + n as i64 * (c1.rem_euclid(n as i64) + n as i64 * c2.rem_euclid(n as i64));
                sum += w * f64::from(c[idx as usize]);
            }
        }
    }
    sum as f32
}

#[test]
fn sample_is_continuous_across_cell_boundaries() {
    let tile = tile3();
    for &x in &[0.5f64, 1.5, 7.5, 15.5, 16.0, 3.0] {
        let below = tile.sample([x - 1e-9, 4.2, 9.1]);
        let above = tile.sample([x + 1e-9, 4.2, 9.1]);
        assert!((below - above).abs() < 1e-6, "x={x}: {below} {above}");
        let (_, gb) = tile.sample_with_gradient([x - 1e-9, 4.2, 9.1]);
        let (_, ga) = tile.sample_with_gradient([x + 1e-9, 4.2, 9.1]);
        assert!((gb[0] - ga[0]).abs() < 1e-5, "x={x}: {gb:?} {ga:?}");
    }
}

#[test]
fn non_finite_points_give_zero() {
    let tile = tile3();
    assert_eq!(tile.sample([f32::NAN, 1.0, 1.0]), 0.0);
    assert_eq!(tile.sample([1.0, f64::INFINITY, 1.0]), 0.0);
    assert_eq!(
        tile.sample_with_gradient([1.0, 1.0, f32::NEG_INFINITY]),
        (0.0, [0.0; 3])
    );
    assert_eq!(
        tile.sample_projected([f32::NAN, 1.0, 1.0], [0.0, 0.0, 1.0]),
        0.0
    );
    assert_eq!(
        tile.sample_projected([1.0f32, 1.0, 1.0], [f32::NAN, 0.0, 1.0]),
        0.0
    );
    assert_eq!(tile.sample_projected([1.0f32, 1.0, 1.0], [0.0; 3]), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Bands

#[test]
fn bands_validate_their_inputs() {
    assert_eq!(
        Bands::new(0, [1.0, f32::NAN]).unwrap_err(),
        Error::NonFiniteWeight { index: 1 }
    );
    assert_eq!(
        Bands::new(0, [f32::INFINITY]).unwrap_err(),
        Error::NonFiniteWeight { index: 0 }
    );
    assert!(matches!(
        Bands::new(999, [1.0, 1.0]),
        Err(Error::BandOutOfRange { .. })
    ));
    assert!(matches!(
        Bands::new(-1002, [1.0]),
        Err(Error::BandOutOfRange { .. })
    ));
    let b = Bands::new(-3, [3.0, 4.0]).unwrap();
    assert_eq!(b.unit_weights(), &[0.6, 0.8]);
    // Extreme weights keep their ratio.
    let e = Bands::new(0, [1e20f32, 1e-20, -1e20]).unwrap();
    let r = std::f32::consts::FRAC_1_SQRT_2;
    assert!((e.unit_weights()[0] - r).abs() < 1e-7 && (e.unit_weights()[2] + r).abs() < 1e-7);
}

#[test]
fn fade_is_the_papers_rule_at_integers_and_continuous_between() {
    let bands = Bands::new(-4, [1.0; 6]).unwrap();
    for s in -12..6 {
        for b in 0..6 {
            // The paper keeps band b while log2_width + first_band + b < 0.
            let paper = if s + -4 + (b as i32) < 0 { 1.0 } else { 0.0 };
            // At integer s the continuous rule equals the paper's except at the one band whose
            // j = log2_width + first_band + b is exactly -1..0, which it keeps whole (clamp(1) = 1).
            assert_eq!(bands.fade(b, s as f32), paper, "s={s} b={b}");
        }
    }
    assert_eq!(bands.fade(3, 0.5), 0.5);
    assert_eq!(bands.fade(0, f32::NEG_INFINITY), 1.0);
    assert_eq!(bands.fade(0, f32::INFINITY), 0.0);
    assert_eq!(bands.fade(0, f32::NAN), 1.0);
}

/// Mean and variance of `f` over `count` points spread uniformly over `[0, extent)^D`, with a
/// uniformly distributed unit normal per point.
fn moments<const D: usize>(
    count: usize,
    extent: f64,
    mut f: impl FnMut([f64; D], [f32; 3]) -> f32,
) -> (f64, f64) {
    let mut pts = Points(0x9e37_79b9);
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..count {
        let mut p = [0.0f64; D];
        for x in p.iter_mut() {
            *x = pts.unit() * extent;
        }
        let z = 2.0 * pts.unit() - 1.0;
        let phi = pts.unit() * std::f64::consts::TAU;
        let r = (1.0 - z * z).sqrt();
        let n = [(r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32];
        let v = f64::from(f(p, n));
        s1 += v;
        s2 += v * v;
    }
    let mean = s1 / count as f64;
    (mean, s2 / count as f64 - mean * mean)
}

#[test]
fn multiband_variance_is_one_when_nothing_is_culled() {
    let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125]).unwrap();
    let all = f32::NEG_INFINITY;
    // The lowest band has period 4N; the points spread over several of them.
    fn plain<const N: usize, const D: usize>(bands: &Bands<4>) -> f64 {
        let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], 17).unwrap();
        moments::<D>(60_000, N as f64 * 16.0, |p, _| {
            tile.multiband(p, bands, f32::NEG_INFINITY)
        })
        .1
    }
    let t32 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 17).unwrap();
    let cases = [
        ("plain N=64 D=1", plain::<64, 1>(&bands)),
        ("plain N=32 D=2", plain::<32, 2>(&bands)),
        ("plain N=16 D=3", plain::<16, 3>(&bands)),
        ("plain N=8 D=4", plain::<8, 4>(&bands)),
        (
            "projected N=32",
            moments::<3>(60_000, 512.0, |p, n| {
                t32.multiband_projected(p, n, &bands, all)
            })
            .1,
        ),
    ];
    for (name, v) in &cases {
        println!("{name}: variance {v:.4}");
    }
    for (name, v) in cases {
        assert!((v - 1.0).abs() < 0.03, "{name}: {v}");
    }
}

#[test]
fn culled_bands_fade_towards_the_mean() {
    let tile = tile3();
    let bands = Bands::new(-3, [1.0, 1.0, 1.0, 1.0]).unwrap();
    // At s = 0 bands with j = s - 3 + b >= 0 go: b = 3 is culled, b = 2 keeps weight 1.
    let (_, full) = moments::<3>(20_000, 64.0, |p, _| {
        tile.multiband(p, &bands, f32::NEG_INFINITY)
    });
    let (_, culled) = moments::<3>(20_000, 64.0, |p, _| tile.multiband(p, &bands, 0.0));
    let (_, none) = moments::<3>(2_000, 64.0, |p, _| tile.multiband(p, &bands, 10.0));
    println!("variance: all bands {full:.3}, 3 of 4 {culled:.3}, none {none}");
    assert!((culled - 0.75).abs() < 0.05, "{culled}");
    assert_eq!(none, 0.0);
}

#[test]
fn single_band_variances_match_the_measured_mean_square() {
    // plain: exact quadratic form; projected: autocorrelation against the normal-averaged
    // kernel. Both against the mean square of the noise at random points (and normals).
    for seed in 0..3 {
        let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], seed).unwrap();
        let plain = moments::<3>(200_000, 8.0, |p, _| tile.sample(p));
        let projected = moments::<3>(200_000, 8.0, |p, n| tile.sample_projected(p, n));
        let ms = |(mean, var): (f64, f64)| var + mean * mean;
        let (vp, vq) = (
            ms(plain) / f64::from(tile.variance()),
            ms(projected) / f64::from(tile.projected_variance()),
        );
        println!("seed {seed}: measured / computed variance: plain {vp:.4}, projected {vq:.4}");
        assert!(
            (vp - 1.0).abs() < 0.01 && (vq - 1.0).abs() < 0.01,
            "{vp} {vq}"
        );
    }
}
