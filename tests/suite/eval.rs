//! The evaluation mode: every `Eval` over a slice of arbitrary points (with per-point normals
//! and footprints) gives the per-point method's bits, bad requests are errors that leave the
//! output alone, and the statistics that follow a band set's window.

use rand_core::Rng;
use rand_pcg::Pcg32;
use wavelet_noise::distribution::retained_std_dev;
use wavelet_noise::{
    Bands, Decorrelation, Error, Eval, FadeWindow, Footprint, FootprintBands, Grid, Tile,
};

fn uniform(rng: &mut Pcg32, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
}

fn points(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = Pcg32::new(seed, 1);
    (0..n)
        .map(|_| core::array::from_fn(|_| uniform(&mut rng, -300.0, 300.0)))
        .collect()
}

fn normals(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = Pcg32::new(seed, 2);
    (0..n)
        .map(|_| core::array::from_fn(|_| uniform(&mut rng, -1.0, 1.0) as f32))
        .collect()
}

fn footprints(n: usize, seed: u64) -> Vec<Footprint<3>> {
    let mut rng = Pcg32::new(seed, 3);
    (0..n)
        .map(|i| {
            let mut v = || uniform(&mut rng, -0.3, 0.3) as f32;
            if i % 3 == 0 {
                Footprint::Width(v())
            } else {
                Footprint::Differentials {
                    dx: [v(), v(), v()],
                    dy: [v(), v(), v()],
                }
            }
        })
        .collect()
}

fn assert_bits(got: &[f32], want: impl Fn(usize) -> f32, what: &str) {
    for (i, &v) in got.iter().enumerate() {
        assert_eq!(v.to_bits(), want(i).to_bits(), "{what}, point {i}");
    }
}

#[test]
fn point_slices_give_the_per_point_bits_in_every_mode() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 77).unwrap();
    let n = 600;
    let (p, nrm, fp) = (points(n, 1), normals(n, 1), footprints(n, 1));
    for decorrelation in [
        Decorrelation::Offsets,
        Decorrelation::Rotations,
        Decorrelation::Aperiodic,
    ] {
        let bands = Bands::new(-4, [1.0, 0.6, 0.36, 0.2, 0.1])
            .unwrap()
            .with_decorrelation(decorrelation);
        let fb = FootprintBands::new(bands);
        let mut out = vec![0.0f32; n];
        let mut run = |eval: &Eval<'_, 3, 5>, want: &dyn Fn(usize) -> f32, what: &str| {
            tile.fill(&p[..], eval, &mut out).unwrap();
            assert_bits(&out, want, what);
        };
        run(
            &Eval::multiband(&bands, -2.5),
            &|i| tile.multiband(p[i], &bands, -2.5),
            "multiband",
        );
        run(
            &Eval::multiband(&fb, -2.5),
            &|i| tile.multiband(p[i], &fb, -2.5),
            "multiband, footprint window",
        );
        run(
            &Eval::multiband_projected(&nrm[..], &bands, -1.0),
            &|i| tile.multiband_projected(p[i], nrm[i], &bands, -1.0),
            "multiband projected, per-point normals",
        );
        run(
            &Eval::multiband_projected(nrm[0], &bands, -1.0),
            &|i| tile.multiband_projected(p[i], nrm[0], &bands, -1.0),
            "multiband projected, one normal",
        );
        run(
            &Eval::footprint(&fp[..], &fb),
            &|i| tile.multiband_footprint(p[i], &fp[i], &fb),
            "footprint, per point",
        );
        run(
            &Eval::footprint_on_surface(&fp[..], &nrm[..], &fb),
            &|i| {
                let s = fp[i].in_plane(nrm[i]).log2_width();
                tile.multiband_projected(p[i], nrm[i], &fb, s)
            },
            "footprint on a surface, per point",
        );
    }
    let mut out = vec![0.0f32; n];
    tile.fill(&p[..], &Eval::plain(), &mut out).unwrap();
    assert_bits(&out, |i| tile.sample(p[i]), "plain");
    tile.fill(&p[..], &Eval::projected(&nrm[..]), &mut out)
        .unwrap();
    assert_bits(&out, |i| tile.sample_projected(p[i], nrm[i]), "projected");
    tile.fill(&p[..], &Eval::projected(nrm[7]), &mut out)
        .unwrap();
    assert_bits(
        &out,
        |i| tile.sample_projected(p[i], nrm[7]),
        "projected, one normal",
    );
}

#[test]
fn per_point_values_on_a_grid_follow_its_output_order() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 5).unwrap();
    let grid = Grid::plane(
        [0.25f32, 1.0, 2.0],
        [[0.5, 0.0, 0.0], [0.0, 0.75, 0.1]],
        7,
        5,
    );
    let nrm = normals(35, 9);
    let mut out = vec![0.0f32; 35];
    tile.fill(&grid, &Eval::projected(&nrm[..]), &mut out)
        .unwrap();
    assert_bits(
        &out,
        |i| tile.sample_projected(grid.point([i % 7, i / 7]), nrm[i]),
        "grid, per-point normals",
    );
}

#[test]
fn bad_requests_are_errors_and_leave_the_output_alone() {
    let flat = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3).unwrap();
    let solid = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3).unwrap();
    let sentinel = -7.5f32;
    let row = Grid::row([0.0f32, 0.0], [0.5, 0.0], 4);
    let mut out = [sentinel; 4];
    let fb = FootprintBands::new(Bands::new(-2, [1.0, 0.5]).unwrap());
    let n = [0.0f32, 0.0, 1.0];
    fn refused<const K: usize>(
        tile: &Tile<Vec<f32>, 16, 2>,
        row: &Grid<2, 1>,
        eval: Eval<'_, 2, K>,
        out: &mut [f32],
    ) {
        let want = Err(Error::NotThreeDimensional { dimensions: 2 });
        assert_eq!(tile.fill(row, &eval, out), want);
        assert_eq!(tile.fill(&[[0.5f32, 1.0]; 4][..], &eval, out), want);
    }
    refused(&flat, &row, Eval::projected(n), &mut out);
    refused(
        &flat,
        &row,
        Eval::multiband_projected(n, &fb, 0.0),
        &mut out,
    );
    let surface = Eval::footprint_on_surface(Footprint::Width(0.1), n, &fb);
    refused(&flat, &row, surface, &mut out);
    let p = points(4, 2);
    let three = normals(3, 2);
    assert_eq!(
        solid.fill(&p[..], &Eval::projected(&three[..]), &mut out),
        Err(Error::PerPointLength {
            expected: 4,
            actual: 3
        })
    );
    let fps = footprints(5, 2);
    assert_eq!(
        solid.fill(&p[..], &Eval::footprint(&fps[..], &fb), &mut out),
        Err(Error::PerPointLength {
            expected: 4,
            actual: 5
        })
    );
    assert_eq!(
        solid.fill(&p[..], &Eval::plain(), &mut out[..3]),
        Err(Error::FillLength {
            expected: 4,
            actual: 3
        })
    );
    assert!(out.iter().all(|v| v.to_bits() == sentinel.to_bits()));
    // The plain mode of a 2D tile is fine, and an empty slice is an empty fill.
    assert_eq!(flat.fill(&row, &Eval::plain(), &mut out), Ok(()));
    assert_eq!(solid.fill(&p[..0], &Eval::plain(), &mut []), Ok(()));
}

/// `retained_std_dev` follows the window of a `FootprintBands`: the measured standard
/// deviation of `multiband_footprint` matches it, and the paper's window (all the function knew
/// before) gives a value off by far more than the measurement's error.
#[test]
fn retained_std_dev_follows_the_band_sets_window() {
    let tile = Tile::<_, 32, 2>::generate(vec![0.0f32; 1024], 8).unwrap();
    let bands = Bands::new(-3, [1.0, 0.7, 0.5, 0.35, 0.25, 0.18]).unwrap();
    let mut rng = Pcg32::new(4, 4);
    for window in [FadeWindow::WIDE, FadeWindow::CENTRED] {
        let fb = FootprintBands::with_window(bands, window);
        // Footprints where the first bands fade, so that the windows disagree.
        for s in [2.5f32, 3.0] {
            let fp = Footprint::Width(libm::exp2(f64::from(s)) as f32);
            let s = fp.log2_width();
            let count = 200_000;
            let mut sum2 = 0.0f64;
            for _ in 0..count {
                let p = [
                    uniform(&mut rng, 0.0, 4096.0),
                    uniform(&mut rng, 0.0, 4096.0),
                ];
                sum2 += f64::from(tile.multiband_footprint(p, &fp, &fb)).powi(2);
            }
            let measured = (sum2 / count as f64).sqrt();
            let predicted = f64::from(retained_std_dev(&fb, s));
            let paper = f64::from(retained_std_dev(&bands, s));
            println!(
                "retained_std_dev {window:?} s={s}: measured {measured:.4}, predicted \
                 {predicted:.4}, paper window {paper:.4}"
            );
            assert!(
                (measured / predicted - 1.0).abs() < 0.04,
                "{window:?} s={s}: measured {measured} vs {predicted}"
            );
            assert!(
                (measured / paper - 1.0).abs() > 0.1,
                "the test must be able to fail: {window:?} s={s} paper {paper}"
            );
        }
    }
}

#[test]
fn debug_shows_the_size_and_statistics_not_the_coefficients() {
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3).unwrap();
    let text = format!("{tile:?}");
    assert!(text.starts_with("Tile { n: 16, d: 3, variance: "), "{text}");
    assert!(text.contains("projected_variance"), "{text}");
    assert!(text.len() < 120, "{} characters: {text}", text.len());
    let first = format!("{:?}", tile.coefficients()[0]);
    assert!(!text.contains(&first), "{text} shows coefficient {first}");
}
