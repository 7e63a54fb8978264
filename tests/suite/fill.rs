//! Batched fills: every value has the bits of the per-point call at `grid.point(index)`, for
//! rows, planes and volumes of every orientation, tile sizes and dimensions; wrong buffer
//! sizes are errors.

use crate::common;

use common::Points;
use wavelet_noise::{Bands, Error, Grid, Tile};

fn random_tile<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    let mut p = Points(seed | 1);
    let len = N.pow(D as u32);
    Tile::from_coefficients((0..len).map(|_| (p.unit() * 2.0 - 1.0) as f32).collect()).unwrap()
}

/// Steps of every kind the fast paths distinguish: along axis 0 only, along other axes, mixed,
/// negative, zero, long (several cells), tiny, non-finite.
fn steps<const D: usize>(points: &mut Points) -> [[f64; D]; 3] {
    let mut s = [[0.0f64; D]; 3];
    let kind = (points.unit() * 7.0) as u32;
    for (g, step) in s.iter_mut().enumerate() {
        for (a, v) in step.iter_mut().enumerate() {
            let u = points.unit() * 2.0 - 1.0;
            *v = match kind {
                // Axis-aligned: step g along axis g.
                0..=2 => {
                    if a == g {
                        [0.5, 0.37, -0.25, 3.75][(points.unit() * 4.0) as usize]
                    } else {
                        0.0
                    }
                }
                // Step 0 along axis 0, the others anywhere (incl. along axis 0).
                3 => {
                    if g == 0 {
                        if a == 0 {
                            0.3 + u
                        } else {
                            0.0
                        }
                    } else {
                        u * 2.0
                    }
                }
                4 => u * 0.7,
                5 => {
                    if a == g {
                        u * 1e-7
                    } else {
                        -0.0
                    }
                }
                _ => {
                    if a == g && g == 1 {
                        f64::INFINITY
                    } else if a == g {
                        0.5
                    } else {
                        0.0
                    }
                }
            };
        }
    }
    s
}

fn origin<const D: usize>(points: &mut Points, n: usize) -> [f64; D] {
    core::array::from_fn(|_| match (points.unit() * 5.0) as u32 {
        0 => -0.0,
        1 => (points.unit() - 0.5) * 1e9,
        _ => (points.unit() - 0.3) * 3.0 * n as f64,
    })
}

fn bands() -> Bands<5> {
    Bands::new(-4, [1.0, 0.6, 0.4, 0.3, 0.2]).unwrap()
}

fn check_plain<const N: usize, const D: usize>(cases: usize) {
    let tile = random_tile::<N, D>(N as u64 + 10 * D as u64);
    let mut points = Points(0xf111 + N as u64 * 3 + D as u64);
    let bands = bands();
    for case in 0..cases {
        let o = origin::<D>(&mut points, N);
        let s = steps::<D>(&mut points);
        let width = [1, 3, 64, 70, 150][case % 5];
        let fade = [f32::NEG_INFINITY, -2.5, 1.0][case % 3];

        let row = Grid::row(o, s[0], width);
        let mut out = vec![f32::NAN; width];
        tile.fill(&row, &wavelet_noise::Eval::plain(), &mut out)
            .unwrap();
        for (i, &v) in out.iter().enumerate() {
            let want = tile.sample(row.point([i]));
            assert_eq!(
                v.to_bits(),
                want.to_bits(),
                "row N={N} D={D} {o:?} {s:?} i={i}"
            );
        }
        tile.fill(
            &row,
            &wavelet_noise::Eval::multiband(&bands, fade),
            &mut out,
        )
        .unwrap();
        for (i, &v) in out.iter().enumerate() {
            let want = tile.multiband(row.point([i]), &bands, fade);
            assert_eq!(
                v.to_bits(),
                want.to_bits(),
                "multiband row {o:?} {s:?} i={i}"
            );
        }

        let (w, h) = (width.min(70), 1 + case % 19);
        let plane = Grid::plane(o, [s[0], s[1]], w, h);
        let mut out = vec![f32::NAN; w * h];
        tile.fill(&plane, &wavelet_noise::Eval::plain(), &mut out)
            .unwrap();
        for j in 0..h {
            for i in 0..w {
                let want = tile.sample(plane.point([i, j]));
                assert_eq!(
                    out[i + w * j].to_bits(),
                    want.to_bits(),
                    "plane {o:?} {s:?}"
                );
            }
        }
        tile.fill(
            &plane,
            &wavelet_noise::Eval::multiband(&bands, fade),
            &mut out,
        )
        .unwrap();
        for j in 0..h {
            for i in 0..w {
                let want = tile.multiband(plane.point([i, j]), &bands, fade);
                assert_eq!(
                    out[i + w * j].to_bits(),
                    want.to_bits(),
                    "mb plane {o:?} {s:?}"
                );
            }
        }

        let dims = [w.min(67), 1 + case % 6, 1 + case % 4];
        volume_matches(&tile, &Grid::volume(o, s, dims), &bands, fade);
    }
}

/// Plain and multiband fills of `volume` have the bits of the per-point calls.
fn volume_matches<const N: usize, const D: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    volume: &Grid<D, 3>,
    bands: &Bands<5>,
    fade: f32,
) {
    let dims = volume.dims();
    let mut out = vec![f32::NAN; dims.iter().product()];
    tile.fill(volume, &wavelet_noise::Eval::plain(), &mut out)
        .unwrap();
    tile_matches(&out, dims, |idx| tile.sample(volume.point(idx)));
    tile.fill(
        volume,
        &wavelet_noise::Eval::multiband(bands, fade),
        &mut out,
    )
    .unwrap();
    tile_matches(&out, dims, |idx| {
        tile.multiband(volume.point(idx), bands, fade)
    });
}

fn tile_matches(out: &[f32], dims: [usize; 3], want: impl Fn([usize; 3]) -> f32) {
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let got = out[i + dims[0] * (j + dims[1] * k)];
                assert_eq!(
                    got.to_bits(),
                    want([i, j, k]).to_bits(),
                    "at {:?}",
                    [i, j, k]
                );
            }
        }
    }
}

#[test]
fn plain_and_multiband_fills_have_the_bits_of_per_point_calls() {
    check_plain::<6, 1>(20);
    check_plain::<6, 1>(20);
    check_plain::<64, 1>(20);
    check_plain::<2, 2>(20);
    check_plain::<6, 2>(20);
    check_plain::<32, 2>(40);
    check_plain::<2, 3>(20);
    check_plain::<4, 3>(20);
    check_plain::<6, 3>(20);
    check_plain::<16, 3>(60);
    check_plain::<4, 4>(10);
}

/// Volumes with more rows per plane and more planes than the row cache maps apart (its blocks
/// are 8 × 4 output rows), on tiles whose size is 2 modulo 4 or 8 (where one lookup's rows can
/// share a slot) and others.
fn check_volume<const N: usize>(cases: usize) {
    let tile = random_tile::<N, 3>(N as u64 + 77);
    let mut points = Points(0xb10c + N as u64);
    let bands = bands();
    for case in 0..cases {
        let o = origin::<3>(&mut points, N);
        let s = steps::<3>(&mut points);
        let dims = [[5, 9, 20], [3, 17, 11], [1, 24, 9]][case % 3];
        volume_matches(&tile, &Grid::volume(o, s, dims), &bands, -1.0);
    }
}

#[test]
fn volume_fills_in_blocks_of_rows_have_the_bits_of_per_point_calls() {
    check_volume::<2>(12);
    check_volume::<18>(24);
    check_volume::<10>(24);
    check_volume::<16>(24);
    check_volume::<32>(12);
}

#[test]
fn projected_fills_have_the_bits_of_per_point_calls() {
    let tile = random_tile::<16, 3>(99);
    let mut points = Points(0x9009);
    let bands = bands();
    for case in 0..30 {
        let o = origin::<3>(&mut points, 16);
        let s = steps::<3>(&mut points);
        let normal = match case % 4 {
            0 => [0.0, 0.0, 1.0],
            1 => [0.0, 0.0, 0.0],
            _ => [0, 1, 2].map(|_| (points.unit() * 2.0 - 1.0) as f32),
        };
        let dims = [1 + case % 9, 1 + case % 5, 1 + case % 3];
        let fade = [f32::NEG_INFINITY, -1.5][case % 2];
        let volume = Grid::volume(o, s, dims);
        let mut out = vec![f32::NAN; dims.iter().product()];
        tile.fill(&volume, &wavelet_noise::Eval::projected(normal), &mut out)
            .unwrap();
        tile_matches(&out, dims, |idx| {
            tile.sample_projected(volume.point(idx), normal)
        });
        tile.fill(
            &volume,
            &wavelet_noise::Eval::multiband_projected(normal, &bands, fade),
            &mut out,
        )
        .unwrap();
        tile_matches(&out, dims, |idx| {
            tile.multiband_projected(volume.point(idx), normal, &bands, fade)
        });
        let row = Grid::row(o, s[0], 40);
        let mut out = vec![f32::NAN; 40];
        tile.fill(&row, &wavelet_noise::Eval::projected(normal), &mut out)
            .unwrap();
        for (i, &v) in out.iter().enumerate() {
            let want = tile.sample_projected(row.point([i]), normal);
            assert_eq!(v.to_bits(), want.to_bits());
        }
    }
}

#[test]
fn a_volume_fill_is_a_stack_of_row_fills() {
    // The same points reached three ways: a volume, its planes and its rows.
    let tile = random_tile::<32, 3>(5);
    let (o, s) = (
        [0.3f64, -4.1, 7.7],
        [[0.25, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.75]],
    );
    let dims = [100, 7, 5];
    let mut volume = vec![0.0f32; 3500];
    tile.fill(
        &Grid::volume(o, s, dims),
        &wavelet_noise::Eval::plain(),
        &mut volume,
    )
    .unwrap();
    for k in 0..5 {
        let mut plane = vec![0.0f32; 700];
        let po = Grid::volume(o, s, dims).point([0, 0, k]);
        tile.fill(
            &Grid::plane(po, [s[0], s[1]], 100, 7),
            &wavelet_noise::Eval::plain(),
            &mut plane,
        )
        .unwrap();
        for j in 0..7 {
            let ro = Grid::volume(o, s, dims).point([0, j, k]);
            let mut row = vec![0.0f32; 100];
            tile.fill(
                &Grid::row(ro, s[0], 100),
                &wavelet_noise::Eval::plain(),
                &mut row,
            )
            .unwrap();
            // The origins are exact here (multiples of powers of two), so the points agree.
            assert_eq!(&row[..], &volume[100 * (j + 7 * k)..100 * (j + 7 * k + 1)]);
            assert_eq!(&row[..], &plane[100 * j..100 * (j + 1)]);
        }
    }
}

#[test]
fn wrong_buffer_sizes_are_errors_and_leave_the_buffer_alone() {
    let tile = random_tile::<8, 3>(1);
    let grid = Grid::plane([0.0f32; 3], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], 5, 4);
    let mut short = vec![7.0f32; 19];
    let err = tile
        .fill(&grid, &wavelet_noise::Eval::plain(), &mut short)
        .unwrap_err();
    assert_eq!(
        err,
        Error::FillLength {
            expected: 20,
            actual: 19
        }
    );
    let msg = err.to_string();
    assert!(msg.contains("20") && msg.contains("19"), "{msg}");
    assert!(short.iter().all(|&v| v == 7.0));
    let mut long = vec![7.0f32; 21];
    assert!(tile
        .fill(
            &grid,
            &wavelet_noise::Eval::projected([0.0, 0.0, 1.0]),
            &mut long
        )
        .is_err());
    assert!(tile
        .fill(
            &grid,
            &wavelet_noise::Eval::multiband(&bands(), 0.0),
            &mut long
        )
        .is_err());
    assert!(tile
        .fill(
            &grid,
            &wavelet_noise::Eval::multiband_projected([1.0, 0.0, 0.0], &bands(), 0.0),
            &mut long
        )
        .is_err());
    assert!(long.iter().all(|&v| v == 7.0));

    let huge = Grid::volume([0.0f32; 3], [[1.0, 0.0, 0.0]; 3], [usize::MAX, 2, 1]);
    assert_eq!(huge.len(), None);
    assert_eq!(
        tile.fill(&huge, &wavelet_noise::Eval::plain(), &mut long),
        Err(Error::Overflow)
    );

    let empty = Grid::volume([0.0f32; 3], [[1.0, 0.0, 0.0]; 3], [4, 0, 3]);
    assert!(empty.is_empty());
    assert_eq!(
        tile.fill(&empty, &wavelet_noise::Eval::plain(), &mut []),
        Ok(())
    );
}

#[test]
fn non_finite_points_give_zero_in_fills_too() {
    let tile = random_tile::<8, 2>(2);
    let grid = Grid::row([0.5f64, f64::NAN], [0.5, 0.0], 10);
    let mut out = vec![1.0f32; 10];
    tile.fill(&grid, &wavelet_noise::Eval::plain(), &mut out)
        .unwrap();
    assert!(out.iter().all(|&v| v.to_bits() == 0.0f32.to_bits()));
    let grid = Grid::row([f64::MAX, 0.0], [f64::MAX, 0.0], 3);
    tile.fill(&grid, &wavelet_noise::Eval::plain(), &mut out[..3])
        .unwrap();
    assert_eq!(out[0], tile.sample([f64::MAX, 0.0]));
    assert_eq!(out[1].to_bits(), 0.0f32.to_bits()); // MAX + MAX = inf
}

#[test]
fn rotated_and_aperiodic_bands_fill_like_per_point_calls() {
    use wavelet_noise::Decorrelation;
    for decorrelation in [Decorrelation::Rotations, Decorrelation::Aperiodic] {
        let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 8).unwrap();
        let bands = Bands::new(-3, [1.0, 0.5, 0.25])
            .unwrap()
            .with_decorrelation(decorrelation);
        let grid = Grid::plane(
            [0.25f32, -3.0, 2.5],
            [[0.375, 0.0, 0.0], [0.0, 0.5, 0.125]],
            9,
            7,
        );
        let mut out = [0.0f32; 63];
        tile.fill(
            &grid,
            &wavelet_noise::Eval::multiband(&bands, -1.25),
            &mut out,
        )
        .unwrap();
        let mut projected = [0.0f32; 63];
        tile.fill(
            &grid,
            &wavelet_noise::Eval::multiband_projected([0.2, 0.3, 0.9], &bands, -1.25),
            &mut projected,
        )
        .unwrap();
        for j in 0..7 {
            for i in 0..9 {
                let p = grid.point([i, j]);
                assert_eq!(
                    out[j * 9 + i].to_bits(),
                    tile.multiband(p, &bands, -1.25).to_bits()
                );
                let q = tile.multiband_projected(p, [0.2, 0.3, 0.9], &bands, -1.25);
                assert_eq!(projected[j * 9 + i].to_bits(), q.to_bits());
            }
        }
    }
}

/// A grid with a zero dimension has no points however large the others are: their product
/// may overflow `usize`, and the fills must neither compute it nor panic (debug builds check
/// overflow) but return `Ok` and write nothing.
#[test]
fn empty_grids_whose_other_dimensions_overflow_are_empty() {
    use wavelet_noise::{Eval, Footprint, FootprintBands};
    let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 3).unwrap();
    let bands = Bands::new(-1, [1.0f32, 0.5, 0.25]).unwrap();
    let fb = FootprintBands::new(bands);
    let fp = Footprint::Width(0.01);
    let n = [0.0f32, 0.0, 1.0];
    let evals: [Eval<'_, 3, 3>; 6] = [
        Eval::Plain,
        Eval::multiband(&bands, -4.0),
        Eval::Projected { normal: n.into() },
        Eval::multiband_projected(n, &bands, -4.0),
        Eval::footprint(fp, &fb),
        Eval::footprint_on_surface(fp, n, &fb),
    ];
    for dims in [
        [0, usize::MAX, 2],
        [0, 2, usize::MAX],
        [0, usize::MAX, usize::MAX],
    ] {
        let g = Grid::volume([0.0f64; 3], [[0.5, 0.0, 0.0]; 3], dims);
        assert_eq!(g.len(), Some(0));
        for eval in &evals {
            assert_eq!(tile.fill(&g, eval, &mut []), Ok(()), "{dims:?}");
            assert!(tile.fill(&g, eval, &mut [0.0]).is_err(), "{dims:?}");
        }
    }
}

/// Found by the raw fuzz target (corpus file `grid-huge-width-no-rows`): a grid with a huge
/// first dimension and no rows has no points, but the row kernels walked its width in chunks
/// before finding no row to write, which for `usize::MAX` never ends. Each fill must return
/// at once (here: within 20 s, where the old walk took longer than the age of the universe).
#[test]
fn empty_grids_with_a_huge_first_dimension_return_at_once() {
    use std::sync::mpsc;
    use std::time::Duration;
    use wavelet_noise::Eval;
    let (done, finished) = mpsc::channel();
    std::thread::spawn(move || {
        let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 3).unwrap();
        let bands = Bands::new(-1, [1.0f32, 0.5, 0.25]).unwrap();
        for dims in [
            [usize::MAX, 0, 0],
            [usize::MAX, 0, 7],
            [usize::MAX - 1, 3, 0],
        ] {
            let g = Grid::volume([0.0f64; 3], [[0.5, 0.0, 0.0]; 3], dims);
            assert_eq!(g.len(), Some(0));
            let evals: [Eval<'_, 3, 3>; 3] = [
                Eval::Plain,
                Eval::multiband(&bands, -4.0),
                Eval::Projected {
                    normal: [0.0f32, 0.0, 1.0].into(),
                },
            ];
            for eval in &evals {
                assert_eq!(tile.fill(&g, eval, &mut []), Ok(()), "{dims:?}");
            }
        }
        let plane = Grid::plane([0.0f32; 3], [[0.5, 0.0, 0.0]; 2], usize::MAX, 0);
        assert_eq!(tile.fill(&plane, &Eval::plain(), &mut []), Ok(()));
        done.send(()).unwrap();
    });
    assert!(
        finished.recv_timeout(Duration::from_secs(20)).is_ok(),
        "a fill of an empty grid did not return (or panicked)"
    );
}
