//! Where the tests look: an R_d low-discrepancy sequence, uniform unit vectors and a
//! SplitMix generator for tables of points (none of them the crate's own stream).

/// An R_d low-discrepancy sequence (Roberts) in `[0, 1)^K`, started at 0.2.
pub(crate) struct Rd<const K: usize>([f64; K]);

impl<const K: usize> Rd<K> {
    pub(crate) fn new() -> Self {
        // phi_K: the positive root of x^(K+1) = x + 1; the steps are its inverse powers.
        let mut phi = 2.0f64;
        for _ in 0..64 {
            phi = (1.0 + phi).powf(1.0 / (K as f64 + 1.0));
        }
        let mut g = 1.0;
        Rd(core::array::from_fn(|_| {
            g /= phi;
            g
        }))
    }

    pub(crate) fn point(&self, i: u64) -> [f64; K] {
        self.0.map(|a| {
            let v = 0.2 + a * (i as f64 + 1.0);
            v - v.floor()
        })
    }
}

/// A uniformly distributed unit vector from two uniforms.
pub(crate) fn sphere(u: f64, v: f64) -> [f64; 3] {
    let z = 2.0 * u - 1.0;
    let rho = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (std::f64::consts::TAU * v).sin_cos();
    [rho * c, rho * s, z]
}

/// A pseudo-random generator for tables of test points (not the crate's stream).
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}
