//! `runtime`: graph → validate → load → wire → run.

mod autobuild;
mod bench;
mod chart;
mod check;
mod compare;
mod dist;
use schemas::envelope;
mod exec;
mod graph;
mod placement;
mod plugin;
mod record;
mod ros2;
mod schema;
mod stats;
mod sweep;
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
#[command(
    name = "runtime",
    version,
    about = "Run dataflow graphs of plugin nodes over Zenoh"
)]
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
    /// Instance id, the second segment of every link key (default: the graph's `instance:`,
    /// else `main`); give two copies of one graph different ones to run them side by side.
    #[arg(long)]
    instance: Option<String>,
    /// Do not build missing or stale workspace node crates (also RUNTIME_NO_BUILD=1);
    /// `build:` steps of nodes with a missing `path:` still run.
    #[arg(long)]
    no_build: bool,
}

/// Where a `run` / `record` process sits in a graph spread over hosts.
#[derive(clap::Args, Clone)]
struct PlaceArgs {
    /// Run only the nodes placed on this host (`host:`; `hosts:` names them). Without it:
    /// the nodes of `default_host:`, or the nodes without `host:`.
    #[arg(long)]
    host: Option<String>,
    /// Seconds to wait for linked nodes on other hosts (default: the graph's `wait_timeout_s`, 30).
    #[arg(long, value_name = "SECS")]
    wait_timeout: Option<f64>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a graph until every source has ended and every sink has finished.
    Run {
        #[command(flatten)]
        g: GraphArgs,
        #[command(flatten)]
        p: PlaceArgs,
        /// Source pacing: realtime (rate_hz), max (as fast as downstream allows), or a factor.
        #[arg(long, default_value = "realtime")]
        speed: exec::Speed,
    },
    /// Run a graph like `run` and record the messages of some of its links into an MCAP
    /// file (one channel per link, JSON messages, or a ROS 2 bag with `--format ros2`;
    /// Foxglove opens both, `mcap-source` replays them).
    Record {
        #[command(flatten)]
        g: GraphArgs,
        #[command(flatten)]
        p: PlaceArgs,
        /// Links to record, as node/port (comma-separated or repeated), or `all`.
        #[arg(long, value_delimiter = ',', required = true)]
        links: Vec<String>,
        /// The MCAP file to write (replaced; parent folders are created).
        #[arg(short = 'o', long = "output", value_name = "FILE")]
        output: PathBuf,
        /// json: our schemas as JSON; ros2: a ROS 2 bag (CDR, ros2msg schemas, `ros2 bag
        /// play` replays it) of the clouds, tracks and detections.
        #[arg(long, value_enum, default_value = "json")]
        format: record::Format,
        /// Source pacing: realtime (rate_hz), max (as fast as downstream allows), or a factor.
        #[arg(long, default_value = "realtime")]
        speed: exec::Speed,
    },
    /// Run a graph and put candidate nodes side by side: their figures (the `Metrics` of
    /// evaluators downstream of each) and latency, as a table, JSON and a PNG bar chart.
    Compare {
        #[command(flatten)]
        g: GraphArgs,
        /// Node ids to compare (default: the graph's `compare.candidates`).
        #[arg(long, value_delimiter = ',')]
        candidates: Vec<String>,
        /// Write the bar chart here (default: the graph's `compare.chart`).
        #[arg(long)]
        chart: Option<PathBuf>,
        /// Write the comparison as JSON here (default: the graph's `compare.json`).
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value = "max")]
        speed: exec::Speed,
    },
    /// Run a graph once per point of its `sweep:` section and tabulate the compare
    /// candidates' figure (`sweep.metric`) per point.
    Sweep {
        #[command(flatten)]
        g: GraphArgs,
        #[arg(long, default_value = "max")]
        speed: exec::Speed,
    },
    /// Validate a graph offline: files, plugins, ports, schemas, cycles, node configs.
    Check {
        #[command(flatten)]
        g: GraphArgs,
    },
    /// List every node kind on the plugin search path (or one kind in detail).
    Nodes { kind: Option<String> },
    /// Print a graph as Mermaid (default) or DOT.
    Graph {
        #[command(flatten)]
        g: GraphArgs,
        #[arg(long)]
        dot: bool,
    },
    /// Print the decoded messages of a link (`<graph>/<instance>/<node>/<port>`, the
    /// instance is `main` unless set; Zenoh wildcards work, e.g. `indoor/*/track/tracks`).
    Echo {
        key: String,
        #[command(flatten)]
        tap: tools::TapArgs,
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
        #[command(flatten)]
        tap: tools::TapArgs,
        /// Stop after this many seconds.
        #[arg(long)]
        duration: Option<f64>,
    },
    /// Publish on a link key: inject a test message (--schema S --json '{…}'), or check that
    /// receivers and access control refuse what they should (--payload / --raw bytes).
    /// Exit 0 once sent to a subscriber, 3 if none was reachable.
    Put {
        key: String,
        #[command(flatten)]
        tap: tools::TapArgs,
        /// Schema of --json / --payload, e.g. PointCloud.
        #[arg(long)]
        schema: Option<String>,
        /// The message as JSON, as `runtime echo --full` prints it (needs --schema).
        #[arg(long, conflicts_with_all = ["payload", "raw"])]
        json: Option<String>,
        /// This text as the payload of an envelope naming --schema, unchecked.
        #[arg(long, conflicts_with = "raw")]
        payload: Option<String>,
        /// This text as it is, without the runtime's envelope.
        #[arg(long)]
        raw: Option<String>,
        /// How many times to send it.
        #[arg(long, default_value_t = 1)]
        count: u64,
        #[arg(long, default_value_t = 10.0)]
        rate_hz: f64,
        /// Seconds to wait for a subscriber before sending.
        #[arg(long, default_value_t = 5.0)]
        wait: f64,
    },
    /// Print a JSON Schema (draft 7) of the graph file, node configs included from the
    /// kinds on the plugin search path, for editors (yaml-language-server).
    Schema {
        /// Write it to this file instead of stdout.
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
    /// Pack the runtime, every node library, the models, ONNX Runtime and the graphs into
    /// one folder that runs on any machine of this architecture, without the build tree.
    Dist {
        /// The folder to create (it must not exist or be empty).
        out: PathBuf,
    },
    /// Run a Zenoh router (Zenoh's own router mode) that runtime processes of a distributed
    /// graph connect to instead of to each other; runs until Ctrl-C.
    Router {
        /// Endpoints to listen on.
        #[arg(long, default_value = "tcp/0.0.0.0:7447")]
        listen: Vec<String>,
        /// Other routers to connect to.
        #[arg(long)]
        connect: Vec<String>,
        /// A Zenoh config file (JSON5): TLS certificates, access control (deploy/tls/);
        /// --listen / --connect replace its endpoints.
        #[arg(long)]
        zenoh_config: Option<PathBuf>,
    },
    /// Measure one hop's overhead (node → Zenoh → node) next to raw Zenoh put → callback,
    /// in one process and to a second process over TCP and over shared memory.
    Bench {
        /// Messages per measurement (at most 2 GB of payload per measurement: fewer for
        /// large sizes).
        #[arg(long, default_value_t = 20_000)]
        messages: usize,
        /// Payload sizes in bytes, comma-separated: one table each.
        #[arg(long, value_delimiter = ',', default_value = "20000,2400000")]
        size: Vec<usize>,
        /// The hop graph to measure.
        #[arg(long, default_value = "graphs/bench-hop.yaml")]
        graph: PathBuf,
    },
    /// Remove the shared-memory segments no live process maps, once process `after` has
    /// exited (started by every process with `zenoh.shared_memory`; not for direct use).
    #[command(hide = true)]
    ShmCleanup {
        #[arg(long)]
        after: u32,
    },
    /// `runtime bench`'s second process for the raw Zenoh rows (not for direct use).
    #[command(hide = true)]
    BenchPeer {
        #[arg(long)]
        connect: String,
        /// Messages to time, after `warmup` untimed ones.
        #[arg(long)]
        count: usize,
        #[arg(long)]
        warmup: usize,
        #[arg(long)]
        shared_memory: bool,
    },
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_env("RUNTIME_LOG")
                .unwrap_or_else(|_| "error".into()),
        )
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
        Cmd::Run { g, p, speed } => run(&g, Some(&p), speed, None, None),
        Cmd::Record {
            g,
            p,
            links,
            output,
            format,
            speed,
        } => run(&g, Some(&p), speed, None, Some((links, output, format))),
        Cmd::Compare {
            g,
            candidates,
            chart,
            json,
            speed,
        } => {
            let mut sets = vec![];
            if !candidates.is_empty() {
                sets.push((
                    "compare.candidates".to_string(),
                    serde_yaml::to_value(&candidates).map_err(|e| e.to_string())?,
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
            run(&g, None, speed, Some(sets), None)
        }
        Cmd::Sweep { g, speed } => run_sweep(&g, speed),
        Cmd::Check { g } => {
            let plan = plan(&g)?;
            let sources = plan.nodes.iter().filter(|n| n.kind.is_source()).count();
            let links: usize = plan.nodes.iter().map(|n| n.inputs.len()).sum();
            println!(
                "{}: ok — {} nodes ({sources} sources), {links} links",
                g.graph.display(),
                plan.nodes.len()
            );
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Nodes { kind } => tools::list_nodes(kind.as_deref()),
        Cmd::Graph { g, dot } => {
            let plan = plan(&g)?;
            print!(
                "{}",
                if dot {
                    tools::dot(&plan)
                } else {
                    tools::mermaid(&plan)
                }
            );
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Echo {
            key,
            tap,
            count,
            full,
        } => tools::echo(&key, tap, count, full),
        Cmd::Hz { key, tap, duration } => tools::hz(&key, tap, duration),
        Cmd::Put {
            key,
            tap,
            schema,
            json,
            payload,
            raw,
            count,
            rate_hz,
            wait,
        } => {
            let what =
                match (schema, json, payload, raw) {
                    (_, _, _, Some(raw)) => tools::PutWhat::Raw(raw.into_bytes()),
                    (Some(schema), Some(json), None, None) => tools::PutWhat::Json { schema, json },
                    (Some(schema), None, Some(p), None) => tools::PutWhat::Payload {
                        schema,
                        bytes: p.into_bytes(),
                    },
                    _ => return Err(
                        "put: give --schema S with --json '{…}' or --payload TEXT, or --raw TEXT"
                            .into(),
                    ),
                };
            tools::put(&key, tap, what, count, rate_hz, wait)
        }
        Cmd::Schema { out } => {
            let registry = plugin::Registry::scan(plugin::search_dirs());
            for p in &registry.problems {
                eprintln!("runtime: schema: warning: {p}");
            }
            let text = serde_json::to_string_pretty(&schema::graph_schema(&registry))
                .map_err(|e| format!("schema: {e}"))?;
            match out {
                Some(path) => {
                    std::fs::write(&path, text + "\n")
                        .map_err(|e| format!("schema: cannot write {}: {e}", path.display()))?;
                    eprintln!(
                        "runtime: wrote {} ({} node kinds); in a graph file: # yaml-language-server: $schema={}",
                        path.display(),
                        registry.kinds.len(),
                        path.display()
                    );
                }
                None => println!("{text}"),
            }
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Dist { out } => {
            let c = dist::dist(&out)?;
            for w in &c.warnings {
                eprintln!("runtime: dist: warning: {w}");
            }
            println!(
                "{}: the runtime, {} node libraries ({} kinds), {} model files, ONNX Runtime {}, {}; {:.1} MB",
                out.display(),
                c.libraries,
                c.kinds,
                c.shipped_files,
                if c.onnx_runtime {
                    "included"
                } else {
                    "not found"
                },
                if c.folders.is_empty() {
                    "no graphs".to_string()
                } else {
                    c.folders.join("/ and ") + "/"
                },
                c.bytes as f64 / 1e6
            );
            println!(
                "run it there: {}/runtime run graphs/indoor.yaml  (ship it: tar czf runtime.tar.gz -C {} .)",
                out.display(),
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Router {
            listen,
            connect,
            zenoh_config,
        } => tools::router(listen, connect, zenoh_config),
        Cmd::Bench {
            messages,
            size,
            graph,
        } => bench::run(messages, &size, graph),
        Cmd::ShmCleanup { after } => {
            transport::cleanup_after(after);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::BenchPeer {
            connect,
            count,
            warmup,
            shared_memory,
        } => bench::peer(&connect, count, warmup, shared_memory),
    }
}

/// Load, build what is missing, resolve and validate a graph.
fn plan(g: &GraphArgs) -> Result<check::Plan, String> {
    plan_with(g, Vec::new())
}

/// [`plan`], with overrides applied before the command line's `--set`s.
fn plan_with(
    g: &GraphArgs,
    mut sets: Vec<(String, serde_yaml::Value)>,
) -> Result<check::Plan, String> {
    if let Some(i) = &g.instance {
        sets.push(("instance".into(), serde_yaml::Value::String(i.clone())));
    }
    for s in &g.sets {
        sets.push(graph::parse_set(s)?);
    }
    let loaded = graph::load(&g.graph, &sets)?;
    for note in &loaded.notes {
        eprintln!("runtime: note: {note}");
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

/// `compare`: `Some(overrides)` (possibly none) makes a `compare:` section mandatory.
/// `record`: links to record and the MCAP file (`runtime record`).
/// `place`: `run` / `record` honour `--host`; `compare` runs the whole graph in one process.
fn run(
    g: &GraphArgs,
    place: Option<&PlaceArgs>,
    speed: exec::Speed,
    compare: Option<Vec<(String, serde_yaml::Value)>>,
    record: Option<(Vec<String>, PathBuf, record::Format)>,
) -> Result<ExitCode, String> {
    let must_compare = compare.is_some();
    // The whole graph is validated (every port, every schema, on every host) before the
    // nodes of other hosts are set aside.
    let plan = plan_with(g, compare.unwrap_or_default())?;
    if let Some(t) = place.and_then(|p| p.wait_timeout)
        && !(t.is_finite() && t > 0.0)
    {
        return Err(format!(
            "--wait-timeout {t}: must be a positive number of seconds"
        ));
    }
    // `--links` name links of the whole graph; check them before the other hosts' nodes go.
    let wanted = match &record {
        Some((links, _, format)) if links.iter().any(|l| l.trim() != "all") => Some(
            record::select(&plan, links, *format)
                .map_err(|e| format!("{e}\n{}: cannot record", g.graph.display()))?,
        ),
        _ => None,
    };
    let (plan, placement) = match place {
        Some(p) => placement::select(plan, p.host.as_deref(), p.wait_timeout)?,
        None => {
            let everything = placement::Placement::everything(&plan);
            (plan, everything)
        }
    };
    if must_compare && plan.graph.graph.compare.is_none() {
        return Err(format!(
            "{}: nothing to compare: give --candidates a,b or add `compare: {{ candidates: [a, b] }}` to the graph",
            g.graph.display()
        ));
    }
    let recorder = match &record {
        Some((links, path, format)) => {
            let links = match wanted {
                Some(w) => w,
                None => record::select(&plan, links, *format)
                    .map_err(|e| format!("{e}\n{}: cannot record", g.graph.display()))?,
            };
            let gr = &plan.graph.graph;
            if let Some(l) = links.iter().find(|l| {
                !plan
                    .nodes
                    .iter()
                    .any(|n| l.topic.starts_with(&format!("{}/", n.id)))
            }) {
                let node = l.topic.split('/').next().unwrap_or_default();
                let host = gr
                    .nodes
                    .get(node)
                    .and_then(|n| n.host.as_deref())
                    .or(gr.default_host.as_deref());
                let run = host
                    .map(|h| format!("--host {h}"))
                    .unwrap_or_else(|| "no --host".into());
                return Err(format!(
                    "error: --links: `{}` is produced by node `{node}`, which runs in another process\n  fix: record it in that process (`runtime record ... {run}`)\n{}: cannot record",
                    l.topic,
                    g.graph.display()
                ));
            }
            Some(record::Recorder::start(
                path, links, &plan, &g.graph, *format,
            )?)
        }
        None => None,
    };
    let control = exec::Control::new();
    install_ctrlc(control.clone());
    let sources: Vec<bool> = plan.nodes.iter().map(|n| n.kind.is_source()).collect();
    let name = plan.graph.graph.name.clone();
    describe_start(
        &plan,
        g.graph.as_path(),
        place.and_then(|p| p.host.as_deref()),
    );
    let taps = recorder.as_ref().map(|r| r.taps()).unwrap_or_default();
    let outcome = exec::run_placed(&plan, speed, control, taps, &placement);
    // Close the recording whatever happened, so that it is readable.
    let recorded = recorder.map(record::Recorder::finish);
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            match &recorded {
                Some(Err(r)) => eprintln!("error: record: {r}"),
                // Nothing ran: leave no empty recording behind.
                Some(Ok(report)) if report.messages() == 0 => {
                    let _ = std::fs::remove_file(&report.path);
                }
                _ => {}
            }
            return Err(e);
        }
    };
    println!("\n{}", stats::table(&outcome.reports, &sources));
    println!(
        "graph `{name}` finished in {:.2} s",
        outcome.elapsed.as_secs_f64()
    );
    match recorded {
        Some(Ok(report)) => print!("\n{}", report.table()),
        Some(Err(e)) => {
            eprintln!("error: record: {e}");
            return Ok(ExitCode::from(1));
        }
        None => {}
    }
    if let Some(spec) = &plan.graph.graph.compare
        && outcome.failures.is_empty()
    {
        let comparison = compare::collect(&plan, spec, &outcome);
        println!(
            "\ncomparison ({}):\n{}",
            g.graph.display(),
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
            match chart::bars(path, &format!("{name}: side by side"), &series, &panels) {
                Ok(()) => println!("wrote {}", path.display()),
                Err(e) => eprintln!("runtime: warning: no chart: {e}"),
            }
        }
    }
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

fn describe_start(plan: &check::Plan, file: &Path, host: Option<&str>) {
    let g = &plan.graph.graph;
    let z = &g.zenoh;
    let on = host
        .or(g.default_host.as_deref())
        .map(|h| format!(" on host `{h}`"))
        .unwrap_or_default();
    let instance = if g.instance == graph::DEFAULT_INSTANCE {
        String::new()
    } else {
        format!(" (instance `{}`)", g.instance)
    };
    eprintln!(
        "runtime: graph `{}`{instance} from {}: {} nodes{on}",
        g.name,
        file.display(),
        plan.nodes.len()
    );
    for n in &plan.nodes {
        eprintln!(
            "runtime:   {:<10} {:<14} {}",
            n.id,
            n.kind.name,
            n.kind.file.display()
        );
    }
    if !z.listen.is_empty() {
        eprintln!(
            "runtime: links are tappable at {} (e.g. runtime echo {}/{}/<node>/<port>)",
            z.listen.join(", "),
            g.name,
            g.instance
        );
    }
}

fn install_ctrlc(control: Arc<exec::Control>) {
    let result = ctrlc::set_handler(move || {
        if control.stop.swap(true, Ordering::SeqCst) && control.interrupted.load(Ordering::SeqCst) {
            eprintln!("runtime: second Ctrl-C: aborting without flushing");
            std::process::exit(130);
        }
        control.interrupted.store(true, Ordering::SeqCst);
        eprintln!(
            "runtime: Ctrl-C: stopping sources; the graph drains and sinks flush (Ctrl-C again to abort)"
        );
    });
    if let Err(e) = result {
        eprintln!("runtime: warning: cannot install the Ctrl-C handler: {e}");
    }
}

/// `runtime sweep`: validate every point first, then run them one after another.
fn run_sweep(g: &GraphArgs, speed: exec::Speed) -> Result<ExitCode, String> {
    let base = plan(g)?;
    let (Some(spec), Some(compare)) = (
        base.graph.graph.sweep.clone(),
        base.graph.graph.compare.clone(),
    ) else {
        return Err(format!(
            "{}: nothing to sweep: add `sweep: {{ points: [...] }}` and `compare: {{ candidates: [...] }}`",
            g.graph.display()
        ));
    };
    let mut plans = Vec::new();
    for (i, point) in spec.points.iter().enumerate() {
        let sets = point
            .set
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let plan = plan_with(g, sets)
            .map_err(|e| format!("sweep.points[{i}] (`{}`):\n{e}", point.label))?;
        plans.push(plan);
    }
    let control = exec::Control::new();
    install_ctrlc(control.clone());
    let bar = indicatif::ProgressBar::new(plans.len() as u64).with_style(
        indicatif::ProgressStyle::with_template(
            "sweep [{bar:30}] {pos}/{len} points, {elapsed} (eta {eta}) {msg}",
        )
        .map_err(|e| e.to_string())?
        .progress_chars("=> "),
    );
    let mut result = sweep::SweepResult::new(&spec, &compare.candidates);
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
        result.points.push(sweep::PointResult {
            label: point.label.clone(),
            seconds: outcome.elapsed.as_secs_f64(),
            comparison,
        });
        bar.inc(1);
        if control.stop.load(Ordering::SeqCst) {
            eprintln!("runtime: Ctrl-C: sweep stopped after `{}`", point.label);
            break;
        }
    }
    bar.finish_with_message("done");
    println!(
        "\nsweep of {} ({}):\n{}",
        g.graph.display(),
        spec.metric,
        result.table()
    );
    if let Some(path) = &spec.json {
        compare::write_json(path, &result)?;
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
            &format!("{}: {} per point", base.graph.graph.name, spec.metric),
            &compare.candidates,
            &[panel],
        ) {
            Ok(()) => println!("wrote {}", path.display()),
            Err(e) => eprintln!("runtime: warning: no chart: {e}"),
        }
    }
    Ok(if control.interrupted.load(Ordering::SeqCst) {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}
