//! Thin adapter from [`Simulator`] to the node ABI.

use crate::config::{CONFIG_DOCS, LidarSimConfig};
use crate::sim::Simulator;
use runtime_sdk::prelude::*;
use runtime_sdk::progress::FrameSource;

pub struct LidarSim {
    sim: Simulator,
    source: FrameSource,
}

impl Node for LidarSim {
    node_spec!(config: LidarSimConfig, kind: "lidar-sim",
        description: "VLP-16-style LiDAR scene: walking people, carts, person-sized hard negatives in a room or outdoor streets, campus, car park with poles, trees, cars, bicycles, fences; per-point truth",
        outputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth")],
        docs: CONFIG_DOCS, validate: validate);
    fn new(config: LidarSimConfig) -> Result<Self, NodeError> {
        let show = config.progress;
        let sim = Simulator::new(config).map_err(NodeError::new)?;
        let source = FrameSource::new(show, "lidar-sim", sim.total_frames());
        Ok(LidarSim { sim, source })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(frame) = self.sim.frame(self.source.seq) else {
            return Ok(Poll::Done);
        };
        let starts_scenario = self.source.seq.is_multiple_of(self.sim.config().frames);
        self.source
            .send(out, &frame.cloud, &frame.truth, starts_scenario)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.source.finish(self.sim.scenarios().len())
    }
}
