//! The `rayon` build: parallel generation and fills give the bits of the serial calls.
#![cfg(feature = "rayon")]

use wavelet_noise::{Bands, Grid, Tile};

fn same_tile<const N: usize, const D: usize>(seed: u64) {
    let len = N.pow(D as u32);
    let serial = Tile::<_, N, D>::generate(vec![0.0f32; len], seed).unwrap();
    let parallel = Tile::<_, N, D>::par_generate(
        vec![1.0f32; len],
        seed,
        &wavelet_noise::GenerateOptions::new(),
    )
    .unwrap();
    let bits = |t: &Tile<Vec<f32>, N, D>| {
        t.coefficients()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert!(bits(&serial) == bits(&parallel), "N={N} D={D}");
    assert_eq!(serial.variance().to_bits(), parallel.variance().to_bits());
    assert_eq!(
        serial.projected_variance().to_bits(),
        parallel.projected_variance().to_bits()
    );
    assert!(Tile::<_, N, D>::par_generate(
        vec![0.0f32; len + 1],
        seed,
        &wavelet_noise::GenerateOptions::new()
    )
    .is_err());
}

#[test]
fn par_generate_gives_the_serial_tile() {
    same_tile::<2, 2>(1);
    same_tile::<64, 1>(2);
    same_tile::<6, 2>(3);
    same_tile::<128, 2>(4);
    same_tile::<4, 3>(5);
    same_tile::<10, 3>(6);
    same_tile::<32, 3>(7);
    same_tile::<64, 3>(8);
    same_tile::<6, 4>(9);
}

#[test]
fn par_fills_give_the_serial_values() {
    let tile = Tile::<_, 32, 3>::generate(vec![0.0f32; 32 * 32 * 32], 3).unwrap();
    let bands = Bands::new(-5, [1.0, 0.5, 0.25, 0.125]).unwrap();
    let steps = [[0.37, 0.0, 0.0], [0.0, 0.5, 0.0], [0.1, 0.0, 0.75]];
    let grid = Grid::volume([1.3f64, -2.0, 5.5], steps, [70, 33, 9]);
    let len = 70 * 33 * 9;
    let (mut a, mut b) = (vec![0.0f32; len], vec![1.0f32; len]);
    tile.fill(&grid, &wavelet_noise::Eval::plain(), &mut a)
        .unwrap();
    tile.par_fill(&grid, &wavelet_noise::Eval::plain(), &mut b)
        .unwrap();
    assert_eq!(a, b);
    tile.fill(&grid, &wavelet_noise::Eval::multiband(&bands, -2.0), &mut a)
        .unwrap();
    tile.par_fill(&grid, &wavelet_noise::Eval::multiband(&bands, -2.0), &mut b)
        .unwrap();
    assert_eq!(a, b);
    let plane = Grid::plane(
        [0.5f32, 0.25, 3.0],
        [[0.5, 0.0, 0.1], [0.0, 0.5, 0.0]],
        40,
        30,
    );
    let (mut a, mut b) = (vec![0.0f32; 1200], vec![1.0f32; 1200]);
    tile.fill(
        &plane,
        &wavelet_noise::Eval::projected([0.2, 0.3, 0.9]),
        &mut a,
    )
    .unwrap();
    tile.par_fill(
        &plane,
        &wavelet_noise::Eval::projected([0.2, 0.3, 0.9]),
        &mut b,
    )
    .unwrap();
    assert_eq!(a, b);
    tile.fill(
        &plane,
        &wavelet_noise::Eval::multiband_projected([0.2, 0.3, 0.9], &bands, -2.0),
        &mut a,
    )
    .unwrap();
    tile.par_fill(
        &plane,
        &wavelet_noise::Eval::multiband_projected([0.2, 0.3, 0.9], &bands, -2.0),
        &mut b,
    )
    .unwrap();
    assert_eq!(a, b);
    assert!(tile
        .par_fill(&plane, &wavelet_noise::Eval::plain(), &mut b[..1199])
        .is_err());
}

/// A volume with enough blocks of 4 planes for tasks of whole blocks (on a pool of two threads,
/// and on one of three, whose tasks do not start on a block).
#[test]
fn par_fills_of_volumes_in_blocks_give_the_serial_values() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 4).unwrap();
    let bands = Bands::new(-4, [1.0, 0.5, 0.25]).unwrap();
    let steps = [[0.31, 0.0, 0.0], [0.0, 0.45, 0.0], [0.0, 0.0, 0.55]];
    let grid = Grid::volume([0.3f64, 1.0, -7.5], steps, [12, 10, 80]);
    let len = 12 * 10 * 80;
    for threads in [2, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let same = |eval: &wavelet_noise::Eval<'_, 3, 3>| {
            let (mut a, mut b) = (vec![0.0f32; len], vec![1.0f32; len]);
            tile.fill(&grid, eval, &mut a).unwrap();
            pool.install(|| tile.par_fill(&grid, eval, &mut b)).unwrap();
            assert_eq!(a, b, "{threads} threads");
        };
        same(&wavelet_noise::Eval::Plain);
        same(&wavelet_noise::Eval::multiband(&bands, -1.5));
    }
}

#[test]
fn par_fill_of_a_point_slice_gives_the_serial_values() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 12).unwrap();
    let bands = Bands::new(-3, [1.0, 0.5, 0.25]).unwrap();
    let points: Vec<[f32; 3]> = (0..5000)
        .map(|i| {
            let t = i as f32;
            [t * 0.37, (t * 0.011).sin() * 40.0, -t * 0.05]
        })
        .collect();
    let normals: Vec<[f32; 3]> = points.iter().map(|p| [p[1], 1.0, 0.25]).collect();
    let eval = wavelet_noise::Eval::multiband_projected(&normals[..], &bands, -1.5);
    let (mut a, mut b) = (vec![0.0f32; 5000], vec![1.0f32; 5000]);
    tile.fill(&points[..], &eval, &mut a).unwrap();
    tile.par_fill(&points[..], &eval, &mut b).unwrap();
    assert_eq!(a, b);
    assert!(tile.par_fill(&points[..], &eval, &mut b[..4999]).is_err());
}

/// `par_fill` of a grid with a zero dimension and others whose product overflows `usize`:
/// `Ok`, nothing written, no overflow (tests build with overflow checks).
#[test]
fn par_fill_of_empty_grids_whose_other_dimensions_overflow() {
    let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 3).unwrap();
    let bands = Bands::new(-1, [1.0f32, 0.5, 0.25]).unwrap();
    for dims in [
        [0, usize::MAX, 2],
        [0, 2, usize::MAX],
        [0, usize::MAX, usize::MAX],
    ] {
        let g = Grid::volume([0.0f64; 3], [[0.5, 0.0, 0.0]; 3], dims);
        let plain = wavelet_noise::Eval::plain();
        assert_eq!(tile.par_fill(&g, &plain, &mut []), Ok(()), "{dims:?}");
        let multiband = wavelet_noise::Eval::multiband(&bands, -3.0);
        assert_eq!(tile.par_fill(&g, &multiband, &mut []), Ok(()), "{dims:?}");
        assert!(tile.par_fill(&g, &plain, &mut [0.0]).is_err(), "{dims:?}");
    }
}
