//! Error bounds and their measurement: the `f32` unit roundoff, a report that prints a
//! class's worst error next to its bound and asserts it, a running maximum for property
//! closures, and neighbouring floats.

use super::*;

/// The unit roundoff of `f32`, `2^-24`.
pub(crate) const U: f64 = f32::EPSILON as f64 / 2.0;

/// Print a class's worst error next to its bound and assert the bound.
pub(crate) fn report(class: &str, worst: f64, bound: f64) {
    println!("stability: {class:<58} worst {worst:<10.3e} bound {bound:.3e}");
    assert!(
        worst <= bound,
        "{class}: worst error {worst:e} exceeds the bound {bound:e}"
    );
}

/// A running maximum of non-negative `f64` that property closures can update.
pub(crate) struct Worst(AtomicU64);

impl Worst {
    pub(crate) const fn new() -> Self {
        Worst(AtomicU64::new(0))
    }
    pub(crate) fn see(&self, x: f64) {
        assert!(
            x >= 0.0 && !x.is_nan(),
            "error measure {x} is not a number >= 0"
        );
        // For non-negative floats the bit patterns order like the values.
        self.0.fetch_max(x.to_bits(), Ordering::Relaxed);
    }
    pub(crate) fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }
}

pub(crate) fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    })
}

pub(crate) fn generate<const N: usize, const D: usize>(seed: u64) -> Tile<Vec<f32>, N, D> {
    let len = wavelet_noise::tile_len(N, D).unwrap();
    Tile::generate(vec![0.0f32; len], seed).unwrap()
}

pub(crate) fn max_abs(c: &[f32]) -> f64 {
    c.iter().fold(0.0f64, |m, &x| m.max(f64::from(x).abs()))
}

pub(crate) fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

pub(crate) fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

pub(crate) fn next_up32(x: f32) -> f32 {
    if x.is_nan() || x == f32::INFINITY {
        x
    } else if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    }
}

pub(crate) fn next_down32(x: f32) -> f32 {
    -next_up32(-x)
}
