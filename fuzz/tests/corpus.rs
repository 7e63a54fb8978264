//! The fuzz targets' invariants on stable: every file of `fuzz/corpus/<target>/` goes through
//! the same `check_*` function the libFuzzer target calls (the fuzz crate's library,
//! `src/checks.rs` and `src/checks/`), so the committed corpora, crash reproducers included,
//! keep passing without nightly and without libFuzzer:
//! `cargo test -p wavelet-noise-fuzz --no-default-features`.

use wavelet_noise_fuzz as checks;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// Replay every file of one target's corpus; fail naming each file whose check panicked.
fn replay(target: &str, check: fn(&[u8])) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("corpus entry").path())
        .filter(|path| path.is_file())
        .collect();
    files.sort();
    assert!(
        files.len() >= 3,
        "{}: expected a seed corpus, found {} files",
        dir.display(),
        files.len()
    );
    let failed: Vec<String> = files
        .iter()
        .filter(|path| {
            let data = std::fs::read(path).expect("corpus file");
            catch_unwind(AssertUnwindSafe(|| check(&data))).is_err()
        })
        .map(|path| path.display().to_string())
        .collect();
    assert!(failed.is_empty(), "{target}: checks failed on {failed:#?}");
}

#[test]
fn corpus_filters() {
    replay("filters", checks::check_filters);
}

#[test]
fn corpus_tiles() {
    replay("tiles", checks::check_tiles);
}

#[test]
fn corpus_tiles3d() {
    replay("tiles3d", checks::check_tiles3d);
}

#[test]
fn corpus_evaluate() {
    replay("evaluate", checks::check_evaluate);
}

// The oracles of the filters target, against values read off the published taps by hand, so
// that a slip in the naive formulas cannot hide a slip in the crate.

#[test]
fn naive_downsample_of_a_delta_picks_single_taps() {
    // from = e_0 on a row of 40: to[i] = a[-2i] for the one k = 0 (or 40) in 2i-16 .. 2i+16.
    let mut from = vec![0.0f32; 40];
    from[0] = 1.0;
    let to = checks::naive_downsample(&from, 40, 1);
    assert_eq!(to.len(), 20);
    assert_eq!(to[0], 0.655340); // a[0]
    assert_eq!(to[1], 0.033979); // a[-2]
    assert_eq!(to[8], 0.000334); // a[-16]: k = 0 is the first tap of output 8
    assert_eq!(to[9], 0.0); // 2*9 - 16 = 2 > 0: out of reach
    assert_eq!(to[12], 0.0); // k = 40 would need a[16], past the half-open end
    assert_eq!(to[13], -0.001528); // k = 40: a[40 - 26] = a[14]
    assert_eq!(to[14], 0.003546); // a[12], the published asymmetric tap
    assert_eq!(to[19], -0.243780); // a[2]
}

#[test]
fn naive_downsample_reads_each_tap_once() {
    // On a row of exactly 32 every one of the 32 taps meets one element: a constant row gives
    // the sum of the taps, 0.999999 (up to 32 roundings in f32, each at most EPSILON / 2 of a
    // partial sum below 1.01). The published `k <= 2i + 16` would add a 33rd tap, at least
    // 0.000334 more.
    let to = checks::naive_downsample(&[1.0f32; 32], 32, 1);
    let taps: f64 = checks::PUBLISHED_ANALYSIS
        .iter()
        .map(|&a| f64::from(a))
        .sum();
    assert!(
        (taps - 0.999999).abs() < 1e-6,
        "published taps sum to {taps}"
    );
    let bound = 1e-6 + 32.0 * 0.505 * f64::from(f32::EPSILON);
    for v in to {
        assert!((f64::from(v) - 0.999999).abs() < bound, "{v}");
    }
    // With a stride, elements between the row's values are never read.
    let mut strided = vec![f32::NAN; 3 * 31 + 1];
    for j in 0..32 {
        strided[3 * j] = 1.0;
    }
    assert!(checks::naive_downsample(&strided, 32, 3)
        .iter()
        .all(|v| (f64::from(*v) - 0.999999).abs() < bound));
}

#[test]
fn naive_upsample_matches_the_refinement_by_hand() {
    assert_eq!(
        checks::naive_upsample(&[0.0, 4.0], 4, 1),
        [1.0, 3.0, 3.0, 1.0]
    );
    // n = 2: both taps of every output read the single coarse value.
    assert_eq!(checks::naive_upsample(&[8.0], 2, 1), [8.0, 8.0]);
    // n = 6, stride 2: to[i] = p[i - 2k] from[k mod 3] for k = i/2, i/2 + 1.
    let from = [4.0f32, f32::NAN, 8.0, f32::NAN, 16.0];
    let to = checks::naive_upsample(&from, 6, 2);
    assert_eq!(to, [5.0, 7.0, 10.0, 14.0, 13.0, 7.0]);
}

// Found by the tiles3d target (corpus file `from-n4-max-checkerboard`): a tile of coefficients
// near MAX_COEFFICIENT is accepted and evaluates to finite values, but its variance, a mean of
// squares, does not fit in f32. The accessors now document `+inf` for that case.
#[test]
fn huge_coefficients_overflow_only_the_variance_accessors() {
    use wavelet_noise::{Bands, Tile, MAX_COEFFICIENT};
    let checkerboard = |m: f32| -> Vec<f32> {
        (0..64usize)
            .map(|i| {
                if (i ^ (i >> 2) ^ (i >> 4)) & 1 == 0 {
                    m
                } else {
                    -m
                }
            })
            .collect()
    };
    let bands = Bands::new(-2, [1.0, 0.5]).unwrap();
    let huge = Tile::<_, 4, 3>::from_coefficients(checkerboard(MAX_COEFFICIENT)).unwrap();
    assert_eq!(huge.variance(), f32::INFINITY);
    assert_eq!(huge.projected_variance(), f32::INFINITY);
    let p = [0.3f32, 1.7, 2.2];
    assert!(huge.sample(p).is_finite());
    assert!(huge.multiband(p, &bands, f32::NEG_INFINITY).is_finite());
    assert!(huge
        .multiband_projected(p, [0.0, 0.6, 0.8], &bands, f32::NEG_INFINITY)
        .is_finite());
    // Below sqrt(f32::MAX) the plain variance is finite, and scales with the square.
    let big = Tile::<_, 4, 3>::from_coefficients(checkerboard(1.0e19)).unwrap();
    let unit = Tile::<_, 4, 3>::from_coefficients(checkerboard(1.0)).unwrap();
    let ratio = f64::from(big.variance()) / f64::from(unit.variance());
    assert!((ratio / 1.0e38 - 1.0).abs() < 1e-5, "{ratio:e}");
}

// Found by the evaluate target (corpus file `k0-first-band-i32-max-exponent-overflow`): an empty
// band set accepts any `first_band`, and `Bands::exponent(0)` computed `i32::MAX + 0 + 1`,
// which panics with overflow checks on. It now saturates past the last band.
#[test]
fn band_exponent_never_overflows() {
    use wavelet_noise::{Bands, MAX_BAND};
    let empty = Bands::<0>::new(i32::MAX, []).unwrap();
    assert_eq!(empty.exponent(0), i32::MAX);
    assert_eq!(
        Bands::<0>::new(i32::MIN, []).unwrap().exponent(0),
        i32::MIN + 1
    );
    let bands = Bands::new(MAX_BAND - 2, [1.0, 1.0]).unwrap();
    assert_eq!(
        (bands.exponent(0), bands.exponent(1)),
        (MAX_BAND - 1, MAX_BAND)
    );
    assert_eq!(bands.exponent(usize::MAX), i32::MAX);
}

#[test]
fn fills_corpus() {
    replay("fills", checks::check_fills);
}

#[test]
fn footprint_corpus() {
    replay("footprint", checks::check_footprint);
}

#[test]
fn distribution_corpus() {
    replay("distribution", checks::check_distribution);
}

#[test]
fn raw_corpus() {
    replay("raw", checks::check_raw);
}
