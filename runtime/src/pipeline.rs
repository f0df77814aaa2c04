//! `run`, `record`, `compare` and `check`, top-down as one pipeline of types:
//! graph file ([`GraphArgs`]) → validated plan ([`plan`]: load, build, check) → this
//! host's part (`placement::select`) → running graph (`exec::run_placed`) → report (the
//! statistics table, then each [`Observer`]'s part). What `record` and `compare` add to a
//! run is an observer attached to it, not a mode of this code.

use crate::check::Plan;
use crate::cli::{GraphArgs, PlaceArgs};
use crate::exec::{self, Outcome, Tap};
use crate::{autobuild, check, graph, placement, plugin, stats};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// Something attached to a run. Called in this order: [`Observer::whole`] (the whole
/// graph's plan, before other hosts' nodes are set aside), [`Observer::start`] (this
/// host's plan; its taps are attached), [`Observer::stop`] (right after the run, whatever
/// happened), [`Observer::report`] (after the statistics, if the run completed).
pub trait Observer {
    /// Check what the observer needs of the whole graph.
    fn whole(&mut self, _plan: &Plan) -> Result<(), String> {
        Ok(())
    }
    /// Start on this host's plan; returns the links to tap.
    fn start(&mut self, plan: &Plan) -> Result<Vec<Tap>, String>;
    /// The run ended (`ran`: it got as far as running the graph): close what is open.
    fn stop(&mut self, _ran: bool) {}
    /// Print this observer's part of the report; an `Err` is printed and makes the exit
    /// code 1.
    fn report(self: Box<Self>, plan: &Plan, outcome: &Outcome) -> Result<(), String>;
}

/// Load, build what is missing, resolve and validate a graph.
pub fn plan(g: &GraphArgs) -> Result<Plan, String> {
    plan_with(g, Vec::new())
}

/// [`plan`], with overrides applied before the command line's `--set`s.
pub fn plan_with(
    g: &GraphArgs,
    mut sets: Vec<(String, serde_yaml::Value)>,
) -> Result<Plan, String> {
    if let Some(i) = &g.instance {
        sets.push(("instance".into(), serde_yaml::Value::String(i.clone())));
    }
    for s in &g.sets {
        sets.push(graph::parse_set(s)?);
    }
    let loaded = graph::load(&g.graph, &sets)?;
    for note in &loaded.notes {
        tracing::info!("{note}");
    }
    let no_build = g.no_build
        || std::env::var_os("RUNTIME_NO_BUILD").is_some_and(|v| v != "0" && !v.is_empty());
    run_build_steps(&loaded)?;
    if !no_build && let Some(ws) = autobuild::detect() {
        let kinds: Vec<&str> = loaded
            .graph
            .nodes
            .values()
            .filter(|n| n.path.is_none())
            .map(|n| n.plugin.as_str())
            .collect();
        ws.ensure(&kinds)?;
    }
    let mut registry = plugin::Registry::scan(plugin::search_dirs());
    let file = g.graph.display().to_string();
    check::plan(loaded, &mut registry).map_err(|diags| {
        let mut out: Vec<String> = diags.iter().map(|d| d.render(&file)).collect();
        if diags.iter().any(|d| d.key.ends_with(".plugin")) && !registry.problems.is_empty() {
            out.push("note: libraries on the plugin search path that could not be used:".into());
            out.extend(registry.problems.iter().map(|p| format!("  {p}")));
        }
        out.push(format!("{file}: {} problem(s) found", diags.len()));
        out.join("\n")
    })
}

/// `build:` commands of nodes whose explicit `path:` does not exist yet.
fn run_build_steps(loaded: &graph::LoadedGraph) -> Result<(), String> {
    for (id, spec) in &loaded.graph.nodes {
        if let (Some(path), Some(cmd)) = (&spec.path, &spec.build) {
            let file = if path.is_absolute() {
                path.clone()
            } else {
                loaded.dir().join(path)
            };
            if !file.exists() {
                autobuild::run_build_step(id, cmd, loaded.dir(), &file)?;
            }
        }
    }
    Ok(())
}

/// `runtime check`: the plan, summed up.
pub fn check(g: &GraphArgs) -> Result<ExitCode, String> {
    let plan = plan(g)?;
    let sources = plan.nodes.iter().filter(|n| n.kind.is_source()).count();
    let links: usize = plan.nodes.iter().map(|n| n.inputs.len()).sum();
    println!(
        "{}: ok — {} nodes ({sources} sources), {links} links",
        g.graph.display(),
        plan.nodes.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// Run a graph (this host's part with `place`), with `sets` applied before the command
/// line's and `observers` attached.
pub fn run(
    g: &GraphArgs,
    place: Option<&PlaceArgs>,
    speed: exec::Speed,
    sets: Vec<(String, serde_yaml::Value)>,
    mut observers: Vec<Box<dyn Observer>>,
) -> Result<ExitCode, String> {
    // The whole graph is validated (every port, every schema, on every host) before the
    // nodes of other hosts are set aside.
    let plan = plan_with(g, sets)?;
    if let Some(t) = place.and_then(|p| p.wait_timeout)
        && !(t.is_finite() && t > 0.0)
    {
        return Err(format!(
            "--wait-timeout {t}: must be a positive number of seconds"
        ));
    }
    for o in &mut observers {
        o.whole(&plan)?;
    }
    let (plan, placement) = match place {
        Some(p) => placement::select(plan, p.host.as_deref(), p.wait_timeout)?,
        None => {
            let everything = placement::Placement::everything(&plan);
            (plan, everything)
        }
    };
    let mut taps = Vec::new();
    for o in &mut observers {
        match o.start(&plan) {
            Ok(t) => taps.extend(t),
            Err(e) => {
                observers.iter_mut().for_each(|o| o.stop(false));
                return Err(e);
            }
        }
    }
    let control = exec::Control::new();
    install_ctrlc(control.clone());
    describe_start(
        &plan,
        g.graph.as_path(),
        place.and_then(|p| p.host.as_deref()),
    );
    let outcome = exec::run_placed(&plan, speed, control, taps, &placement);
    // Close recordings whatever happened, so that they are readable.
    for o in &mut observers {
        o.stop(outcome.is_ok());
    }
    let outcome = outcome?;
    let sources: Vec<bool> = plan.nodes.iter().map(|n| n.kind.is_source()).collect();
    println!("\n{}", stats::table(&outcome.reports, &sources));
    println!(
        "graph `{}` finished in {:.2} s",
        plan.graph.graph.name,
        outcome.elapsed.as_secs_f64()
    );
    let mut failed = !outcome.failures.is_empty();
    for o in observers {
        if let Err(e) = o.report(&plan, &outcome) {
            tracing::error!("{e}");
            failed = true;
        }
    }
    for f in &outcome.failures {
        tracing::error!("{f}");
    }
    if failed {
        return Ok(ExitCode::from(1));
    }
    if outcome.interrupted {
        tracing::info!("stopped by Ctrl-C; sinks were flushed");
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

fn describe_start(plan: &Plan, file: &Path, host: Option<&str>) {
    let g = &plan.graph.graph;
    let on = host
        .or(g.default_host.as_deref())
        .map(|h| format!(" on host `{h}`"))
        .unwrap_or_default();
    let instance = if g.instance == graph::DEFAULT_INSTANCE {
        String::new()
    } else {
        format!(" (instance `{}`)", g.instance)
    };
    tracing::info!(
        "graph `{}`{instance} from {}: {} nodes{on}",
        g.name,
        file.display(),
        plan.nodes.len()
    );
    for n in &plan.nodes {
        tracing::info!(
            "  {:<10} {:<14} {}",
            n.id,
            n.kind.name,
            n.kind.file.display()
        );
    }
    if !g.zenoh.listen.is_empty() {
        tracing::info!(
            "links are tappable at {} (e.g. runtime echo {}/{}/<node>/<port>)",
            g.zenoh.listen.join(", "),
            g.name,
            g.instance
        );
    }
}

/// First Ctrl-C: stop the sources and drain; the second: exit at once.
pub fn install_ctrlc(control: Arc<exec::Control>) {
    let result = ctrlc::set_handler(move || {
        if control.stop.swap(true, Ordering::SeqCst) && control.interrupted.load(Ordering::SeqCst) {
            tracing::info!("second Ctrl-C: aborting without flushing");
            std::process::exit(130);
        }
        control.interrupted.store(true, Ordering::SeqCst);
        tracing::info!(
            "Ctrl-C: stopping sources; the graph drains and sinks flush (Ctrl-C again to abort)"
        );
    });
    if let Err(e) = result {
        tracing::warn!("cannot install the Ctrl-C handler: {e}");
    }
}
