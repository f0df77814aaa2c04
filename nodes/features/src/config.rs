//! Config of the `feature-dataset` sink.

use runtime_sdk::NodeError;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FeatureDatasetConfig {
    pub path: String,
    pub max_pending: usize,
    /// Truth without per-point labels (a Kinect's skeleton): a point belongs to the
    /// nearest object within this x-y distance (m), else to no object.
    pub label_distance: f32,
}

impl Default for FeatureDatasetConfig {
    fn default() -> Self {
        // `path` has no sensible default: an empty one is refused by `check`.
        FeatureDatasetConfig {
            path: String::new(),
            max_pending: 1000,
            label_distance: 0.6,
        }
    }
}

impl FeatureDatasetConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "path",
            "CSV file to write (required; parent dirs are created, an existing file is replaced)",
        ),
        (
            "max_pending",
            "messages buffered per input while waiting for the other two of the same seq (oldest evicted); >= 1",
        ),
        (
            "label_distance",
            "m; truth without point labels (objects only, e.g. kinect-truth): a point is the nearest object's within this x-y distance, else noise; > 0",
        ),
    ];

    /// No side effects: `runtime check` calls this; the file is created by the node.
    pub fn check(&self) -> Result<(), NodeError> {
        if self.path.trim().is_empty() {
            return Err(NodeError::new(
                "config.path: required (the CSV file to write)",
            ));
        }
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1"));
        }
        if !(self.label_distance.is_finite() && self.label_distance > 0.0) {
            return Err(NodeError::new(format!(
                "config.label_distance: must be a distance > 0 m, got {}",
                self.label_distance
            )));
        }
        Ok(())
    }
}
