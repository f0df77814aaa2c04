//! `cluster-eval`: scores a clusterer against ground truth, frame by frame (joined by seq),
//! and prints frame accuracy, ARI and V-measure per scenario type at end of stream.
//! See README.md for the exact definitions.

pub mod evaluator;
pub mod metrics;

use evaluator::Evaluator;
use runtime_sdk::evaluator::{EvalSink, ReportTo, Scorer};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClusterEvalConfig {
    pub label: String,
    pub min_recall: f64,
    pub min_purity: f64,
    pub min_object_points: usize,
    /// Also write the report as JSON here (`json` is the old name of the key).
    #[serde(alias = "json")]
    pub report: String,
    pub max_pending: usize,
    pub print: bool,
}

impl Default for ClusterEvalConfig {
    fn default() -> Self {
        ClusterEvalConfig {
            label: "cluster-eval".into(),
            min_recall: 0.8,
            min_purity: 0.8,
            min_object_points: 3,
            report: String::new(),
            max_pending: 1000,
            print: true,
        }
    }
}

impl ClusterEvalConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("label", "printed above the table"),
        (
            "min_recall",
            "share of an object's points its matched cluster must hold for a correct frame, in (0, 1]",
        ),
        (
            "min_purity",
            "share of a matched cluster's points that must come from its object, in (0, 1]",
        ),
        (
            "min_object_points",
            "objects with fewer points are \"don't care\" in the detectable accuracy (det. %); 0 or 1 = none",
        ),
        (
            "report",
            "also write the table as JSON to this path (empty = off; parent dirs are created; `json` is accepted too)",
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

    pub fn check(&self) -> Result<(), NodeError> {
        for (name, v) in [
            ("min_recall", self.min_recall),
            ("min_purity", self.min_purity),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(NodeError::new(format!(
                    "config.{name}: must be in (0, 1], got {v}"
                )));
            }
        }
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1"));
        }
        Ok(())
    }
}

/// The `cluster-eval` node: the SDK's evaluator sink around [`Evaluator`].
pub type ClusterEval = EvalSink<Evaluator>;

impl Scorer for Evaluator {
    node_spec!(config: ClusterEvalConfig, kind: "cluster-eval",
        description: "scores clusters against ground truth (joined by seq): frame accuracy, ARI, V-measure per scenario type",
        docs: ClusterEvalConfig::DOCS, validate: check);

    type Item = ClusteredCloud;
    type Report = evaluator::Report;
    const ITEM_PORT: &'static str = "clusters";
    fn new(c: &ClusterEvalConfig) -> Self {
        let mut eval = Evaluator::new(c.min_recall, c.min_purity, c.max_pending);
        eval.min_object_points = c.min_object_points;
        eval
    }
    fn report_to(c: &ClusterEvalConfig) -> ReportTo<'_> {
        ReportTo::new(&c.label, c.print, &c.report)
    }
    fn push_item(&mut self, c: ClusteredCloud) {
        self.push_clusters(c);
    }
    fn push_truth(&mut self, t: GroundTruth) {
        Evaluator::push_truth(self, t);
    }
    fn report(&self, label: &str) -> evaluator::Report {
        Evaluator::report(self, label)
    }
}

runtime_sdk::export_nodes!(ClusterEval);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_defaults_validation_and_unknown_fields() {
        let c = runtime_sdk::testing::empty_config::<ClusterEvalConfig>();
        assert!(c.check().is_ok());
        assert!(serde_json::from_str::<ClusterEvalConfig>(r#"{"min_recal": 0.5}"#).is_err());
        for bad in [
            r#"{"min_recall": 0}"#,
            r#"{"min_purity": 1.5}"#,
            r#"{"max_pending": 0}"#,
        ] {
            let c: ClusterEvalConfig = serde_json::from_str(bad).unwrap();
            assert!(c.check().is_err(), "{bad}");
        }
        assert!(
            ClusterEvalConfig {
                min_recall: 1.0,
                ..Default::default()
            }
            .check()
            .is_ok()
        );
        let old: ClusterEvalConfig = serde_json::from_str(r#"{"json": "a.json"}"#).unwrap();
        assert_eq!(old.report, "a.json", "the old key name still reads");
        let documented: Vec<&str> = ClusterEval::config_docs().iter().map(|d| d.0).collect();
        assert_eq!(
            documented,
            [
                "label",
                "min_recall",
                "min_purity",
                "min_object_points",
                "report",
                "max_pending",
                "print"
            ]
        );
    }

    #[test]
    fn json_report_creates_parent_dirs_and_errors_name_the_path() {
        let report = Evaluator::new(0.8, 0.8, 10).report("x");
        let v = runtime_sdk::testing::written_json_report("cluster-eval", &report);
        assert_eq!(v["rows"][0]["scenario"], "all");
    }
}
