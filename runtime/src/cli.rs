//! The command line: every subcommand and its arguments (clap). `main` dispatches them.

use crate::{exec, record, tools};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "runtime",
    version,
    about = "Run dataflow graphs of plugin nodes over Zenoh"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Cmd,
}

#[derive(clap::Args, Clone)]
pub struct GraphArgs {
    /// Graph file (YAML).
    pub graph: PathBuf,
    /// Override a graph key, e.g. --set nodes.cluster.plugin=dbscan (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Instance id, the second segment of every link key (default: the graph's `instance:`,
    /// else `main`); give two copies of one graph different ones to run them side by side.
    #[arg(long)]
    pub instance: Option<String>,
    /// Do not build missing or stale workspace node crates (also RUNTIME_NO_BUILD=1);
    /// `build:` steps of nodes with a missing `path:` still run.
    #[arg(long)]
    pub no_build: bool,
}

/// Where a `run` / `record` process sits in a graph spread over hosts.
#[derive(clap::Args, Clone)]
pub struct PlaceArgs {
    /// Run only the nodes placed on this host (`host:`; `hosts:` names them). Without it:
    /// the nodes of `default_host:`, or the nodes without `host:`.
    #[arg(long)]
    pub host: Option<String>,
    /// Seconds to wait for linked nodes on other hosts (default: the graph's `wait_timeout_s`, 30).
    #[arg(long, value_name = "SECS")]
    pub wait_timeout: Option<f64>,
}

#[derive(Subcommand)]
pub enum Cmd {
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
    Record(RecordArgs),
    /// Run a graph and put candidate nodes side by side: their figures (the `Metrics` of
    /// evaluators downstream of each) and latency, as a table, JSON and a PNG bar chart.
    Compare(CompareArgs),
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

/// `runtime record`.
#[derive(clap::Args)]
pub struct RecordArgs {
    #[command(flatten)]
    pub g: GraphArgs,
    #[command(flatten)]
    pub p: PlaceArgs,
    /// Links to record, as node/port (comma-separated or repeated), or `all`.
    #[arg(long, value_delimiter = ',', required = true)]
    pub links: Vec<String>,
    /// The MCAP file to write (replaced; parent folders are created).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: PathBuf,
    /// json: our schemas as JSON; ros2: a ROS 2 bag (CDR, ros2msg schemas, `ros2 bag
    /// play` replays it) of the clouds, tracks and detections.
    #[arg(long, value_enum, default_value = "json")]
    pub format: record::Format,
    /// Source pacing: realtime (rate_hz), max (as fast as downstream allows), or a factor.
    #[arg(long, default_value = "realtime")]
    pub speed: exec::Speed,
}

/// `runtime compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub g: GraphArgs,
    /// Node ids to compare (default: the graph's `compare.candidates`).
    #[arg(long, value_delimiter = ',')]
    pub candidates: Vec<String>,
    /// Write the bar chart here (default: the graph's `compare.chart`).
    #[arg(long)]
    pub chart: Option<PathBuf>,
    /// Write the comparison as JSON here (default: the graph's `compare.json`).
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[arg(long, default_value = "max")]
    pub speed: exec::Speed,
}
