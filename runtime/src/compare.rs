//! `compare`: the figures of several candidate nodes of one run, side by side.
//!
//! Generic over node kinds: a candidate is any node; its figures are the `Metrics`
//! messages sent by nodes downstream of it and of no other candidate (an evaluator fed by
//! two candidates measures neither alone), its latency is its own per-message processing
//! time from the run's statistics.

use crate::check::Plan;
use crate::exec::Outcome;
use crate::graph::CompareSpec;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub node: String,
    pub kind: String,
    /// Messages the candidate processed.
    pub messages: u64,
    pub p50_us: f64,
    pub p99_us: f64,
    /// Every figure its evaluators sent, in the order they sent them.
    pub figures: Vec<(String, f64)>,
    /// The nodes those figures came from.
    pub evaluators: Vec<String>,
}

impl Row {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub rows: Vec<Row>,
    /// The figures the table and chart show.
    pub shown: Vec<String>,
    /// Things a reader should know (figures that could not be attributed, …).
    pub notes: Vec<String>,
}

/// Nodes downstream of `from` (not including it).
fn downstream(plan: &Plan, from: &str) -> BTreeSet<String> {
    let mut reached = BTreeSet::new();
    // The plan is in topological order: one pass reaches everything.
    for node in &plan.nodes {
        if node
            .inputs
            .iter()
            .any(|i| i.from_node == from || reached.contains(&i.from_node))
        {
            reached.insert(node.id.clone());
        }
    }
    reached
}

pub fn collect(plan: &Plan, spec: &CompareSpec, outcome: &Outcome) -> Comparison {
    let below: Vec<BTreeSet<String>> = spec
        .candidates
        .iter()
        .map(|c| downstream(plan, c))
        .collect();
    let mut rows: Vec<Row> = spec
        .candidates
        .iter()
        .map(|id| {
            let report = outcome.reports.iter().find(|r| &r.id == id);
            Row {
                node: id.clone(),
                kind: report.map_or_else(String::new, |r| r.kind.clone()),
                messages: report.map_or(0, |r| r.calls),
                p50_us: report.map_or(0.0, |r| r.p50.as_secs_f64() * 1e6),
                p99_us: report.map_or(0.0, |r| r.p99.as_secs_f64() * 1e6),
                figures: Vec::new(),
                evaluators: Vec::new(),
            }
        })
        .collect();
    let mut notes = Vec::new();
    for (sender, metrics) in &outcome.metrics {
        let owners: Vec<usize> = (0..below.len())
            .filter(|&i| below[i].contains(sender))
            .collect();
        match owners.as_slice() {
            [one] => {
                let row = &mut rows[*one];
                row.evaluators.push(sender.clone());
                for m in &metrics.values {
                    match row.figures.iter_mut().find(|(n, _)| *n == m.name) {
                        Some(slot) => {
                            notes.push(format!("`{}`: figure `{}` sent again by `{sender}`; the later value is shown", row.node, m.name));
                            slot.1 = m.value;
                        }
                        None => row.figures.push((m.name.clone(), m.value)),
                    }
                }
            }
            [] => notes.push(format!(
                "figures of `{sender}` are downstream of no candidate; not shown"
            )),
            many => {
                let names: Vec<&str> = many.iter().map(|&i| spec.candidates[i].as_str()).collect();
                notes.push(format!(
                    "figures of `{sender}` depend on several candidates ({}); not shown",
                    names.join(", ")
                ));
            }
        }
    }
    for row in rows.iter().filter(|r| r.evaluators.is_empty()) {
        notes.push(format!(
            "no node downstream of `{}` sent figures (Metrics); only its latency is shown",
            row.node
        ));
    }
    let shown = if spec.metrics.is_empty() {
        let mut names = Vec::new();
        for (name, _) in rows.iter().flat_map(|r| &r.figures) {
            if !name.contains('/') && !names.contains(name) {
                names.push(name.clone());
            }
        }
        names
    } else {
        for name in &spec.metrics {
            if !rows.iter().any(|r| r.get(name).is_some()) {
                notes.push(format!(
                    "compare.metrics: no candidate has a figure `{name}`"
                ));
            }
        }
        spec.metrics.clone()
    };
    Comparison { rows, shown, notes }
}

pub fn format_value(v: Option<f64>) -> String {
    match v {
        None => "-".into(),
        Some(v) if v.fract() == 0.0 && v.abs() < 1e12 => format!("{v:.0}"),
        Some(v) if v.abs() >= 100.0 => format!("{v:.1}"),
        Some(v) => format!("{v:.3}"),
    }
}

/// Aligned text table, one row per candidate.
pub fn table(c: &Comparison) -> String {
    let mut header = vec!["candidate".to_string(), "kind".into()];
    header.extend(c.shown.iter().cloned());
    header.extend(["msgs".into(), "p50 µs".into(), "p99 µs".into()]);
    let body: Vec<Vec<String>> = c
        .rows
        .iter()
        .map(|r| {
            let mut line = vec![r.node.clone(), r.kind.clone()];
            line.extend(c.shown.iter().map(|m| format_value(r.get(m))));
            line.extend([
                r.messages.to_string(),
                format!("{:.1}", r.p50_us),
                format!("{:.1}", r.p99_us),
            ]);
            line
        })
        .collect();
    let mut out = aligned(&header, &body, 2);
    for note in &c.notes {
        let _ = writeln!(out, "note: {note}");
    }
    out
}

/// Rows as text columns: the first `left` columns left-aligned, the rest right-aligned.
pub fn aligned(header: &[String], body: &[Vec<String>], left: usize) -> String {
    let widths: Vec<usize> = (0..header.len())
        .map(|i| {
            body.iter()
                .map(|l| l[i].chars().count())
                .chain([header[i].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for line in std::iter::once(header).chain(body.iter().map(Vec::as_slice)) {
        let cells: Vec<String> = line
            .iter()
            .enumerate()
            .map(|(i, cell)| {
                if i < left {
                    format!("{cell:<w$}", w = widths[i])
                } else {
                    format!("{cell:>w$}", w = widths[i])
                }
            })
            .collect();
        let _ = writeln!(out, "{}", cells.join("  ").trim_end());
    }
    out
}

/// Writes `value` as pretty JSON, creating parent folders; the error names the file.
pub fn write_json(path: &std::path::Path, value: &impl Serialize) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(&e))?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| fail(&e))?;
    std::fs::write(path, text + "\n").map_err(|e| fail(&e))
}

/// Figures per candidate, for charts: `series[candidate][figure]`.
pub fn series(
    c: &Comparison,
    with_latency: bool,
) -> (Vec<String>, BTreeMap<String, Vec<Option<f64>>>) {
    let mut panels = c.shown.clone();
    if with_latency {
        panels.push("p50 µs".into());
    }
    let mut values = BTreeMap::new();
    for panel in &panels {
        let column = c
            .rows
            .iter()
            .map(|r| {
                if panel == "p50 µs" {
                    Some(r.p50_us)
                } else {
                    r.get(panel)
                }
            })
            .collect();
        values.insert(panel.clone(), column);
    }
    (panels, values)
}
