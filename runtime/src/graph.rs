//! The graph file: its types, and loading it with figment (file, then `RUNTIME_GRAPH__…`
//! environment variables, then `--set a.b.c=value` overrides).

use figment::Figment;
use figment::providers::{Env, Format, Serialized, Yaml};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Environment prefix for graph overrides; `__` separates key levels, e.g.
/// `RUNTIME_GRAPH__NODES__CLUSTER__PLUGIN=dbscan`. Scoped so that other `RUNTIME_*`
/// variables (plugin path, log level) never collide with graph keys.
pub const ENV_PREFIX: &str = "RUNTIME_GRAPH__";

#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Graph {
    /// First segment of every link key: `<name>/<instance>/<node>/<port>`.
    pub name: String,
    /// Second segment of every link key, so that copies of one graph (an A/B of whole
    /// pipelines) run side by side without crosstalk. Every process of one distributed run
    /// must use the same instance, so the default is a constant, not a random id.
    #[serde(default = "default_instance")]
    pub instance: String,
    #[serde(default)]
    pub zenoh: ZenohSpec,
    /// Named hosts (used by `host:` placement): the Zenoh endpoints of the process that
    /// runs each host's nodes (`runtime run G --host NAME`).
    #[serde(default)]
    pub hosts: BTreeMap<String, HostSpec>,
    /// Host of the nodes without `host:`; unset, they run in the process started without `--host`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default_host: Option<String>,
    /// How long a process waits for the nodes it is linked to on other hosts (seconds).
    #[serde(default = "default_wait_timeout")]
    pub wait_timeout_s: f64,
    /// The space objects can be in (`x`, `y`, `z`: [min, max] m in the pipeline frame),
    /// copied into the config of every node whose kind has a `scene` key and sets none of
    /// its own (denoise's gate, the tracker's area): one room, described once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<serde_json::Value>,
    /// Keyed by node id, so that overrides can address any node.
    pub nodes: BTreeMap<String, NodeSpec>,
    /// Links as ROS 2 topics over rmw_zenoh (see `crate::ros2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ros2: Option<crate::ros2::Ros2Spec>,
    /// Side-by-side comparison printed at the end of `runtime run` / `runtime compare`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareSpec>,
    /// Parameter points `runtime sweep` runs the graph at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
}

/// Which nodes to put side by side. Each candidate's figures are the `Metrics` sent by
/// nodes downstream of it (and of no other candidate); its latency is its own per-message
/// processing time.
#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// Node ids, in table order.
    pub candidates: Vec<String>,
    /// Figures to show (names sent in `Metrics`); empty: every overall figure (no `/`).
    #[serde(default)]
    pub metrics: Vec<String>,
    /// Bar chart (PNG) of the shown figures and the latency, relative to the working directory
    /// (like sinks' output paths).
    #[serde(default)]
    pub chart: Option<PathBuf>,
    /// The whole comparison as JSON.
    #[serde(default)]
    pub json: Option<PathBuf>,
}

/// Runs of one graph at several parameter points (`runtime sweep`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub points: Vec<SweepPoint>,
    /// The figure tabulated per point and candidate.
    #[serde(default = "default_sweep_metric")]
    pub metric: String,
    #[serde(default)]
    pub chart: Option<PathBuf>,
    #[serde(default)]
    pub json: Option<PathBuf>,
}

#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepPoint {
    pub label: String,
    /// Overrides for this point, like `--set` (`nodes.cluster.config.alpha: 1`).
    #[schemars(with = "BTreeMap<String, serde_json::Value>")]
    pub set: BTreeMap<String, serde_yaml::Value>,
}

pub const DEFAULT_INSTANCE: &str = "main";

fn default_instance() -> String {
    DEFAULT_INSTANCE.into()
}

fn default_wait_timeout() -> f64 {
    30.0
}

fn default_sweep_metric() -> String {
    "accuracy".into()
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ZenohSpec {
    /// `peer` (default) or `client`.
    #[serde(default)]
    pub mode: Option<String>,
    /// Endpoints to listen on, e.g. `tcp/127.0.0.1:7447`. Empty: no listener (links stay in-process).
    #[serde(default)]
    pub listen: Vec<String>,
    /// Endpoints to connect to.
    #[serde(default)]
    pub connect: Vec<String>,
    /// Multicast scouting; off unless asked for, so runs never join strangers' graphs.
    #[serde(default)]
    pub multicast_scouting: bool,
    /// A full Zenoh config file (JSON5); the keys above are applied on top of it.
    #[serde(default)]
    pub config: Option<PathBuf>,
    /// Zenoh shared memory between the processes of one machine: large messages are
    /// written into a shared-memory pool and receivers on the same host map it; links to
    /// other machines (or to a process with it off) keep the network path. Off by default.
    #[serde(default)]
    pub shared_memory: bool,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HostSpec {
    #[serde(default)]
    pub listen: Vec<String>,
    #[serde(default)]
    pub connect: Vec<String>,
    /// This host's own Zenoh config file (its TLS certificate, say), instead of `zenoh.config`.
    #[serde(default)]
    pub config: Option<PathBuf>,
    /// This host's `zenoh.shared_memory` (unset: the graph's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shared_memory: Option<bool>,
}

#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    /// Node kind, looked up on the plugin search path.
    pub plugin: String,
    /// Explicit library file (escape hatch for libraries outside the search path).
    #[serde(default)]
    pub path: Option<PathBuf>,
    /// Shell command that builds `path` when it is missing (run in the graph file's folder).
    #[serde(default)]
    pub build: Option<String>,
    /// Passed to the node as JSON.
    #[serde(default = "empty_map")]
    pub config: serde_json::Value,
    /// `input_port: node/output_port`, or the long form with a queue.
    #[serde(default)]
    pub inputs: BTreeMap<String, InputSpec>,
    #[serde(default)]
    pub host: Option<String>,
    /// Default queue of this node's inputs.
    #[serde(default)]
    pub queue: QueueSpec,
    /// What happens when the node fails.
    #[serde(default)]
    pub restart: RestartPolicy,
    /// Restarts allowed before the node counts as failed (policy `restart`).
    #[serde(default = "default_max_restarts")]
    pub max_restarts: u32,
    /// Sources: pace `next` calls at this rate (overridden by `--speed`).
    #[serde(default)]
    pub rate_hz: Option<f64>,
}

fn empty_map() -> serde_json::Value {
    serde_json::Value::Object(Default::default())
}

fn default_max_restarts() -> u32 {
    10
}

#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum InputSpec {
    Short(String),
    Long(InputLong),
}

#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InputLong {
    pub from: String,
    #[serde(default)]
    pub queue: Option<QueueSpec>,
}

impl InputSpec {
    pub fn from(&self) -> &str {
        match self {
            InputSpec::Short(s) => s,
            InputSpec::Long(l) => &l.from,
        }
    }
    pub fn queue<'a>(&'a self, default: &'a QueueSpec) -> &'a QueueSpec {
        match self {
            InputSpec::Long(InputLong { queue: Some(q), .. }) => q,
            _ => default,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct QueueSpec {
    #[serde(default = "default_capacity")]
    pub capacity: usize,
    #[serde(default)]
    pub policy: QueuePolicy,
}

fn default_capacity() -> usize {
    64
}

impl Default for QueueSpec {
    fn default() -> Self {
        QueueSpec {
            capacity: default_capacity(),
            policy: QueuePolicy::default(),
        }
    }
}

#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum QueuePolicy {
    /// A full queue holds the sender back (no loss; backpressure reaches the source).
    #[default]
    Block,
    /// A full queue drops its oldest message (counted) to make room.
    DropOldest,
}

#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum RestartPolicy {
    /// A failing node stops the graph with an error (sources end, sinks flush, exit 1).
    #[default]
    Stop,
    /// A failing node is destroyed and created again; the message that failed is lost (counted).
    Restart,
}

/// A loaded graph and where it came from.
#[derive(Clone, Debug)]
pub struct LoadedGraph {
    pub graph: Graph,
    pub file: PathBuf,
    /// Said once when the graph is used (a swapped plugin's config was reset).
    pub notes: Vec<String>,
}

impl LoadedGraph {
    /// Folder relative paths in the graph are resolved against.
    pub fn dir(&self) -> &Path {
        folder_of(&self.file)
    }
}

fn folder_of(file: &Path) -> &Path {
    file.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// One `--set key=value`: the value is parsed as YAML, so numbers, booleans and lists keep their type.
pub fn parse_set(arg: &str) -> Result<(String, serde_yaml::Value), String> {
    let (key, value) = arg.split_once('=').ok_or_else(|| {
        format!("--set {arg}: expected KEY=VALUE, e.g. --set nodes.cluster.plugin=dbscan")
    })?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(format!(
            "--set {arg}: `{key}` is not a key path like nodes.source.config.frames"
        ));
    }
    let value = serde_yaml::from_str(value)
        .unwrap_or_else(|_| serde_yaml::Value::String(value.to_string()));
    Ok((key.to_string(), value))
}

/// Load a graph file with environment and `--set` overrides applied.
pub fn load(file: &Path, sets: &[(String, serde_yaml::Value)]) -> Result<LoadedGraph, String> {
    if !file.exists() {
        return Err(format!("{}: no such graph file", file.display()));
    }
    let text = std::fs::read_to_string(file)
        .map_err(|e| format!("{}: cannot read: {e}", file.display()))?;
    check_yaml_text(file, &text)?;
    let mut overrides = Figment::new().merge(Env::prefixed(ENV_PREFIX).split("__"));
    for (key, value) in sets {
        overrides = overrides.merge(Serialized::default(key, value));
    }
    let fig = Figment::new()
        .merge(Yaml::string(&text))
        .merge(overrides.clone());
    let mut graph: Graph = fig.extract().map_err(|e| describe_figment(file, e))?;
    check_zenoh_mode(graph.zenoh.mode.as_deref())
        .map_err(|e| format!("{}: {e}", file.display()))?;
    let notes = reset_swapped_configs(&mut graph, &text, &overrides);
    // Like `path:`, a Zenoh config file is relative to the graph file.
    let host_configs = graph.hosts.values_mut().filter_map(|h| h.config.as_mut());
    for cfg in graph
        .zenoh
        .config
        .as_mut()
        .into_iter()
        .chain(host_configs)
        .filter(|c| c.is_relative())
    {
        *cfg = folder_of(file).join(&*cfg);
    }

    Ok(LoadedGraph {
        graph,
        file: file.to_path_buf(),
        notes,
    })
}

/// Zenoh's session modes. Checked when the graph is loaded, so `runtime check` refuses a
/// typo as `run` does (the session itself would only say so when it opens).
pub const ZENOH_MODES: [&str; 3] = ["peer", "client", "router"];

pub fn check_zenoh_mode(mode: Option<&str>) -> Result<(), String> {
    match mode {
        Some(m) if !ZENOH_MODES.contains(&m) => Err(format!(
            "zenoh.mode: `{m}` is not one of {}",
            ZENOH_MODES.join(", ")
        )),
        _ => Ok(()),
    }
}

/// A node whose `plugin` an override changed starts from the new kind's defaults: the
/// file's `config:` was written for the old kind (radar-sim's `frames` means nothing to a
/// CSV reader). Config keys given as overrides too are kept. Returns one note per node.
fn reset_swapped_configs(graph: &mut Graph, text: &str, overrides: &Figment) -> Vec<String> {
    let Ok(file) = serde_yaml::from_str::<serde_yaml::Value>(text) else {
        return Vec::new();
    };
    let mut notes = Vec::new();
    for (id, spec) in &mut graph.nodes {
        let in_file = &file["nodes"][id.as_str()];
        let Some(file_plugin) = in_file["plugin"].as_str() else {
            continue;
        };
        if file_plugin == spec.plugin {
            continue;
        }
        let dropped: Vec<String> = match in_file["config"].as_mapping() {
            Some(m) => m
                .keys()
                .filter_map(|k| k.as_str().map(str::to_string))
                .collect(),
            None => Vec::new(),
        };
        spec.config = overrides
            .extract_inner::<serde_json::Value>(&format!("nodes.{id}.config"))
            .unwrap_or_else(|_| empty_map());
        if !dropped.is_empty() {
            notes.push(format!(
                "nodes.{id}: plugin `{file_plugin}` → `{}`: the file's config for `{file_plugin}` ({}) is not used; \
                 `{}` starts from its defaults and the config keys you set",
                spec.plugin,
                dropped.join(", "),
                spec.plugin
            ));
        }
    }
    notes
}

/// Syntax errors and duplicate keys, with their line, before figment sees the text
/// (figment merges duplicate keys silently).
fn check_yaml_text(file: &Path, text: &str) -> Result<(), String> {
    match serde_yaml::from_str::<serde_yaml::Value>(text) {
        Ok(serde_yaml::Value::Mapping(_)) => Ok(()),
        Ok(serde_yaml::Value::Null) => Err(format!(
            "{}: the file is empty; a graph needs `name:` and `nodes:`",
            file.display()
        )),
        Ok(_) => Err(format!(
            "{}: a graph file must be a YAML mapping with `name:` and `nodes:`",
            file.display()
        )),
        Err(e) => {
            let at = e
                .location()
                .map(|l| format!(":{}:{}", l.line(), l.column()))
                .unwrap_or_default();
            let mut msg = e.to_string();
            if let Some(i) = msg.find(" at line ") {
                msg.truncate(i);
            }
            Err(format!("{}{at}: YAML syntax error: {msg}", file.display()))
        }
    }
}

/// Turn figment's errors into `file: key.path: what — fix` lines.
fn describe_figment(file: &Path, err: figment::Error) -> String {
    use figment::error::Kind;
    let mut lines = Vec::new();
    for e in err {
        let path: Vec<&str> = e.path.iter().map(String::as_str).collect();
        let from_env = e
            .metadata
            .as_ref()
            .is_some_and(|m| m.name.contains("environment"));
        let origin = if from_env {
            format!("{} (from environment {ENV_PREFIX}…)", file.display())
        } else if e
            .metadata
            .as_ref()
            .is_some_and(|m| !m.name.contains("YAML"))
        {
            format!("{} (from --set)", file.display())
        } else {
            file.display().to_string()
        };
        let key = path.join(".");
        let here = if key.is_empty() {
            String::new()
        } else {
            format!("{key}: ")
        };
        let text = match &e.kind {
            Kind::UnknownField(field, expected) => {
                // figment's path already ends with the unknown field.
                let full = if path.last() == Some(&field.as_str()) {
                    key.clone()
                } else {
                    format!("{key}.{field}")
                };
                format!(
                    "{full}: unknown key `{field}`; expected one of: {}",
                    expected.join(", ")
                )
            }
            Kind::MissingField(field) => {
                let full = if key.is_empty() {
                    field.to_string()
                } else {
                    format!("{key}.{field}")
                };
                format!("{full}: missing; add `{field}:`")
            }
            Kind::InvalidType(actual, expected) if expected == "a boolean" => {
                format!("{here}expected true or false, found {actual}")
            }
            Kind::InvalidType(actual, expected) => {
                format!("{here}expected {expected}, found {actual}")
            }
            Kind::UnknownVariant(v, expected) => {
                format!(
                    "{here}unknown value `{v}`; expected one of: {}",
                    expected.join(", ")
                )
            }
            other => format!("{here}{other}"),
        };
        lines.push(format!("{origin}: {text}"));
    }
    lines.join("\n")
}

#[cfg(test)]
mod tests;
