//! Validation: turns a loaded graph into a [`Plan`] (every node resolved to a kind, every
//! link to a key, nodes in topological order), or into every problem found, each naming
//! the file, the key path and the fix.

mod graph_keys;
mod nodes;
mod order;

use crate::graph::{LoadedGraph, NodeSpec, QueueSpec};
use crate::plugin::{Kind, PortInfo, Registry};
use std::collections::BTreeMap;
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

/// Validate a loaded graph into a [`Plan`], or every problem found.
pub fn plan(loaded: LoadedGraph, reg: &mut Registry) -> Result<Plan, Vec<Diag>> {
    let g = &loaded.graph;
    let mut diags = Vec::new();
    graph_keys::check_graph_keys(&loaded, &mut diags);
    let kinds = nodes::resolve_kinds(&loaded, reg, &mut diags);
    let mut ctx = nodes::Ctx {
        g,
        kinds: &kinds,
        diags: &mut diags,
    };
    let planned: Vec<PlannedNode> = g
        .nodes
        .iter()
        .filter_map(|(id, spec)| {
            let kind = kinds.get(id.as_str())?;
            Some(nodes::plan_node(&mut ctx, id, spec, kind))
        })
        .collect();
    let output = |node: &str, port: &str| crate::ros2::plan::output_of(g, &kinds, node, port);
    let env_domain = std::env::var("ROS_DOMAIN_ID").ok();
    let ros2 = crate::ros2::plan::plan(g, &output, env_domain.as_deref(), &mut diags);
    let order = match order::topo_order(&planned) {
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
