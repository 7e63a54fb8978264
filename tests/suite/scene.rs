//! The acceptance test of `examples/scene.rs` at a smaller size: 96x96 of the 512x512 view's
//! pixels, spread evenly over it (so every pixel has the footprint it has in the example), with
//! 8x8 truth samples per pixel. The footprint-culled rendering has at most 0.6 times the RMS
//! error of the full-band one against the supersampled truth, with at least 3 times fewer band
//! evaluations; the default fade window beats the paper's; and culling white-coefficient bands
//! (not band-limited) is worse than culling wavelet bands.

use wavelet_noise_testkit::scene;

use scene::{Lookup, Scene, Textures};
use wavelet_noise::FadeWindow;

const FULL: usize = 512;
const SIZE: usize = 96;
const TRUTH_PER_AXIS: usize = 8;

#[test]
fn footprint_culling_beats_full_band_at_a_third_of_the_cost() {
    let threads = scene::threads();
    let wavelet = Textures::wavelet(2005);
    let white = Textures::white(2005);
    let bands = scene::bands();
    let view = Scene::horizon(FULL, FULL).sampled(SIZE, SIZE);

    let truth = scene::render_truth(&view, &wavelet, &bands, TRUTH_PER_AXIS, threads);
    let white_truth = scene::render_truth(&view, &white, &bands, TRUTH_PER_AXIS, threads);
    let interior = |i: usize| truth.interior[i];
    let error = |tex: &Textures, truth: &[f32], lookup: Lookup| {
        let r = scene::render(&view, tex, &bands, lookup, threads);
        scene::rms(&r.values, truth, interior)
    };

    let ours = Lookup::Culled(FadeWindow::default());
    let (full, pixels) = error(&wavelet, &truth.values, Lookup::FullBand);
    let (culled, _) = error(&wavelet, &truth.values, ours);
    let (paper, _) = error(&wavelet, &truth.values, Lookup::Culled(FadeWindow::PAPER));
    let (white_culled, _) = error(&white, &white_truth.values, ours);
    let full_evals = scene::evaluations(&view, &bands, Lookup::FullBand);
    let ours_evals = scene::evaluations(&view, &bands, ours);
    println!(
        "{pixels} interior pixels; RMS full {full:.4}, ours {culled:.4} ({:.2}x), paper window \
         {paper:.4}, white culled {white_culled:.4}; band evaluations {} -> {} ({:.2}x fewer)",
        culled / full,
        full_evals.total(),
        ours_evals.total(),
        full_evals.total() as f64 / ours_evals.total() as f64
    );

    // The scene is what it claims: mostly plane, some sphere, some sky.
    assert!(pixels > SIZE * SIZE / 3, "{pixels}");
    assert!(full_evals.sphere > 0 && ours_evals.sphere > 0);
    assert_eq!(
        full_evals.total(),
        (scene::BANDS
            * scene::pixel_info(&view)
                .iter()
                .filter(|p| p.surface.is_some())
                .count()) as u64
    );

    assert!(culled <= 0.6 * full, "ours {culled} vs full band {full}");
    assert!(
        3 * ours_evals.total() <= full_evals.total(),
        "{} vs {}",
        ours_evals.total(),
        full_evals.total()
    );
    assert!(culled < paper, "default window {culled} vs paper's {paper}");
    assert!(
        white_culled > culled,
        "white culled {white_culled} vs wavelet culled {culled}"
    );
}
