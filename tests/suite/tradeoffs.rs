//! The accuracy knobs: analysis filters, generation options, band rotations. Each test checks a
//! property that the documentation (the API docs, docs/tradeoffs.md) claims for a knob.

use crate::common;

use common::*;
use rand_pcg::Pcg32;
use wavelet_noise::filter::{
    AnalysisFilter, Truncation, ANALYSIS_COEFFS, EXACT_ANALYSIS_COEFFS, MAX_ANALYSIS_RADIUS,
};
use wavelet_noise::{Bands, Decorrelation, Error, GenerateOptions, Tile, SEED_STREAM};

// ---------------------------------------------------------------------------------------------
// Defaults keep the published bits

#[test]
fn default_options_give_the_golden_bits() {
    let published_16 = AnalysisFilter::published(16, Truncation::Drop).unwrap();
    assert_eq!(published_16, AnalysisFilter::PUBLISHED);
    let all = [
        GenerateOptions::new(),
        GenerateOptions::default(),
        GenerateOptions::new().with_filter(AnalysisFilter::PUBLISHED),
        GenerateOptions::new().with_filter(published_16),
    ];
    // The golden hashes (`common/golden.rs`), also pinned for `Tile::generate` in tests/suite/basics.rs.
    for options in &all {
        assert_eq!(golden_tiles(Some(options)), golden::TILE_HASHES);
    }
    let mut rng = Pcg32::new(5, SEED_STREAM);
    let a = Tile::<_, 8, 2>::generate_with(vec![0.0f32; 64], &mut rng, &all[0]);
    assert_eq!(
        a.unwrap().coefficients(),
        Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 5)
            .unwrap()
            .coefficients()
    );
}

#[test]
fn default_decorrelation_gives_the_golden_multiband_bits() {
    // The golden values (`common/golden.rs`), also pinned for the default bands in tests/suite/basics.rs.
    let g = golden::SAMPLED;
    assert_eq!((g.tile.n, g.tile.d), (16, 3));
    let tile = Tile::<_, 16, 3>::generate(vec![0.0; 4096], g.tile.seed).unwrap();
    let bands = Bands::new(g.first_band, g.weights).unwrap();
    assert_eq!(bands.decorrelation(), Decorrelation::Offsets);
    let explicit = bands.with_decorrelation(Decorrelation::Offsets);
    let p = g.point;
    let multiband = golden::SAMPLED_NAMES.iter().position(|&n| n == "multiband");
    let projected = golden::SAMPLED_NAMES
        .iter()
        .position(|&n| n == "multiband_projected");
    assert_eq!(
        tile.multiband(p, &explicit, g.s).to_bits(),
        g.bits[multiband.unwrap()]
    );
    assert_eq!(
        tile.multiband_projected(p, g.normal, &explicit, g.s)
            .to_bits(),
        g.bits[projected.unwrap()]
    );
}

#[test]
fn skipping_the_projected_variance_changes_nothing_else() {
    let default = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 4).unwrap();
    let options = GenerateOptions::new().with_projected_variance(false);
    let none = Tile::<_, 32, 3>::generate_with(vec![0.0f32; 32768], 4, &options).unwrap();
    assert_eq!(none.coefficients(), default.coefficients());
    assert_eq!(none.variance(), default.variance());
    assert!(default.projected_variance() > 0.2);
    assert_eq!(none.projected_variance(), 0.0);
    let bands = Bands::new(-2, [1.0, 0.5]).unwrap();
    assert_eq!(
        none.multiband_projected(
            [1.0f32, 2.0, 3.0],
            [0.0, 0.0, 1.0],
            &bands,
            f32::NEG_INFINITY
        ),
        0.0
    );
}

// ---------------------------------------------------------------------------------------------
// Filters

#[test]
fn filter_constructors_validate_and_treat_the_tail_as_documented() {
    assert_eq!(
        AnalysisFilter::published(0, Truncation::Drop).unwrap_err(),
        Error::FilterRadius { radius: 0, max: 16 }
    );
    assert_eq!(
        AnalysisFilter::published(17, Truncation::Drop).unwrap_err(),
        Error::FilterRadius {
            radius: 17,
            max: 16
        }
    );
    assert_eq!(
        AnalysisFilter::exact(33, Truncation::Rescale).unwrap_err(),
        Error::FilterRadius {
            radius: 33,
            max: 32
        }
    );
    assert_eq!(
        AnalysisFilter::from_taps(&[0.5; 3]).unwrap_err(),
        Error::TapCount { len: 3 }
    );
    assert_eq!(
        AnalysisFilter::from_taps(&[]).unwrap_err(),
        Error::TapCount { len: 0 }
    );
    assert_eq!(
        AnalysisFilter::from_taps(&[0.5; 66]).unwrap_err(),
        Error::TapCount { len: 66 }
    );
    assert_eq!(
        AnalysisFilter::from_taps(&[0.5, f32::NAN]).unwrap_err(),
        Error::InvalidTap { index: 1 }
    );
    assert_eq!(
        AnalysisFilter::from_taps(&[1.5, 0.5]).unwrap_err(),
        Error::InvalidTap { index: 0 }
    );
    assert!(Error::FilterRadius { radius: 0, max: 16 }
        .to_string()
        .contains("16"));
    let custom = AnalysisFilter::from_taps(&[0.5, 0.5]).unwrap();
    assert_eq!((custom.radius(), custom.taps()), (1, &[0.5f32, 0.5][..]));

    let sum = |f: &AnalysisFilter| f.taps().iter().map(|&a| f64::from(a)).sum::<f64>();
    for radius in 1..=MAX_ANALYSIS_RADIUS {
        let centre = &EXACT_ANALYSIS_COEFFS[32 - radius..32 + radius];
        let drop = AnalysisFilter::exact(radius, Truncation::Drop).unwrap();
        let rescale = AnalysisFilter::exact(radius, Truncation::Rescale).unwrap();
        let fold = AnalysisFilter::exact(radius, Truncation::FoldIntoEnds).unwrap();
        assert_eq!(drop.taps(), centre);
        assert!((sum(&rescale) - 1.0).abs() < 1e-6, "{radius}");
        assert!((sum(&fold) - 1.0).abs() < 1e-6, "{radius}");
        let ratio = f64::from(rescale.taps()[radius]) / f64::from(centre[radius]);
        assert!((ratio * sum(&drop) - 1.0).abs() < 1e-6, "{radius}");
        let last = 2 * radius - 1;
        assert_eq!(fold.taps()[1..last], centre[1..last]);
    }
    // Folding the tail beyond radius 16 into the end taps is how the published taps were made:
    // the exact filter folded at 16 is the published one to within 1e-5 everywhere.
    let folded = AnalysisFilter::exact(16, Truncation::FoldIntoEnds).unwrap();
    for (j, (&a, &b)) in folded.taps().iter().zip(&ANALYSIS_COEFFS).enumerate() {
        assert!((a - b).abs() < 1e-5, "a[{}]: {a} vs {b}", j as i32 - 16);
    }
}

/// `U^T G U D - U^T G` on a periodic grid of `n` fine values, its largest entry, for the
/// downsample matrix `D` of `taps`: the normal equations of the least-squares projection onto
/// the half-resolution B-spline space (G: the fine Gram matrix, the B-spline autocorrelation;
/// U: the upsample matrix).
fn gram_residual(taps: &[f32], n: usize) -> f64 {
    let h = n / 2;
    let wrap = |i: i64, m: usize| i.rem_euclid(m as i64) as usize;
    let g = |d: i64| match d.abs() {
        0 => 11.0 / 20.0,
        1 => 13.0 / 60.0,
        2 => 1.0 / 120.0,
        _ => 0.0,
    };
    let mut gram = vec![vec![0.0f64; n]; n];
    for i in 0..n {
        for d in -2i64..=2 {
            gram[i][wrap(i as i64 + d, n)] += g(d);
        }
    }
    // U[i][k] = p[i - 2k], p[-2..2] = 1/4, 3/4, 3/4, 1/4.
    let mut up = vec![vec![0.0f64; h]; n];
    for k in 0..h {
        for (j, p) in [0.25, 0.75, 0.75, 0.25].iter().enumerate() {
            up[wrap(2 * k as i64 + j as i64 - 2, n)][k] += p;
        }
    }
    // D[k][j] = a[j - 2k].
    let r = taps.len() as i64 / 2;
    let mut down = vec![vec![0.0f64; n]; h];
    for (k, row) in down.iter_mut().enumerate() {
        for (j, &a) in taps.iter().enumerate() {
            row[wrap(2 * k as i64 + j as i64 - r, n)] += f64::from(a);
        }
    }
    let matmul = |a: &Vec<Vec<f64>>, b: &Vec<Vec<f64>>| -> Vec<Vec<f64>> {
        let (rows, inner, cols) = (a.len(), b.len(), b[0].len());
        let mut out = vec![vec![0.0; cols]; rows];
        for i in 0..rows {
            for k in 0..inner {
                if a[i][k] != 0.0 {
                    for j in 0..cols {
                        out[i][j] += a[i][k] * b[k][j];
                    }
                }
            }
        }
        out
    };
    let ut: Vec<Vec<f64>> = (0..h).map(|k| (0..n).map(|i| up[i][k]).collect()).collect();
    let utg = matmul(&ut, &gram);
    let lhs = matmul(&matmul(&utg, &up), &down);
    let mut worst = 0.0f64;
    for k in 0..h {
        for j in 0..n {
            worst = worst.max((lhs[k][j] - utg[k][j]).abs());
        }
    }
    worst
}

#[test]
fn exact_taps_solve_the_gram_system_and_match_the_published_ones_but_at_the_ends() {
    let exact = AnalysisFilter::exact(32, Truncation::Drop).unwrap();
    let exact_residual = gram_residual(exact.taps(), 128);
    let published_residual = gram_residual(&ANALYSIS_COEFFS, 128);
    println!("Gram residual: exact {exact_residual:.2e}, published {published_residual:.2e}");
    // The first taps left out beyond radius 32 are 7.8e-7 and the coarse Gram matrix has 1.1
    // on its diagonal: the residual of the exact taps is about 9e-7.
    assert!(exact_residual < 1.5e-6, "{exact_residual}");
    // The published end taps carry the tail, which the normal equations notice.
    assert!(published_residual > 1e-4, "{published_residual}");
    // Radius 16 cut from the exact taps still leaves the tail out of the equations.
    let cut = AnalysisFilter::exact(16, Truncation::Drop).unwrap();
    assert!(gram_residual(cut.taps(), 128) > 1e-4);

    // The published taps agree with the exact ones to 1e-6 in the middle, 1e-5 away from the
    // ends; the end taps differ by the folded tail (about 5e-4).
    let centre = &EXACT_ANALYSIS_COEFFS[16..48];
    for (j, (&e, &p)) in centre.iter().zip(&ANALYSIS_COEFFS).enumerate() {
        let k = j as i32 - 16;
        let bound = match k {
            -16 | 15 => continue,
            -9..=8 => 1e-6,
            _ => 1e-5,
        };
        assert!((e - p).abs() < bound, "a[{k}]: exact {e} published {p}");
    }
    let tail: f32 = EXACT_ANALYSIS_COEFFS[..16].iter().sum();
    assert!((ANALYSIS_COEFFS[0] - centre[0] - tail).abs() < 1e-5);
    assert!((ANALYSIS_COEFFS[0] - centre[0]).abs() > 4e-4);
}

/// The mean fraction of a tile's energy below its band over `seeds` 2D N = 64 tiles.
fn below_band(filter: AnalysisFilter, seeds: u64) -> f64 {
    let options = GenerateOptions::new().with_filter(filter);
    (0..seeds)
        .map(|seed| {
            let tile = Tile::<_, 64, 2>::generate_with(vec![0.0f32; 4096], seed, &options);
            energy_below_band(tile.unwrap().coefficients(), 64, 2)
        })
        .sum::<f64>()
        / seeds as f64
}

#[test]
fn shorter_filters_leave_more_energy_below_the_band() {
    let cut = |r, t| AnalysisFilter::published(r, t).unwrap();
    let r2 = below_band(cut(2, Truncation::Drop), 4);
    let r2_rescaled = below_band(cut(2, Truncation::Rescale), 4);
    let r4 = below_band(cut(4, Truncation::Drop), 4);
    let r4_rescaled = below_band(cut(4, Truncation::Rescale), 4);
    let r8 = below_band(cut(8, Truncation::Drop), 4);
    let r16 = below_band(AnalysisFilter::PUBLISHED, 4);
    let exact = below_band(AnalysisFilter::exact(32, Truncation::Drop).unwrap(), 4);
    println!(
        "below band: r2 {r2:.4} (rescaled {r2_rescaled:.4}), r4 {r4:.4} (rescaled \
         {r4_rescaled:.4}), r8 {r8:.4}, r16 {r16:.4}, exact {exact:.4}"
    );
    // Measured: about 11% (r = 2), 4.7% (4), 2.3% (8), 2.1% (16, the published filter) and
    // 2.07% (exact); white noise has 25% of its energy there (every |k_i| < n/4 in 2D).
    assert!((0.09..0.13).contains(&r2), "{r2}");
    assert!((0.04..0.055).contains(&r4), "{r4}");
    assert!((0.02..0.026).contains(&r8), "{r8}");
    assert!((0.018..0.023).contains(&r16), "{r16}");
    assert!((0.018..0.023).contains(&exact), "{exact}");
    assert!(r2 > r4 && r4 > r8 && r8 > r16, "ordering");
    assert!(exact <= r16 + 1e-4, "{exact} vs {r16}");
    // Where rescaling the cut taps to sum 1 is the better filter: radius 2 (the cut taps sum
    // to 1.38), not radius 4 (0.84, where rescaling more than doubles the energy).
    assert!(r2_rescaled < r2, "{r2_rescaled} vs {r2}");
    assert!(r4_rescaled > 1.5 * r4, "{r4_rescaled} vs {r4}");
}

// ---------------------------------------------------------------------------------------------
// Band rotations

fn moments<const D: usize>(count: usize, extent: f64, mut f: impl FnMut([f64; D]) -> f32) -> f64 {
    let mut pts = Points(0x2545_f491);
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..count {
        let p = [(); D].map(|_| pts.unit() * extent);
        let v = f64::from(f(p));
        s1 += v;
        s2 += v * v;
    }
    let mean = s1 / count as f64;
    s2 / count as f64 - mean * mean
}

#[test]
fn rotations_keep_the_variance_normalisation() {
    let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125])
        .unwrap()
        .with_decorrelation(Decorrelation::Rotations);
    let all = f32::NEG_INFINITY;
    let t2 = Tile::<_, 32, 2>::generate(vec![0.0f32; 1024], 17).unwrap();
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 17).unwrap();
    let t32 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 17).unwrap();
    let mut normals = Points(77);
    let cases = [
        (
            "2D N=32",
            moments::<2>(60_000, 512.0, |p| t2.multiband(p, &bands, all)),
        ),
        (
            "3D N=16",
            moments::<3>(60_000, 256.0, |p| t3.multiband(p, &bands, all)),
        ),
        (
            "projected N=32",
            moments::<3>(60_000, 512.0, |p| {
                let z = 2.0 * normals.unit() - 1.0;
                let phi = normals.unit() * std::f64::consts::TAU;
                let r = (1.0 - z * z).sqrt();
                let n = [(r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32];
                t32.multiband_projected(p, n, &bands, all)
            }),
        ),
    ];
    for (name, v) in &cases {
        println!("rotations, {name}: variance {v:.4}");
    }
    for (name, v) in cases {
        assert!((v - 1.0).abs() < 0.03, "{name}: {v}");
    }
}

/// Max/min over the sub-cell offsets `f` in `{0, 1/4, 1/2, 3/4}^D` of the variance of `noise`
/// at the points `2^-finest (k + f)`, `k` random lattice points of the finest band.
fn cell_contrast<const D: usize>(finest: i32, period: f64, noise: impl Fn([f64; D]) -> f32) -> f64 {
    let scale = (-f64::from(finest)).exp2();
    let cells = (period / scale) as u64;
    let offsets = 4usize.pow(D as u32);
    let mut variances = Vec::new();
    for o in 0..offsets {
        let mut f = [0.0f64; D];
        let mut rest = o;
        for x in f.iter_mut() {
            *x = (rest % 4) as f64 / 4.0;
            rest /= 4;
        }
        let mut pts = Points(0x9e37_79b9 + o as u64);
        let (mut s1, mut s2, count) = (0.0, 0.0, 20_000);
        for _ in 0..count {
            let mut p = [0.0f64; D];
            for (x, fx) in p.iter_mut().zip(&f) {
                let k = (pts.unit() * cells as f64) as u64;
                *x = (k as f64 + fx) * scale;
            }
            let v = f64::from(noise(p));
            s1 += v;
            s2 += v * v;
        }
        let mean = s1 / count as f64;
        variances.push(s2 / count as f64 - mean * mean);
    }
    let max = variances.iter().cloned().fold(f64::MIN, f64::max);
    let min = variances.iter().cloned().fold(f64::MAX, f64::min);
    max / min
}

#[test]
fn a_single_band_varies_over_its_cell_and_rotations_turn_the_pattern_off_the_grid() {
    let all = f32::NEG_INFINITY;
    let t2 = Tile::<_, 64, 2>::generate(vec![0.0f32; 4096], 3).unwrap();
    let t3 = Tile::<_, 32, 3>::generate(vec![0.0f32; 32768], 3).unwrap();
    // One band at exponent 0 is the tile itself.
    let single = Bands::new(-1, [1.0]).unwrap();
    let single2 = cell_contrast::<2>(0, 64.0, |p| t2.multiband(p, &single, all));
    let single3 = cell_contrast::<3>(0, 32.0, |p| t3.multiband(p, &single, all));
    // Four equal bands, exponents -2..=1: the finest cell is half a unit.
    let offsets = Bands::new(-3, [1.0; 4]).unwrap();
    let rotated = offsets.with_decorrelation(Decorrelation::Rotations);
    let period = 64.0 * 4.0 * 61.0;
    let off2 = cell_contrast::<2>(1, period, |p| t2.multiband(p, &offsets, all));
    let rot2 = cell_contrast::<2>(1, period, |p| t2.multiband(p, &rotated, all));
    let period = 32.0 * 4.0 * 60.0;
    let off3 = cell_contrast::<3>(1, period, |p| t3.multiband(p, &offsets, all));
    let rot3 = cell_contrast::<3>(1, period, |p| t3.multiband(p, &rotated, all));
    println!(
        "cell contrast (max/min): single band 2D {single2:.3} 3D {single3:.3}; four bands \
         2D offsets {off2:.3} rotations {rot2:.3}, 3D offsets {off3:.3} rotations {rot3:.3}"
    );
    // A single band's variance depends on where in its cell the point falls: about 0.37 at the
    // most and 0.18 at the least in 2D (N = 64), 0.28 and 0.12 in 3D (N = 32), contrasts of
    // about 2.1 and 2.3.
    assert!((1.7..2.5).contains(&single2), "{single2}");
    assert!((2.0..2.8).contains(&single3), "{single3}");
    // Offsets leave the finest band's pattern in place; rotations remove at least half of the
    // excess contrast over 1.
    assert!(off2 > 1.1 && off3 > 1.1, "{off2} {off3}");
    assert!(rot2 - 1.0 < 0.5 * (off2 - 1.0), "{rot2} vs {off2}");
    assert!(rot3 - 1.0 < 0.5 * (off3 - 1.0), "{rot3} vs {off3}");
}

#[test]
fn rotated_bands_are_continuous_across_their_reduction_period_and_exact_far_away() {
    let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 8).unwrap();
    let t3 = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 8).unwrap();
    let bands = Bands::new(-2, [1.0, 0.5, 0.25])
        .unwrap()
        .with_decorrelation(Decorrelation::Rotations);
    let all = f32::NEG_INFINITY;
    // Band exponent e is reduced modulo m N 2^-e (m the rotation's denominator); wrong
    // reductions would show as jumps at multiples of N 2^-e. Probe every multiple of 8 up to
    // 2000, which includes all of those and the periods of the bands here (2D: 1952, 80, 104;
    // 3D: 784, 88, 88).
    for k in 1..=250 {
        let edge = 8.0 * k as f64;
        let h = 1e-7;
        let below = tile.multiband([edge - h, 3.3], &bands, all);
        let above = tile.multiband([edge + h, 3.3], &bands, all);
        assert!(
            (below - above).abs() < 1e-4,
            "x = {edge}: {below} vs {above}"
        );
        let below = t3.multiband([1.7, edge - h, -2.2], &bands, all);
        let above = t3.multiband([1.7, edge + h, -2.2], &bands, all);
        assert!(
            (below - above).abs() < 1e-4,
            "y = {edge}: {below} vs {above}"
        );
    }
    // The whole multiband repeats after the least common multiple of the band periods, and
    // far from the origin gives the same bits as near it.
    let period = 126_880.0; // lcm(1952, 80, 104)
    let p = [1.375f64, -2.625];
    let far = [p[0] + 1e6 * period, p[1] - 3.0 * period];
    assert_eq!(
        tile.multiband(p, &bands, all),
        tile.multiband(far, &bands, all)
    );
    // An f32 point computes in f32: the rotation `A x / m` rounds its products (entries and
    // denominators up to m = 61, points below m N), so a band point moves by at most
    // (3 m + 5) N u and the value by 2 max|c| per unit of that per axis; plus the two f32
    // kernels' roundings (12 D u), the band sum's and the normalisation's
    // (docs/numerical-guarantees.md).
    let u = f64::from(f32::EPSILON) / 2.0;
    let largest = tile
        .coefficients()
        .iter()
        .fold(0.0f32, |m, c| m.max(c.abs()));
    let inv_std = 1.0 / f64::from(tile.variance()).sqrt();
    let weight_sum: f64 = bands
        .unit_weights()
        .iter()
        .map(|w| f64::from(w.abs()))
        .sum();
    let k = (2 * (2 * (3 * 61 + 5) * 16 + 16) + 3 + 5) as f64;
    let bound = k * u * inv_std * (1.0 + 4.0 * u) * weight_sum * f64::from(largest);
    let (a, b) = (
        tile.multiband([1.375f32, -2.625], &bands, all),
        tile.multiband(p, &bands, all),
    );
    assert!(
        (f64::from(a) - f64::from(b)).abs() <= bound && bound < 0.05,
        "{a} vs {b}, bound {bound:e}"
    );
    // One- and four-dimensional tiles have no rotation: the offsets alone.
    let t1 = Tile::<_, 16, 1>::generate(vec![0.0f32; 16], 1).unwrap();
    let t4 = Tile::<_, 4, 4>::generate(vec![0.0f32; 256], 1).unwrap();
    let plain = bands.with_decorrelation(Decorrelation::Offsets);
    assert_eq!(
        t1.multiband([3.7f64], &bands, all),
        t1.multiband([3.7f64], &plain, all)
    );
    assert_eq!(
        t4.multiband([0.3f64, 1.1, 2.9, 3.5], &bands, all),
        t4.multiband([0.3f64, 1.1, 2.9, 3.5], &plain, all)
    );
}
