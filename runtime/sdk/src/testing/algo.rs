//! Small helpers for the algorithm crates' unit tests.

/// A small deterministic generator (xorshift), so tests depend neither on a rand crate
/// nor on its streams.
pub struct Xorshift(pub u64);

impl Xorshift {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [low, high).
    pub fn range(&mut self, low: f32, high: f32) -> f32 {
        low + (high - low) * self.uniform()
    }
}
