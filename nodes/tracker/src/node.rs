//! The `tracker` node: decodes `Detections`, steps the [`Tracker`], sends `Tracks`.

use crate::config::TrackerConfig;
use crate::tracker::Tracker;
use runtime_sdk::prelude::*;

pub struct TrackerNode {
    tracker: Tracker,
}

impl Node for TrackerNode {
    node_spec!(config: TrackerConfig, kind: "tracker",
        description: "multi-object Kalman tracker: detections → tracks (GNN / Hungarian association, M-of-N lifecycle, class vote), and the detections with the track's label (take_noise)",
        inputs: [Port::of::<Detections>("detections")], outputs: [Port::of::<Tracks>("tracks"), Port::of::<Detections>("detections")],
        docs: TrackerConfig::DOCS, validate: check);
    fn new(config: TrackerConfig) -> Result<Self, NodeError> {
        Ok(TrackerNode {
            tracker: Tracker::new(config)?,
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        if input.port != "detections" {
            return Err(NodeError::new(format!("no input port `{}`", input.port)));
        }
        let detections: Detections = input.decode()?;
        out.send("tracks", &self.tracker.frame(&detections))?;
        out.send("detections", &self.tracker.labelled(&detections))
    }
}
