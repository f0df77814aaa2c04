//! `lidar-sim`: a LiDAR scene simulator with per-point ground truth, for training and
//! evaluating a mobile robot's human-detection pipeline (ground removal, background
//! subtraction, clustering, a human / non-human classifier, tracking) without recorded
//! data. A Velodyne VLP-16 (by default) scans a room with walking people, carts and
//! person-sized static things; occlusion comes from ray casting (nearest hit wins).
//!
//! Layers, each a plain library: [`geometry`] (shapes and ray hits), [`path`] (where movers
//! go), [`body`] (what people, carts and hard negatives are made of), [`scene`] (floor,
//! walls, furniture), [`scan`] (the sensor), [`scenario`] (the catalogue), [`sim`] (frames);
//! `node` adapts [`Simulator`] to the runtime as kind `lidar-sim`.

pub mod body;
pub mod config;
pub mod geometry;
mod node;
pub mod outdoor;
pub mod path;
pub mod scan;
pub mod scenario;
pub mod scene;
pub mod sim;

pub use config::LidarSimConfig;
pub use node::LidarSim;
pub use sim::{Frame, Simulator};

use runtime_sdk::schemas::PointCloud;

runtime_sdk::export_nodes!(node::LidarSim);

/// The dense preset behind [`bench_frame`]: a 64-laser scan (−25° to +15°, 0.18° steps;
/// HDL-64-like) of the `crowd` scenario.
pub fn bench_config(seed: u64) -> LidarSimConfig {
    LidarSimConfig {
        scenario: "crowd".into(),
        seed,
        rings: 64,
        elevation_min_deg: -25.0,
        elevation_max_deg: 15.0,
        azimuth_resolution_deg: 0.18,
        ..LidarSimConfig::default()
    }
}

/// A dense frame of about 120,000 points (frame 0 of [`bench_config`]) for benchmarks of
/// voxel → ground → cluster stages.
pub fn bench_frame(seed: u64) -> PointCloud {
    // The preset is a constant config; a test checks that it validates.
    let sim = Simulator::new(bench_config(seed)).expect("bench_config is valid");
    sim.frame(0).expect("frame 0 exists").cloud
}

#[cfg(test)]
mod tests;
