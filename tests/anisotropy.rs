//! Anisotropic footprints (`FootprintBands::with_max_anisotropy`): one probe is the isotropic
//! lookup bit for bit, the probes are the mean of isotropic lookups along the longer axis
//! culled by the shorter one (checked against that definition), bad input behaves as it does
//! without probes, and on a small render of the scene of `examples/scene.rs` the probes have at
//! most 0.45 times the RMS error of one lookup (0.5 times where the anisotropy is 8 or more).

mod common;
use wavelet_noise_testkit::scene;

use common::Points;
use scene::{Lookup, Scene, Textures};
use wavelet_noise::{
    Bands, Decorrelation, Eval, FadeWindow, Footprint, FootprintBands, Grid, Tile,
};

fn bands5() -> Bands<5> {
    Bands::new(-3, [1.0, 0.7, 0.5, 0.35, 0.25]).unwrap()
}

/// Differentials of every shape: isotropic, mildly and very anisotropic, degenerate, rotated.
fn some_differentials<const D: usize>(points: &mut Points) -> Vec<Footprint<D>> {
    let mut out = Vec::new();
    for _ in 0..300 {
        let scale = (points.unit() * 16.0 - 12.0).exp2();
        let thin = (points.unit() * 8.0).exp2();
        let mut dx = [0.0f32; D];
        let mut dy = [0.0f32; D];
        for a in 0..D {
            dx[a] = ((points.unit() - 0.5) * scale) as f32;
            dy[a] = ((points.unit() - 0.5) * scale * thin) as f32;
        }
        out.push(Footprint::Differentials { dx, dy });
    }
    out.push(Footprint::Differentials {
        dx: [0.0; D],
        dy: [0.0; D],
    });
    let mut line = [0.0f32; D];
    line[0] = 0.5;
    out.push(Footprint::Differentials {
        dx: line,
        dy: [0.0; D],
    });
    out
}

/// The probes as the documentation defines them: `(count, s, points)`.
fn probes<const D: usize>(
    footprint: &Footprint<D>,
    max: u32,
    p: [f64; D],
) -> (u32, f32, Vec<[f64; D]>) {
    let Footprint::Differentials { dx, dy } = *footprint else {
        unreachable!()
    };
    let (longer, shorter) = scene::axes(&dx, &dy);
    let count = ((longer / (2.0 * shorter)).ceil().min(f64::from(max))) as u32;
    let width = (2.0 * shorter).max(longer / f64::from(count));
    // The longer axis: the image direction maximising |dx u + dy v|, by a fine search (not the
    // eigenvector formula the crate uses).
    let along = |t: f64| -> [f64; D] {
        let (u, v) = (t.cos(), t.sin());
        core::array::from_fn(|a| f64::from(dx[a]) * u + f64::from(dy[a]) * v)
    };
    let len = |m: &[f64; D]| m.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut best = (0.0, 0.0);
    for k in 0..200_000 {
        let t = k as f64 * std::f64::consts::PI / 200_000.0;
        let l = len(&along(t));
        if l > best.1 {
            best = (t, l);
        }
    }
    let major = along(best.0);
    let points = (0..count)
        .map(|i| {
            let t = (f64::from(i) + 0.5) / f64::from(count) - 0.5;
            core::array::from_fn(|a| p[a] + t * major[a])
        })
        .collect();
    (count, width.log2() as f32, points)
}

#[test]
fn the_setting_is_clamped_to_one_and_the_cap() {
    let fb = FootprintBands::new(bands5());
    assert_eq!(fb.max_anisotropy(), 1);
    assert_eq!(fb.with_max_anisotropy(0).max_anisotropy(), 1);
    assert_eq!(fb.with_max_anisotropy(1).max_anisotropy(), 1);
    assert_eq!(fb.with_max_anisotropy(17).max_anisotropy(), 17);
    let cap = wavelet_noise::MAX_ANISOTROPY;
    assert_eq!(cap, 64);
    assert_eq!(fb.with_max_anisotropy(cap).max_anisotropy(), cap);
    assert_eq!(fb.with_max_anisotropy(cap + 1).max_anisotropy(), cap);
    assert_eq!(fb.with_max_anisotropy(u32::MAX).max_anisotropy(), cap);
    // Zero probes act as one: the same bits as the default.
    let t = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 4).unwrap();
    let grazing = Footprint::Differentials {
        dx: [0.01f32, 0.0],
        dy: [0.0, 0.5],
    };
    let v = t.multiband_footprint([1.25f64, 3.5], &grazing, &fb);
    let zero = t.multiband_footprint([1.25f64, 3.5], &grazing, &fb.with_max_anisotropy(0));
    assert_eq!(v.to_bits(), zero.to_bits());
    assert_ne!(
        v,
        t.multiband_footprint([1.25f64, 3.5], &grazing, &fb.with_max_anisotropy(8))
    );
}

#[test]
fn one_probe_is_the_isotropic_lookup_bit_for_bit() {
    let t2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 4).unwrap();
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 4).unwrap();
    let mut points = Points(0x5eed);
    let mut checked_curl = 0;
    // Square pixels of power-of-two sizes, whose s every path has exactly.
    let squares = (-12..4).map(|e| {
        let w = 2.0f32.powi(e);
        Footprint::Differentials {
            dx: [w, 0.0, 0.0],
            dy: [0.0, 0.0, w],
        }
    });
    let mut footprints: Vec<Footprint<3>> = squares.collect();
    footprints.extend(some_differentials::<3>(&mut points));
    for decorrelation in [Decorrelation::Offsets, Decorrelation::Rotations] {
        let bands = bands5().with_decorrelation(decorrelation);
        for window in [FadeWindow::PAPER, FadeWindow::WIDE] {
            let fb = FootprintBands::with_window(bands, window);
            for &fp in &footprints {
                let p = [
                    points.unit() * 40.0 - 20.0,
                    points.unit() * 9.0,
                    points.unit() * 3.0,
                ];
                let s = fp.log2_width();
                for one in [fb, fb.with_max_anisotropy(1), fb.with_max_anisotropy(0)] {
                    let (count, s1) = one.lookups(&fp);
                    assert_eq!((count, s1.to_bits()), (1, s.to_bits()));
                    let v = t3.multiband_footprint(p, &fp, &one);
                    assert_eq!(v.to_bits(), t3.multiband(p, &one, s).to_bits());
                    // Curl: against a width of the same s, where one has it exactly.
                    let width = Footprint::Width(s.exp2());
                    if width.log2_width() == s {
                        let c = t3.curl_footprint(p, &fp, &one);
                        let want = t3.curl_footprint(p, &width, &one);
                        assert_eq!(c.map(f32::to_bits), want.map(f32::to_bits));
                        checked_curl += 1;
                    }
                    let normal = [0.3f32, -0.5, 0.8];
                    let mut out = [0.0f32];
                    t3.fill(
                        &[p][..],
                        &Eval::footprint_on_surface(fp, normal, &one),
                        &mut out,
                    )
                    .unwrap();
                    let want =
                        t3.multiband_projected(p, normal, &one, fp.in_plane(normal).log2_width());
                    assert_eq!(out[0].to_bits(), want.to_bits());
                }
                // A near-isotropic pixel costs one lookup with probes allowed, with the same bits.
                let Footprint::Differentials { dx, dy } = fp else {
                    unreachable!()
                };
                let (longer, shorter) = scene::axes(&dx, &dy);
                if longer <= 1.99 * shorter {
                    let many = fb.with_max_anisotropy(64);
                    assert_eq!(many.lookups(&fp), (1, s));
                    let v = t3.multiband_footprint(p, &fp, &many);
                    assert_eq!(v.to_bits(), t3.multiband(p, &fb, s).to_bits());
                }
                let q = [p[0], p[1]];
                let Footprint::Differentials { dx, dy } = fp else {
                    unreachable!()
                };
                let fp2 = Footprint::Differentials {
                    dx: [dx[0], dx[1]],
                    dy: [dy[0], dy[1]],
                };
                let v = t2.multiband_footprint(q, &fp2, &fb);
                assert_eq!(
                    v.to_bits(),
                    t2.multiband(q, &fb, fp2.log2_width()).to_bits()
                );
            }
        }
    }
    assert!(checked_curl >= 4 * 16, "{checked_curl}");
}

#[test]
fn probes_are_the_mean_of_lookups_along_the_longer_axis() {
    let t2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 8).unwrap();
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 8).unwrap();
    let fb = FootprintBands::new(bands5());
    let mut points = Points(0xfeed);
    let (mut probed, mut differs) = (0, 0);
    for max in [2, 5, 16, 64] {
        let many = fb.with_max_anisotropy(max);
        for fp in some_differentials::<2>(&mut points).into_iter().take(60) {
            let p = [points.unit() * 30.0, points.unit() * 30.0 - 15.0];
            let (count, s) = many.lookups(&fp);
            let Footprint::Differentials { dx, dy } = fp else {
                unreachable!()
            };
            let (longer, shorter) = scene::axes(&dx, &dy);
            if longer <= 2.0 * shorter || many.visible(s).is_empty() || longer == 0.0 {
                assert_eq!((count, s), (1, fp.log2_width()), "{fp:?}");
                continue;
            }
            let (want_count, want_s, at) = probes(&fp, max, p);
            assert_eq!(count, want_count, "{fp:?}");
            assert!((s - want_s).abs() < 1e-5, "{s} vs {want_s}");
            let want = at
                .iter()
                .map(|&q| f64::from(t2.multiband(q, &many, s)))
                .sum::<f64>()
                / f64::from(count);
            let got = t2.multiband_footprint(p, &fp, &many);
            assert!(
                (f64::from(got) - want).abs() < 1e-4,
                "{fp:?}: {got} vs {want}"
            );
            let one = t2.multiband_footprint(p, &fp, &fb);
            probed += 1;
            differs += usize::from(one != got);
            // A fill with the footprint shared by a grid gives the per-point values.
            let grid = Grid::row(p, [0.37, 0.11], 7);
            let mut out = [0.0f32; 7];
            t2.fill(&grid, &Eval::footprint(fp, &many), &mut out)
                .unwrap();
            for (i, v) in out.iter().enumerate() {
                assert_eq!(
                    v.to_bits(),
                    t2.multiband_footprint(grid.point([i]), &fp, &many)
                        .to_bits()
                );
            }
        }
    }
    assert!(
        probed > 40 && differs > probed / 2,
        "{probed} probed, {differs} differ"
    );

    // On a surface: the probes run along the footprint in the surface's plane; curl likewise.
    let many = fb.with_max_anisotropy(64);
    let normal = [0.0f32, 0.6, 0.8];
    let fp = Footprint::Differentials {
        dx: [0.02f32, 0.0, 0.0],
        dy: [0.1, 0.48, -0.36],
    };
    let flat = fp.in_plane(normal);
    let p = [1.5f64, 2.25, -3.0];
    let (count, s) = many.lookups(&flat);
    assert!(count > 1);
    let (_, want_s, at) = probes(&flat, 64, p);
    assert!((s - want_s).abs() < 1e-5);
    let mut out = [0.0f32];
    t3.fill(
        &[p][..],
        &Eval::footprint_on_surface(fp, normal, &many),
        &mut out,
    )
    .unwrap();
    let want = at
        .iter()
        .map(|&q| f64::from(t3.multiband_projected(q, normal, &many, s)))
        .sum::<f64>()
        / f64::from(count);
    assert!(
        (f64::from(out[0]) - want).abs() < 1e-4,
        "{} vs {want}",
        out[0]
    );
    let curl = t3.curl_footprint(p, &flat, &many);
    let width = Footprint::Width(s.exp2());
    for k in 0..3 {
        let want = at
            .iter()
            .map(|&q| f64::from(t3.curl_footprint(q, &width, &many)[k]))
            .sum::<f64>()
            / f64::from(count);
        assert!(
            (f64::from(curl[k]) - want).abs() < 1e-3 * want.abs().max(1.0),
            "{curl:?}"
        );
    }
    // At a time: differentials with zero time components probe in space.
    let t4 = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 8).unwrap();
    let fp4 = Footprint::Differentials {
        dx: [0.015625f32, 0.0, 0.0, 0.0],
        dy: [0.0, 0.25, 0.0, 0.0],
    };
    let p4 = [1.0f64, 2.0, 3.0, 0.75];
    let (count, s) = many.lookups(&fp4);
    assert_eq!(count, 8);
    let (_, _, at) = probes(&fp4, 64, p4);
    assert!(at.iter().all(|q| q[3] == 0.75));
    let want = at
        .iter()
        .map(|&q| f64::from(t4.multiband(q, &many, s)))
        .sum::<f64>()
        / 8.0;
    assert!((f64::from(t4.multiband_footprint(p4, &fp4, &many)) - want).abs() < 1e-4);
}

#[test]
fn bad_differentials_behave_as_without_probes() {
    let t = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 8).unwrap();
    let fb = FootprintBands::new(bands5());
    let many = fb.with_max_anisotropy(64);
    let p = [3.25f64, -1.5];
    for (dx, dy) in [
        ([0.0f32, 0.0], [0.0f32, 0.0]),
        ([f32::NAN, 0.0], [0.0, 1.0]),
        ([f32::INFINITY, 0.0], [0.0, 1e-3]),
        ([1e-3, 0.0], [0.0, f32::NEG_INFINITY]),
        ([f32::MAX, f32::MAX], [f32::MAX, -f32::MAX]),
        ([f32::from_bits(1), 0.0], [0.0, 1e-30]),
    ] {
        let fp = Footprint::Differentials { dx, dy };
        let v = t.multiband_footprint(p, &fp, &many);
        assert!(v.is_finite(), "{fp:?}: {v}");
        if !dx.iter().chain(&dy).all(|c| c.is_finite()) || dx.iter().chain(&dy).all(|&c| c == 0.0) {
            let (count, s) = many.lookups(&fp);
            assert_eq!((count, s.to_bits()), (1, fp.log2_width().to_bits()));
            assert_eq!(
                v.to_bits(),
                t.multiband_footprint(p, &fp, &fb).to_bits(),
                "{fp:?}"
            );
        }
    }
    // Zero differentials show every band; infinite ones none; NaN ones every band.
    let zero = Footprint::Differentials {
        dx: [0.0f32; 2],
        dy: [0.0; 2],
    };
    assert_eq!(
        t.multiband_footprint(p, &zero, &many),
        t.multiband(p, &fb, f32::NEG_INFINITY)
    );
    let inf = Footprint::Differentials {
        dx: [f32::INFINITY, 0.0],
        dy: [0.0; 2],
    };
    assert_eq!(t.multiband_footprint(p, &inf, &many), 0.0);
    // A point near the end of the f64 range: probes past it count as the mean, finitely.
    let far = [f64::MAX, 0.5];
    let grazing = Footprint::Differentials {
        dx: [0.0f32, 1e-3],
        dy: [f32::MAX, 0.0],
    };
    assert!(t.multiband_footprint(far, &grazing, &many).is_finite());
    assert_eq!(t.multiband_footprint([f64::NAN, 0.5], &grazing, &many), 0.0);
}

const FULL: usize = 512;
const SIZE: usize = 96;
const TRUTH_PER_AXIS: usize = 8;

#[test]
fn probes_cut_the_error_of_the_scene_where_pixels_are_anisotropic() {
    let threads = scene::threads();
    let wavelet = Textures::wavelet(2005);
    let bands = scene::bands();
    let view = Scene::horizon(FULL, FULL).sampled(SIZE, SIZE);
    let truth = scene::render_truth(&view, &wavelet, &bands, TRUTH_PER_AXIS, threads);
    let info = scene::pixel_info(&view);
    let one = Lookup::Culled(FadeWindow::default());
    let probed = Lookup::Probed(FadeWindow::default(), scene::PROBES);
    let (before, after) = (
        scene::render(&view, &wavelet, &bands, one, threads),
        scene::render(&view, &wavelet, &bands, probed, threads),
    );
    let interior = |i: usize| truth.interior[i];
    let thin = |i: usize| interior(i) && info[i].anisotropy >= 8.0;
    let (e1, pixels) = scene::rms(&before.values, &truth.values, interior);
    let (e2, _) = scene::rms(&after.values, &truth.values, interior);
    let (t1, thin_pixels) = scene::rms(&before.values, &truth.values, thin);
    let (t2, _) = scene::rms(&after.values, &truth.values, thin);
    let (n1, n2) = (
        scene::evaluations(&view, &bands, one).total(),
        scene::evaluations(&view, &bands, probed).total(),
    );
    println!(
        "{pixels} interior pixels: RMS {e1:.4} -> {e2:.4} ({:.2}x); {thin_pixels} with anisotropy \
         >= 8: {t1:.4} -> {t2:.4} ({:.2}x); band evaluations {n1} -> {n2} ({:.2}x)",
        e2 / e1,
        t2 / t1,
        n2 as f64 / n1 as f64
    );
    assert!(
        thin_pixels > pixels / 5,
        "the view is not grazing enough: {thin_pixels}"
    );
    assert!(e2 <= 0.45 * e1, "{e2} vs {e1}");
    assert!(t2 <= 0.5 * t1, "{t2} vs {t1}");
    // The cost: measured 5.6x the band evaluations of one lookup (3.6x the time, in the
    // example); the bound catches a rule that probes where it need not.
    assert!(n2 <= 7 * n1, "{n2} vs {n1}");
    // Near-isotropic pixels cost what they did.
    let square: Vec<usize> = (0..info.len())
        .filter(|&i| info[i].surface.is_some() && info[i].anisotropy <= 2.0)
        .collect();
    for &i in &square {
        assert_eq!(before.values[i].to_bits(), after.values[i].to_bits());
    }
}
