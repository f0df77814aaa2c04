//! Thin adapter from `Simulator` to the node ABI.

use crate::sim::{SimConfig, Simulator};
use runtime_sdk::prelude::*;

pub struct RadarSim {
    sim: Simulator,
    seq: u64,
}

impl Node for RadarSim {
    type Config = SimConfig;
    const KIND: &'static str = "radar-sim";
    const DESCRIPTION: &'static str = "indoor FMCW radar scene: humans, drones, clutter, ghosts, with per-point truth";

    fn outputs() -> Vec<Port> {
        vec![Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        vec![
            ("scenario", "name (above-p2-circle-slow), index 0-219, `paper` (all 210) or `all` (+10 multi-object)"),
            ("frames", "frames per scenario"),
            ("frame_rate_hz", "radar frame rate (timestamps; pacing is the graph's rate_hz)"),
            ("seed", "random seed: the same seed gives identical frames"),
            ("frame_id", "frame id of every header"),
            ("radar", "sensor and hall model (see nodes/radar-sim/README.md)"),
        ]
    }
    fn validate(config: &SimConfig) -> Result<(), NodeError> {
        config.check().map_err(NodeError::new)
    }
    fn new(config: SimConfig) -> Result<Self, NodeError> {
        Ok(RadarSim { sim: Simulator::new(config).map_err(NodeError::new)?, seq: 0 })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(frame) = self.sim.frame(self.seq) else { return Ok(Poll::Done) };
        out.send("cloud", &frame.cloud)?;
        out.send("truth", &frame.truth)?;
        self.seq += 1;
        Ok(Poll::Ready)
    }
}
