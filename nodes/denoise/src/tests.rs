//! Unit tests, one file per module. Helpers shared by several live here.

use runtime_sdk::schemas::Point;

mod align;
mod clutter;
mod config;
mod denoiser;
mod gate;
mod node;
mod outlier;
mod pipeline;
mod voxel;

/// A point at (x, y, z) with doppler `v` and power 10.
pub(crate) fn at(x: f32, y: f32, z: f32, v: f32) -> Point {
    Point {
        x,
        y,
        z,
        v,
        power: 10.0,
    }
}

/// A small deterministic generator (xorshift), so no test depends on a rand crate.
pub(crate) struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub(crate) fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}
