//! The `detection-eval` config: serde struct, docs for `runtime nodes`, validation. The
//! evaluator is set up by it too (it reads the scoring keys; label, print and report are
//! the sink's), so the keys are declared once.

use crate::score::Scoring;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::Class;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectionEvalConfig {
    pub label: String,
    pub class: Class,
    /// Metres: the largest XY distance between a detection and the object it finds.
    pub gate: f64,
    pub report: String,
    pub max_pending: usize,
    pub print: bool,
    /// Azimuth limits in degrees; objects and detections outside are not scored.
    pub fov_deg: Option<[f64; 2]>,
    /// XY range limit in metres; beyond it, not scored.
    pub max_range: Option<f64>,
    /// Ascending XY range edges (m): one row per band `[e_i, e_i+1)` (the last closed).
    pub range_bands: Vec<f64>,
    /// `Unknown` truth objects are don't-care.
    pub dont_care: bool,
    /// Target objects with fewer labelled points are not scored (0 = off).
    pub min_points: u32,
}

impl Default for DetectionEvalConfig {
    fn default() -> Self {
        DetectionEvalConfig {
            label: "detection-eval".into(),
            class: Class::Human,
            gate: 0.5,
            report: String::new(),
            max_pending: 1000,
            print: true,
            fov_deg: None,
            max_range: None,
            range_bands: Vec::new(),
            dont_care: false,
            min_points: 0,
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
    (
        "fov_deg",
        "[min, max] azimuth atan2(y, x) in degrees, sensor frame, inclusive; target objects and detections outside are not scored (null = all)",
    ),
    (
        "max_range",
        "metres, > 0: XY range beyond which target objects and detections are not scored (null = no limit)",
    ),
    (
        "range_bands",
        "ascending XY range edges in metres, e.g. [0, 10, 20, 25]: a row per band (TP/FN by the object's range, FP by the detection's); [] = off",
    ),
    (
        "dont_care",
        "truth objects of class Unknown are don't-care: never FN, and a detection within the gate of one (matched to no target) is not FP",
    ),
    (
        "min_points",
        "target objects with fewer points labelled with their id in the truth's point_labels are not scored (neither TP nor FN; a detection on one is not FP), as benchmarks leave out objects the sensor barely saw; 0 = all scored; frames without point labels are scored in full and counted",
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
        if let Some([lo, hi]) = self.fov_deg
            && !(lo.is_finite()
                && hi.is_finite()
                && lo < hi
                && hi - lo <= 360.0
                && lo >= -360.0
                && hi <= 360.0)
        {
            return Err(NodeError::new(format!(
                "config.fov_deg: must be [min, max] degrees with -360 <= min < max <= 360 and max - min <= 360, got [{lo}, {hi}]"
            )));
        }
        if let Some(max) = self.max_range
            && !(max.is_finite() && max > 0.0)
        {
            return Err(NodeError::new(format!(
                "config.max_range: must be a distance > 0 m, got {max}"
            )));
        }
        let b = &self.range_bands;
        if b.len() == 1 {
            return Err(NodeError::new(format!(
                "config.range_bands: needs at least two edges (one band), got [{}]",
                b[0]
            )));
        }
        if let Some(k) = b.iter().position(|e| !(e.is_finite() && *e >= 0.0)) {
            return Err(NodeError::new(format!(
                "config.range_bands: edge {k} must be a distance >= 0 m, got {}",
                b[k]
            )));
        }
        if let Some(k) = b.windows(2).position(|w| w[1] <= w[0]) {
            return Err(NodeError::new(format!(
                "config.range_bands: edges must increase, but edge {} ({}) is not above edge {k} ({})",
                k + 1,
                b[k + 1],
                b[k]
            )));
        }
        Ok(())
    }

    pub fn scoring(&self) -> Scoring {
        Scoring {
            class: self.class,
            gate: self.gate,
            fov_deg: self.fov_deg,
            max_range: self.max_range,
            dont_care: self.dont_care,
            min_points: self.min_points,
        }
    }

    /// The band of a range: `[e_i, e_i+1)`, the last band closed; `None` outside.
    pub fn band_of(&self, range: f64) -> Option<usize> {
        let e = &self.range_bands;
        if e.len() < 2 || !(range >= e[0] && range <= e[e.len() - 1]) {
            return None;
        }
        Some(
            e.windows(2)
                .position(|w| range < w[1])
                .unwrap_or(e.len() - 2),
        )
    }
}
