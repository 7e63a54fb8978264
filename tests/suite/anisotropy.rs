//! Anisotropic footprints (`FootprintBands::with_max_anisotropy`): one probe is the isotropic
//! lookup bit for bit; the probes are decided band by band (checked against the documented
//! rule, computed here independently): a band finer than the width across gets no lookup, a
//! band whose quarter wavelength covers the longer axis one at the centre, the others lookups
//! a quarter of their wavelength apart (up to the cap), each band the mean of its lookups; bad
//! input behaves as it does without probes; on a synthetic band the probes' error against a
//! box-filtered truth is within the bound the midpoint rule gives; and on a small render of the
//! scene of `examples/scene.rs`, on both its spectra, the probes have at most 0.45 times the
//! RMS error of one lookup (0.5 times where the anisotropy is 8 or more).

use crate::common;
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

/// The width across, in units of the shorter axis, and the spacing, in units of a band's
/// wavelength, that the documentation of `with_max_anisotropy` gives.
const ACROSS: f64 = 1.875;
const SPACING: f64 = 0.25;

/// One band's lookups as the documentation defines them.
struct BandProbes<const D: usize> {
    band: usize,
    /// The culling variable of its lookups.
    s: f32,
    points: Vec<[f64; D]>,
}

/// The longer axis: the image direction maximising |dx u + dy v|, by a fine search (not the
/// eigenvector formula the crate uses).
fn major_axis<const D: usize>(dx: [f32; D], dy: [f32; D]) -> [f64; D] {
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
    along(best.0)
}

/// The documented probes of an anisotropic footprint (longer axis more than twice the shorter),
/// band by band: `(count per band, the bands' lookups)`.
fn probes<const D: usize, const K: usize>(
    footprint: &Footprint<D>,
    fb: &FootprintBands<K>,
    p: [f64; D],
) -> ([u32; K], Vec<BandProbes<D>>) {
    let Footprint::Differentials { dx, dy } = *footprint else {
        unreachable!()
    };
    let (longer, shorter) = scene::axes(&dx, &dy);
    let across = ACROSS * shorter;
    let major = major_axis(dx, dy);
    let mut counts = [0u32; K];
    let mut out = Vec::new();
    for b in fb.visible(across.log2() as f32) {
        let wavelength = (-f64::from(fb.bands().first_band() + b as i32)).exp2();
        let spacing = across.max(SPACING * wavelength);
        let n = ((longer / spacing).ceil().max(1.0)).min(f64::from(fb.max_anisotropy())) as u32;
        let s = if n == 1 {
            footprint.log2_width()
        } else {
            across.max(longer / f64::from(n)).log2() as f32
        };
        if fb.fade(b, s) == 0.0 {
            continue;
        }
        counts[b] = n;
        let points = (0..n)
            .map(|i| {
                let t = (f64::from(i) + 0.5) / f64::from(n) - 0.5;
                core::array::from_fn(|a| p[a] + t * major[a])
            })
            .collect();
        out.push(BandProbes { band: b, s, points });
    }
    (counts, out)
}

/// `fb` with band `b` alone (the others' weights zero, so it keeps its index and so its
/// decorrelation), and the factor that makes its value band `b`'s term in `fb`'s sum.
fn alone<const K: usize>(fb: &FootprintBands<K>, b: usize) -> (FootprintBands<K>, f64) {
    let mut w = [0.0f32; K];
    w[b] = 1.0;
    let bands = Bands::new(fb.bands().first_band(), w)
        .unwrap()
        .with_decorrelation(fb.bands().decorrelation());
    (
        FootprintBands::with_window(bands, fb.window()).with_max_anisotropy(fb.max_anisotropy()),
        f64::from(fb.bands().unit_weights()[b]),
    )
}

/// The one-lookup counts: 1 for every band shown at `s`.
fn isotropic<const K: usize>(fb: &FootprintBands<K>, s: f32) -> [u32; K] {
    core::array::from_fn(|b| u32::from(fb.visible(s).contains(&b)))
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
                    assert_eq!(one.lookups(&fp), isotropic(&one, s));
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
                    assert_eq!(many.lookups(&fp), isotropic(&many, s));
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

/// The documented value of a probed footprint: each band's mean over its lookups, summed.
fn reference<const D: usize, const K: usize>(
    fb: &FootprintBands<K>,
    probes: &[BandProbes<D>],
    mut value: impl FnMut([f64; D], &FootprintBands<K>, f32) -> f64,
) -> f64 {
    probes
        .iter()
        .map(|band| {
            let (one, factor) = alone(fb, band.band);
            let sum: f64 = band.points.iter().map(|&q| value(q, &one, band.s)).sum();
            factor * sum / band.points.len() as f64
        })
        .sum()
}

#[test]
fn each_band_is_the_mean_of_its_own_lookups() {
    let t2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 8).unwrap();
    let t3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 8).unwrap();
    let fb = FootprintBands::new(bands5());
    let mut points = Points(0xfeed);
    let (mut probed, mut differs) = (0, 0);
    for max in [2, 5, 16, 64] {
        let many = fb.with_max_anisotropy(max);
        for fp in some_differentials::<2>(&mut points).into_iter().take(60) {
            let p = [points.unit() * 30.0, points.unit() * 30.0 - 15.0];
            let lookups = many.lookups(&fp);
            let Footprint::Differentials { dx, dy } = fp else {
                unreachable!()
            };
            let (longer, shorter) = scene::axes(&dx, &dy);
            let (counts, at) = if longer > 2.0 * shorter {
                probes(&fp, &many, p)
            } else {
                ([0; 5], vec![])
            };
            if longer <= 2.0 * shorter || counts.iter().all(|&n| n <= 1) {
                assert_eq!(lookups, isotropic(&many, fp.log2_width()), "{fp:?}");
                continue;
            }
            assert_eq!(lookups, counts, "{fp:?}");
            let want = reference(&many, &at, |q, one, s| f64::from(t2.multiband(q, one, s)));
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
    let (counts, at) = probes(&flat, &many, p);
    assert_eq!(many.lookups(&flat), counts);
    assert!(counts.iter().any(|&n| n > 1), "{counts:?}");
    let mut out = [0.0f32];
    t3.fill(
        &[p][..],
        &Eval::footprint_on_surface(fp, normal, &many),
        &mut out,
    )
    .unwrap();
    let want = reference(&many, &at, |q, one, s| {
        f64::from(t3.multiband_projected(q, normal, one, s))
    });
    assert!(
        (f64::from(out[0]) - want).abs() < 1e-4,
        "{} vs {want}",
        out[0]
    );
    let curl = t3.curl_footprint(p, &flat, &many);
    for k in 0..3 {
        let want = reference(&many, &at, |q, one, s| {
            f64::from(t3.curl_footprint(q, &Footprint::Width(s.exp2()), one)[k])
        });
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
    let (counts, at) = probes(&fp4, &many, p4);
    assert_eq!(many.lookups(&fp4), counts);
    assert!(counts.iter().any(|&n| n > 1), "{counts:?}");
    assert!(at.iter().flat_map(|b| &b.points).all(|q| q[3] == 0.75));
    let want = reference(&many, &at, |q, one, s| f64::from(t4.multiband(q, one, s)));
    assert!((f64::from(t4.multiband_footprint(p4, &fp4, &many)) - want).abs() < 1e-4);
}

/// A grazing footprint `longer` long and `longer / 64` wide along a direction at 30 degrees.
fn grazing(longer: f32) -> Footprint<2> {
    let (c, s) = (0.866_025_4f32, 0.5f32);
    let shorter = longer / 64.0;
    Footprint::Differentials {
        dx: [c * shorter, s * shorter],
        dy: [-s * longer, c * longer],
    }
}

#[test]
fn bands_are_culled_across_probed_by_their_wavelength_and_coarse_ones_looked_up_once() {
    // Twelve bands, wavelengths 2^-(first_band + b) = 8, 4, ..., 2^-8.
    let fb = FootprintBands::new(Bands::new(-3, [1.0; 12]).unwrap()).with_max_anisotropy(16);
    let wavelength = |b: usize| (3.0 - b as f64).exp2();
    for longer in [0.75f32, 1.0, 2.0, 3.0] {
        let fp = grazing(longer);
        let lookups = fb.lookups(&fp);
        let (l, shorter) = (f64::from(longer), f64::from(longer) / 64.0);
        let across = (ACROSS * shorter).log2() as f32;
        for (b, &n) in lookups.iter().enumerate() {
            let λ = wavelength(b);
            if fb.fade(b, across) == 0.0 {
                // Finer than the width across: no lookup, so no weight.
                assert_eq!(n, 0, "band {b} at {longer}");
            } else if SPACING * λ >= l {
                // A quarter wavelength covers the pixel: one lookup.
                assert_eq!(n, 1, "band {b} at {longer}");
            } else if n == 0 {
                // Capped, and culled by the spacing of the cap.
                let s = (ACROSS * shorter).max(l / 16.0).log2() as f32;
                assert_eq!(fb.fade(b, s), 0.0, "band {b} at {longer}");
            } else {
                // Spaced by a quarter of its wavelength (no closer than the width across), the
                // fewest lookups that achieve it, or capped at 16.
                let want = (ACROSS * shorter).max(SPACING * λ);
                let spacing = l / f64::from(n);
                if n < 16 {
                    assert!(spacing <= want, "band {b}: {spacing} vs {want}");
                    assert!(l / f64::from(n - 1) > want, "band {b}: {n} too many");
                } else {
                    assert!(spacing >= want || l / 15.0 > want, "band {b}: {n}");
                }
            }
        }
        // The counts grow with the band up to the cap; some band of each kind is there (one
        // lookup while the coarsest band's quarter wavelength, 2, covers the pixel).
        assert!(
            lookups.windows(2).all(|w| w[1] >= w[0] || w[1] == 0),
            "{lookups:?}"
        );
        assert!(
            (lookups.contains(&1) || longer > 2.0) && lookups.contains(&16) && lookups.contains(&0),
            "{longer}: {lookups:?}"
        );
    }
    // A band looked up once at the centre is faded as the one lookup fades it: with the
    // coarse bands alone the probes are the isotropic lookup.
    let t = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3).unwrap();
    let coarse = FootprintBands::new(Bands::new(-3, [1.0, 0.5, 0.0, 0.0]).unwrap());
    let fp = grazing(1.0);
    for p in [[0.3f64, 0.7], [5.5, -2.25], [-7.0, 1.0]] {
        let (one, many) = (coarse, coarse.with_max_anisotropy(16));
        assert_eq!(many.lookups(&fp), [1, 1, 0, 0]);
        assert_eq!(
            t.multiband_footprint(p, &fp, &many).to_bits(),
            t.multiband_footprint(p, &fp, &one).to_bits()
        );
    }
}

#[test]
fn probes_of_one_band_are_within_the_midpoint_rules_bound_of_the_box_filter() {
    // One band, wavelength 1 (frequencies up to about 1 cycle per unit), seen through a pixel 4
    // units long and 1/64 wide: one lookup culls it (j = 2), the probes take 16 lookups a
    // quarter wavelength apart at full weight. Against the box filter of the pixel (a dense
    // midpoint sum), the midpoint rule with spacing d has, per frequency f along the axis, the
    // response sin(pi f L) / (n sin(pi f d)) against sin(pi f L) / (pi f L): an error of at
    // most (x / sin x - 1) times the truth's, x = pi f d. Wavelet noise keeps its energy below
    // twice its band's upper edge (nearly all of it), f d <= 1/2, so the error is at most
    // pi/2 - 1 = 0.571 of the truth's RMS, which is one lookup's error; the truth's box across
    // the pixel (1/16 wide, which the probes leave out) adds at most 1 - sinc(2 / 16) = 0.026
    // (sinc(x) = sin(pi x) / (pi x)).
    let t = Tile::<_, 32, 2>::generate(vec![0.0f32; 1024], 21).unwrap();
    let fb = FootprintBands::new(Bands::new(0, [1.0]).unwrap());
    let many = fb.with_max_anisotropy(16);
    let fp = grazing(4.0);
    assert_eq!(many.lookups(&fp), [16]);
    assert_eq!(fb.lookups(&fp), [0]);
    let Footprint::Differentials { dx, dy } = fp else {
        unreachable!()
    };
    let mut points = Points(0xb0c5);
    let (mut one, mut probed, mut n) = (0.0f64, 0.0f64, 0);
    let full = Footprint::Width(0.0);
    for _ in 0..150 {
        let p = [points.unit() * 32.0, points.unit() * 32.0];
        // The truth: 256 x 2 midpoints of the pixel's parallelogram.
        let mut truth = 0.0f64;
        for i in 0..256 {
            for j in 0..2 {
                let (u, v) = (
                    (f64::from(j) + 0.5) / 2.0 - 0.5,
                    (f64::from(i) + 0.5) / 256.0 - 0.5,
                );
                let q = [0, 1].map(|a| p[a] + u * f64::from(dx[a]) + v * f64::from(dy[a]));
                truth += f64::from(t.multiband_footprint(q, &full, &fb));
            }
        }
        truth /= 512.0;
        let iso = f64::from(t.multiband_footprint(p, &fp, &fb));
        assert_eq!(iso, 0.0);
        let got = f64::from(t.multiband_footprint(p, &fp, &many));
        one += (iso - truth).powi(2);
        probed += (got - truth).powi(2);
        n += 1;
    }
    let (one, probed) = ((one / n as f64).sqrt(), (probed / n as f64).sqrt());
    println!(
        "one band through a 64:1 pixel: RMS one lookup {one:.4}, probes {probed:.4} ({:.3}x)",
        probed / one
    );
    assert!(one > 0.05, "the truth keeps the band: {one}");
    let x = std::f64::consts::PI / 8.0;
    let bound = (std::f64::consts::FRAC_PI_2 - 1.0) + (1.0 - x.sin() / x);
    assert!(probed <= bound * one, "{probed} vs {one}");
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
            assert_eq!(many.lookups(&fp), isotropic(&many, fp.log2_width()));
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
    let view = Scene::horizon(FULL, FULL).sampled(SIZE, SIZE);
    let info = scene::pixel_info(&view);
    for gain in [scene::OCTAVE_GAIN, scene::FLAT_GAIN] {
        let bands = scene::bands_with_gain(gain);
        let truth = scene::render_truth(&view, &wavelet, &bands, TRUTH_PER_AXIS, threads);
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
            "weights x{gain:.3} per octave, {pixels} interior pixels: RMS {e1:.4} -> {e2:.4} \
             ({:.2}x); {thin_pixels} with anisotropy >= 8: {t1:.4} -> {t2:.4} ({:.2}x); band \
             evaluations {n1} -> {n2} ({:.2}x)",
            e2 / e1,
            t2 / t1,
            n2 as f64 / n1 as f64
        );
        assert!(
            thin_pixels > pixels / 5,
            "the view is not grazing enough: {thin_pixels}"
        );
        assert!(e2 <= 0.45 * e1, "{gain}: {e2} vs {e1}");
        assert!(t2 <= 0.5 * t1, "{gain}: {t2} vs {t1}");
        // The cost: measured 5.6x the band evaluations of one lookup in the example (within 4x
        // the time); the bound catches a rule that probes where it need not.
        assert!(n2 <= 7 * n1, "{gain}: {n2} vs {n1}");
        // Near-isotropic pixels cost what they did.
        let square: Vec<usize> = (0..info.len())
            .filter(|&i| info[i].surface.is_some() && info[i].anisotropy <= 2.0)
            .collect();
        for &i in &square {
            assert_eq!(before.values[i].to_bits(), after.values[i].to_bits());
        }
    }
}
