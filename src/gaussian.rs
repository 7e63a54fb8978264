//! Standard normal values from any [`Rng`], computed through `libm` so that the same generator
//! state gives the same bits on every platform (no platform `ln`, `sin` or `cos`).

use rand_core::Rng;

/// The stream a seed selects for [`Tile::generate`](crate::Tile::generate) (PCG's stream
/// parameter; it never changes, because changing it would change every tile).
pub const SEED_STREAM: u64 = 0x5761_7665_6c65_744e; // "WaveletN"

/// A stream of independent standard normal values: the Box–Muller transform in `f64`, two
/// values per pair of 53-bit uniforms, rounded to `f32`.
pub(crate) struct Gaussians<'a, R: Rng + ?Sized> {
    rng: &'a mut R,
    spare: Option<f32>,
}

impl<'a, R: Rng + ?Sized> Gaussians<'a, R> {
    pub(crate) fn new(rng: &'a mut R) -> Self {
        Gaussians { rng, spare: None }
    }

    /// The next value of the stream.
    #[inline]
    pub(crate) fn next_value(&mut self) -> f32 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        // u1 in (0, 1]: never zero, so the logarithm is finite (at most sqrt(2 * 53 ln 2) ~ 8.6).
        let u1 = ((self.rng.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64);
        let u2 = (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let radius = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(core::f64::consts::TAU * u2);
        self.spare = Some((radius * s) as f32);
        (radius * c) as f32
    }
}
