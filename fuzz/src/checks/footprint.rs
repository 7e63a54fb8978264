//! Footprint-driven evaluation: fuzzed footprints and fade windows, the visible bands they
//! select and the values they give.

use super::evaluate::fixed;
use super::fills::three_bands;
use super::tiles::has_direction;
use super::*;

/// A footprint: a width, or differentials, each component often special.
fn fuzzed_footprint<const D: usize>(input: &mut Bytes<'_>) -> Footprint<D> {
    if input.u8().is_multiple_of(2) {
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

/// `visible(s)` is a prefix of the bands, and exactly those whose fade is not zero.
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

fn check_curl_footprint<const N: usize>(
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
}

/// Fuzz the footprint-driven entry points (`sample_footprint` in 2D and 3D,
/// `multiband_projected` at the footprint's `s` in the surface's plane, `multiband` at a 4D
/// point with time, `curl_footprint`) and the
/// footprint arithmetic (`log2_width`, `in_plane`, `transfer`, `FadeWindow`, `visible`)
/// against fixed tiles. Besides no panic and finite output: `visible` is exactly the bands
/// with a non-zero fade, and with the paper's window every footprint-driven value equals the
/// `multiband` call at the footprint's `s` bit for bit.
pub fn check_footprint(data: &[u8]) {
    let mut input = Bytes::new(data);
    let tag = input.u8();
    let f = fixed();
    let bands = three_bands(&mut input, tag, 2);
    let window = fuzzed_window(&mut input);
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
            let fp = fuzzed_footprint::<2>(&mut input);
            let s = fp.log2_width();
            check_visible(&fb, s);
            let q = [p[0], p[1]];
            let v = f.d2.sample_footprint(q, &fp, &fb);
            check_footprint_value(v, finite(&q), "sample_footprint 2D");
            let v = f.d2.sample_footprint(q, &fp, &paper);
            let want = f.d2.multiband(q, &bands, s);
            assert!(
                same_value(v, want),
                "2D paper window {v} vs multiband {want}"
            );
        }
        1 => {
            let fp = fuzzed_footprint::<3>(&mut input);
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
            let v = f.d3.sample_footprint(q, &fp, &paper);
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
            let all_finite =
                direction.iter().chain(&normal).all(|c| c.is_finite()) && distance.is_finite();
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
        }
        2 => {
            let fp = fuzzed_footprint::<3>(&mut input);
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
        }
        _ => {
            let fp = fuzzed_footprint::<3>(&mut input);
            let q = [p[0], p[1], p[2]];
            match input.u8() % 3 {
                0 => check_curl_footprint(&f.d3, q, &fp, &fb),
                1 => check_curl_footprint(&f.d3_huge, q, &fp, &fb),
                _ => check_curl_footprint(&f.d3_tiny, q, &fp, &fb),
            }
        }
    }
}
