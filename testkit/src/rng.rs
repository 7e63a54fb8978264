//! The small deterministic generator every test and measurement draws its points from
//! (xorshift64*), written once.

/// xorshift64*: a small deterministic generator for test points. The state must not be 0.
#[derive(Clone, Debug)]
pub struct Points(pub u64);

impl Points {
    /// The next 64 bits of the stream.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// The next value, uniform in `[0, 1)` (the top 53 bits of [`next_u64`](Self::next_u64)).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next value, uniform in `[-1, 1)`, as `f32`.
    pub fn signed(&mut self) -> f32 {
        (self.unit() * 2.0 - 1.0) as f32
    }

    /// The next integer, uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.unit() * n as f64) as usize
    }
}
