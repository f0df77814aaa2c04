//! `runtime`: graph → validate → load → wire → run.

mod autobuild;
mod bench;
mod check;
mod envelope;
mod exec;
mod graph;
mod plugin;
mod stats;
mod tools;
mod transport;

use clap::{Parser, Subcommand};

// Link buffers are allocated on the sending node's thread and freed on the receiving one;
// glibc's arenas serialise such cross-thread frees on a lock, mimalloc does not.
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;

#[derive(Parser)]
#[command(name = "runtime", version, about = "Run dataflow graphs of plugin nodes over Zenoh")]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(clap::Args, Clone)]
struct GraphArgs {
    /// Graph file (YAML).
    graph: PathBuf,
    /// Override a graph key, e.g. --set nodes.cluster.plugin=dbscan (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Do not build missing or stale workspace node crates (also RUNTIME_NO_BUILD=1);
    /// `build:` steps of nodes with a missing `path:` still run.
    #[arg(long)]
    no_build: bool,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a graph until every source has ended and every sink has finished.
    Run {
        #[command(flatten)]
        g: GraphArgs,
        /// Source pacing: realtime (rate_hz), max (as fast as downstream allows), or a factor.
        #[arg(long, default_value = "realtime")]
        speed: exec::Speed,
    },
    /// Validate a graph offline: files, plugins, ports, schemas, cycles, node configs.
    Check {
        #[command(flatten)]
        g: GraphArgs,
    },
    /// List every node kind on the plugin search path (or one kind in detail).
    Nodes {
        kind: Option<String>,
    },
    /// Print a graph as Mermaid (default) or DOT.
    Graph {
        #[command(flatten)]
        g: GraphArgs,
        #[arg(long)]
        dot: bool,
    },
    /// Print the decoded messages of a link (`<graph>/<node>/<port>`; Zenoh wildcards work).
    Echo {
        key: String,
        /// Endpoint of a running graph's Zenoh listener.
        #[arg(long, default_value = "tcp/127.0.0.1:7447")]
        connect: Vec<String>,
        /// Exit after this many messages.
        #[arg(long)]
        count: Option<u64>,
        /// Print whole arrays instead of the first few items.
        #[arg(long)]
        full: bool,
    },
    /// Print the message rate of a link once a second.
    Hz {
        key: String,
        #[arg(long, default_value = "tcp/127.0.0.1:7447")]
        connect: Vec<String>,
        /// Stop after this many seconds.
        #[arg(long)]
        duration: Option<f64>,
    },
    /// Measure one hop's overhead (node → Zenoh → node) next to raw Zenoh put → callback.
    Bench {
        /// Messages per measurement.
        #[arg(long, default_value_t = 20_000)]
        messages: usize,
        /// Payload size in bytes.
        #[arg(long, default_value_t = 20_000)]
        size: usize,
        /// The hop graph to measure.
        #[arg(long, default_value = "graphs/bench-hop.yaml")]
        graph: PathBuf,
    },
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_env("RUNTIME_LOG").unwrap_or_else(|_| "error".into()))
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::from(2)
        }
    }
}

fn dispatch(cmd: Cmd) -> Result<ExitCode, String> {
    match cmd {
        Cmd::Run { g, speed } => run(&g, speed),
        Cmd::Check { g } => {
            let plan = plan(&g)?;
            let sources = plan.nodes.iter().filter(|n| n.kind.is_source()).count();
            let links: usize = plan.nodes.iter().map(|n| n.inputs.len()).sum();
            println!("{}: ok — {} nodes ({sources} sources), {links} links", g.graph.display(), plan.nodes.len());
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Nodes { kind } => tools::list_nodes(kind.as_deref()),
        Cmd::Graph { g, dot } => {
            let plan = plan(&g)?;
            print!("{}", if dot { tools::dot(&plan) } else { tools::mermaid(&plan) });
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Echo { key, connect, count, full } => tools::echo(&key, connect, count, full),
        Cmd::Hz { key, connect, duration } => tools::hz(&key, connect, duration),
        Cmd::Bench { messages, size, graph } => bench::run(messages, size, graph),
    }
}

/// Load, build what is missing, resolve and validate a graph.
fn plan(g: &GraphArgs) -> Result<check::Plan, String> {
    let sets = g.sets.iter().map(|s| graph::parse_set(s)).collect::<Result<Vec<_>, _>>()?;
    let loaded = graph::load(&g.graph, &sets)?;
    let no_build = g.no_build || std::env::var_os("RUNTIME_NO_BUILD").is_some_and(|v| v != "0" && !v.is_empty());
    run_build_steps(&loaded)?;
    if !no_build && let Some(ws) = autobuild::detect() {
        let kinds: Vec<&str> =
            loaded.graph.nodes.values().filter(|n| n.path.is_none()).map(|n| n.plugin.as_str()).collect();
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
            let file = if path.is_absolute() { path.clone() } else { loaded.dir().join(path) };
            if !file.exists() {
                autobuild::run_build_step(id, cmd, loaded.dir(), &file)?;
            }
        }
    }
    Ok(())
}

fn run(g: &GraphArgs, speed: exec::Speed) -> Result<ExitCode, String> {
    let plan = plan(g)?;
    let control = exec::Control::new();
    install_ctrlc(control.clone());
    let sources: Vec<bool> = plan.nodes.iter().map(|n| n.kind.is_source()).collect();
    let name = plan.graph.graph.name.clone();
    describe_start(&plan, g.graph.as_path());
    let outcome = exec::run(plan, speed, control)?;
    println!("\n{}", stats::table(&outcome.reports, &sources));
    println!("graph `{name}` finished in {:.2} s", outcome.elapsed.as_secs_f64());
    if !outcome.failures.is_empty() {
        for f in &outcome.failures {
            eprintln!("error: {f}");
        }
        return Ok(ExitCode::from(1));
    }
    if outcome.interrupted {
        eprintln!("runtime: stopped by Ctrl-C; sinks were flushed");
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

fn describe_start(plan: &check::Plan, file: &Path) {
    let z = &plan.graph.graph.zenoh;
    eprintln!("runtime: graph `{}` from {}: {} nodes", plan.graph.graph.name, file.display(), plan.nodes.len());
    for n in &plan.nodes {
        eprintln!("runtime:   {:<10} {:<14} {}", n.id, n.kind.name, n.kind.file.display());
    }
    if !z.listen.is_empty() {
        eprintln!("runtime: links are tappable at {} (e.g. runtime echo {}/<node>/<port>)", z.listen.join(", "), plan.graph.graph.name);
    }
}

fn install_ctrlc(control: Arc<exec::Control>) {
    let result = ctrlc::set_handler(move || {
        if control.stop.swap(true, Ordering::SeqCst) && control.interrupted.load(Ordering::SeqCst) {
            eprintln!("runtime: second Ctrl-C: aborting without flushing");
            std::process::exit(130);
        }
        control.interrupted.store(true, Ordering::SeqCst);
        eprintln!("runtime: Ctrl-C: stopping sources; the graph drains and sinks flush (Ctrl-C again to abort)");
    });
    if let Err(e) = result {
        eprintln!("runtime: warning: cannot install the Ctrl-C handler: {e}");
    }
}
