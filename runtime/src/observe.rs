//! The observers `runtime record` and `runtime compare` attach to a run
//! ([`crate::pipeline::Observer`]): a recorder of links into MCAP, and the side-by-side
//! table of the `compare:` candidates.

use crate::check::Plan;
use crate::cli::{CompareArgs, RecordArgs};
use crate::exec::{Outcome, Tap};
use crate::pipeline::{self, Observer};
use crate::{chart, compare, record};
use std::path::PathBuf;

/// `runtime record`: `run` with a recorder (and the comparison if the graph declares one).
pub fn record(a: RecordArgs) -> Result<std::process::ExitCode, String> {
    let recorder = Record::new(a.links, a.output, a.format, a.g.graph.clone());
    let compare = Compare::if_declared(a.g.graph.clone());
    let observers: Vec<Box<dyn Observer>> = vec![Box::new(recorder), Box::new(compare)];
    pipeline::run(&a.g, Some(&a.p), a.speed, vec![], observers)
}

/// `runtime compare`: the whole graph in one process (`--host` does not apply), the
/// command line's choices over the graph's `compare:` section.
pub fn compare(a: CompareArgs) -> Result<std::process::ExitCode, String> {
    let sets = Compare::overrides(&a.candidates, a.chart, a.json)?;
    let compare = Compare::new(a.g.graph.clone());
    pipeline::run(&a.g, None, a.speed, sets, vec![Box::new(compare)])
}

/// `runtime record`: the named links (or `all` of this host's) into an MCAP file.
pub struct Record {
    links: Vec<String>,
    path: PathBuf,
    format: record::Format,
    graph_file: PathBuf,
    /// Chosen on the whole graph when links are named, so that a link of another host's
    /// node is named as such rather than as unknown.
    wanted: Option<Vec<record::Link>>,
    recorder: Option<record::Recorder>,
    result: Option<Result<record::Report, String>>,
}

impl Record {
    pub fn new(
        links: Vec<String>,
        path: PathBuf,
        format: record::Format,
        graph_file: PathBuf,
    ) -> Record {
        Record {
            links,
            path,
            format,
            graph_file,
            wanted: None,
            recorder: None,
            result: None,
        }
    }

    fn cannot(&self, e: String) -> String {
        format!("{e}\n{}: cannot record", self.graph_file.display())
    }
}

impl Observer for Record {
    fn whole(&mut self, plan: &Plan) -> Result<(), String> {
        if self.links.iter().any(|l| l.trim() != "all") {
            let links =
                record::select(plan, &self.links, self.format).map_err(|e| self.cannot(e))?;
            self.wanted = Some(links);
        }
        Ok(())
    }

    fn start(&mut self, plan: &Plan) -> Result<Vec<Tap>, String> {
        let links = match self.wanted.take() {
            Some(w) => w,
            None => record::select(plan, &self.links, self.format).map_err(|e| self.cannot(e))?,
        };
        if let Some(l) = links.iter().find(|l| !produced_here(plan, &l.topic)) {
            return Err(self.cannot(elsewhere(plan, &l.topic)));
        }
        let recorder =
            record::Recorder::start(&self.path, links, plan, &self.graph_file, self.format)?;
        let taps = recorder.taps();
        self.recorder = Some(recorder);
        Ok(taps)
    }

    fn stop(&mut self, ran: bool) {
        let Some(recorder) = self.recorder.take() else {
            return;
        };
        let result = recorder.finish();
        match &result {
            Err(r) if !ran => tracing::error!("record: {r}"),
            // Nothing ran: leave no empty recording behind.
            Ok(report) if !ran && report.messages() == 0 => {
                let _ = std::fs::remove_file(&report.path);
            }
            _ => {}
        }
        self.result = Some(result);
    }

    fn report(self: Box<Self>, _plan: &Plan, _outcome: &Outcome) -> Result<(), String> {
        match self.result {
            Some(Ok(report)) => {
                print!("\n{}", report.table());
                Ok(())
            }
            Some(Err(e)) => Err(format!("record: {e}")),
            None => Ok(()),
        }
    }
}

fn produced_here(plan: &Plan, topic: &str) -> bool {
    plan.nodes
        .iter()
        .any(|n| topic.starts_with(&format!("{}/", n.id)))
}

/// A link of a node that another process runs: where to record it instead.
fn elsewhere(plan: &Plan, topic: &str) -> String {
    let gr = &plan.graph.graph;
    let node = topic.split('/').next().unwrap_or_default();
    let host = gr
        .nodes
        .get(node)
        .and_then(|n| n.host.as_deref())
        .or(gr.default_host.as_deref());
    let run = host
        .map(|h| format!("--host {h}"))
        .unwrap_or_else(|| "no --host".into());
    format!(
        "error: --links: `{topic}` is produced by node `{node}`, which runs in another process\n  fix: record it in that process (`runtime record ... {run}`)"
    )
}

/// The graph's `compare:` candidates side by side, as a table, JSON and a bar chart:
/// what `runtime compare` is for, and what `run` and `record` add when the graph has a
/// `compare:` section.
pub struct Compare {
    graph_file: PathBuf,
    /// `runtime compare`: a graph without a `compare:` section is an error.
    required: bool,
}

impl Compare {
    /// For `runtime compare`.
    pub fn new(graph_file: PathBuf) -> Compare {
        Compare {
            graph_file,
            required: true,
        }
    }

    /// For `run` and `record`: compares if the graph says what.
    pub fn if_declared(graph_file: PathBuf) -> Compare {
        Compare {
            graph_file,
            required: false,
        }
    }

    /// The command line's choices as overrides of the graph's `compare:` section.
    pub fn overrides(
        candidates: &[String],
        chart: Option<PathBuf>,
        json: Option<PathBuf>,
    ) -> Result<Vec<(String, serde_yaml::Value)>, String> {
        let mut sets = vec![];
        if !candidates.is_empty() {
            sets.push((
                "compare.candidates".to_string(),
                serde_yaml::to_value(candidates).map_err(|e| e.to_string())?,
            ));
        }
        for (key, path) in [("compare.chart", chart), ("compare.json", json)] {
            if let Some(p) = path {
                sets.push((
                    key.to_string(),
                    serde_yaml::Value::String(p.display().to_string()),
                ));
            }
        }
        Ok(sets)
    }
}

impl Observer for Compare {
    fn start(&mut self, plan: &Plan) -> Result<Vec<Tap>, String> {
        if self.required && plan.graph.graph.compare.is_none() {
            return Err(format!(
                "{}: nothing to compare: give --candidates a,b or add `compare: {{ candidates: [a, b] }}` to the graph",
                self.graph_file.display()
            ));
        }
        Ok(Vec::new())
    }

    fn report(self: Box<Self>, plan: &Plan, outcome: &Outcome) -> Result<(), String> {
        let Some(spec) = &plan.graph.graph.compare else {
            return Ok(());
        };
        if !outcome.failures.is_empty() {
            return Ok(());
        }
        let comparison = compare::collect(plan, spec, outcome);
        println!(
            "\ncomparison ({}):\n{}",
            self.graph_file.display(),
            compare::table(&comparison)
        );
        if let Some(path) = &spec.json {
            compare::write_json(path, &comparison)?;
            println!("wrote {}", path.display());
        }
        if let Some(path) = &spec.chart {
            let (names, values) = compare::series(&comparison, true);
            let one_group = [String::new()];
            let panels: Vec<chart::Panel> = names
                .iter()
                .map(|n| chart::Panel {
                    title: n,
                    groups: &one_group,
                    values: vec![values[n].clone()],
                })
                .collect();
            let series: Vec<String> = comparison
                .rows
                .iter()
                .map(|r| format!("{} ({})", r.node, r.kind))
                .collect();
            let title = format!("{}: side by side", plan.graph.graph.name);
            match chart::bars(path, &title, &series, &panels) {
                Ok(()) => println!("wrote {}", path.display()),
                Err(e) => tracing::warn!("no chart: {e}"),
            }
        }
        Ok(())
    }
}
