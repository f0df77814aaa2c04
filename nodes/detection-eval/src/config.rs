//! The `detection-eval` config: serde struct, docs for `runtime nodes`, validation.

use crate::evaluator::Settings;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::Class;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectionEvalConfig {
    pub label: String,
    pub class: Class,
    pub gate: f64,
    pub report: String,
    pub max_pending: usize,
    pub print: bool,
}

impl Default for DetectionEvalConfig {
    fn default() -> Self {
        let s = Settings::default();
        DetectionEvalConfig {
            label: "detection-eval".into(),
            class: s.class,
            gate: s.gate,
            report: String::new(),
            max_pending: s.max_pending,
            print: true,
        }
    }
}

/// One line per key, for `runtime nodes` (the README's table says the same).
pub const CONFIG_DOCS: &[(&str, &str)] = &[
    ("label", "printed above the table; the `Metrics` label"),
    (
        "class",
        "target class: Human, NonHuman or Drone; only its detections and truth objects are matched",
    ),
    (
        "gate",
        "metres, > 0: largest XY distance between a detection's and an object's centre for a match (inclusive)",
    ),
    (
        "report",
        "also write the report as JSON to this path (empty = off; parent dirs are created)",
    ),
    (
        "max_pending",
        "messages buffered per input while waiting for the partner of the same seq (oldest evicted)",
    ),
    (
        "print",
        "print the table at end of stream (the figures also go out on `metrics`)",
    ),
];

impl DetectionEvalConfig {
    pub fn validate(&self) -> Result<(), NodeError> {
        if matches!(self.class, Class::Unknown | Class::Noise) {
            return Err(NodeError::new(format!(
                "config.class: {:?} is not an object class to detect; use Human, NonHuman or Drone",
                self.class
            )));
        }
        if !(self.gate.is_finite() && self.gate > 0.0) {
            return Err(NodeError::new(format!(
                "config.gate: must be a distance > 0 m, got {}",
                self.gate
            )));
        }
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1"));
        }
        Ok(())
    }

    pub fn settings(&self) -> Settings {
        Settings {
            class: self.class,
            gate: self.gate,
            max_pending: self.max_pending,
        }
    }
}
