//! Every evaluation path of `f64` points is pinned: the hashes of `wavelet_noise_testkit::modes`
//! (each mode's values at hard points on the pinned tiles) against `golden::MODES`. A change
//! here changes what users' code evaluates: a breaking change. The failure names every mode
//! that moved, so a change says which path it touched.

use wavelet_noise_testkit::{golden, modes};

#[test]
fn every_mode_is_pinned() {
    let got = modes::all();
    let pinned = &golden::MODES;
    let mut problems = Vec::new();
    for (i, (name, _)) in got.iter().enumerate() {
        if got[..i].iter().any(|(n, _)| n == name) {
            problems.push(format!("{name}: computed twice"));
        }
    }
    for (name, hash) in &got {
        match pinned.iter().find(|(n, _)| n == name) {
            None => problems.push(format!("{name}: not pinned (got {hash:016x})")),
            Some((_, p)) if p != hash => {
                problems.push(format!("{name}: got {hash:016x}, pinned {p:016x}"))
            }
            Some(_) => {}
        }
    }
    for (name, _) in pinned {
        if !got.iter().any(|(n, _)| n == name) {
            problems.push(format!("{name}: pinned but no longer computed"));
        }
    }
    for problem in &problems {
        println!("modes: {problem}");
    }
    assert!(
        problems.is_empty(),
        "{} of {} pinned modes moved:\n{}",
        problems.len(),
        pinned.len(),
        problems.join("\n")
    );
}
