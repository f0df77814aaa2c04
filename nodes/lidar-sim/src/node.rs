//! Thin adapter from [`Simulator`] to the node ABI.

use crate::config::{CONFIG_DOCS, LidarSimConfig};
use crate::sim::Simulator;
use runtime_sdk::prelude::*;
use runtime_sdk::progress::FrameProgress;

pub struct LidarSim {
    sim: Simulator,
    seq: u64,
    progress: Option<FrameProgress>,
}

impl Node for LidarSim {
    type Config = LidarSimConfig;
    const KIND: &'static str = "lidar-sim";
    const DESCRIPTION: &'static str = "VLP-16-style LiDAR scene: walking people, carts, person-sized hard negatives in a room or outdoor streets, campus, car park with poles, trees, cars, bicycles, fences; per-point truth";

    fn outputs() -> Vec<Port> {
        vec![
            Port::of::<PointCloud>("cloud"),
            Port::of::<GroundTruth>("truth"),
        ]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        CONFIG_DOCS.to_vec()
    }
    fn validate(config: &LidarSimConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: LidarSimConfig) -> Result<Self, NodeError> {
        let show = config.progress;
        let sim = Simulator::new(config).map_err(NodeError::new)?;
        let progress = FrameProgress::new(show, "lidar-sim", sim.total_frames());
        Ok(LidarSim {
            sim,
            seq: 0,
            progress,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(frame) = self.sim.frame(self.seq) else {
            return Ok(Poll::Done);
        };
        let starts_scenario = self.seq.is_multiple_of(self.sim.config().frames);
        out.send("cloud", &frame.cloud)?;
        out.send("truth", &frame.truth)?;
        self.seq += 1;
        if let Some(bar) = &self.progress {
            bar.frame(starts_scenario.then_some(frame.truth.scenario));
        }
        Ok(Poll::Ready)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        if let Some(bar) = self.progress.take() {
            bar.finish(self.seq, self.sim.scenarios().len());
        }
        Ok(())
    }
}
