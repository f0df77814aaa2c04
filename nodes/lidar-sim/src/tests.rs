mod config;
mod geometry;
mod node;
mod outdoor;
mod path;
mod sim;

use crate::{LidarSimConfig, Simulator};

/// A simulator for one scenario, coarse enough for debug-build tests unless `resolution`
/// says otherwise.
fn sim_with(scenario: &str, resolution: f32, tweak: impl FnOnce(&mut LidarSimConfig)) -> Simulator {
    let mut config = LidarSimConfig {
        scenario: scenario.into(),
        azimuth_resolution_deg: resolution,
        ..LidarSimConfig::default()
    };
    tweak(&mut config);
    Simulator::new(config).expect("valid test config")
}
