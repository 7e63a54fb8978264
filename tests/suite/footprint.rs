//! The footprint-driven entry points seen from outside: `log2_width` from a footprint, the fade window,
//! the visible band range, ray-differential transfer, and their agreement with `multiband`.

use crate::common;

use common::Points;
use wavelet_noise::{Bands, Error, FadeWindow, Footprint, FootprintBands, Tile};

fn bands6() -> Bands<6> {
    Bands::new(-3, [1.0, 0.8, 0.6, 0.45, 0.3, 0.2]).unwrap()
}

fn some_windows() -> Vec<FadeWindow> {
    vec![
        FadeWindow::PAPER,
        FadeWindow::CENTRED,
        FadeWindow::new(-1.0, 1.0).unwrap(),
        FadeWindow::new(0.25, 0.25).unwrap(),
        FadeWindow::new(-2.5, -0.75).unwrap(),
        // Found by the footprint fuzz target: for s far below one ulp of first_band,
        // log2_width + first_band rounds; visible() and fade() must agree about the last band.
        FadeWindow::new(0.0, 3.205_324_2e-23).unwrap(),
        // A ramp so wide that a weight inside it is below the smallest f32.
        FadeWindow::new(-f32::MAX, 2.0f32.powi(-140)).unwrap(),
    ]
}

/// Values of `log2_width` that matter: integers, half-integers, fractions near the band edges, huge,
/// infinite and NaN.
fn some_s() -> Vec<f32> {
    let mut s: Vec<f32> = (-40..=40).map(|k| k as f32 * 0.25).collect();
    s.extend([
        -1e-7,
        1e-7,
        0.499_999_97,
        0.500_000_06,
        -3.000_000_2,
        3.202_489e-23,
        -3.202_489e-23,
        f32::from_bits(1),
        1e30,
        -1e30,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ]);
    let mut p = Points(77);
    s.extend((0..200).map(|_| (p.unit() * 24.0 - 12.0) as f32));
    s
}

#[test]
fn visible_range_is_exactly_the_bands_with_a_non_zero_fade() {
    for window in some_windows() {
        let fb = FootprintBands::with_window(bands6(), window);
        for s in some_s() {
            let visible = fb.visible(s);
            assert_eq!(visible.start, 0);
            for b in 0..6 {
                assert_eq!(
                    fb.fade(b, s) > 0.0,
                    visible.contains(&b),
                    "window {window:?} s={s} b={b} visible {visible:?}"
                );
            }
        }
    }
}

#[test]
fn paper_window_is_the_bands_own_fade() {
    let fb = FootprintBands::with_window(bands6(), FadeWindow::PAPER);
    for s in some_s() {
        for b in 0..6 {
            // Equal as values (Bands::fade gives -0.0 at j = 0, which multiband skips as 0).
            assert_eq!(fb.fade(b, s), bands6().fade(b, s), "s={s} b={b}");
        }
    }
}

#[test]
fn fade_window_ramps_linearly_and_validates() {
    let w = FadeWindow::new(-0.5, 1.5).unwrap();
    assert_eq!(w.fade(-0.5), 1.0);
    assert_eq!(w.fade(-7.0), 1.0);
    assert_eq!(w.fade(0.5), 0.5);
    assert_eq!(w.fade(1.0), 0.25);
    assert_eq!(w.fade(1.5), 0.0);
    assert_eq!(w.fade(f64::INFINITY), 0.0);
    assert_eq!(w.fade(f64::NAN), 1.0);
    let cut = FadeWindow::new(0.0, 0.0).unwrap();
    assert_eq!(cut.fade(-1e-9), 1.0);
    assert_eq!(cut.fade(0.0), 0.0); // j >= end culls the band
    assert_eq!(cut.fade(1e-9), 0.0);
    for (a, b) in [
        (1.0, 0.0),
        (f32::NAN, 0.0),
        (0.0, f32::NAN),
        (f32::NEG_INFINITY, 0.0),
        (0.0, f32::INFINITY),
    ] {
        assert_eq!(
            FadeWindow::new(a, b),
            Err(Error::InvalidFadeWindow),
            "{a}..{b}"
        );
    }
    assert_eq!(FadeWindow::default(), FadeWindow::WIDE);
    assert_eq!(
        (FadeWindow::WIDE.start(), FadeWindow::WIDE.end()),
        (-1.0, 1.0)
    );
    assert_eq!(
        FootprintBands::new(bands6()).window(),
        FadeWindow::default()
    );
}

/// The largest singular value of [dx dy] by brute force: the longest image of a unit vector.
fn longest_image<const D: usize>(dx: [f32; D], dy: [f32; D]) -> f64 {
    (0..20_000)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 20_000.0;
            (0..D)
                .map(|i| {
                    let v = a.cos() * f64::from(dx[i]) + a.sin() * f64::from(dy[i]);
                    v * v
                })
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn log2_width_is_the_longer_semi_axis() {
    let mut p = Points(5);
    for _ in 0..200 {
        let mut r = || (p.unit() * 2.0 - 1.0) as f32 * 10f32.powi(3);
        let (dx, dy) = ([r(), r(), r()], [r(), r(), r()]);
        let s = Footprint::Differentials { dx, dy }.log2_width();
        let brute = longest_image(dx, dy).log2();
        assert!((f64::from(s) - brute).abs() < 1e-4, "{s} vs {brute}");
    }
    // Rotating the image plane changes max(|dx|, |dy|) but not the footprint.
    let (dx, dy) = ([1.0f32, 0.0], [0.0f32, 0.25]);
    let (c, s) = (
        std::f32::consts::FRAC_1_SQRT_2,
        std::f32::consts::FRAC_1_SQRT_2,
    );
    let rot = Footprint::Differentials {
        dx: [c * dx[0] + s * dy[0], c * dx[1] + s * dy[1]],
        dy: [-s * dx[0] + c * dy[0], -s * dx[1] + c * dy[1]],
    };
    assert_eq!(Footprint::Differentials { dx, dy }.log2_width(), 0.0);
    assert!(rot.log2_width().abs() < 1e-6, "{}", rot.log2_width());
    // Isotropic widths and special values.
    assert_eq!(Footprint::<2>::Width(8.0).log2_width(), 3.0);
    assert_eq!(Footprint::<2>::Width(-8.0).log2_width(), 3.0);
    assert_eq!(Footprint::<2>::Width(0.0).log2_width(), f32::NEG_INFINITY);
    assert_eq!(
        Footprint::<2>::Width(f32::INFINITY).log2_width(),
        f32::INFINITY
    );
    // A non-finite footprint culls every band, as an infinite one does.
    assert_eq!(Footprint::<2>::Width(f32::NAN).log2_width(), f32::INFINITY);
    let zero = Footprint::Differentials {
        dx: [0.0f32; 3],
        dy: [0.0; 3],
    };
    assert_eq!(zero.log2_width(), f32::NEG_INFINITY);
    let inf = Footprint::Differentials {
        dx: [0.0f32, f32::INFINITY],
        dy: [f32::NEG_INFINITY, 0.0],
    };
    assert_eq!(inf.log2_width(), f32::INFINITY);
    let nan = Footprint::Differentials {
        dx: [0.0f32, f32::INFINITY],
        dy: [f32::NAN, 0.0],
    };
    assert_eq!(nan.log2_width(), f32::INFINITY);
    // Extremes of f32 neither overflow nor underflow.
    let big = Footprint::Differentials {
        dx: [f32::MAX, f32::MAX],
        dy: [0.0f32, 0.0],
    };
    assert!((big.log2_width() - (128.0 + 0.5)).abs() < 1e-3);
    let tiny = Footprint::Differentials {
        dx: [1e-45f32, 0.0],
        dy: [0.0f32, 0.0],
    };
    assert!((tiny.log2_width() + 149.0).abs() < 1e-3);
}

#[test]
fn in_plane_removes_only_the_part_along_the_normal() {
    let fp = Footprint::Differentials {
        dx: [1.0f32, 2.0, 3.0],
        dy: [0.0f32, -1.0, 0.5],
    };
    let Footprint::Differentials { dx, dy } = fp.in_plane([0.0, 0.0, 7.0]) else {
        panic!("differentials stay differentials");
    };
    assert_eq!(dx, [1.0, 2.0, 0.0]);
    assert_eq!(dy, [0.0, -1.0, 0.0]);
    assert_eq!(fp.in_plane([0.0; 3]), fp);
    assert_eq!(
        Footprint::<3>::Width(2.0).in_plane([1.0, 0.0, 0.0]),
        Footprint::Width(2.0)
    );
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn transfer_is_the_derivative_of_the_hit_point() {
    // A tilted plane through q with normal n, hit by pinhole rays from the origin.
    let n = [0.3f64, 0.9, -0.2];
    let q = [0.5f64, -2.0, 4.0];
    let hit = |d: [f64; 3]| {
        let t = dot(sub(q, [0.0; 3]), n) / dot(d, n);
        ([d[0] * t, d[1] * t, d[2] * t], t)
    };
    let d = [0.1f64, -0.4, 1.0];
    let dd = [[0.003f64, 0.0005, 0.0], [-0.0002, 0.002, 0.001]];
    let (p0, t) = hit(d);
    let fp = Footprint::transfer(
        d.map(|x| x as f32),
        [dd[0].map(|x| x as f32), dd[1].map(|x| x as f32)],
        t as f32,
        n.map(|x| x as f32),
    );
    let Footprint::Differentials { dx, dy } = fp else {
        panic!("a ray that meets the plane has differentials");
    };
    for (k, got) in [dx, dy].into_iter().enumerate() {
        // The hit point is a projective (rational) function of the direction: central
        // differences converge quadratically.
        let h = 1e-3;
        let plus = hit([0, 1, 2].map(|i| d[i] + h * dd[k][i])).0;
        let minus = hit([0, 1, 2].map(|i| d[i] - h * dd[k][i])).0;
        for i in 0..3 {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (f64::from(got[i]) - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "axis {i} differential {k}: {} vs {fd}",
                got[i]
            );
        }
        // And it lies in the plane.
        let along = dot(got.map(f64::from), n);
        assert!(along.abs() < 1e-6, "{along}");
    }
    let _ = p0;
    // Scaling the normal or flipping it changes nothing.
    let flipped = Footprint::transfer(
        d.map(|x| x as f32),
        [dd[0].map(|x| x as f32), dd[1].map(|x| x as f32)],
        t as f32,
        n.map(|x| (-3.0 * x) as f32),
    );
    let (Footprint::Differentials { dx: a, .. }, Footprint::Differentials { dx: b, .. }) =
        (fp, flipped)
    else {
        panic!()
    };
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() <= 1e-6 * a[i].abs().max(1e-3));
    }
    // A ray parallel to the surface has an infinite footprint.
    let grazing = Footprint::transfer([1.0, 0.0, 0.0], [[0.0; 3]; 2], 1.0, [0.0, 1.0, 0.0]);
    assert_eq!(grazing.log2_width(), f32::INFINITY);
    let bad = Footprint::transfer([f32::NAN, 0.0, 0.0], [[0.0; 3]; 2], 1.0, [0.0, 1.0, 0.0]);
    assert_eq!(bad.log2_width(), f32::INFINITY);
}

#[test]
fn paper_window_reproduces_multiband_bit_for_bit() {
    let t1 = Tile::<_, 32, 1>::generate(vec![0.0f32; 32], 3).unwrap();
    let t2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3).unwrap();
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3).unwrap();
    let t4 = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 3).unwrap();
    let fb = FootprintBands::with_window(bands6(), FadeWindow::PAPER);
    let mut pts = Points(99);
    for _ in 0..2000 {
        let mut r = || pts.unit() * 200.0 - 100.0;
        let p = [r(), r(), r(), r()];
        let w = (2.0f64).powf(r() * 0.08) as f32;
        let fp1 = Footprint::<1>::Width(w);
        let s = fp1.log2_width();
        let bands = bands6();
        assert_eq!(
            t1.multiband_footprint([p[0]], &Footprint::Width(w), &fb)
                .to_bits(),
            t1.multiband([p[0]], &bands, s).to_bits()
        );
        let d2 = Footprint::Differentials {
            dx: [w, 0.3 * w],
            dy: [-0.1 * w, 0.5 * w],
        };
        assert_eq!(
            t2.multiband_footprint([p[0], p[1]], &d2, &fb).to_bits(),
            t2.multiband([p[0], p[1]], &bands, d2.log2_width())
                .to_bits()
        );
        let p3 = [p[0], p[1], p[2]];
        assert_eq!(
            t3.multiband_footprint(p3, &Footprint::Width(w), &fb)
                .to_bits(),
            t3.multiband(p3, &bands, s).to_bits()
        );
        let n = [0.2f32, -0.5, 0.8];
        assert_eq!(
            t3.multiband_projected(p3, n, &fb, (Footprint::Width(w)).in_plane(n).log2_width())
                .to_bits(),
            t3.multiband_projected(p3, n, &bands, s).to_bits()
        );
        assert_eq!(
            t4.multiband_footprint(p, &Footprint::Width(w), &fb)
                .to_bits(),
            t4.multiband(p, &bands, s).to_bits()
        );
        // Time-varying noise is the 4D noise with the footprint measured in space alone.
        let d3 = Footprint::Differentials {
            dx: [w, 0.0, 0.2 * w],
            dy: [0.0, 0.7 * w, 0.0],
        };
        let d4 = Footprint::Differentials {
            dx: [w, 0.0, 0.2 * w, 0.0],
            dy: [0.0, 0.7 * w, 0.0, 0.0],
        };
        assert_eq!(
            t4.multiband([p3[0], p3[1], p3[2], p[3]], &fb, d3.log2_width())
                .to_bits(),
            t4.multiband_footprint(p, &d4, &fb).to_bits()
        );
    }
}

#[test]
fn on_a_surface_the_footprint_is_measured_in_its_plane() {
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 8).unwrap();
    let fb = FootprintBands::new(bands6());
    let n = [0.0f32, 0.0, 1.0];
    let p = [3.3f64, -1.7, 9.25];
    // A differential that is long only along the normal is no footprint on the surface.
    let along_normal = Footprint::Differentials {
        dx: [0.01f32, 0.0, 50.0],
        dy: [0.0f32, 0.01, 0.0],
    };
    let flat = Footprint::Differentials {
        dx: [0.01f32, 0.0, 0.0],
        dy: [0.0f32, 0.01, 0.0],
    };
    let a = t3.multiband_projected(p, n, &fb, along_normal.in_plane(n).log2_width());
    assert_eq!(
        a,
        t3.multiband_projected(p, n, &fb, flat.in_plane(n).log2_width())
    );
    assert!(a != 0.0);
    // Degenerate inputs give the documented zero.
    assert_eq!(
        t3.multiband_projected(p, [0.0; 3], &fb, flat.in_plane([0.0; 3]).log2_width()),
        0.0
    );
    assert_eq!(
        t3.multiband_projected([f64::NAN, 0.0, 0.0], n, &fb, flat.in_plane(n).log2_width()),
        0.0
    );
    assert_eq!(
        t3.multiband_footprint([f64::INFINITY, 0.0, 0.0], &flat, &fb),
        0.0
    );
}

#[test]
fn footprints_beyond_every_band_give_the_mean_and_cost_nothing() {
    let t2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 8).unwrap();
    let fb = FootprintBands::new(bands6());
    // The default window ends at j = 1: j = s - 3 + b >= 1 for every band from s = 4 on.
    assert_eq!(fb.visible(4.0), 0..0);
    assert_eq!(fb.visible(3.999), 0..1);
    let mut pts = Points(3);
    for _ in 0..100 {
        let p = [pts.unit() * 50.0, pts.unit() * 50.0];
        assert_eq!(
            t2.multiband_footprint(p, &Footprint::Width(16.01), &fb),
            0.0
        );
        assert!(t2.multiband_footprint(p, &Footprint::Width(15.9), &fb) != 0.0);
    }
}

#[test]
fn time_varying_noise_changes_smoothly_with_time() {
    let t4 = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 21).unwrap();
    let fb = FootprintBands::new(Bands::new(-2, [1.0, 0.6, 0.35]).unwrap());
    let fp = Footprint::<3>::Width(0.01f32);
    let mut pts = Points(11);
    let (mut small, mut large, mut var) = (0.0f64, 0.0f64, 0.0f64);
    let count = 4000;
    for _ in 0..count {
        let p = [pts.unit() * 40.0, pts.unit() * 40.0, pts.unit() * 40.0];
        let t = pts.unit() * 40.0;
        let v = f64::from(t4.multiband([p[0], p[1], p[2], t], &fb, fp.log2_width()));
        let dt_small = f64::from(t4.multiband([p[0], p[1], p[2], t + 1e-3], &fb, fp.log2_width()));
        let dt_large = f64::from(t4.multiband([p[0], p[1], p[2], t + 5.25], &fb, fp.log2_width()));
        small += (v - dt_small).powi(2);
        large += (v - dt_large).powi(2);
        var += v * v;
    }
    let (small, large, var) = (
        small / count as f64,
        large / count as f64,
        var / count as f64,
    );
    println!(
        "variance {var:.3}, mean square change over dt=1e-3 {small:.2e}, over dt=5.25 {large:.3}"
    );
    assert!((var - 1.0).abs() < 0.1, "{var}");
    // Continuous in time, and decorrelated after several lattice cells of the lowest band.
    assert!(small < 1e-4, "{small}");
    assert!((large - 2.0).abs() < 0.3, "{large}");
}

/// A footprint with a NaN (a width or any differential) culls every band, as an infinite one
/// does, through every footprint entry point: the value is the culled value, 0.
#[test]
fn non_finite_footprints_cull_every_band() {
    use wavelet_noise::{Eval, Grid};
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3).unwrap();
    let fb = FootprintBands::new(bands6());
    let nans = [
        Footprint::Width(f32::NAN),
        Footprint::Differentials {
            dx: [f32::NAN, 0.0, 0.0],
            dy: [0.0, 0.01, 0.0],
        },
        Footprint::Differentials {
            dx: [0.01, 0.0, 0.0],
            dy: [0.0, f32::NAN, f32::INFINITY],
        },
    ];
    let n = [0.0f32, 0.0, 1.0];
    let p = [0.3f64, 1.7, 2.2];
    let fine = Footprint::Width(1e-3);
    // The point shows detail at a small footprint, so 0 below is culling, not chance.
    assert_ne!(t3.multiband_footprint(p, &fine, &fb), 0.0);
    for fp in nans {
        assert_eq!(fp.log2_width(), f32::INFINITY, "{fp:?}");
        assert_eq!(fb.lookups(&fp), [0; 6], "{fp:?}");
        assert!(fb.visible(fp.log2_width()).is_empty());
        assert_eq!(fp.in_plane(n).log2_width(), f32::INFINITY, "{fp:?}");
        assert_eq!(t3.multiband_footprint(p, &fp, &fb), 0.0, "{fp:?}");
        assert_eq!(t3.curl_footprint(p, &fp, &fb), [0.0; 3], "{fp:?}");
        for many in [fb, fb.with_max_anisotropy(8)] {
            let grid = Grid::row(p, [0.25, 0.0, 0.0], 8);
            let mut out = [1.0f32; 8];
            t3.fill(&grid, &Eval::footprint(fp, &many), &mut out)
                .unwrap();
            assert_eq!(out, [0.0; 8], "{fp:?}");
            let mut out = [1.0f32; 8];
            t3.fill(&grid, &Eval::footprint_on_surface(fp, n, &many), &mut out)
                .unwrap();
            assert_eq!(out, [0.0; 8], "{fp:?}");
        }
    }
}

/// `in_plane` of a huge finite footprint: the part along the normal is removed without the
/// f32 dot product overflowing into NaN, so a footprint that differentials of `1e30` cull
/// entirely is culled entirely with a `3e38` part along the normal too.
#[test]
fn in_plane_of_huge_footprints_is_finite() {
    use wavelet_noise::{Eval, Grid};
    let huge = Footprint::Differentials {
        dx: [3e38f32, 3e38, 0.0],
        dy: [0.0, 0.0, 1e30],
    };
    let n = [1.0f32, 1.0, 0.0];
    let Footprint::Differentials { dx, dy } = huge.in_plane(n) else {
        panic!("in_plane of differentials")
    };
    // dx lies along the normal: what is left is rounding, far below |dx| = 4.2e38.
    assert!(dx.iter().all(|c| c.abs() <= 3e38 * 1e-6), "{dx:?}");
    assert_eq!(dy, [0.0, 0.0, 1e30]);
    for f32max in [f32::MAX, -f32::MAX] {
        let fp = Footprint::Differentials {
            dx: [f32max; 3],
            dy: [f32max, -f32max, f32max],
        };
        for normal in [[1.0f32, 1.0, 1.0], [1.0, -1.0, 0.5], [f32::MAX, 1.0, 0.0]] {
            let Footprint::Differentials { dx, dy } = fp.in_plane(normal) else {
                panic!()
            };
            assert!(dx.iter().chain(&dy).all(|c| !c.is_nan()), "{dx:?} {dy:?}");
        }
    }
    // Through the fill on a surface: the values of the culled footprint of 1e30 differentials.
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3).unwrap();
    let fb = FootprintBands::new(Bands::new(-2, [1.0f32, 0.5, 0.25]).unwrap());
    let grid = Grid::row([0.3f64, 1.7, 2.2], [0.37, 0.0, 0.0], 4);
    let culled = Footprint::Differentials {
        dx: [1e30f32, 0.0, 0.0],
        dy: [0.0, 0.0, 1e30],
    };
    let mut want = [1.0f32; 4];
    t3.fill(
        &grid,
        &Eval::footprint_on_surface(culled, n, &fb),
        &mut want,
    )
    .unwrap();
    assert_eq!(want, [0.0; 4]);
    let mut got = [1.0f32; 4];
    t3.fill(&grid, &Eval::footprint_on_surface(huge, n, &fb), &mut got)
        .unwrap();
    assert_eq!(got, want);
}

/// `transfer` with a non-finite derivative of the direction: the documented infinite
/// footprint, not NaN differentials.
#[test]
fn transfer_of_non_finite_direction_derivatives_is_infinite() {
    let (dir, normal) = ([0.0f32, -1.0, 0.0], [0.0f32, 1.0, 0.0]);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for at in 0..6 {
            let mut dd = [[0.01f32, 0.0, 0.0], [0.0, 0.0, 0.01]];
            dd[at / 3][at % 3] = bad;
            let f = Footprint::transfer(dir, dd, 2.0, normal);
            assert_eq!(f, Footprint::Width(f32::INFINITY), "{dd:?}");
        }
    }
}
