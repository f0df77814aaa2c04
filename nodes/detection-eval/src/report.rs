//! The end-of-stream report: one row per scenario and `all`, as a table, JSON and `Metrics`.

use crate::evaluator::Settings;
use crate::score::Counts;
use runtime_sdk::schemas::Metrics;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub scenario: String,
    #[serde(flatten)]
    pub counts: Counts,
    pub precision: f64,
    pub recall: f64,
    pub f1: f64,
    pub mean_error_m: f64,
    pub exact_ratio: f64,
}

impl Row {
    fn new(scenario: &str, c: &Counts) -> Row {
        Row {
            scenario: scenario.to_string(),
            counts: c.clone(),
            precision: c.precision(),
            recall: c.recall(),
            f1: c.f1(),
            mean_error_m: c.mean_error_m(),
            exact_ratio: c.exact_ratio(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub label: String,
    /// The target class, as the config names it.
    pub class: String,
    pub gate_m: f64,
    /// Messages pushed out of a full join buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
    /// Messages still waiting for their partner at end of stream (not evaluated).
    pub unmatched_at_end: u64,
    /// One row per scenario (alphabetical), then `all`.
    pub rows: Vec<Row>,
}

impl Report {
    pub fn new(
        label: &str,
        s: &Settings,
        per_scenario: &BTreeMap<String, Counts>,
        evicted: u64,
        unmatched_at_end: u64,
    ) -> Report {
        let mut all = Counts::default();
        let mut rows = Vec::new();
        for (scenario, c) in per_scenario {
            all.add(c);
            rows.push(Row::new(scenario, c));
        }
        rows.push(Row::new("all", &all));
        Report {
            label: label.into(),
            class: format!("{:?}", s.class),
            gate_m: s.gate,
            evicted,
            unmatched_at_end,
            rows,
        }
    }

    pub fn all(&self) -> &Row {
        self.rows.last().expect("the `all` row is always there")
    }

    /// `all` as `<name>`, each scenario as `<name>/<scenario>`, overall figures first.
    pub fn metrics(&self) -> Metrics {
        Metrics::from_rows(
            &self.label,
            self.rows.iter().map(|r| {
                let c = &r.counts;
                (
                    r.scenario.as_str(),
                    [
                        ("precision", r.precision),
                        ("recall", r.recall),
                        ("f1", r.f1),
                        ("mean_error_m", r.mean_error_m),
                        ("exact_ratio", r.exact_ratio),
                        ("tp", c.tp as f64),
                        ("fp", c.fp as f64),
                        ("fn", c.fn_ as f64),
                        ("confusions", c.confusions as f64),
                        ("truth", c.truth as f64),
                        ("detections", c.detections as f64),
                        ("frames", c.frames as f64),
                    ],
                )
            }),
        )
    }

    pub fn table(&self) -> String {
        let mut s = format!(
            "{} (class {}, gate {} m)\n",
            self.label, self.class, self.gate_m
        );
        let width = self
            .rows
            .iter()
            .map(|r| r.scenario.len())
            .max()
            .unwrap_or(0)
            .max(8);
        let _ = writeln!(
            s,
            "{:<width$} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "scenario",
            "frames",
            "truth",
            "dets",
            "TP",
            "FP",
            "FN",
            "confuse",
            "prec",
            "recall",
            "F1",
            "err m",
            "exact"
        );
        for r in &self.rows {
            let c = &r.counts;
            let _ = writeln!(
                s,
                "{:<width$} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>7} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3}",
                r.scenario,
                c.frames,
                c.truth,
                c.detections,
                c.tp,
                c.fp,
                c.fn_,
                c.confusions,
                r.precision,
                r.recall,
                r.f1,
                r.mean_error_m,
                r.exact_ratio
            );
        }
        let _ = writeln!(
            s,
            "confuse = false positives on an object of another class; exact = share of frames whose detections and objects pair one to one within the gate; non-finite detections: {}, evicted: {}, unmatched at end: {}",
            self.all().counts.non_finite,
            self.evicted,
            self.unmatched_at_end
        );
        s
    }
}
