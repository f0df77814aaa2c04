//! `track-eval`: scores a tracker against ground truth, frame by frame (joined by seq):
//! CLEAR-MOT (MOTA, MOTP, ID switches, fragmentations, MT/ML), IDF1, position error and
//! GOSPA, per scenario type, printed at end of stream. See README.md for the exact
//! definitions.

pub mod assign;
pub mod clear_mot;
pub mod count;
pub mod count_detections;
pub mod evaluator;
pub mod frame;
pub mod gospa;
pub mod idf1;
pub mod report;

use evaluator::Evaluator;
use runtime_sdk::evaluator::{EvalSink, ReportTo, Scorer};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackEvalConfig {
    pub label: String,
    /// Metres; a truth object and a track further apart never match (CLEAR-MOT, IDF1).
    pub gate: f64,
    /// 2 = distances on the ground plane (x, y), 3 = in space.
    pub dims: usize,
    pub gospa_c: f64,
    pub gospa_p: f64,
    /// Also write the report as JSON here (`json` is the old name of the key).
    #[serde(alias = "json")]
    pub report: String,
    /// Messages buffered per input while waiting for the partner of the same seq.
    pub max_pending: usize,
    pub print: bool,
    /// Score only truth objects of this class (None = every object).
    pub class: Option<Class>,
    /// `type` (default): a row per scenario type (name up to its first `-`); `scenario`: per name.
    pub rows: String,
}

impl Default for TrackEvalConfig {
    fn default() -> Self {
        TrackEvalConfig {
            label: "track-eval".into(),
            gate: 0.5,
            dims: 2,
            gospa_c: 1.0,
            gospa_p: 2.0,
            report: String::new(),
            max_pending: 1000,
            print: true,
            class: None,
            rows: "type".into(),
        }
    }
}

impl TrackEvalConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("label", "printed above the table"),
        (
            "gate",
            "metres, > 0: a truth object and a track further apart never match (CLEAR-MOT, IDF1)",
        ),
        (
            "dims",
            "2 = distances on the ground plane (x, y; the tracker is 2-D), 3 = with z",
        ),
        (
            "gospa_c",
            "GOSPA cut-off distance c in metres, > 0 (alpha is fixed at 2)",
        ),
        ("gospa_p", "GOSPA order p, >= 1"),
        (
            "report",
            "also write the report as JSON to this path (empty = off; parent dirs are created; `json` is accepted too)",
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
            "class",
            "score only truth objects of this class, e.g. Human (null = every object)",
        ),
        (
            "rows",
            "type: one table row per scenario type (name up to its first `-`); scenario: one per scenario name",
        ),
    ];

    pub fn check(&self) -> Result<(), NodeError> {
        for (name, v) in [("gate", self.gate), ("gospa_c", self.gospa_c)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(NodeError::new(format!(
                    "config.{name}: must be a distance > 0 m, got {v}"
                )));
            }
        }
        if !(self.gospa_p.is_finite() && self.gospa_p >= 1.0) {
            return Err(NodeError::new(format!(
                "config.gospa_p: must be >= 1, got {}",
                self.gospa_p
            )));
        }
        if !matches!(self.dims, 2 | 3) {
            return Err(NodeError::new(format!(
                "config.dims: must be 2 or 3, got {}",
                self.dims
            )));
        }
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1"));
        }
        if !matches!(self.rows.as_str(), "type" | "scenario") {
            return Err(NodeError::new(format!(
                "config.rows: must be `type` or `scenario`, got `{}`",
                self.rows
            )));
        }
        Ok(())
    }

    /// `rows: scenario`: one table row per whole scenario name, not per type.
    pub fn rows_by_scenario(&self) -> bool {
        self.rows == "scenario"
    }
}

/// The `track-eval` node: the SDK's evaluator sink around [`Evaluator`].
pub type TrackEval = EvalSink<Evaluator>;

impl Scorer for Evaluator {
    node_spec!(config: TrackEvalConfig, kind: "track-eval",
        description: "scores tracks against ground truth (joined by seq): MOTA, MOTP, IDF1, ID switches, MT/ML, GOSPA per scenario type",
        docs: TrackEvalConfig::DOCS, validate: check);

    type Item = Tracks;
    type Report = report::Report;
    const ITEM_PORT: &'static str = "tracks";
    fn new(config: &TrackEvalConfig) -> Self {
        Evaluator::new(config.clone())
    }
    fn report_to(c: &TrackEvalConfig) -> ReportTo<'_> {
        ReportTo::new(&c.label, c.print, &c.report)
    }
    fn push_item(&mut self, t: Tracks) {
        self.push_tracks(t);
    }
    fn push_truth(&mut self, t: GroundTruth) {
        Evaluator::push_truth(self, t);
    }
    fn report(&self, label: &str) -> report::Report {
        Evaluator::report(self, label)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CountEvalConfig {
    pub label: String,
    pub people: usize,
    /// Also write the report as JSON here (`json` is the old name of the key).
    #[serde(alias = "json")]
    pub report: String,
    pub print: bool,
}

impl Default for CountEvalConfig {
    fn default() -> Self {
        CountEvalConfig {
            // Empty: each kind prints its own name (`count-eval`, `detection-count-eval`).
            label: String::new(),
            people: 1,
            report: String::new(),
            print: true,
        }
    }
}

impl CountEvalConfig {
    /// `label`, or `kind` when it is empty.
    fn label_or<'a>(&'a self, kind: &'a str) -> &'a str {
        if self.label.is_empty() {
            kind
        } else {
            &self.label
        }
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "label",
            "printed above the table (e.g. the recording's name); empty (default) = the node's kind",
        ),
        ("people", "how many people the recording holds (0..=100)"),
        (
            "report",
            "also write the report as JSON to this path (empty = off; parent dirs are created; `json` is accepted too)",
        ),
        (
            "print",
            "print the table at end of stream (the figures also go out on `metrics`)",
        ),
    ];

    pub fn check(&self) -> Result<(), NodeError> {
        if self.people > 100 {
            return Err(NodeError::new(format!(
                "config.people: at most 100, got {}",
                self.people
            )));
        }
        Ok(())
    }
}

/// The `count-eval` node: the SDK's evaluator sink around [`count::CountEval`] (no truth input).
pub type CountEvalNode = EvalSink<count::CountEval>;

impl Scorer for count::CountEval {
    node_spec!(config: CountEvalConfig, kind: "count-eval",
        description: "scores tracks when only the number of people is known: frames with exactly N Human tracks, ids, Drone/other tracks, coverage",
        docs: CountEvalConfig::DOCS, validate: check);

    type Item = Tracks;
    type Report = count::CountReport;
    const ITEM_PORT: &'static str = "tracks";
    const TAKES_TRUTH: bool = false;
    fn new(config: &CountEvalConfig) -> Self {
        count::CountEval::new(config.people)
    }
    fn report_to(c: &CountEvalConfig) -> ReportTo<'_> {
        ReportTo::new(c.label_or("count-eval"), c.print, &c.report)
    }
    fn push_item(&mut self, t: Tracks) {
        self.push(&t);
    }
    fn report(&self, label: &str) -> count::CountReport {
        count::CountEval::report(self, label)
    }
}

/// The `detection-count-eval` node: `count-eval`'s config and known count, on detections.
pub type DetectionCountNode = EvalSink<count_detections::DetectionCount>;

impl Scorer for count_detections::DetectionCount {
    node_spec!(config: CountEvalConfig, kind: "detection-count-eval",
        description: "scores detections when only the number of people is known: frames with exactly N, fewer or more Human detections, frames with a Drone detection",
        docs: CountEvalConfig::DOCS, validate: check);

    type Item = Detections;
    type Report = count_detections::DetectionCountReport;
    const ITEM_PORT: &'static str = "detections";
    const TAKES_TRUTH: bool = false;
    fn new(config: &CountEvalConfig) -> Self {
        count_detections::DetectionCount::new(config.people)
    }
    fn report_to(c: &CountEvalConfig) -> ReportTo<'_> {
        ReportTo::new(c.label_or("detection-count-eval"), c.print, &c.report)
    }
    fn push_item(&mut self, d: Detections) {
        self.push(&d);
    }
    fn report(&self, label: &str) -> count_detections::DetectionCountReport {
        count_detections::DetectionCount::report(self, label)
    }
}

runtime_sdk::export_nodes!(TrackEval, CountEvalNode, DetectionCountNode);

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::evaluator::EvalReport;

    #[test]
    fn a_known_count_report_is_titled_by_its_kind_unless_labelled() {
        let mut c = CountEvalConfig::default();
        assert_eq!(c.label_or("detection-count-eval"), "detection-count-eval");
        c.label = "walk6".into();
        assert_eq!(c.label_or("detection-count-eval"), "walk6");
    }

    #[test]
    fn config_defaults_validation_and_unknown_fields() {
        let c = runtime_sdk::testing::empty_config::<TrackEvalConfig>();
        assert_eq!(
            (c.gate, c.dims, c.gospa_c, c.gospa_p, c.max_pending),
            (0.5, 2, 1.0, 2.0, 1000)
        );
        assert!(c.check().is_ok());
        let err = runtime_sdk::testing::parse_error::<TrackEvalConfig>(r#"{"gat": 0.5}"#);
        assert!(err.contains("unknown field `gat`"), "{err}");
        runtime_sdk::testing::eval::assert_config_errors::<Evaluator>(&[
            (r#"{"gate": 0}"#, "config.gate"),
            (r#"{"gate": -0.5}"#, "config.gate"),
            (r#"{"gospa_c": 0}"#, "config.gospa_c"),
            (r#"{"gospa_p": 0.5}"#, "config.gospa_p"),
            (r#"{"dims": 1}"#, "config.dims"),
            (r#"{"max_pending": 0}"#, "config.max_pending"),
            (r#"{"rows": "per-frame"}"#, "config.rows"),
        ]);
        let nan = TrackEvalConfig {
            gate: f64::NAN,
            ..Default::default()
        };
        assert!(nan.check().is_err());
        assert!(
            TrackEvalConfig {
                dims: 3,
                gate: 1.0,
                ..Default::default()
            }
            .check()
            .is_ok()
        );
        let old: CountEvalConfig = serde_json::from_str(r#"{"json": "a.json"}"#).unwrap();
        assert_eq!(old.report, "a.json", "the old key name still reads");
        let documented: Vec<&str> = TrackEval::config_docs().iter().map(|d| d.0).collect();
        assert_eq!(
            documented,
            [
                "label",
                "gate",
                "dims",
                "gospa_c",
                "gospa_p",
                "report",
                "max_pending",
                "print",
                "class",
                "rows"
            ]
        );
        let keys = serde_json::to_value(TrackEvalConfig::default()).unwrap();
        assert_eq!(keys.as_object().unwrap().len(), documented.len());
    }

    #[test]
    fn metrics_names_overall_first_then_per_type() {
        let mut e = Evaluator::new(TrackEvalConfig::default());
        let truth = GroundTruth {
            header: Header {
                seq: 0,
                ..Default::default()
            },
            scenario: "human-w1-circle-slow".into(),
            objects: vec![TruthObject {
                id: 1,
                ..Default::default()
            }],
            point_labels: vec![],
        };
        e.push_truth(truth);
        e.push_tracks(Tracks {
            header: Header::default(),
            tracks: vec![Track {
                id: 4,
                ..Default::default()
            }],
        })
        .unwrap();
        let m = e.report("x").metrics();
        let names: Vec<&str> = m.values.iter().map(|v| v.name.as_str()).collect();
        for name in [
            "mota",
            "motp_m",
            "idf1",
            "id_switches",
            "fragmentations",
            "mostly_tracked",
            "mostly_lost",
            "mean_error_m",
            "rms_error_m",
            "gospa",
            "gospa_localisation",
            "gospa_missed",
            "gospa_false",
            "frames",
        ] {
            assert!(names.contains(&name), "{name}");
            assert!(
                names.contains(&format!("{name}/human").as_str()),
                "{name}/human"
            );
        }
        assert!(
            !names[..names.len() / 2].iter().any(|n| n.contains('/')),
            "overall figures first"
        );
        assert_eq!(
            (
                m.label.as_str(),
                m.get("mota"),
                m.get("idf1/human"),
                m.get("gospa")
            ),
            ("x", Some(1.0), Some(1.0), Some(0.0))
        );
    }

    #[test]
    fn json_report_creates_parent_dirs_and_errors_name_the_path() {
        let report = Evaluator::new(TrackEvalConfig::default()).report("x");
        let v = runtime_sdk::testing::written_json_report("track-eval", &report);
        assert_eq!(
            (v["rows"][0]["scenario"].as_str(), v["gate_m"].as_f64()),
            (Some("all"), Some(0.5))
        );
    }
}
