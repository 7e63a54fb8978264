//! What the integration tests share, from the test kit crate. Each test binary uses a subset.
#![allow(unused_imports)]

pub use wavelet_noise_testkit::golden::{self, fnv1a, GoldenTile};
pub use wavelet_noise_testkit::reference::*;
pub use wavelet_noise_testkit::rng::Points;
pub use wavelet_noise_testkit::spectrum::energy_below_band;
