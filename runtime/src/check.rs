//! Validation: turns a loaded graph into a [`Plan`] (every node resolved to a kind, every
//! link to a key, nodes in topological order), or into every problem found, each naming
//! the file, the key path and the fix.

use crate::graph::{LoadedGraph, NodeSpec, QueueSpec};
use crate::plugin::{Kind, PortInfo, Registry};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// One problem in a graph.
#[derive(Debug, Clone, PartialEq)]
pub struct Diag {
    pub key: String,
    pub msg: String,
    pub fix: Option<String>,
}

impl Diag {
    pub(crate) fn new(key: impl Into<String>, msg: impl Into<String>) -> Diag {
        Diag {
            key: key.into(),
            msg: msg.into(),
            fix: None,
        }
    }
    pub(crate) fn fix(mut self, fix: impl Into<String>) -> Diag {
        self.fix = Some(fix.into());
        self
    }
    pub fn render(&self, file: &str) -> String {
        let key = if self.key.is_empty() {
            String::new()
        } else {
            format!("{}: ", self.key)
        };
        match &self.fix {
            Some(fix) => format!("error: {file}: {key}{}\n  fix: {fix}", self.msg),
            None => format!("error: {file}: {key}{}", self.msg),
        }
    }
}

pub struct PlannedInput {
    pub port_index: usize,
    pub port: PortInfo,
    pub from_node: String,
    pub from_port: String,
    pub key: String,
    pub queue: QueueSpec,
    /// Fed by a `ros2.subscribe` entry (the runtime's bridge), not by a node.
    pub ros2: bool,
}

pub struct PlannedNode {
    pub id: String,
    pub spec: NodeSpec,
    pub kind: Arc<Kind>,
    pub inputs: Vec<PlannedInput>,
    /// Link key of each output port, by port index.
    pub output_keys: Vec<String>,
}

pub struct Plan {
    pub graph: LoadedGraph,
    /// Upstream before downstream.
    pub nodes: Vec<PlannedNode>,
    /// The `ros2:` section, resolved.
    pub ros2: Option<crate::ros2::plan::Ros2Plan>,
}

/// The graph's `scene:` in the config of a node whose kind has a `scene` key and that sets
/// none of its own (see `Graph::scene`).
fn with_scene(spec: &NodeSpec, scene: Option<&serde_json::Value>, kind: &Kind) -> NodeSpec {
    let mut spec = spec.clone();
    if let (Some(scene), Some(config)) = (scene, spec.config.as_object_mut())
        && kind.config_docs.contains_key("scene")
        && !config.contains_key("scene")
    {
        config.insert("scene".into(), scene.clone());
    }
    spec
}

/// `compare.candidates` (also used by `sweep`) must name nodes, each once.
fn check_candidates(loaded: &LoadedGraph, diags: &mut Vec<Diag>) {
    let g = &loaded.graph;
    let Some(compare) = &g.compare else {
        if g.sweep.is_some() {
            diags.push(
                Diag::new(
                    "sweep",
                    "a sweep tabulates the candidates of `compare:`, and there is none",
                )
                .fix("add `compare: { candidates: [node, ...] }`"),
            );
        }
        return;
    };
    if compare.candidates.is_empty() {
        diags.push(
            Diag::new("compare.candidates", "empty").fix("list the node ids to put side by side"),
        );
    }
    let mut seen = BTreeSet::new();
    for (i, id) in compare.candidates.iter().enumerate() {
        let key = format!("compare.candidates[{i}]");
        if !seen.insert(id) {
            diags.push(Diag::new(key, format!("`{id}` is listed twice")));
        } else if !g.nodes.contains_key(id) {
            let d = Diag::new(key, format!("there is no node `{id}`"));
            diags.push(match suggest(id, g.nodes.keys().map(String::as_str)) {
                Some(s) => d.fix(format!("did you mean `{s}`?")),
                None => d.fix(format!("nodes: {}", list(g.nodes.keys()))),
            });
        }
    }
    if let Some(sweep) = &g.sweep {
        if sweep.points.is_empty() {
            diags.push(
                Diag::new("sweep.points", "empty")
                    .fix("add `- { label: ..., set: { nodes.x.config.y: value } }`"),
            );
        }
        for (i, p) in sweep.points.iter().enumerate() {
            if let Some(k) = p.set.keys().find(|k| k.split('.').any(str::is_empty)) {
                diags.push(Diag::new(
                    format!("sweep.points[{i}].set"),
                    format!("`{k}` is not a key path like nodes.cluster.config.eps"),
                ));
            }
        }
    }
}

/// A host named by `host:` or `default_host:` must be declared under `hosts:`.
fn check_host(g: &crate::graph::Graph, key: String, host: &str, diags: &mut Vec<Diag>) {
    if g.hosts.contains_key(host) {
        return;
    }
    let d = Diag::new(key, format!("unknown host `{host}`"));
    diags.push(match suggest(host, g.hosts.keys().map(String::as_str)) {
        Some(s) => d.fix(format!("did you mean `{s}`?")),
        None if g.hosts.is_empty() => d.fix(format!(
            "declare it: `hosts: {{ {host}: {{ listen: [tcp/0.0.0.0:7447] }} }}`"
        )),
        None => d.fix(format!("hosts: {}", list(g.hosts.keys()))),
    });
}

/// Link key of an output port: `<graph>/<instance>/<node>/<port>`.
pub fn link_key(graph: &str, instance: &str, node: &str, port: &str) -> String {
    format!("{graph}/{instance}/{node}/{port}")
}

/// Characters Zenoh reserves in key expressions, plus `/` (our separator).
pub(crate) fn bad_key_chars(s: &str) -> bool {
    s.is_empty()
        || s.chars()
            .any(|c| matches!(c, '/' | '*' | '$' | '#' | '?' | ' ') || c.is_control())
}

pub fn suggest<'a>(word: &str, options: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    options
        .into_iter()
        .map(|o| (strsim::damerau_levenshtein(word, o), o))
        .filter(|(d, o)| *d < word.len() && *d <= 1.max(o.len() / 3))
        .min()
        .map(|(_, o)| o)
}

pub fn list(names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let v: Vec<String> = names.into_iter().map(|n| n.as_ref().to_string()).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// Resolve the node kind of one node: explicit `path:` or the search path.
fn resolve_kind(
    id: &str,
    spec: &NodeSpec,
    loaded: &LoadedGraph,
    reg: &mut Registry,
) -> Result<Arc<Kind>, Diag> {
    let key = format!("nodes.{id}");
    if let Some(path) = &spec.path {
        let file = if path.is_absolute() {
            path.clone()
        } else {
            loaded.dir().join(path)
        };
        let kinds = reg.explicit(&file).map_err(|e| {
            let d = Diag::new(format!("{key}.path"), e.to_string());
            match e {
                crate::plugin::LoadError::Missing(_) => {
                    d.fix("build the plugin (or add `build:` with the command that builds it), or correct `path:`")
                }
                crate::plugin::LoadError::NotALibrary { .. } | crate::plugin::LoadError::NoEntry { .. } => {
                    d.fix("point `path:` at the cdylib of a node crate (target/release/lib<crate>.so)")
                }
                _ => d,
            }
        })?;
        return kinds
            .iter()
            .find(|k| k.name == spec.plugin)
            .cloned()
            .ok_or_else(|| {
                Diag::new(
                    format!("{key}.plugin"),
                    format!(
                        "{} has no node kind `{}` (it has: {})",
                        file.display(),
                        spec.plugin,
                        list(kinds.iter().map(|k| &k.name))
                    ),
                )
            });
    }
    reg.kinds.get(&spec.plugin).cloned().ok_or_else(|| {
        let mut d = Diag::new(
            format!("{key}.plugin"),
            format!("unknown node kind `{}`", spec.plugin),
        );
        d = match suggest(&spec.plugin, reg.kinds.keys().map(String::as_str)) {
            Some(s) => d.fix(format!(
                "did you mean `{s}`? (`runtime nodes` lists every kind)"
            )),
            None => d.fix(format!(
                "known kinds: {}; searched {} (set RUNTIME_PLUGIN_PATH or `path:` for others)",
                list(reg.kinds.keys()),
                list(reg.dirs.iter().map(|d| d.display().to_string()))
            )),
        };
        d
    })
}

/// Check everything that can be checked without running: returns the plan or every problem.
pub fn plan(loaded: LoadedGraph, reg: &mut Registry) -> Result<Plan, Vec<Diag>> {
    let g = &loaded.graph;
    let mut diags = Vec::new();
    if bad_key_chars(&g.name) {
        diags.push(
            Diag::new(
                "name",
                format!("`{}` cannot be a Zenoh key segment", g.name),
            )
            .fix("use letters, digits, `-` or `_`"),
        );
    }
    if g.nodes.is_empty() {
        diags.push(
            Diag::new("nodes", "the graph has no nodes")
                .fix("add at least a source and a sink under `nodes:`"),
        );
    }
    if bad_key_chars(&g.instance) {
        diags.push(
            Diag::new(
                "instance",
                format!("`{}` cannot be a Zenoh key segment", g.instance),
            )
            .fix("use letters, digits, `-` or `_`"),
        );
    }
    if let Some(host) = &g.default_host {
        check_host(g, "default_host".into(), host, &mut diags);
    }
    if !(g.wait_timeout_s.is_finite() && g.wait_timeout_s > 0.0) {
        diags.push(Diag::new(
            "wait_timeout_s",
            format!(
                "must be a positive number of seconds, got {}",
                g.wait_timeout_s
            ),
        ));
    }
    check_candidates(&loaded, &mut diags);
    let mut kinds: BTreeMap<&str, Arc<Kind>> = BTreeMap::new();
    for (id, spec) in &g.nodes {
        if bad_key_chars(id) {
            diags.push(
                Diag::new(
                    format!("nodes.{id}"),
                    "a node id cannot contain `/ * $ # ?` or spaces",
                )
                .fix("rename the node"),
            );
        }
        if let Some(host) = &spec.host {
            check_host(g, format!("nodes.{id}.host"), host, &mut diags);
        }
        if spec.queue.capacity == 0 {
            diags.push(Diag::new(
                format!("nodes.{id}.queue.capacity"),
                "must be at least 1",
            ));
        }
        match resolve_kind(id, spec, &loaded, reg) {
            Ok(k) => {
                kinds.insert(id, k);
            }
            Err(d) => diags.push(d),
        }
    }

    let mut planned = Vec::new();
    for (id, spec) in &g.nodes {
        let Some(kind) = kinds.get(id.as_str()) else {
            continue;
        };
        let key = format!("nodes.{id}");
        let spec = with_scene(spec, g.scene.as_ref(), kind);
        if let Err(e) = kind.validate(&spec.config) {
            diags.push(
                Diag::new(
                    format!("{key}.config"),
                    format!("rejected by node kind `{}`: {e}", kind.name),
                )
                .fix(format!(
                    "`runtime nodes {}` lists its config keys and defaults",
                    kind.name
                )),
            );
        }
        match spec.rate_hz {
            Some(r) if !kind.is_source() => diags.push(
                Diag::new(
                    format!("{key}.rate_hz"),
                    format!(
                        "only sources are paced, and `{}` has inputs (got {r})",
                        kind.name
                    ),
                )
                .fix("remove `rate_hz:`"),
            ),
            Some(r) if !(r.is_finite() && r > 0.0) => diags.push(Diag::new(
                format!("{key}.rate_hz"),
                format!("must be a positive rate, got {r}"),
            )),
            _ => {}
        }
        let mut inputs = Vec::new();
        for (port_name, input) in &spec.inputs {
            let ikey = format!("{key}.inputs.{port_name}");
            let Some((port_index, port)) = kind.input(port_name) else {
                let d = Diag::new(
                    &ikey,
                    format!("node kind `{}` has no input port `{port_name}`", kind.name),
                );
                diags.push(d.fix(format!(
                    "its inputs: {}",
                    list(kind.inputs.iter().map(|p| &p.name))
                )));
                continue;
            };
            let from = input.from();
            let Some((from_node, from_port)) = from.split_once('/') else {
                diags.push(
                    Diag::new(&ikey, format!("`{from}` is not `node/port`"))
                        .fix("write the upstream as `node_id/output_port`"),
                );
                continue;
            };
            let queue = input.queue(&spec.queue).clone();
            if crate::ros2::plan::is_subscribed(g, from) {
                if let Err(d) = crate::ros2::plan::check_consumer(from, port, &ikey) {
                    diags.push(d);
                    continue;
                }
                inputs.push(PlannedInput {
                    port_index,
                    port: port.clone(),
                    from_node: from_node.to_string(),
                    from_port: from_port.to_string(),
                    key: link_key(&g.name, &g.instance, from_node, from_port),
                    queue,
                    ros2: true,
                });
                continue;
            }
            let Some(up) = g.nodes.get(from_node) else {
                let mut d = Diag::new(
                    &ikey,
                    format!("wired to `{from}`, but there is no node `{from_node}`"),
                );
                d = match suggest(from_node, g.nodes.keys().map(String::as_str)) {
                    Some(s) => d.fix(format!("did you mean `{s}/{from_port}`?")),
                    None => d.fix(format!("nodes: {}", list(g.nodes.keys()))),
                };
                diags.push(d);
                continue;
            };
            let Some(up_kind) = kinds.get(from_node) else {
                continue;
            };
            let Some((_, out)) = up_kind.output(from_port) else {
                let d = Diag::new(
                    &ikey,
                    format!(
                        "wired to `{from}`, but node `{from_node}` ({}) has no output port `{from_port}`",
                        up.plugin
                    ),
                );
                diags.push(d.fix(format!(
                    "its outputs: {}",
                    list(up_kind.outputs.iter().map(|p| &p.name))
                )));
                continue;
            };
            if !port.accepts_any() && (out.schema != port.schema || out.version != port.version) {
                diags.push(
                    Diag::new(&ikey, format!("schema mismatch: `{from}` sends {}, but input `{port_name}` of `{id}` takes {}", out.schema_id(), port.schema_id()))
                        .fix("wire an output of the matching schema, or put a converting node between them"),
                );
                continue;
            }
            if queue.capacity == 0 {
                diags.push(Diag::new(
                    format!("{ikey}.queue.capacity"),
                    "must be at least 1",
                ));
            }
            inputs.push(PlannedInput {
                port_index,
                port: port.clone(),
                from_node: from_node.to_string(),
                from_port: from_port.to_string(),
                key: link_key(&g.name, &g.instance, from_node, from_port),
                queue,
                ros2: false,
            });
        }
        for port in kind
            .inputs
            .iter()
            .filter(|p| p.required && !spec.inputs.contains_key(&p.name))
        {
            diags.push(
                Diag::new(
                    format!("{key}.inputs"),
                    format!(
                        "required input `{}` ({}) is not connected",
                        port.name,
                        port.schema_id()
                    ),
                )
                .fix(format!("add `inputs: {{ {}: <node>/<port> }}`", port.name)),
            );
        }
        let output_keys = kind
            .outputs
            .iter()
            .map(|p| link_key(&g.name, &g.instance, id, &p.name))
            .collect();
        planned.push(PlannedNode {
            id: id.clone(),
            spec,
            kind: kind.clone(),
            inputs,
            output_keys,
        });
    }

    let output = |node: &str, port: &str| crate::ros2::plan::output_of(g, &kinds, node, port);
    let env_domain = std::env::var("ROS_DOMAIN_ID").ok();
    let ros2 = crate::ros2::plan::plan(g, &output, env_domain.as_deref(), &mut diags);
    let order = match topo_order(&planned) {
        Ok(order) => order,
        Err(cycle) => {
            diags.push(
                Diag::new(
                    "nodes",
                    format!("the graph has a cycle: {}", cycle.join(" → ")),
                )
                .fix("dataflow graphs must be acyclic; remove one of these links"),
            );
            Vec::new()
        }
    };
    let ros_source = ros2.as_ref().is_some_and(|r| !r.subscribe.is_empty());
    if diags.is_empty() && !ros_source && !planned.iter().any(|n| n.kind.is_source()) {
        diags.push(Diag::new(
            "nodes",
            "the graph has no source (a node without inputs), so it would never end",
        ));
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    let mut by_id: BTreeMap<String, PlannedNode> =
        planned.into_iter().map(|n| (n.id.clone(), n)).collect();
    let nodes = order.iter().filter_map(|id| by_id.remove(id)).collect();
    Ok(Plan {
        graph: loaded,
        nodes,
        ros2,
    })
}

/// Kahn's algorithm; on a cycle, returns one cycle's node ids.
fn topo_order(nodes: &[PlannedNode]) -> Result<Vec<String>, Vec<String>> {
    let ids: BTreeSet<&str> = nodes.iter().map(|n| n.id.as_str()).collect();
    let ups = |n: &PlannedNode| -> BTreeSet<String> {
        n.inputs
            .iter()
            .map(|i| i.from_node.clone())
            .filter(|u| ids.contains(u.as_str()))
            .collect()
    };
    let mut pending: BTreeMap<String, BTreeSet<String>> =
        nodes.iter().map(|n| (n.id.clone(), ups(n))).collect();
    let mut order = Vec::new();
    while let Some(ready) = pending
        .iter()
        .find(|(_, ups)| ups.is_empty())
        .map(|(id, _)| id.clone())
    {
        pending.remove(&ready);
        for ups in pending.values_mut() {
            ups.remove(&ready);
        }
        order.push(ready);
    }
    if pending.is_empty() {
        return Ok(order);
    }
    // Walk upstream from any remaining node until a node repeats: that is a cycle.
    let mut path = vec![pending.keys().next().unwrap().clone()];
    loop {
        let last = path.last().unwrap();
        let next = pending[last].iter().next().unwrap().clone();
        if let Some(i) = path.iter().position(|p| *p == next) {
            let mut cycle: Vec<String> = path[i..].to_vec();
            cycle.reverse();
            cycle.push(cycle[0].clone());
            return Err(cycle);
        }
        path.push(next);
    }
}
