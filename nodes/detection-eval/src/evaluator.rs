//! The node's logic without the runtime: joining detections with truth and summing each
//! frame's score per scenario.

use crate::join::Join;
use crate::report::Report;
use crate::score::{Counts, FrameScore, score_frame};
use runtime_sdk::schemas::{Class, Detections, GroundTruth};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub class: Class,
    /// Metres: the largest XY distance between a detection and the object it finds.
    pub gate: f64,
    pub max_pending: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            class: Class::Human,
            gate: 0.5,
            max_pending: 1000,
        }
    }
}

/// The per-scenario row name: the scenario as the truth names it, `(none)` when empty.
pub fn scenario_row(name: &str) -> String {
    if name.is_empty() {
        "(none)".into()
    } else {
        name.to_string()
    }
}

pub struct Evaluator {
    pub settings: Settings,
    join: Join<Detections, GroundTruth>,
    per_scenario: BTreeMap<String, Counts>,
}

impl Evaluator {
    pub fn new(settings: Settings) -> Evaluator {
        let join = Join::new(settings.max_pending);
        Evaluator {
            settings,
            join,
            per_scenario: BTreeMap::new(),
        }
    }

    /// The frame's score when this completed a pair.
    pub fn push_detections(&mut self, d: Detections) -> Option<FrameScore> {
        let seq = d.header.seq;
        let (d, t) = self.join.push_left(seq, d)?;
        Some(self.evaluate(&d, &t))
    }

    pub fn push_truth(&mut self, t: GroundTruth) -> Option<FrameScore> {
        let seq = t.header.seq;
        let (d, t) = self.join.push_right(seq, t)?;
        Some(self.evaluate(&d, &t))
    }

    fn evaluate(&mut self, d: &Detections, t: &GroundTruth) -> FrameScore {
        let score = score_frame(
            &d.detections,
            &t.objects,
            self.settings.class,
            self.settings.gate,
        );
        self.per_scenario
            .entry(scenario_row(&t.scenario))
            .or_default()
            .add(&score.counts);
        score
    }

    pub fn report(&self, label: &str) -> Report {
        Report::new(
            label,
            &self.settings,
            &self.per_scenario,
            self.join.evicted,
            self.join.pending() as u64,
        )
    }
}
