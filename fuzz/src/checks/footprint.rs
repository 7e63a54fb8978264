//! Footprint-driven evaluation: fuzzed footprints and fade windows, the visible bands they
//! select and the values they give.

use super::evaluate::fixed;
use super::fills::three_bands;
use super::tiles::has_direction;
use super::*;
use wavelet_noise::Eval;

/// A footprint: a width, or differentials, each component often special; with `structured`,
/// a finite one of any shape from the crate's `Arbitrary` impl.
fn fuzzed_footprint<const D: usize>(input: &mut Bytes<'_>, structured: bool) -> Footprint<D> {
    if structured {
        input.structured()
    } else if input.u8().is_multiple_of(2) {
        Footprint::Width(input.f32_edgy())
    } else {
        Footprint::Differentials {
            dx: core::array::from_fn(|_| input.f32_edgy()),
            dy: core::array::from_fn(|_| input.f32_edgy()),
        }
    }
}

/// One of the named windows, or a fuzzed one (whose refusal is checked).
fn fuzzed_window(input: &mut Bytes<'_>) -> FadeWindow {
    match input.u8() % 4 {
        0 => FadeWindow::PAPER,
        1 => FadeWindow::WIDE,
        2 => FadeWindow::CENTRED,
        _ => {
            let (start, end) = (input.f32_edgy(), input.f32_edgy());
            let valid = start.is_finite() && end.is_finite() && start <= end;
            match FadeWindow::new(start, end) {
                Ok(w) => {
                    assert!(valid, "FadeWindow::new accepted {start}..{end}");
                    assert_eq!(
                        (w.start().to_bits(), w.end().to_bits()),
                        (start.to_bits(), end.to_bits())
                    );
                    w
                }
                Err(Error::InvalidFadeWindow) => {
                    assert!(!valid, "FadeWindow::new refused {start}..{end}");
                    FadeWindow::WIDE
                }
                Err(e) => panic!("FadeWindow::new: unexpected {e:?}"),
            }
        }
    }
}

/// `visible(log2_width)` is a prefix of the bands, and exactly those whose fade is not zero.
fn check_visible<const K: usize>(bands: &FootprintBands<K>, s: f32) {
    let visible = bands.visible(s);
    assert_eq!(visible.start, 0, "visible({s}) = {visible:?}");
    assert!(visible.end <= K, "visible({s}) = {visible:?} of {K}");
    for b in 0..K {
        let fade = bands.fade(b, s);
        assert!((0.0..=1.0).contains(&fade), "fade({b}, {s}) = {fade}");
        assert_eq!(
            b < visible.end,
            fade != 0.0,
            "band {b} at s = {s}: visible {visible:?}, fade {fade}, window {:?}",
            bands.window()
        );
    }
}

/// A coordinate that is usually a small multiple of 1/8 and sometimes anything.
pub(super) fn coordinate(input: &mut Bytes<'_>) -> f64 {
    if input.u8().is_multiple_of(4) {
        input.f64_edgy()
    } else {
        f64::from(input.u8() as i8) / 8.0
    }
}

/// The checks every footprint-driven value shares: finite, and 0 for a non-finite point.
fn check_footprint_value(v: f32, finite_point: bool, what: &str) {
    assert!(v.is_finite(), "{what}: {v}");
    if !finite_point {
        assert_eq!(v, 0.0, "{what}: non-finite point gave {v}");
    }
}

/// The anisotropy setting: a fuzzed probe count (0 and values past the cap too) is clamped to
/// `1..=MAX_ANISOTROPY`; `lookups` gives no band more lookups than allowed, and one lookup for
/// each band shown at `log2_width` (the isotropic lookup) wherever the footprint is a width,
/// not finite, zero or only one probe is allowed. Returns 1 where the lookups are the
/// isotropic one's, 2 otherwise.
fn probed<const K: usize, const D: usize>(
    input: &mut Bytes<'_>,
    fb: &FootprintBands<K>,
    footprint: &Footprint<D>,
) -> (FootprintBands<K>, u32) {
    let asked = match input.u8() % 4 {
        0 => u32::from(input.u8()),
        1 => input.u32(),
        _ => u32::from(input.u8() % 8),
    };
    let cap = wavelet_noise::MAX_ANISOTROPY;
    let many = fb.with_max_anisotropy(asked);
    assert_eq!(many.max_anisotropy(), asked.clamp(1, cap), "asked {asked}");
    let lookups = many.lookups(footprint);
    assert!(
        lookups.iter().all(|&n| n <= many.max_anisotropy()),
        "{lookups:?} lookups"
    );
    let s = footprint.log2_width();
    let weights = many.bands().unit_weights();
    let isotropic: [u32; K] =
        core::array::from_fn(|b| u32::from(weights[b] * many.fade(b, s) != 0.0));
    let plain = match footprint {
        Footprint::Width(_) => true,
        Footprint::Differentials { dx, dy } => {
            let all = || dx.iter().chain(dy);
            !all().all(|c| c.is_finite()) || all().all(|&c| c == 0.0)
        }
    };
    if plain || many.max_anisotropy() == 1 {
        assert_eq!(lookups, isotropic, "{footprint:?} took {lookups:?} lookups");
    }
    (many, if lookups == isotropic { 1 } else { 2 })
}

/// With probes: finite, 0 for a non-finite point, and one probe gives the isotropic bits.
fn check_probed_value(v: f32, isotropic: f32, count: u32, finite_point: bool, what: &str) {
    check_footprint_value(v, finite_point, what);
    if count == 1 {
        assert!(
            same_value(v, isotropic),
            "{what}: one probe gave {v}, the isotropic lookup {isotropic}"
        );
    }
}

fn check_curl_footprint<const N: usize>(
    input: &mut Bytes<'_>,
    tile: &Tile<Vec<f32>, N, 3>,
    p: [f64; 3],
    footprint: &Footprint<3>,
    bands: &FootprintBands<3>,
) {
    let v = tile.curl_footprint(p, footprint, bands);
    assert!(v.iter().all(|c| c.is_finite()), "curl_footprint {v:?}");
    let culled = bands.visible(footprint.log2_width()).is_empty();
    if !p.iter().all(|x| x.is_finite()) || culled {
        assert_eq!(v, [0.0; 3], "curl_footprint: nothing to show but {v:?}");
    }
    let single = tile.curl(p);
    assert!(single.iter().all(|c| c.is_finite()), "curl {single:?}");
    let (many, count) = probed(input, bands, footprint);
    let w = tile.curl_footprint(p, footprint, &many);
    assert!(
        w.iter().all(|c| c.is_finite()),
        "curl_footprint, probed {w:?}"
    );
    if !p.iter().all(|x| x.is_finite()) {
        assert_eq!(
            w, [0.0; 3],
            "curl_footprint, probed: non-finite point gave {w:?}"
        );
    }
    if count == 1 {
        for k in 0..3 {
            assert!(
                same_value(w[k], v[k]),
                "curl: one probe {w:?}, isotropic {v:?}"
            );
        }
    }
}

/// Fuzz the footprint-driven entry points (`multiband_footprint` in 2D and 3D,
/// `multiband_projected` at the footprint's `log2_width` in the surface's plane, `multiband` at a 4D
/// point with time, `curl_footprint`) and the
/// footprint arithmetic (`log2_width`, `in_plane`, `transfer`, `FadeWindow`, `visible`)
/// against fixed tiles. Besides no panic and finite output: `visible` is exactly the bands
/// with a non-zero fade, and with the paper's window every footprint-driven value equals the
/// `multiband` call at the footprint's `log2_width` bit for bit. Each case also runs with a fuzzed
/// `with_max_anisotropy` (the entry points above and the on-surface batch): the setting is
/// clamped to `1..=MAX_ANISOTROPY`, `lookups` never exceeds it, and one probe (one allowed,
/// a width, bad or zero differentials, a near-isotropic pixel) gives the isotropic bits.
/// The first byte picks the case (bits 0 and 1), rotated raw bands (bit 7) and structured
/// parameters (bit 6).
pub fn check_footprint(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    // Bit 6: the bands, the window and the footprints come from the crate's `Arbitrary`
    // impls (valid values of any shape: any first band in range, any finite weights, any
    // window including a hard cut, any finite footprint); raw parameters otherwise, aimed at
    // the edges and at invalid input (whose refusal is checked).
    let structured = tag & 0x40 != 0;
    let f = fixed();
    let (bands, window) = if structured {
        let bands: Bands<3> = input.structured();
        (bands, input.structured())
    } else {
        let bands = three_bands(&mut input, tag, 2);
        (bands, fuzzed_window(&mut input))
    };
    let fb = FootprintBands::with_window(bands, window);
    let paper = FootprintBands::with_window(bands, FadeWindow::PAPER);
    let s = input.f32_edgy();
    check_visible(&fb, s);
    check_visible(&paper, s);
    for b in 0..3 {
        // As values: at j = 0 exactly, Bands::fade clamps -0.0 and gives -0.0.
        let (a, b2) = (paper.fade(b, s), bands.fade(b, s));
        assert!(
            same_value(a, b2),
            "the paper's window is Bands::fade (band {b}, s = {s}): {a} vs {b2}"
        );
    }
    let p: [f64; 4] = core::array::from_fn(|_| coordinate(&mut input));
    let finite = |q: &[f64]| q.iter().all(|x| x.is_finite());
    match tag % 4 {
        0 => {
            let fp = fuzzed_footprint::<2>(&mut input, structured);
            let s = fp.log2_width();
            check_visible(&fb, s);
            let q = [p[0], p[1]];
            let v = f.d2.multiband_footprint(q, &fp, &fb);
            check_footprint_value(v, finite(&q), "multiband_footprint 2D");
            let v = f.d2.multiband_footprint(q, &fp, &paper);
            let want = f.d2.multiband(q, &bands, s);
            assert!(
                same_value(v, want),
                "2D paper window {v} vs multiband {want}"
            );
            let isotropic = f.d2.multiband_footprint(q, &fp, &fb);
            let (many, count) = probed(&mut input, &fb, &fp);
            let v = f.d2.multiband_footprint(q, &fp, &many);
            check_probed_value(
                v,
                isotropic,
                count,
                finite(&q),
                "multiband_footprint 2D, probed",
            );
            // One probe allowed is today's evaluation: multiband at the footprint's s.
            let one = f.d2.multiband_footprint(q, &fp, &fb.with_max_anisotropy(1));
            let want = f.d2.multiband(q, &fb, s);
            assert!(same_value(one, want), "one probe {one} vs multiband {want}");
        }
        1 => {
            let fp = fuzzed_footprint::<3>(&mut input, structured);
            let normal = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
            let q = [p[0], p[1], p[2]];
            check_visible(&fb, fp.in_plane(normal).log2_width());
            let v =
                f.d3.multiband_projected(q, normal, &fb, fp.in_plane(normal).log2_width());
            check_footprint_value(v, finite(&q), "footprint on a surface");
            if !has_direction(normal) {
                assert_eq!(v, 0.0, "no normal gave {v}");
            }
            if let Footprint::Width(_) = fp {
                // A width lies in every plane: the same s as the plain footprint.
                let v =
                    f.d3.multiband_projected(q, normal, &paper, fp.in_plane(normal).log2_width());
                let want = f.d3.multiband_projected(q, normal, &bands, fp.log2_width());
                assert!(
                    same_value(v, want),
                    "surface paper window {v} vs multiband_projected {want}"
                );
            }
            let v = f.d3.multiband_footprint(q, &fp, &paper);
            let want = f.d3.multiband(q, &bands, fp.log2_width());
            assert!(
                same_value(v, want),
                "3D paper window {v} vs multiband {want}"
            );
            // The transfer of a ray's differentials to the surface: an infinite width for a
            // ray along the surface or non-finite input, differentials otherwise.
            let direction = [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()];
            let dd = [
                [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
                [input.f32_edgy(), input.f32_edgy(), input.f32_edgy()],
            ];
            let distance = input.f32_edgy();
            let moved = Footprint::transfer(direction, dd, distance, normal);
            let facing: f64 = (0..3)
                .map(|i| f64::from(direction[i]) * f64::from(normal[i]))
                .sum();
            // Non-finite derivatives of the direction are non-finite input too (documented).
            let all_finite = direction.iter().chain(&normal).all(|c| c.is_finite())
                && dd.iter().flatten().all(|c| c.is_finite())
                && distance.is_finite();
            if !all_finite || facing == 0.0 || !facing.is_finite() {
                assert_eq!(moved, Footprint::Width(f32::INFINITY), "transfer {moved:?}");
            } else {
                assert!(
                    matches!(moved, Footprint::Differentials { .. }),
                    "transfer {moved:?}"
                );
            }
            let v =
                f.d3.multiband_projected(q, normal, &fb, moved.in_plane(normal).log2_width());
            check_footprint_value(v, finite(&q), "footprint on a surface, transferred");
            // The batch on a surface, with probes along the footprint in the surface's plane.
            let flat = moved.in_plane(normal);
            let (many, count) = probed(&mut input, &fb, &flat);
            let mut out = [0.0f32];
            f.d3.fill(
                &[q][..],
                &Eval::footprint_on_surface(moved, normal, &many),
                &mut out,
            )
            .expect("one point, one footprint, one normal");
            check_probed_value(
                out[0],
                v,
                count,
                finite(&q),
                "footprint on a surface, probed",
            );
            if !has_direction(normal) {
                assert_eq!(out[0], 0.0, "no normal gave {}", out[0]);
            }
            let isotropic = f.d3.multiband_footprint(q, &fp, &fb);
            let (many, count) = probed(&mut input, &fb, &fp);
            let v = f.d3.multiband_footprint(q, &fp, &many);
            check_probed_value(
                v,
                isotropic,
                count,
                finite(&q),
                "multiband_footprint 3D, probed",
            );
        }
        2 => {
            let fp = fuzzed_footprint::<3>(&mut input, structured);
            let q = [p[0], p[1], p[2]];
            let v =
                f.d4.multiband([q[0], q[1], q[2], p[3]], &fb, fp.log2_width());
            check_footprint_value(v, finite(&p), "footprint at a time");
            let v =
                f.d4.multiband([q[0], q[1], q[2], p[3]], &paper, fp.log2_width());
            let want = f.d4.multiband(p, &bands, fp.log2_width());
            assert!(
                same_value(v, want),
                "4D paper window {v} vs multiband {want}"
            );
            // At a time: the spatial footprint with zero time components.
            let fp4 = match fp {
                Footprint::Width(w) => Footprint::Width(w),
                Footprint::Differentials { dx, dy } => Footprint::Differentials {
                    dx: [dx[0], dx[1], dx[2], 0.0],
                    dy: [dy[0], dy[1], dy[2], 0.0],
                },
            };
            let isotropic = f.d4.multiband(p, &fb, fp4.log2_width());
            let (many, count) = probed(&mut input, &fb, &fp4);
            let v = f.d4.multiband_footprint(p, &fp4, &many);
            check_probed_value(
                v,
                isotropic,
                count,
                finite(&p),
                "footprint at a time, probed",
            );
        }
        _ => {
            let fp = fuzzed_footprint::<3>(&mut input, structured);
            let q = [p[0], p[1], p[2]];
            match input.u8() % 3 {
                0 => check_curl_footprint(&mut input, &f.d3, q, &fp, &fb),
                1 => check_curl_footprint(&mut input, &f.d3_huge, q, &fp, &fb),
                _ => check_curl_footprint(&mut input, &f.d3_tiny, q, &fp, &fb),
            }
        }
    }
}
