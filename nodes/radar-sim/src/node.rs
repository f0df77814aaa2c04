//! Thin adapter from `Simulator` to the node ABI.

use crate::sim::{SimConfig, Simulator};
use runtime_sdk::prelude::*;
use runtime_sdk::progress::FrameSource;

pub struct RadarSim {
    sim: Simulator,
    source: FrameSource,
    /// `log_randomization`: one line per scenario with its sampled radar.
    log: bool,
}

impl Node for RadarSim {
    node_spec!(config: SimConfig, kind: "radar-sim",
    description: "indoor FMCW radar scene: humans, drones, clutter, ghosts, with per-point truth",
    outputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth")],
    docs: [
        ("scenario",
            "name (above-p2-circle-slow), index 0-219, `paper` (all 210) or `all` (+10 multi-object)"),
        ("frames", "frames per scenario"),
        ("frame_rate_hz", "radar frame rate (timestamps; pacing is the graph's rate_hz)"),
        ("seed", "random seed: the same seed gives identical frames"),
        ("frame_id", "frame id of every header"),
        ("progress", "show a progress bar on the terminal"),
        ("radar",
            "sensor and hall model, incl. height and pitch_deg (see nodes/radar-sim/README.md)"),
        ("randomize",
            "null (off) or [min, max] ranges per scenario: height, pitch_deg, power_scale, power_offset, density, angle_noise, clutter, multipath, height_error"),
        ("log_randomization", "print each scenario's sampled radar to stderr when it starts"),
    ], validate: check);
    fn new(config: SimConfig) -> Result<Self, NodeError> {
        let show = config.progress;
        let log = config.log_randomization;
        let sim = Simulator::new(config).map_err(NodeError::new)?;
        let source = FrameSource::new(show, "radar-sim", sim.total_frames());
        Ok(RadarSim { sim, source, log })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(frame) = self.sim.frame(self.source.seq) else {
            return Ok(Poll::Done);
        };
        let frames = self.sim.config().frames;
        let starts_scenario = self.source.seq.is_multiple_of(frames);
        if self.log && starts_scenario {
            let position = (self.source.seq / frames) as usize;
            if let (Some(s), Some(r)) = (
                self.sim.scenarios().get(position),
                self.sim.randomization(position),
            ) {
                let line = format!("radar-sim: scenario {} ({}): {r}", s.index, s.name);
                match self.source.bar() {
                    Some(bar) => bar.println(line),
                    None => runtime_sdk::tracing::info!("{line}"),
                }
            }
        }
        self.source
            .send(out, &frame.cloud, &frame.truth, starts_scenario)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.source.finish(self.sim.scenarios().len())
    }
}
