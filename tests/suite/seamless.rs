//! Seamless textures: the period mapped onto any number of texels, in 1D to 4D, plain and
//! multiband. The edges match exactly (the texel past the last is the first, bit for bit, and
//! the point of the unreduced index is the period itself, where the noise repeats its bits),
//! the step across the seam is a step like the others, and the culling is `multiband`'s at
//! the texel's width.

use wavelet_noise::{
    Bands, Decorrelation, Error, Eval, FadeWindow, FootprintBands, Grid, Seamless, Tile,
};

fn tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    Tile::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap()
}

fn fill<const N: usize, const D: usize, const G: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    texture: &Seamless<D, G, K>,
) -> Vec<f32> {
    let mut out = vec![0.0f32; texture.grid().len().unwrap()];
    tile.fill(texture.grid(), &texture.eval(), &mut out)
        .unwrap();
    out
}

/// The output position of texel `index` (axis 0 fastest).
fn at<const G: usize>(dims: [usize; G], index: [usize; G]) -> usize {
    index
        .iter()
        .zip(&dims)
        .rev()
        .fold(0, |acc, (&i, &d)| acc * d + i)
}

/// Every texel of `texture` against the fill, and across every face: the texel one past
/// the last along an axis (the same mapping, the index `dims[g]`) has the bits of the first,
/// and the point of the unreduced index — exactly `origin + period` along that axis, for an
/// origin that makes the sum exact — has them as well, evaluated by the per-point call.
fn check_edges<const N: usize, const D: usize, const G: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    texture: &Seamless<D, G, K>,
    per_point: impl Fn([f64; D]) -> f32,
) {
    let dims = texture.grid().dims();
    let out = fill(tile, texture);
    let period = texture.period();
    let mut index = [0usize; G];
    let mut faces = 0usize;
    for (k, &v) in out.iter().enumerate() {
        let mut rest = k;
        for (i, &d) in index.iter_mut().zip(&dims) {
            *i = rest % d;
            rest /= d;
        }
        assert_eq!(
            texture.texel(tile, index).to_bits(),
            v.to_bits(),
            "{index:?}"
        );
        for g in 0..G {
            if index[g] != 0 {
                continue;
            }
            faces += 1;
            let mut past = index;
            past[g] = dims[g];
            assert_eq!(texture.texel(tile, past).to_bits(), v.to_bits(), "{past:?}");
            let mut p = texture.grid().point(index);
            let unwrapped = p[g] + period;
            // The origin of these textures makes `origin + period` exact.
            assert_eq!(unwrapped - period, p[g]);
            p[g] = unwrapped;
            assert_eq!(
                per_point(p).to_bits(),
                v.to_bits(),
                "{index:?} + period on axis {g}"
            );
        }
    }
    assert!(faces >= out.len() / dims.iter().max().unwrap());
}

#[test]
fn edges_match_exactly_in_every_dimension() {
    // Sizes that are neither powers of two nor multiples of N, and a tile size (12) that is
    // not a power of two either.
    let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125]).unwrap();

    let t1 = tile::<12, 1>(1);
    let row = Seamless::multiband(&t1, &bands, [5.5], [1000]).unwrap();
    assert_eq!(row.period(), 12.0 * 4.0);
    check_edges(&t1, &row, |p| t1.multiband(p, &bands, row.log2_width()));
    let row = Seamless::plain(&t1, [0.0], [37]).unwrap();
    check_edges(&t1, &row, |p| t1.sample(p));

    let t2 = tile::<16, 2>(2);
    let plane = Seamless::multiband(&t2, &bands, [0.0, 3.25], [300, 75]).unwrap();
    check_edges(&t2, &plane, |p| t2.multiband(p, &bands, plane.log2_width()));
    let plane = Seamless::plain(&t2, [1.0, 2.0], [100, 57]).unwrap();
    check_edges(&t2, &plane, |p| t2.sample(p));

    let t3 = tile::<12, 3>(3);
    // A wrapping volume; a texture whose frames loop in time; a 2D texture from a 3D tile.
    let volume = Seamless::multiband(&t3, &bands, [0.5, 0.25, 0.0], [50, 33, 20]).unwrap();
    check_edges(&t3, &volume, |p| {
        t3.multiband(p, &bands, volume.log2_width())
    });
    let frames = Seamless::plain(&t3, [0.0; 3], [40, 30, 7]).unwrap();
    check_edges(&t3, &frames, |p| t3.sample(p));
    let slice = Seamless::multiband(&t3, &bands, [0.0, 0.0, 7.75], [45, 45]).unwrap();
    check_edges(&t3, &slice, |p| t3.multiband(p, &bands, slice.log2_width()));

    let t4 = tile::<8, 4>(4);
    // A volume that loops in time, and a 2D texture looping in time on a 4D tile.
    let looped = Seamless::multiband(&t4, &bands, [0.0; 4], [12, 10, 9, 6]).unwrap();
    check_edges(&t4, &looped, |p| {
        t4.multiband(p, &bands, looped.log2_width())
    });
    let looped = Seamless::plain(&t4, [0.0, 0.0, 0.0, 1.5], [14, 11, 5]).unwrap();
    check_edges(&t4, &looped, |p| t4.sample(p));
}

/// Points on a dyadic lattice in `[0, 4 period)` (so every `x + k period` is exact): the noise
/// repeats its bits with the texture's period along every axis, and not with half of it: the
/// period a texture spans is the noise's coarsest.
fn check_period<const N: usize, const D: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    period: f64,
    value: impl Fn([f64; D]) -> f32,
) {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let _ = tile;
    let mut half_equal = 0;
    let count = 400;
    for _ in 0..count {
        let p: [f64; D] =
            core::array::from_fn(|_| (next() % (1 << 22)) as f64 / (1 << 20) as f64 * period);
        let v = value(p);
        let axis = (next() % D as u64) as usize;
        let k = 1 + next() % 3;
        let mut q = p;
        q[axis] += k as f64 * period;
        assert_eq!(
            value(q).to_bits(),
            v.to_bits(),
            "{p:?} + {k} periods on axis {axis}"
        );
        let mut h = p;
        h[axis] += 0.5 * period;
        half_equal += usize::from(value(h) == v);
    }
    assert!(
        half_equal < count / 20,
        "{half_equal} of {count} repeat at half the period"
    );
}

#[test]
fn the_noise_repeats_with_the_texture_period_and_not_with_half_of_it() {
    let bands = Bands::new(-4, [1.0, 0.7, 0.5, 0.35, 0.25]).unwrap();
    let t2 = tile::<12, 2>(5);
    let texture = Seamless::multiband(&t2, &bands, [0.0; 2], [7, 7]).unwrap();
    assert_eq!(texture.period(), 12.0 * 8.0);
    check_period(&t2, texture.period(), |p| {
        t2.multiband(p, &bands, f32::NEG_INFINITY)
    });
    check_period(&t2, 12.0, |p| t2.sample(p));
    // Bands of weight 0 add nothing: the period is the first weighted band's.
    let upper = Bands::new(-4, [0.0, 0.0, 0.5, 0.35, 0.25]).unwrap();
    let texture = Seamless::multiband(&t2, &upper, [0.0; 2], [7, 7]).unwrap();
    assert_eq!(texture.period(), 12.0 * 2.0);
    check_period(&t2, texture.period(), |p| {
        t2.multiband(p, &upper, f32::NEG_INFINITY)
    });
    let t3 = tile::<16, 3>(6);
    check_period(&t3, 128.0, |p| t3.multiband(p, &bands, f32::NEG_INFINITY));
    let t4 = tile::<8, 4>(7);
    check_period(&t4, 64.0, |p| t4.multiband(p, &bands, f32::NEG_INFINITY));
    // In 1D and 4D rotations are the offsets: accepted, and the same bits.
    let rotated = bands.with_decorrelation(Decorrelation::Rotations);
    let t1 = tile::<16, 1>(8);
    let tex = Seamless::multiband(&t1, &rotated, [0.0], [333]).unwrap();
    let plain = Seamless::multiband(&t1, &bands, [0.0], [333]).unwrap();
    assert_eq!(fill(&t1, &tex), fill(&t1, &plain));
    let tex = Seamless::multiband(&t4, &rotated, [0.0; 4], [5, 6, 7, 3]).unwrap();
    let plain = Seamless::multiband(&t4, &bands, [0.0; 4], [5, 6, 7, 3]).unwrap();
    assert_eq!(fill(&t4, &tex), fill(&t4, &plain));
}

/// The mean square of the steps from each column (axis `axis` position) to the next, the one
/// from the last column to the first (the seam) last.
fn column_steps(values: &[f32], dims: [usize; 2], axis: usize) -> Vec<f64> {
    let (n, m) = (dims[axis], dims[1 - axis]);
    (0..n)
        .map(|c| {
            let sum: f64 = (0..m)
                .map(|r| {
                    let idx = |c: usize| {
                        let mut ij = [0usize; 2];
                        ij[axis] = c % n;
                        ij[1 - axis] = r;
                        at(dims, ij)
                    };
                    let d = f64::from(values[idx(c + 1)]) - f64::from(values[idx(c)]);
                    d * d
                })
                .sum();
            sum / m as f64
        })
        .collect()
}

/// How many standard deviations of the interior columns' mean square steps the seam's lies
/// from their mean.
fn seam_deviation(steps: &[f64]) -> f64 {
    let (seam, interior) = steps.split_last().unwrap();
    let n = interior.len() as f64;
    let mean = interior.iter().sum::<f64>() / n;
    let var = interior
        .iter()
        .map(|s| (s - mean) * (s - mean))
        .sum::<f64>()
        / (n - 1.0);
    (seam - mean).abs() / var.sqrt()
}

/// The seam is continuous: the steps across it are drawn like the interior ones.
///
/// In noise coordinates every step, the seam's included, is `period / W` to within one ulp of
/// the period (with the origin at 0 each texel's point is the correctly rounded `i · period /
/// W`, at most half an ulp of the period off, and the seam's far side is exactly `period`). Statistically,
/// the seam column is one more column of the texture, so its mean square step over the rows is
/// a draw from the distribution of the interior columns': by Chebyshev's inequality it lies
/// more than `k` of their standard deviations from their mean with probability at most
/// `1 / k²`; `k = 10` bounds a false failure by 1%. A texture over one and a half periods, whose
/// seam joins points half a period apart, fails the same test (the control).
#[test]
fn the_seam_is_a_step_like_the_others() {
    let t = tile::<16, 2>(9);
    let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125, 0.0625]).unwrap();
    let dims = [300usize, 200];
    let texture = Seamless::multiband(&t, &bands, [0.0; 2], dims).unwrap();
    let period = texture.period();
    for (g, &w) in dims.iter().enumerate() {
        let coordinate = |i: usize| {
            let mut index = [0usize; 2];
            index[g] = i;
            texture.grid().point(index)[g]
        };
        let exact = period / w as f64;
        let ulp = period * f64::EPSILON;
        for i in 0..w {
            let next = if i + 1 == w {
                period
            } else {
                coordinate(i + 1)
            };
            let step = next - coordinate(i);
            assert!(
                (step - exact).abs() <= ulp,
                "axis {g} step {i}: {step} vs {exact}"
            );
        }
    }
    let values = fill(&t, &texture);
    for axis in 0..2 {
        let k = seam_deviation(&column_steps(&values, dims, axis));
        assert!(k <= 10.0, "axis {axis}: the seam lies {k} deviations out");
    }
    // The control: 1.5 periods across the same texels.
    let s = 1.5 * period;
    let grid = Grid::plane([0.0f64; 2], [[s / 300.0, 0.0], [0.0, s / 200.0]], 300, 200);
    let mut wrong = vec![0.0f32; 300 * 200];
    t.fill(
        &grid,
        &Eval::multiband(&bands, texture.log2_width()),
        &mut wrong,
    )
    .unwrap();
    for axis in 0..2 {
        let k = seam_deviation(&column_steps(&wrong, dims, axis));
        assert!(
            k > 10.0,
            "axis {axis}: the control's seam lies only {k} deviations out"
        );
    }
}

/// The texels are culled by their footprint: `multiband` at `log2(period / min(dims))`, with the
/// bands' window or a `FootprintBands`' own, and that culls bands a finer texture keeps.
#[test]
fn culling_matches_multiband_at_the_texel_width() {
    let t = tile::<16, 2>(10);
    let bands = Bands::new(-3, [1.0; 8]).unwrap();
    let wide = FootprintBands::with_window(bands, FadeWindow::WIDE);
    for dims in [[300usize, 200], [50, 70], [1, 1], [4096, 3]] {
        let texture = Seamless::multiband(&t, &bands, [0.0; 2], dims).unwrap();
        let width = libm::log2(64.0f64 / dims[0].min(dims[1]) as f64) as f32;
        assert_eq!(texture.log2_width(), width);
        let windowed = Seamless::multiband(&t, &wide, [0.0; 2], dims).unwrap();
        let (a, b) = (fill(&t, &texture), fill(&t, &windowed));
        let step = (dims[0] * dims[1] / 500).max(1);
        for k in (0..a.len()).step_by(step) {
            let p = texture.grid().point([k % dims[0], k / dims[0]]);
            assert_eq!(a[k].to_bits(), t.multiband(p, &bands, width).to_bits());
            assert_eq!(b[k].to_bits(), t.multiband(p, &wide, width).to_bits());
        }
    }
    // 300 x 200 texels over 64 units: log2_width = log2(0.32); the paper's window shows bands
    // b < 3 - log2(0.32) = 4.64, of the 8.
    let texture = Seamless::multiband(&t, &bands, [0.0; 2], [300, 200]).unwrap();
    assert!(bands.fade(4, texture.log2_width()) > 0.0);
    assert_eq!(bands.fade(5, texture.log2_width()), 0.0);
    let unculled = fill(&t, &texture)
        .iter()
        .zip(0..)
        .filter(|&(&v, k)| {
            let p = texture.grid().point([k % 300, k / 300]);
            v != t.multiband(p, &bands, f32::NEG_INFINITY)
        })
        .count();
    assert!(unculled > 300 * 200 * 9 / 10, "{unculled}");
}

#[test]
fn what_cannot_be_seamless_is_an_error() {
    let t2 = tile::<16, 2>(11);
    let t3 = tile::<16, 3>(12);
    let bands = Bands::new(-3, [1.0, 0.5]).unwrap();
    let rotated = bands.with_decorrelation(Decorrelation::Rotations);
    assert_eq!(
        Seamless::multiband(&t2, &rotated, [0.0; 2], [64, 64]),
        Err(Error::SeamlessDecorrelation)
    );
    assert_eq!(
        Seamless::multiband(&t3, &rotated, [0.0; 3], [8, 8, 8]),
        Err(Error::SeamlessDecorrelation)
    );
    let aperiodic = bands.with_decorrelation(Decorrelation::Aperiodic);
    assert_eq!(
        Seamless::multiband(&t2, &aperiodic, [0.0; 2], [64, 64]),
        Err(Error::SeamlessDecorrelation)
    );
    assert_eq!(
        Seamless::multiband(&tile::<16, 1>(13), &aperiodic, [0.0], [64]),
        Err(Error::SeamlessDecorrelation)
    );
    assert_eq!(
        Seamless::plain(&t2, [0.0; 2], [64, 0]),
        Err(Error::SeamlessShape { axis: 1, size: 0 })
    );
    assert_eq!(
        Seamless::plain(&t2, [0.0; 2], [64, 64, 64]),
        Err(Error::SeamlessShape { axis: 3, size: 0 })
    );
    assert_eq!(
        Seamless::plain(&t2, [0.0; 2], [usize::MAX]),
        Err(Error::SeamlessShape {
            axis: 0,
            size: usize::MAX
        })
    );
    assert_eq!(
        Seamless::plain(&t2, [0.0, f64::NAN], [4]),
        Err(Error::NonFiniteOrigin { axis: 1 })
    );
    // The finest and coarsest periods the band limits allow.
    let fine = Bands::new(999, [1.0]).unwrap();
    let coarse = Bands::new(-1001, [1.0]).unwrap();
    assert!(Seamless::multiband(&t2, &fine, [0.0; 2], [300, 300]).is_ok());
    assert!(Seamless::multiband(&t2, &coarse, [0.0; 2], [300, 300]).is_ok());
    // Periods the texels cannot divide in normal f64.
    assert!(matches!(
        Seamless::multiband(&t2, &fine, [0.0; 2], [1 << 40, 1]),
        Err(Error::SeamlessShape { axis: 0, .. })
    ));
    // An empty band set's `first_band` is unchecked; one past every period is an error.
    let empty = Bands::<0>::new(i32::MAX, []).unwrap();
    assert!(matches!(
        Seamless::multiband(&t2, &empty, [0.0; 2], [4, 4]),
        Err(Error::BandOutOfRange { .. })
    ));
    // Origins far away are reduced modulo the period: the same noise, coordinates below two
    // periods.
    let far = Seamless::plain(&t2, [1e300, -3e9], [10, 10]).unwrap();
    let p = far.grid().point([9, 9]);
    assert!(p.iter().all(|&x| (0.0..32.0).contains(&x)), "{p:?}");
}
