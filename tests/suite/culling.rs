//! Monotone culling, as properties over random finite footprints of any magnitude (a
//! log-uniform scale from 1e-30 to 3e38, any sign): a larger footprint never shows more bands
//! than a smaller one.
//!
//! Each property compares a footprint with the same footprint made `k > 1` times larger and
//! asserts that `Footprint::log2_width` does not decrease and that, through
//! `FootprintBands`, the visible range does not grow and no band's fade weight rises. The
//! footprints are widths, differentials, differentials taken into a plane (`in_plane`), and
//! differentials transferred to a surface at a larger distance (`transfer`). Any of these
//! fails if `s` ever decreases with the size of the footprint (a rounding slip in the singular
//! value, a cancellation in the plane, an overflow turned into a smaller value) or if the
//! culling of `visible` and `fade` stops being monotone in `s`.
//!
//! `k` is at least 1.001: the differentials are `f32`, so each component of `k · dx` rounds
//! on its own (relative error 2^-24), which a factor nearer 1 could undo; the properties are
//! about sizes, not about the last bit.

use proptest::prelude::*;
use wavelet_noise::{Bands, FadeWindow, Footprint, FootprintBands};

fn windows() -> [FadeWindow; 4] {
    [
        FadeWindow::PAPER,
        FadeWindow::WIDE,
        FadeWindow::CENTRED,
        FadeWindow::new(-3.5, -3.5).unwrap(),
    ]
}

/// Bands around the footprint's scale: `first_band` near `-log2(scale)`, where the culling
/// decides, clamped to the valid range.
fn bands_for(scale: f64) -> Bands<6> {
    let first = (-scale.log2()).round().clamp(-120.0, 120.0) as i32 - 3;
    Bands::new(first, [1.0, 0.8, 0.6, 0.45, 0.3, 0.2]).unwrap()
}

/// The culling of `s_large` shows no more than that of `s_small`, in every window.
fn shows_no_more(bands: Bands<6>, s_small: f32, s_large: f32) -> Result<(), TestCaseError> {
    prop_assert!(
        s_large >= s_small,
        "log2_width fell from {s_small} to {s_large}"
    );
    for window in windows() {
        let fb = FootprintBands::with_window(bands, window);
        let (small, large) = (fb.visible(s_small), fb.visible(s_large));
        prop_assert!(
            large.end <= small.end,
            "{window:?}: s {s_large} shows {large:?}, s {s_small} shows {small:?}"
        );
        for b in 0..6 {
            let (w_small, w_large) = (fb.fade(b, s_small), fb.fade(b, s_large));
            prop_assert!(
                w_large <= w_small,
                "{window:?} band {b}: fade {w_large} at s {s_large} above {w_small} at {s_small}"
            );
        }
    }
    Ok(())
}

/// A magnitude, log-uniform from 1e-30 to 3e38.
fn scale() -> impl Strategy<Value = f64> {
    (-30.0f64..38.477).prop_map(|e| 10f64.powf(e))
}

/// A factor above 1, log-uniform from 1.001 to 1e6.
fn factor() -> impl Strategy<Value = f64> {
    (0.000_434f64..6.0).prop_map(|e| 10f64.powf(e))
}

/// Differentials of magnitude about `scale`, any signs: the first component of `dx` is at
/// least half of `scale` in magnitude, so a subnormal component never decides the size.
fn differentials<const D: usize>() -> impl Strategy<Value = (f64, [f32; D], [f32; D])> {
    (
        scale(),
        0.5f64..1.0,
        any::<bool>(),
        prop::array::uniform6(-1.0f64..1.0),
    )
        .prop_map(|(scale, lead, negative, rest)| {
            let lead = if negative { -lead } else { lead };
            let dx = core::array::from_fn(|i| {
                let c = if i == 0 { lead } else { rest[i] };
                (c * scale) as f32
            });
            let dy = core::array::from_fn(|i| (rest[3 + i] * scale) as f32);
            (scale, dx, dy)
        })
}

fn times<const D: usize>(v: [f32; D], k: f64) -> [f32; D] {
    v.map(|c| (f64::from(c) * k) as f32)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn a_wider_width_shows_no_more_bands(scale in scale(), negative in any::<bool>(), k in factor()) {
        let w = if negative { -scale } else { scale } as f32;
        let wide = (f64::from(w) * k) as f32;
        let (s_small, s_large) = (Footprint::<3>::Width(w).log2_width(), Footprint::<3>::Width(wide).log2_width());
        shows_no_more(bands_for(scale), s_small, s_large)?;
    }

    #[test]
    fn larger_differentials_show_no_more_bands((scale, dx, dy) in differentials::<3>(), k in factor()) {
        let small = Footprint::Differentials { dx, dy };
        let large = Footprint::Differentials { dx: times(dx, k), dy: times(dy, k) };
        shows_no_more(bands_for(scale), small.log2_width(), large.log2_width())?;
        // In 2D too.
        let small2 = Footprint::Differentials { dx: [dx[0], dx[1]], dy: [dy[0], dy[1]] };
        let large2 = Footprint::Differentials { dx: [times(dx, k)[0], times(dx, k)[1]], dy: [times(dy, k)[0], times(dy, k)[1]] };
        shows_no_more(bands_for(scale), small2.log2_width(), large2.log2_width())?;
    }

    #[test]
    fn larger_differentials_in_a_plane_show_no_more_bands(
        (scale, dx, dy) in differentials::<3>(),
        k in factor(),
        normal in prop::array::uniform3(-1.0f32..1.0),
        normal_scale in -30i32..30,
    ) {
        let normal = normal.map(|c| c * 2f32.powi(normal_scale));
        let small = Footprint::Differentials { dx, dy }.in_plane(normal);
        let large = Footprint::Differentials { dx: times(dx, k), dy: times(dy, k) }.in_plane(normal);
        let s_small = small.log2_width();
        // A footprint almost along the normal leaves only rounding in the plane, which
        // scaling does not order: the in-plane part is kept at least 2^-10 of the whole.
        prop_assume!(s_small >= Footprint::Differentials { dx, dy }.log2_width() - 10.0);
        shows_no_more(bands_for(scale), s_small, large.log2_width())?;
    }

    #[test]
    fn a_farther_surface_shows_no_more_bands(
        direction in prop::array::uniform3(-1.0f32..1.0),
        d_direction in prop::array::uniform2(prop::array::uniform3(-1.0f32..1.0)),
        pixel in scale(),
        distance in scale(),
        k in factor(),
        normal in prop::array::uniform3(-1.0f32..1.0),
    ) {
        // Derivatives of the direction of magnitude `pixel`, at a distance of any magnitude
        // (their product may leave f32 in either direction, as a renderer's can).
        let dd = d_direction.map(|v| v.map(|c| (f64::from(c) * pixel) as f32));
        let (near, far) = (distance as f32, (distance * k) as f32);
        let small = Footprint::transfer(direction, dd, near, normal);
        let large = Footprint::transfer(direction, dd, far, normal);
        shows_no_more(bands_for(pixel * distance), small.log2_width(), large.log2_width())?;
    }
}

/// The properties above can fail: a footprint made smaller, or the culling read the wrong
/// way round, trips `shows_no_more`.
#[test]
fn the_comparison_rejects_a_footprint_that_shows_more() {
    let bands = bands_for(1.0);
    assert!(shows_no_more(bands, 0.0, -1.0).is_err());
    // Same `s` order but a window that shows more at the larger `s` cannot exist; the
    // visible ranges of two `s` in the wrong order differ in the paper's window.
    let fb = FootprintBands::with_window(bands, FadeWindow::PAPER);
    assert!(fb.visible(-4.0).end > fb.visible(4.0).end);
}
