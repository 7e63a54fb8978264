//! `Tile::sample_points` (the batched kernel) against `Tile::sample`, bit for bit, for f32 and
//! f64 points of every kind, D = 1..4, power-of-two and other tile sizes, and batch lengths
//! that are not multiples of the lane count.

use wavelet_noise::{Error, Tile};

use wavelet_noise_testkit::rng::Points as Uniform;

/// A coordinate of one of several kinds: ordinary, negative, near lattice and half-lattice
/// points, tiny (including negative ones within N * 2^-29 of zero), huge, zero, non-finite.
fn coordinate(u: &mut Uniform, n: usize) -> f64 {
    let v = u.unit() * 2.0 - 1.0;
    let n = n as f64;
    match u.below(15) {
        0..=2 => v * 3.0 * n,
        // Within a few ulps of a multiple of the period (either side, either sign).
        12 => {
            let k = (u.below(2001) as f64 - 1000.0) * n;
            f64::from_bits((k.to_bits() as i64 + u.below(9) as i64 - 4).max(0) as u64)
        }
        // Subnormal f64 (and, narrowed, zeros or the smallest f32) of either sign.
        13 => f64::from_bits(u.below(1 << 52) as u64) * if v < 0.0 { -1.0 } else { 1.0 },
        // f32 subnormals and their neighbours.
        14 => v * 2f64.powi(-126 - u.below(24) as i32),
        3 => v * 1e4,
        4 => (u.below(8 * n as usize) as f64 - 4.0 * n) * 0.5 + (u.unit() - 0.5) * 1e-9,
        5 => v * n * 2f64.powi(-29) * 4.0,
        6 => v * 2f64.powi(-(u.below(140) as i32)),
        7 => v * 2f64.powi(u.below(1000) as i32),
        8 => [0.0, -0.0, f64::MAX, -f64::MAX, f64::MIN_POSITIVE][u.below(5)],
        9 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][u.below(3)],
        10 => v * 1e12,
        _ => -v.abs() * n * 0.5,
    }
}

fn random_tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    let mut u = Uniform(seed | 1);
    let len = N.pow(D as u32);
    Tile::from_coefficients((0..len).map(|_| (u.unit() * 2.0 - 1.0) as f32).collect()).unwrap()
}

fn check<const N: usize, const D: usize>(count: usize) {
    let tile = random_tile::<N, D>(N as u64 * 7 + D as u64);
    let mut u = Uniform(0x5eed + N as u64 * 131 + D as u64);
    let points: Vec<[f64; D]> = (0..count)
        .map(|_| core::array::from_fn(|_| coordinate(&mut u, N)))
        .collect();
    // f32 coordinates of the same kinds; the narrowing keeps tiny, huge and non-finite values
    // tiny, huge (or infinite) and non-finite.
    let points32: Vec<[f32; D]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
    let mut non_finite = 0;
    // Every batch length up to three lane widths and one more, then the whole set.
    let lengths = (0..=25).chain([count]);
    for len in lengths {
        let mut out = vec![f32::NAN; len];
        tile.sample_points(&points[..len], &mut out).unwrap();
        for (p, v) in points[..len].iter().zip(&out) {
            assert_eq!(
                v.to_bits(),
                tile.sample(*p).to_bits(),
                "N={N} D={D} p={p:?}"
            );
        }
        let mut out32 = vec![f32::NAN; len];
        tile.sample_points(&points32[..len], &mut out32).unwrap();
        for (p, v) in points32[..len].iter().zip(&out32) {
            assert_eq!(
                v.to_bits(),
                tile.sample(*p).to_bits(),
                "N={N} D={D} p={p:?}"
            );
            if p.iter().any(|x| !x.is_finite()) {
                assert_eq!(v.to_bits(), 0.0f32.to_bits(), "p={p:?}");
                non_finite += 1;
            }
        }
    }
    // Batches of moderate coordinates only (most batches are like that) stay on the lane-wise
    // path; the ones above mix in every kind of coordinate.
    let finite: Vec<[f32; D]> = points32
        .iter()
        .filter(|p| p.iter().all(|x| x.abs() < 1e6))
        .copied()
        .collect();
    let finite64: Vec<[f64; D]> = points
        .iter()
        .filter(|p| p.iter().all(|x| x.abs() < 1e6))
        .copied()
        .collect();
    let mut out = vec![f32::NAN; finite.len()];
    tile.sample_points(&finite, &mut out).unwrap();
    for (p, v) in finite.iter().zip(&out) {
        assert_eq!(
            v.to_bits(),
            tile.sample(*p).to_bits(),
            "N={N} D={D} p={p:?}"
        );
    }
    let mut out = vec![f32::NAN; finite64.len()];
    tile.sample_points(&finite64, &mut out).unwrap();
    for (p, v) in finite64.iter().zip(&out) {
        assert_eq!(
            v.to_bits(),
            tile.sample(*p).to_bits(),
            "N={N} D={D} p={p:?}"
        );
    }
    assert!(finite.len() > count / 4 && finite64.len() > count / 4);
    // The sample must have exercised the non-finite lanes and nonzero values.
    assert!(non_finite > 0);
    let mut out = vec![0.0f32; count];
    tile.sample_points(&points32, &mut out).unwrap();
    assert!(out.iter().filter(|v| **v != 0.0).count() > count / 4);
}

#[test]
fn batched_values_have_the_bits_of_sample() {
    check::<8, 1>(3000);
    check::<8, 2>(3000);
    check::<8, 3>(3000);
    check::<30, 1>(3000);
    check::<30, 2>(3000);
    check::<30, 3>(3000);
    check::<30, 4>(2000);
    check::<32, 1>(3000);
    check::<32, 2>(3000);
    check::<6, 1>(3000);
    check::<4096, 1>(3000);
    check::<2, 2>(3000);
    check::<10, 2>(3000);
    check::<64, 2>(3000);
    check::<2, 3>(3000);
    check::<6, 3>(3000);
    check::<16, 3>(3000);
    check::<24, 3>(3000);
    check::<32, 3>(3000);
    check::<4, 4>(2000);
    check::<6, 4>(2000);
    check::<8, 4>(2000);
    // Tiles larger than the caches, where the batch requests a chunk's rows ahead of its sums.
    check::<1024, 2>(3000);
    check::<32, 4>(2000);
}

#[test]
fn lanes_with_non_finite_coordinates_give_zero_and_leave_their_neighbours_alone() {
    let tile = random_tile::<16, 3>(3);
    let mut points = [[1.25f32, 2.5, 3.75]; 11];
    points[2][1] = f32::NAN;
    points[5][0] = f32::INFINITY;
    points[9][2] = f32::NEG_INFINITY;
    let mut out = [1.0f32; 11];
    tile.sample_points(&points, &mut out).unwrap();
    let finite = tile.sample([1.25f32, 2.5, 3.75]);
    assert_ne!(finite, 0.0);
    for (i, v) in out.iter().enumerate() {
        let want = if [2, 5, 9].contains(&i) { 0.0 } else { finite };
        assert_eq!(v.to_bits(), want.to_bits(), "point {i}");
    }
}

#[test]
fn a_length_mismatch_is_an_error_and_leaves_out_untouched() {
    let tile = random_tile::<8, 2>(5);
    let points = [[0.5f64, 1.5]; 9];
    for len in [0, 8, 10] {
        let mut out = vec![7.0f32; len];
        assert_eq!(
            tile.sample_points(&points, &mut out),
            Err(Error::FillLength {
                expected: 9,
                actual: len
            })
        );
        assert!(out.iter().all(|v| *v == 7.0));
    }
    let mut empty: [f32; 0] = [];
    assert_eq!(tile.sample_points::<f64>(&[], &mut empty), Ok(()));
}

/// `count` points of every kind ([`coordinate`]), and those of them with moderate coordinates
/// only, so that most of their chunks stay on the lanes.
fn point_sets<const N: usize, const D: usize>(
    seed: u64,
    count: usize,
) -> (Vec<[f64; D]>, Vec<[f64; D]>) {
    let mut u = Uniform(seed);
    let mixed: Vec<[f64; D]> = (0..count)
        .map(|_| core::array::from_fn(|_| coordinate(&mut u, N)))
        .collect();
    let moderate = mixed
        .iter()
        .filter(|p| p.iter().all(|x| x.abs() < 1e6))
        .copied()
        .collect();
    (mixed, moderate)
}

/// `fill` over points with `Eval::multiband` (the shown bands found once, the bands of a chunk
/// of points summed lane-wise) against `Tile::multiband` per point, bit for bit: points of
/// every kind, f32 and f64, footprints that show every band, some or none, and decorrelations
/// that take the per-point path.
fn check_multiband<const N: usize, const D: usize>(count: usize) {
    use wavelet_noise::{Bands, Decorrelation, Eval};
    let tile = random_tile::<N, D>(N as u64 * 11 + D as u64);
    let (mixed, moderate) = point_sets::<N, D>(0xba5d + N as u64 * 17 + D as u64, count);
    let weights = [1.0, 0.8, 0.64, 0.5, 0.4, 0.3, 0.25, 0.2];
    let mut nonzero = 0usize;
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        let bands = Bands::new(-5, weights)
            .unwrap()
            .with_decorrelation(decorrelation);
        for log2_width in [f32::NEG_INFINITY, -1.5, 2.25, 9.0] {
            let eval = Eval::multiband(&bands, log2_width);
            for points in [&mixed, &moderate] {
                let points32: Vec<[f32; D]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
                for len in (0..=19).chain([points.len()]) {
                    let mut out = vec![f32::NAN; len];
                    tile.fill(&points[..len], &eval, &mut out).unwrap();
                    for (p, v) in points[..len].iter().zip(&out) {
                        let want = tile.multiband(*p, &bands, log2_width);
                        assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} p={p:?}");
                    }
                    let mut out = vec![f32::NAN; len];
                    tile.fill(&points32[..len], &eval, &mut out).unwrap();
                    for (p, v) in points32[..len].iter().zip(&out) {
                        let want = tile.multiband(*p, &bands, log2_width);
                        assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} p={p:?}");
                        nonzero += usize::from(*v != 0.0);
                    }
                }
            }
        }
    }
    assert!(moderate.len() > count / 4);
    assert!(nonzero > count, "{nonzero}");
}

#[test]
fn multiband_fills_over_points_have_the_bits_of_multiband() {
    check_multiband::<8, 1>(400);
    check_multiband::<30, 2>(400);
    check_multiband::<16, 3>(400);
    check_multiband::<32, 3>(400);
    check_multiband::<6, 3>(400);
    check_multiband::<8, 4>(300);
}

/// Footprints of every kind the footprint fill treats differently: widths (zero, NaN and
/// infinite included), isotropic and nearly isotropic differentials, and anisotropic ones from
/// just over 2:1 to 1000:1 in random directions, some of them at a scale that shows no band
/// or only coarse ones.
fn footprint<const D: usize>(u: &mut Uniform) -> wavelet_noise::Footprint<D> {
    use wavelet_noise::Footprint;
    let direction =
        |u: &mut Uniform| -> [f32; D] { core::array::from_fn(|_| (u.unit() * 2.0 - 1.0) as f32) };
    let scale = 2f64.powi(u.below(14) as i32 - 10) as f32;
    match u.below(8) {
        0 => Footprint::Width([0.0, 0.05, 0.3, 2.0, f32::NAN, f32::INFINITY][u.below(6)]),
        1 => {
            let dx = direction(u).map(|c| c * scale);
            Footprint::Differentials { dx, dy: dx }
        }
        _ => {
            let ratio = [2.1f32, 3.0, 8.0, 40.0, 1000.0][u.below(5)];
            let a = direction(u);
            let b = direction(u);
            Footprint::Differentials {
                dx: a.map(|c| c * scale),
                dy: b.map(|c| c * scale / ratio),
            }
        }
    }
}

fn check_footprint<const N: usize, const D: usize>(count: usize) {
    use wavelet_noise::{Bands, Decorrelation, Eval, FootprintBands};
    let tile = random_tile::<N, D>(N as u64 * 13 + D as u64);
    let (mixed, moderate) = point_sets::<N, D>(0xf007 + N as u64 * 19 + D as u64, count);
    let mut u = Uniform(0xf00d + N as u64);
    let weights = [1.0, 0.8, 0.64, 0.5, 0.4, 0.3, 0.25, 0.2];
    let (mut nonzero, mut compared, mut gradient_nonzero) = (0usize, 0usize, 0usize);
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        let bands = Bands::new(-5, weights)
            .unwrap()
            .with_decorrelation(decorrelation);
        for max_anisotropy in [1, 4, 16, 64] {
            let bands = FootprintBands::new(bands).with_max_anisotropy(max_anisotropy);
            for _ in 0..6 {
                let f = footprint::<D>(&mut u);
                let eval = Eval::footprint(f, &bands);
                for points in [&mixed, &moderate] {
                    let points32: Vec<[f32; D]> =
                        points.iter().map(|p| p.map(|x| x as f32)).collect();
                    for len in [0, 7, 8, 19, points.len()] {
                        let mut out = vec![f32::NAN; len];
                        tile.fill(&points[..len], &eval, &mut out).unwrap();
                        for (p, v) in points[..len].iter().zip(&out) {
                            let want = tile.multiband_footprint(*p, &f, &bands);
                            assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} {f:?} {p:?}");
                        }
                        let mut out = vec![f32::NAN; len];
                        tile.fill(&points32[..len], &eval, &mut out).unwrap();
                        for (p, v) in points32[..len].iter().zip(&out) {
                            let want = tile.multiband_footprint(*p, &f, &bands);
                            assert_eq!(v.to_bits(), want.to_bits(), "N={N} D={D} {f:?} {p:?}");
                            nonzero += usize::from(*v != 0.0);
                            compared += 1;
                        }
                        // The gradient mode with the same footprint: every float of the fill
                        // against `multiband_footprint_with_gradient`'s `[value, gradient…]`.
                        let eval = Eval::footprint_with_gradient(f, &bands);
                        let mut out = vec![f32::NAN; len * (D + 1)];
                        tile.fill(&points[..len], &eval, &mut out).unwrap();
                        let want =
                            |p: &[f64; D]| tile.multiband_footprint_with_gradient(*p, &f, &bands);
                        gradient_nonzero +=
                            expect_gradients(&points[..len], &out, want, "footprint");
                        tile.fill(&points32[..len], &eval, &mut out).unwrap();
                        let want =
                            |p: &[f32; D]| tile.multiband_footprint_with_gradient(*p, &f, &bands);
                        gradient_nonzero +=
                            expect_gradients(&points32[..len], &out, want, "footprint f32");
                    }
                }
            }
        }
    }
    assert!(moderate.len() > count / 4);
    assert!(nonzero > compared / 2, "{nonzero} of {compared}");
    assert!(
        gradient_nonzero > compared / 4,
        "{gradient_nonzero} of {compared}"
    );
}

/// Every float of a gradient fill (`D + 1` per point) against the per-point call's `[value,
/// gradient…]`, bit for bit; the number of points whose gradient has no zero component.
fn expect_gradients<const D: usize, P: core::fmt::Debug>(
    points: &[P],
    out: &[f32],
    want: impl Fn(&P) -> (f32, [f32; D]),
    what: &str,
) -> usize {
    let mut nonzero = 0;
    for (p, o) in points.iter().zip(out.chunks_exact(D + 1)) {
        let (v, g) = want(p);
        let mut w = vec![v];
        w.extend_from_slice(&g);
        let got: Vec<u32> = o.iter().map(|x| x.to_bits()).collect();
        let w: Vec<u32> = w.iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, w, "{what} D={D} p={p:?}");
        nonzero += usize::from(g.iter().all(|x| *x != 0.0));
    }
    nonzero
}

/// A fill with one footprint for every point (its probes found once, the points in lanes)
/// gives the bits of `multiband_footprint` at each point.
#[test]
fn footprint_fills_over_points_have_the_bits_of_multiband_footprint() {
    check_footprint::<8, 1>(120);
    check_footprint::<30, 2>(120);
    check_footprint::<16, 3>(120);
    check_footprint::<6, 3>(120);
    check_footprint::<8, 4>(80);
}

/// A coordinate for the gradient fills: those of [`coordinate`], and exact lattice and
/// half-lattice points (where a weight's derivative is zero or the split changes cell).
fn gradient_coordinate(u: &mut Uniform, n: usize) -> f64 {
    match u.below(6) {
        0 => (u.below(8 * n) as f64 - 4.0 * n as f64) * 0.5,
        _ => coordinate(u, n),
    }
}

/// `fill` over points with `Eval::plain_with_gradient` and `Eval::multiband_with_gradient` (the
/// lanes of the value fills with the gradient sums beside the value's) against
/// `Tile::sample_with_gradient` and `Tile::multiband_with_gradient` per point, bit for bit, every
/// float of every point: points of every kind, f32 and f64, batch lengths that are not
/// multiples of the lane count, footprints that show every band, some or none, and
/// decorrelations that take the per-point path.
fn check_gradients<const N: usize, const D: usize>(count: usize) {
    use wavelet_noise::{Bands, Decorrelation, Eval};
    let tile = random_tile::<N, D>(N as u64 * 13 + D as u64);
    let mut u = Uniform(0x9a7d + N as u64 * 19 + D as u64);
    let mixed: Vec<[f64; D]> = (0..count)
        .map(|_| core::array::from_fn(|_| gradient_coordinate(&mut u, N)))
        .collect();
    // Mostly moderate coordinates, so that most chunks stay on the lanes.
    let moderate: Vec<[f64; D]> = mixed
        .iter()
        .filter(|p| p.iter().all(|x| x.abs() < 1e6))
        .copied()
        .collect();
    assert!(moderate.len() > count / 4);
    let stride = D + 1;
    let lengths = || (0..=19).chain([count / 2 + 3]);
    let (mut plain_nonzero, mut band_nonzero) = (0usize, 0usize);
    for points in [&mixed, &moderate] {
        let points32: Vec<[f32; D]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
        for len in lengths().filter(|&len| len <= points.len()) {
            let eval = Eval::plain_with_gradient();
            let mut out = vec![f32::NAN; len * stride];
            tile.fill(&points[..len], &eval, &mut out).unwrap();
            plain_nonzero += expect_gradients(
                &points[..len],
                &out,
                |p| tile.sample_with_gradient(*p),
                "plain",
            );
            tile.fill(&points32[..len], &eval, &mut out).unwrap();
            plain_nonzero += expect_gradients(
                &points32[..len],
                &out,
                |p| tile.sample_with_gradient(*p),
                "plain f32",
            );
        }
    }
    let weights = [1.0, 0.8, 0.64, 0.5, 0.4, 0.3, 0.25, 0.2];
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        // Band exponents from -6 (coarse) to 1, and from 117 (gradients that saturate in f32).
        for first_band in [-7, 116] {
            let bands = Bands::new(first_band, weights)
                .unwrap()
                .with_decorrelation(decorrelation);
            for log2_width in [f32::NEG_INFINITY, -1.5, 2.25, 9.0] {
                let eval = Eval::multiband_with_gradient(&bands, log2_width);
                for points in [&mixed, &moderate] {
                    let points32: Vec<[f32; D]> =
                        points.iter().map(|p| p.map(|x| x as f32)).collect();
                    for len in lengths().filter(|&len| len <= points.len()) {
                        let mut out = vec![f32::NAN; len * stride];
                        tile.fill(&points[..len], &eval, &mut out).unwrap();
                        let want =
                            |p: &[f64; D]| tile.multiband_with_gradient(*p, &bands, log2_width);
                        band_nonzero += expect_gradients(&points[..len], &out, want, "multiband");
                        tile.fill(&points32[..len], &eval, &mut out).unwrap();
                        let want =
                            |p: &[f32; D]| tile.multiband_with_gradient(*p, &bands, log2_width);
                        band_nonzero +=
                            expect_gradients(&points32[..len], &out, want, "multiband f32");
                    }
                }
            }
        }
    }
    assert!(plain_nonzero > count / 2, "{plain_nonzero}");
    assert!(band_nonzero > count, "{band_nonzero}");
}

#[test]
fn gradient_fills_over_points_have_the_bits_of_the_per_point_gradients() {
    check_gradients::<8, 1>(300);
    check_gradients::<30, 1>(300);
    check_gradients::<30, 2>(300);
    check_gradients::<16, 2>(300);
    check_gradients::<16, 3>(300);
    check_gradients::<32, 3>(300);
    check_gradients::<6, 3>(300);
    check_gradients::<8, 4>(200);
    check_gradients::<6, 4>(200);
}
