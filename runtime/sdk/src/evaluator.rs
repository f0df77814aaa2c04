//! The evaluator sink skeleton: a node that scores one stream (clusters, detections,
//! tracks) against the truth and, at end of stream, prints a table, writes a JSON report
//! and sends its [`Metrics`] (what `runtime compare` and `runtime sweep` read). A
//! [`Scorer`] provides the scoring and the rows; [`EvalSink`] does the ports, the
//! dispatch, the label default and the report, the same way for every evaluator.
//!
//! ```ignore
//! pub type TrackEval = EvalSink<TrackScorer>;
//! runtime_sdk::export_nodes!(TrackEval);
//! ```

use crate::{Input, Node, NodeError, Output, Port};
use schemas::{GroundTruth, Message, Metrics};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

/// A finished evaluation: its console table and its metrics.
pub trait EvalReport: Serialize {
    fn table(&self) -> String;
    fn metrics(&self) -> Metrics;
}

/// Where a report goes, from the evaluator's config: the label (empty: the node kind),
/// whether to print the table, and the JSON file (`report` key; empty: none).
pub struct ReportTo<'a> {
    pub label: &'a str,
    pub print: bool,
    pub report: &'a str,
}

impl<'a> ReportTo<'a> {
    /// From the config's `label`, `print` and `report` keys.
    pub fn new(label: &'a str, print: bool, report: &'a str) -> Self {
        ReportTo {
            label,
            print,
            report,
        }
    }
}

/// What an evaluator provides; [`EvalSink`] makes it a node.
pub trait Scorer: Sized + Send + 'static {
    type Config: Serialize + DeserializeOwned + Default + Send;
    /// The scored messages.
    type Item: Message;
    type Report: EvalReport;
    const KIND: &'static str;
    const DESCRIPTION: &'static str;
    /// The input port of the scored messages (`clusters`, `detections`, `tracks`).
    const ITEM_PORT: &'static str;
    /// Whether the node takes a `truth` input (a known-count evaluator does not).
    const TAKES_TRUTH: bool = true;

    fn config_docs() -> Vec<(&'static str, &'static str)>;
    fn validate(config: &Self::Config) -> Result<(), NodeError>;
    /// Called with a validated config.
    fn new(config: &Self::Config) -> Self;
    fn report_to(config: &Self::Config) -> ReportTo<'_>;
    fn push_item(&mut self, item: Self::Item);
    fn push_truth(&mut self, _truth: GroundTruth) {}
    fn report(&self, label: &str) -> Self::Report;
}

pub struct EvalSink<S: Scorer> {
    config: S::Config,
    scorer: S,
}

impl<S: Scorer> EvalSink<S> {
    pub fn scorer(&self) -> &S {
        &self.scorer
    }

    /// The report as it stands (what `finish` writes).
    pub fn report(&self) -> S::Report {
        let to = S::report_to(&self.config);
        let label = if to.label.is_empty() {
            S::KIND
        } else {
            to.label
        };
        self.scorer.report(label)
    }
}

impl<S: Scorer> Node for EvalSink<S> {
    crate::node_spec!(config: S::Config, kind: S::KIND, description: S::DESCRIPTION,
        // Sent once, at end of stream.
        outputs: [Port::of::<Metrics>("metrics")],
        docs: S::config_docs());

    fn inputs() -> Vec<Port> {
        let mut ports = vec![Port::of::<S::Item>(S::ITEM_PORT)];
        if S::TAKES_TRUTH {
            ports.push(Port::of::<GroundTruth>("truth"));
        }
        ports
    }
    fn validate(config: &S::Config) -> Result<(), NodeError> {
        S::validate(config)
    }
    fn new(config: S::Config) -> Result<Self, NodeError> {
        let scorer = S::new(&config);
        Ok(EvalSink { config, scorer })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        match input.port {
            p if p == S::ITEM_PORT => self.scorer.push_item(input.decode()?),
            "truth" if S::TAKES_TRUTH => self.scorer.push_truth(input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        }
        Ok(())
    }
    fn finish(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        let report = self.report();
        let to = S::report_to(&self.config);
        if to.print {
            print!("{}", report.table());
        }
        if !to.report.is_empty() {
            crate::write_json_report("report", Path::new(to.report), &report)?;
        }
        out.send("metrics", &report.metrics())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::OutputSink;
    use schemas::{Metric, Tracks};
    use std::ffi::c_void;

    #[derive(Default, Serialize, serde::Deserialize)]
    #[serde(default, deny_unknown_fields)]
    struct Config {
        label: String,
        print: bool,
        report: String,
    }

    /// Counts tracks and truths.
    struct Counting(u64, u64);

    #[derive(Serialize)]
    struct Counted {
        label: String,
        tracks: u64,
        truths: u64,
    }

    impl EvalReport for Counted {
        fn table(&self) -> String {
            format!("{}: {} / {}\n", self.label, self.tracks, self.truths)
        }
        fn metrics(&self) -> Metrics {
            Metrics {
                label: self.label.clone(),
                values: vec![Metric {
                    name: "tracks".into(),
                    value: self.tracks as f64,
                }],
                ..Default::default()
            }
        }
    }

    impl Scorer for Counting {
        crate::node_spec!(config: Config, kind: "counting-eval", description: "test",
            docs: [("label", "the label")]);

        type Item = Tracks;
        type Report = Counted;
        const ITEM_PORT: &'static str = "tracks";
        fn validate(c: &Config) -> Result<(), NodeError> {
            if c.label == "bad" {
                Err(NodeError::new("config.label: bad"))
            } else {
                Ok(())
            }
        }
        fn new(_: &Config) -> Self {
            Counting(0, 0)
        }
        fn report_to(c: &Config) -> ReportTo<'_> {
            ReportTo::new(&c.label, c.print, &c.report)
        }
        fn push_item(&mut self, _: Tracks) {
            self.0 += 1;
        }
        fn push_truth(&mut self, _: GroundTruth) {
            self.1 += 1;
        }
        fn report(&self, label: &str) -> Counted {
            Counted {
                label: label.into(),
                tracks: self.0,
                truths: self.1,
            }
        }
    }

    unsafe extern "C" fn collect(ctx: *mut c_void, port: u32, data: *const u8, len: usize) -> i32 {
        // SAFETY: ctx is the test's Vec, data/len the SDK's encoded message.
        let sent = unsafe { &mut *(ctx as *mut Vec<(u32, Vec<u8>)>) };
        sent.push((
            port,
            unsafe { std::slice::from_raw_parts(data, len) }.to_vec(),
        ));
        0
    }

    fn input<'a>(port: &'a str, schema: &'a str, bytes: &'a [u8]) -> Input<'a> {
        Input {
            port,
            schema,
            bytes,
        }
    }

    #[test]
    fn the_sink_dispatches_labels_writes_the_report_and_sends_metrics() {
        type Sink = EvalSink<Counting>;
        let names: Vec<_> = Sink::inputs().iter().map(|p| p.name).collect();
        assert_eq!(names, ["tracks", "truth"]);
        assert!(
            Sink::checked(Config {
                label: "bad".into(),
                ..Default::default()
            })
            .is_err()
        );
        let path = std::env::temp_dir().join(format!("sdk-eval-{}/r.json", std::process::id()));
        let mut sink = Sink::new(Config {
            report: path.display().to_string(),
            ..Default::default()
        })
        .unwrap();
        let mut sent: Vec<(u32, Vec<u8>)> = Vec::new();
        let raw = OutputSink {
            ctx: &mut sent as *mut _ as *mut c_void,
            emit: collect,
            reserve: None,
            commit: None,
        };
        let ports = Sink::outputs();
        let mut out = Output {
            sink: &raw,
            ports: &ports,
        };
        let tracks = schemas::encode(&Tracks::default()).unwrap();
        let truth = schemas::encode(&GroundTruth::default()).unwrap();
        for _ in 0..2 {
            sink.on_input(input("tracks", Tracks::SCHEMA.name, &tracks), &mut out)
                .unwrap();
        }
        sink.on_input(input("truth", GroundTruth::SCHEMA.name, &truth), &mut out)
            .unwrap();
        let e = sink
            .on_input(input("tricks", Tracks::SCHEMA.name, &tracks), &mut out)
            .unwrap_err();
        assert!(e.0.contains("no input port `tricks`"), "{}", e.0);
        sink.finish(&mut out).unwrap();
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(
            report["label"], "counting-eval",
            "an empty label is the kind"
        );
        assert_eq!(
            (report["tracks"].as_u64(), report["truths"].as_u64()),
            (Some(2), Some(1))
        );
        assert_eq!(sent.len(), 1, "one Metrics at the end");
        let metrics: Metrics = schemas::decode(&sent[0].1).unwrap();
        assert_eq!(metrics.values[0].value, 2.0);
        let _ = std::fs::remove_dir_all(path.parent().unwrap());
    }
}
