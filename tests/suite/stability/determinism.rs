//! Determinism: the fingerprints of tiles and sampled values are pinned.

use super::*;

/// The fingerprints of `wavelet_noise_testkit::determinism` (tile bits, variances, plain, gradient,
/// multiband and projected values at hard points), pinned. The same hashes must come out of
/// every build: `.ci/determinism.sh` compares debug, release and release with
/// `-C target-cpu=native`. A change here changes tiles or sampled values: a breaking change.
#[test]
fn determinism_golden_hashes() {
    let pinned = golden::FINGERPRINTS;
    let got = fingerprint::all();
    assert_eq!(got.len(), pinned.len());
    let mut differ = 0;
    for ((label, hash), (pl, ph)) in got.iter().zip(pinned.iter()) {
        assert_eq!(label, pl);
        if hash != ph {
            println!("stability: determinism: {label}: got {hash:016x}, pinned {ph:016x}");
            differ += 1;
        }
    }
    report(
        "determinism: fingerprints differing from the pinned ones",
        differ as f64,
        0.0,
    );
}
