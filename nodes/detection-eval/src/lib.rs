//! `detection-eval`: scores a detector's output against ground truth, frame by frame
//! (joined by seq): TP / FP / FN, precision, recall, F1, localisation error and class
//! confusions for one target class, per scenario. See README.md for the definitions.

pub mod assign;
pub mod config;
pub mod evaluator;
pub mod join;
pub mod report;
pub mod score;

#[cfg(test)]
mod tests;

use config::{CONFIG_DOCS, DetectionEvalConfig};
use evaluator::Evaluator;
use runtime_sdk::prelude::*;
use std::path::Path;

pub struct DetectionEval {
    config: DetectionEvalConfig,
    eval: Evaluator,
}

impl Node for DetectionEval {
    type Config = DetectionEvalConfig;
    const KIND: &'static str = "detection-eval";
    const DESCRIPTION: &'static str = "scores detections of one class against ground truth (joined by seq): TP/FP/FN, precision, recall, F1, error, confusions per scenario";

    fn inputs() -> Vec<Port> {
        vec![
            Port::of::<Detections>("detections"),
            Port::of::<GroundTruth>("truth"),
        ]
    }
    fn outputs() -> Vec<Port> {
        // Sent once, at end of stream: what `runtime compare` and `runtime sweep` read.
        vec![Port::of::<Metrics>("metrics")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        CONFIG_DOCS.to_vec()
    }
    fn validate(config: &DetectionEvalConfig) -> Result<(), NodeError> {
        config.validate()
    }
    fn new(mut config: DetectionEvalConfig) -> Result<Self, NodeError> {
        config.validate()?;
        if config.label.is_empty() {
            config.label = Self::KIND.into();
        }
        let eval = Evaluator::new(config.settings());
        Ok(DetectionEval { config, eval })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        match input.port {
            "detections" => self.eval.push_detections(input.decode()?),
            "truth" => self.eval.push_truth(input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        };
        Ok(())
    }
    fn finish(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        let report = self.eval.report(&self.config.label);
        if self.config.print {
            print!("{}", report.table());
        }
        if !self.config.report.is_empty() {
            runtime_sdk::write_json_report("report", Path::new(&self.config.report), &report)?;
        }
        out.send("metrics", &report.metrics())
    }
}

runtime_sdk::export_nodes!(DetectionEval);
