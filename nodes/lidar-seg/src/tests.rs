//! Unit tests, one file per module. Helpers shared by several live here.

use runtime_sdk::schemas::Point;

/// A point at (x, y, z), v 0, power 1.
pub(crate) fn at(x: f32, y: f32, z: f32) -> Point {
    Point {
        x,
        y,
        z,
        v: 0.0,
        power: 1.0,
    }
}

/// A small deterministic generator (xorshift), so tests do not depend on rand's streams.
pub(crate) struct Xorshift(pub u64);

impl Xorshift {
    /// Uniform in [0, 1).
    pub(crate) fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [low, high).
    pub(crate) fn range(&mut self, low: f32, high: f32) -> f32 {
        low + (high - low) * self.next()
    }
}

mod background;
mod candidates;
mod config;
mod euclidean;
mod join;
mod node;
mod normals;
mod range_aware;
mod ransac;
mod region_growing;
mod scene;
mod stage;
