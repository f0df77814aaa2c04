//! The `tracker` node: decodes `Detections`, steps the [`Tracker`], sends `Tracks`.

use crate::config::TrackerConfig;
use crate::tracker::Tracker;
use runtime_sdk::prelude::*;

pub struct TrackerNode {
    tracker: Tracker,
}

impl Node for TrackerNode {
    type Config = TrackerConfig;
    const KIND: &'static str = "tracker";
    const DESCRIPTION: &'static str = "multi-object Kalman tracker: detections → tracks (GNN / Hungarian association, M-of-N lifecycle, class vote)";

    fn inputs() -> Vec<Port> {
        vec![Port::of::<Detections>("detections")]
    }
    fn outputs() -> Vec<Port> {
        vec![Port::of::<Tracks>("tracks")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        TrackerConfig::DOCS.to_vec()
    }
    fn validate(config: &TrackerConfig) -> Result<(), NodeError> {
        config.check()
    }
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
        out.send("tracks", &self.tracker.frame(&detections))
    }
}
