//! `detection-eval`: scores a detector's output against ground truth, frame by frame
//! (joined by seq): TP / FP / FN, precision, recall, F1, localisation error and class
//! confusions for one target class, per scenario. See README.md for the definitions.

pub mod assign;
pub mod config;
pub mod evaluator;
pub mod report;
pub mod score;

#[cfg(test)]
mod tests;

use config::{CONFIG_DOCS, DetectionEvalConfig};
use evaluator::Evaluator;
use runtime_sdk::evaluator::{EvalSink, ReportTo, Scorer};
use runtime_sdk::prelude::*;

/// The node: the SDK's evaluator sink around [`Evaluator`].
pub type DetectionEval = EvalSink<Evaluator>;

impl Scorer for Evaluator {
    node_spec!(config: DetectionEvalConfig, kind: "detection-eval",
        description: "scores detections of one class against ground truth (joined by seq): TP/FP/FN, precision, recall, F1, error, confusions per scenario",
        docs: CONFIG_DOCS, validate: validate);

    type Item = Detections;
    type Report = report::Report;
    const ITEM_PORT: &'static str = "detections";
    fn new(config: &DetectionEvalConfig) -> Self {
        Evaluator::new(config.clone())
    }
    fn report_to(c: &DetectionEvalConfig) -> ReportTo<'_> {
        ReportTo::new(&c.label, c.print, &c.report)
    }
    fn push_item(&mut self, d: Detections) {
        self.push_detections(d);
    }
    fn push_truth(&mut self, t: GroundTruth) {
        Evaluator::push_truth(self, t);
    }
    fn report(&self, label: &str) -> report::Report {
        Evaluator::report(self, label)
    }
}

runtime_sdk::export_nodes!(DetectionEval);
