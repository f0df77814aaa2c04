//! `runtime sweep`: one graph run at each parameter point of its `sweep:` section, the
//! compare candidates' figure tabulated per point.

use crate::cli::GraphArgs;
use crate::compare::{self, Comparison};
use crate::graph::SweepSpec;
use crate::{chart, exec, pipeline};
use serde::Serialize;
use std::fmt::Write as _;
use std::process::ExitCode;
use std::sync::atomic::Ordering;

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

/// `runtime sweep`: validate every point first, then run them one after another.
pub fn run(g: &GraphArgs, speed: exec::Speed) -> Result<ExitCode, String> {
    let base = pipeline::plan(g)?;
    let (Some(spec), Some(compare)) = (
        base.graph.graph.sweep.clone(),
        base.graph.graph.compare.clone(),
    ) else {
        return Err(format!(
            "{}: nothing to sweep: add `sweep: {{ points: [...] }}` and `compare: {{ candidates: [...] }}`",
            g.graph.display()
        ));
    };
    let plans = plan_points(g, &spec)?;
    let control = exec::Control::new();
    pipeline::install_ctrlc(control.clone());
    let bar = indicatif::ProgressBar::new(plans.len() as u64).with_style(
        indicatif::ProgressStyle::with_template(
            "sweep [{bar:30}] {pos}/{len} points, {elapsed} (eta {eta}) {msg}",
        )
        .map_err(|e| e.to_string())?
        .progress_chars("=> "),
    );
    let mut result = SweepResult::new(&spec, &compare.candidates);
    for (plan, point) in plans.iter().zip(&spec.points) {
        bar.set_message(format!("running `{}`", point.label));
        // Each point gets its own stop flag; Ctrl-C also ends the sweep after this point.
        let run_control = exec::Control::new();
        let outcome = bar.suspend(|| exec::run(plan, speed, run_control.clone()))?;
        if let Some(f) = outcome.failures.first() {
            bar.abandon();
            return Err(format!("sweep point `{}` failed: {f}", point.label));
        }
        let comparison = compare::collect(plan, &compare, &outcome);
        result.points.push(PointResult {
            label: point.label.clone(),
            seconds: outcome.elapsed.as_secs_f64(),
            comparison,
        });
        bar.inc(1);
        if control.stop.load(Ordering::SeqCst) {
            tracing::info!("Ctrl-C: sweep stopped after `{}`", point.label);
            break;
        }
    }
    bar.finish_with_message("done");
    report(
        g,
        &base.graph.graph.name,
        &spec,
        &compare.candidates,
        &result,
    )?;
    Ok(if control.interrupted.load(Ordering::SeqCst) {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}

/// Every point's plan, validated before the first runs.
fn plan_points(g: &GraphArgs, spec: &SweepSpec) -> Result<Vec<crate::check::Plan>, String> {
    spec.points
        .iter()
        .enumerate()
        .map(|(i, point)| {
            let sets = point
                .set
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            pipeline::plan_with(g, sets)
                .map_err(|e| format!("sweep.points[{i}] (`{}`):\n{e}", point.label))
        })
        .collect()
}

/// The table, JSON and chart of a finished sweep.
fn report(
    g: &GraphArgs,
    name: &str,
    spec: &SweepSpec,
    candidates: &[String],
    result: &SweepResult,
) -> Result<(), String> {
    println!(
        "\nsweep of {} ({}):\n{}",
        g.graph.display(),
        spec.metric,
        result.table()
    );
    if let Some(path) = &spec.json {
        compare::write_json(path, result)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &spec.chart {
        let groups: Vec<String> = result.points.iter().map(|p| p.label.clone()).collect();
        let panel = chart::Panel {
            title: &spec.metric,
            groups: &groups,
            values: result.values(),
        };
        match chart::bars(
            path,
            &format!("{}: {} per point", name, spec.metric),
            candidates,
            &[panel],
        ) {
            Ok(()) => println!("wrote {}", path.display()),
            Err(e) => tracing::warn!("no chart: {e}"),
        }
    }
    Ok(())
}
