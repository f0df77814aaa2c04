//! `runtime sweep`: one graph run at each parameter point of its `sweep:` section, the
//! compare candidates' figure tabulated per point.

use crate::compare::{self, Comparison};
use crate::graph::SweepSpec;
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
pub struct PointResult {
    pub label: String,
    pub seconds: f64,
    pub comparison: Comparison,
}

#[derive(Serialize)]
pub struct SweepResult {
    pub metric: String,
    pub candidates: Vec<String>,
    pub points: Vec<PointResult>,
}

impl SweepResult {
    pub fn new(spec: &SweepSpec, candidates: &[String]) -> SweepResult {
        SweepResult {
            metric: spec.metric.clone(),
            candidates: candidates.to_vec(),
            points: Vec::new(),
        }
    }

    /// `values[point][candidate]` of the swept figure.
    pub fn values(&self) -> Vec<Vec<Option<f64>>> {
        self.points
            .iter()
            .map(|p| {
                self.candidates
                    .iter()
                    .map(|c| {
                        p.comparison
                            .rows
                            .iter()
                            .find(|r| &r.node == c)
                            .and_then(|r| r.get(&self.metric))
                    })
                    .collect()
            })
            .collect()
    }

    /// Points down, candidates across, then each candidate's p50 latency.
    pub fn table(&self) -> String {
        let mut header = vec!["point".to_string()];
        header.extend(
            self.candidates
                .iter()
                .map(|c| format!("{c}: {}", self.metric)),
        );
        header.extend(self.candidates.iter().map(|c| format!("{c}: p50 µs")));
        let values = self.values();
        let body: Vec<Vec<String>> = self
            .points
            .iter()
            .zip(&values)
            .map(|(p, vs)| {
                let mut line = vec![p.label.clone()];
                line.extend(vs.iter().map(|v| compare::format_value(*v)));
                line.extend(self.candidates.iter().map(|c| {
                    p.comparison
                        .rows
                        .iter()
                        .find(|r| &r.node == c)
                        .map_or("-".into(), |r| format!("{:.1}", r.p50_us))
                }));
                line
            })
            .collect();
        let mut out = compare::aligned(&header, &body, 1);
        let mut notes: Vec<&String> = self
            .points
            .iter()
            .flat_map(|p| &p.comparison.notes)
            .collect();
        notes.dedup();
        for note in notes {
            let _ = writeln!(out, "note: {note}");
        }
        out
    }
}
