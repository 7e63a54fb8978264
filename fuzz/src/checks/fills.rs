//! Batched fills: every fill against the per-point calls it batches.

use super::evaluate::{fixed, fuzzed_bands};
use super::footprint::coordinate;
use super::*;

/// One fill against the per-point calls: a wrong buffer length is `Err(FillLength)` and leaves
/// the buffer as it was; otherwise the fill writes every point, each value equal to `single`
/// at that point.
fn check_one_fill<const D: usize, const G: usize>(
    grid: &Grid<D, G>,
    len: usize,
    fill: impl Fn(&mut [f32]) -> Result<(), Error>,
    single: impl Fn([f64; D]) -> f32,
) {
    let expected = grid.len().expect("small grid");
    let sentinel = -1234.5f32;
    let mut out = vec![sentinel; len];
    match fill(&mut out) {
        Err(Error::FillLength {
            expected: e,
            actual,
        }) => {
            assert_eq!((e, actual), (expected, len), "FillLength fields");
            assert_ne!(len, expected, "Err for the right length");
            assert!(
                out.iter().all(|&v| v.to_bits() == sentinel.to_bits()),
                "buffer changed on Err"
            );
        }
        Err(other) => panic!("unexpected error {other:?}"),
        Ok(()) => {
            assert_eq!(len, expected, "Ok for a wrong length");
            let dims = grid.dims();
            for (i, &v) in out.iter().enumerate() {
                let mut rest = i;
                let index: [usize; G] = core::array::from_fn(|a| {
                    let k = rest % dims[a].max(1);
                    rest /= dims[a].max(1);
                    k
                });
                let want = single(grid.point(index));
                assert!(
                    same_value(v, want),
                    "point {index:?}: fill {v} vs per point {want}"
                );
            }
        }
    }
}

/// Three fuzzed bands (weights, then `first_band` as a signed byte over `divisor`; a default
/// set where `Bands::new` rightly refuses them), rotated when the tag's top bit is set.
pub(super) fn three_bands(input: &mut Bytes<'_>, tag: u8, divisor: i32) -> Bands<3> {
    let weights = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    let first_band = i32::from(input.u8() as i8) / divisor;
    let bands = fuzzed_bands(first_band, weights)
        .unwrap_or_else(|| Bands::new(-2, [1.0, 0.5, 0.25]).expect("bands"));
    if tag & 0x80 != 0 {
        bands.with_decorrelation(Decorrelation::Rotations)
    } else {
        bands
    }
}

/// The raw geometry of a fills case: grid sizes up to 12 x 6 x 3, and origins and steps that
/// are usually small multiples of 1/8 and sometimes anything, non-finite included.
struct RawGeometry {
    dims: [usize; 3],
    origin: [f64; 3],
    steps: [[f64; 3]; 3],
}

impl RawGeometry {
    fn read(input: &mut Bytes<'_>) -> Self {
        let dims = [
            usize::from(input.u8() % 13),
            usize::from(input.u8() % 7),
            usize::from(input.u8() % 4),
        ];
        let origin: [f64; 3] = core::array::from_fn(|_| coordinate(input));
        let steps: [[f64; 3]; 3] =
            core::array::from_fn(|_| core::array::from_fn(|_| coordinate(input)));
        RawGeometry {
            dims,
            origin,
            steps,
        }
    }
}

/// Fuzz the batched fills (`Grid` rows, planes and volumes; plain, multiband, projected) with
/// arbitrary origins, steps, shapes, band parameters and output lengths against fixed tiles.
/// The first byte picks the case (its value mod 5), rotated raw bands (bit 7) and, with bit 6,
/// bands, grids and per-point footprints from the crate's `Arbitrary` impls: valid values of
/// any shape (finite origins and steps of any size, up to `MAX_ARBITRARY_POINTS` points),
/// where the raw decoding keeps to small grids and aims at the edges, non-finite included.
pub fn check_fills(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    let structured = tag & 0x40 != 0;
    let f = fixed();
    let bands = if structured {
        input.structured()
    } else {
        three_bands(&mut input, tag, 8)
    };
    let s = input.f32_edgy();
    let raw = (!structured).then(|| RawGeometry::read(&mut input));
    let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
    let delta = input.u8();
    let len_for = |grid_len: Option<usize>| {
        let n = grid_len.expect("small grid");
        match delta % 8 {
            0 => n + 1,
            1 => n.saturating_sub(1),
            _ => n,
        }
    };
    match tag % 5 {
        0 => {
            let grid = match &raw {
                Some(g) => Grid::row([g.origin[0]], [g.steps[0][0]], g.dims[0]),
                None => input.structured(),
            };
            let t = &f.d1;
            check_one_fill(
                &grid,
                len_for(grid.len()),
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len_for(grid.len()),
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        1 => {
            let grid = match &raw {
                Some(g) => {
                    let (origin, steps) = (g.origin, g.steps);
                    let o2 = [origin[0], origin[1]];
                    let st = [[steps[0][0], steps[0][1]], [steps[1][0], steps[1][1]]];
                    Grid::plane(o2, st, g.dims[0], g.dims[1])
                }
                None => input.structured(),
            };
            let t = &f.d2;
            check_one_fill(
                &grid,
                len_for(grid.len()),
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len_for(grid.len()),
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        4 => {
            // 4D: no fast path, so every fill takes the per-point fallback.
            let grid = match &raw {
                Some(g) => {
                    let (origin, steps) = (g.origin, g.steps);
                    let w = coordinate(&mut input);
                    let dw: [f64; 3] = core::array::from_fn(|_| coordinate(&mut input));
                    let o4 = [origin[0], origin[1], origin[2], w];
                    let st: [[f64; 4]; 3] =
                        core::array::from_fn(|g| [steps[g][0], steps[g][1], steps[g][2], dw[g]]);
                    Grid::volume(o4, st, g.dims)
                }
                None => input.structured(),
            };
            let len = len_for(grid.len());
            let t = &f.d4;
            check_one_fill(
                &grid,
                len,
                |o| t.fill(&grid, &wavelet_noise::Eval::plain(), o),
                |p| t.sample(p),
            );
            check_one_fill(
                &grid,
                len,
                |o| t.fill(&grid, &wavelet_noise::Eval::multiband(&bands, s), o),
                |p| t.multiband(p, &bands, s),
            );
        }
        _ => {
            let grid = match &raw {
                Some(g) => Grid::volume(g.origin, g.steps, g.dims),
                None => input.structured(),
            };
            let len = len_for(grid.len());
            if tag % 5 == 2 {
                check_volume_fills(&f.d3, &grid, len, normal, &bands, s);
                check_point_fills(&f.d3, &grid, &mut input, structured, &bands, s);
            } else {
                check_volume_fills(&f.d3_small, &grid, len, normal, &bands, s);
                check_point_fills(&f.d3_small, &grid, &mut input, structured, &bands, s);
            }
        }
    }
}

/// The four fills of a 3D tile over a volume grid.
fn check_volume_fills<const N: usize, const K: usize>(
    t: &Tile<Vec<f32>, N, 3>,
    grid: &Grid<3, 3>,
    len: usize,
    normal: [f32; 3],
    bands: &Bands<K>,
    s: f32,
) {
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::plain(), o),
        |p| t.sample(p),
    );
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::multiband(bands, s), o),
        |p| t.multiband(p, bands, s),
    );
    check_one_fill(
        grid,
        len,
        |o| t.fill(grid, &wavelet_noise::Eval::projected(normal), o),
        |p| t.sample_projected(p, normal),
    );
    check_one_fill(
        grid,
        len,
        |o| {
            t.fill(
                grid,
                &wavelet_noise::Eval::multiband_projected(normal, bands, s),
                o,
            )
        },
        |p| t.multiband_projected(p, normal, bands, s),
    );
}

/// The grid's points as a slice of arbitrary points, each with a fuzzed normal and footprint
/// (with `structured`, a finite footprint from the crate's `Arbitrary` impl):
/// every mode with per-point values equals the per-point call bit for bit, and per-point
/// values of the wrong count are `PerPointLength` with the buffer untouched.
fn check_point_fills<const N: usize, const K: usize>(
    t: &Tile<Vec<f32>, N, 3>,
    grid: &Grid<3, 3>,
    input: &mut Bytes<'_>,
    structured: bool,
    bands: &Bands<K>,
    s: f32,
) {
    use wavelet_noise::{Eval, Footprint, FootprintBands};
    let dims = grid.dims();
    let points: Vec<[f64; 3]> = (0..grid.len().expect("small grid"))
        .map(|i| grid.point([i % dims[0], i / dims[0] % dims[1], i / (dims[0] * dims[1])]))
        .collect();
    let normals: Vec<[f32; 3]> = points
        .iter()
        .map(|_| [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()])
        .collect();
    let footprints: Vec<Footprint<3>> = points
        .iter()
        .map(|_| {
            if structured {
                return input.structured();
            }
            match input.u8() % 2 {
                0 => Footprint::Width(input.f32_edgy()),
                _ => Footprint::Differentials {
                    dx: [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
                    dy: [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
                },
            }
        })
        .collect();
    let fb = FootprintBands::new(*bands);
    let n = points.len();
    let run = |eval: &Eval<'_, 3, K>, want: &dyn Fn(usize) -> f32, what: &str| {
        let mut out = vec![0.0f32; n];
        t.fill(&points[..], eval, &mut out)
            .expect("checked lengths");
        for (i, &v) in out.iter().enumerate() {
            assert!(
                same_value(v, want(i)),
                "{what} at point {i}: {v} vs {}",
                want(i)
            );
        }
    };
    run(
        &Eval::multiband(bands, s),
        &|i| t.multiband(points[i], bands, s),
        "multiband",
    );
    run(
        &Eval::multiband_projected(&normals[..], bands, s),
        &|i| t.multiband_projected(points[i], normals[i], bands, s),
        "multiband projected, per-point normals",
    );
    run(
        &Eval::footprint(&footprints[..], &fb),
        &|i| t.multiband_footprint(points[i], &footprints[i], &fb),
        "footprint, per-point footprints",
    );
    // One footprint for every point (the batch finds its probes once), anisotropic probes on.
    if let Some(&f) = footprints.first() {
        let fb = fb.with_max_anisotropy(16);
        run(
            &Eval::footprint(f, &fb),
            &|i| t.multiband_footprint(points[i], &f, &fb),
            "footprint, one for every point",
        );
    }
    // The gradient fills over points (the gradient lanes on vector-unit targets), every float
    // against the per-point call's `[value, gradient…]`.
    let run_gradient = |fill: &dyn Fn(&mut [f32]) -> Result<(), wavelet_noise::Error>,
                        want: &dyn Fn(usize) -> (f32, [f32; 3]),
                        what: &str| {
        let mut out = vec![0.0f32; n * 4];
        fill(&mut out).expect("checked lengths");
        for (i, o) in out.chunks_exact(4).enumerate() {
            let (v, g) = want(i);
            for (got, want) in o.iter().zip([v, g[0], g[1], g[2]]) {
                assert!(
                    same_value(*got, want),
                    "{what} at point {i}: {got} vs {want}"
                );
            }
        }
    };
    run_gradient(
        &|o| t.fill(&points[..], &Eval::plain_with_gradient(), o),
        &|i| t.sample_with_gradient(points[i]),
        "plain gradient",
    );
    run_gradient(
        &|o| t.fill(&points[..], &Eval::multiband_with_gradient(bands, s), o),
        &|i| t.multiband_with_gradient(points[i], bands, s),
        "multiband gradient",
    );
    if let Some(&f) = footprints.first() {
        let fb = fb.with_max_anisotropy(16);
        run_gradient(
            &|o| t.fill(&points[..], &Eval::footprint_with_gradient(f, &fb), o),
            &|i| t.multiband_footprint_with_gradient(points[i], &f, &fb),
            "footprint gradient, one for every point",
        );
    }
    run(
        &Eval::footprint_on_surface(&footprints[..], &normals[..], &fb),
        &|i| {
            let s = footprints[i].in_plane(normals[i]).log2_width();
            t.multiband_projected(points[i], normals[i], &fb, s)
        },
        "footprint on a surface, per-point footprints and normals",
    );
    let mut plain = vec![0.0f32; n];
    t.fill(&points[..], &Eval::plain(), &mut plain)
        .expect("checked lengths");
    let mut projected = vec![0.0f32; n];
    t.fill(&points[..], &Eval::projected(&normals[..]), &mut projected)
        .expect("checked lengths");
    for i in 0..n {
        assert!(
            same_value(plain[i], t.sample(points[i])),
            "plain at point {i}"
        );
        let want = t.sample_projected(points[i], normals[i]);
        assert!(same_value(projected[i], want), "projected at point {i}");
    }
    if n > 0 {
        let sentinel = -1234.5f32;
        let mut out = vec![sentinel; n];
        let short = Eval::projected(&normals[..n - 1]);
        assert_eq!(
            t.fill(&points[..], &short, &mut out),
            Err(Error::PerPointLength {
                expected: n,
                actual: n - 1
            })
        );
        assert!(
            out.iter().all(|v| v.to_bits() == sentinel.to_bits()),
            "written on Err"
        );
    }
}
