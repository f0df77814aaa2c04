//! The simulated frames the study scores: points, truth labels and objects per frame.

use node_eval::evaluator::scenario_type;
use node_radar_sim::{SimConfig, Simulator};
use runtime_sdk::schemas::Class;
use std::collections::BTreeMap;

pub struct Frame {
    pub scene: String,
    /// `above-p1` … for the drone-above-head scenes (gap 0.3 / 0.75 / 1.2 m), else empty.
    pub above: String,
    pub points: Vec<[f32; 3]>,
    pub truth: Vec<i32>,
    /// id → (class, truth position).
    pub objects: BTreeMap<i32, (Class, [f32; 3])>,
}

pub fn simulate(scenario: &str, frames: u64) -> Vec<Frame> {
    let sim = Simulator::new(SimConfig {
        scenario: scenario.into(),
        frames,
        ..SimConfig::default()
    })
    .expect("sim config");
    (0..sim.total_frames())
        .map(|seq| {
            let f = sim.frame(seq).expect("in range");
            Frame {
                scene: scenario_type(&f.truth.scenario),
                above: if f.truth.scenario.starts_with("above-") {
                    f.truth.scenario[..8].to_string()
                } else {
                    String::new()
                },
                points: f.cloud.points.iter().map(|p| [p.x, p.y, p.z]).collect(),
                truth: f.truth.point_labels,
                objects: f
                    .truth
                    .objects
                    .iter()
                    .map(|o| (o.id as i32, (o.class, o.position)))
                    .collect(),
            }
        })
        .collect()
}
