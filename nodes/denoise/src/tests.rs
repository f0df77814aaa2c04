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

pub(crate) use runtime_sdk::testing::algo::Xorshift;
