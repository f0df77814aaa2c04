//! Each node of the graph: its kind, config, pacing and inputs (wiring, schemas, queues).

use super::graph_keys::check_host;
use super::{Diag, PlannedInput, PlannedNode, bad_key_chars, link_key, list, suggest};
use crate::graph::{Graph, InputSpec, LoadedGraph, NodeSpec, QueueSpec};
use crate::plugin::{Kind, PortInfo, Registry};
use std::collections::BTreeMap;
use std::sync::Arc;

/// What planning one node reads of the others, and where problems go.
pub(super) struct Ctx<'a> {
    pub g: &'a Graph,
    pub kinds: &'a BTreeMap<&'a str, Arc<Kind>>,
    pub diags: &'a mut Vec<Diag>,
}

/// Every node's kind (a problem for each node that has none), and its own keys checked.
pub(super) fn resolve_kinds<'a>(
    loaded: &'a LoadedGraph,
    reg: &mut Registry,
    diags: &mut Vec<Diag>,
) -> BTreeMap<&'a str, Arc<Kind>> {
    let g = &loaded.graph;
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
            check_host(g, format!("nodes.{id}.host"), host, diags);
        }
        if spec.queue.capacity == 0 {
            diags.push(Diag::new(
                format!("nodes.{id}.queue.capacity"),
                "must be at least 1",
            ));
        }
        match resolve_kind(id, spec, loaded, reg) {
            Ok(k) => {
                kinds.insert(id, k);
            }
            Err(d) => diags.push(d),
        }
    }
    kinds
}

/// One node of a resolved kind: config, rate, inputs, required inputs, output keys.
pub(super) fn plan_node(
    ctx: &mut Ctx<'_>,
    id: &str,
    spec: &NodeSpec,
    kind: &Arc<Kind>,
) -> PlannedNode {
    let g = ctx.g;
    let key = format!("nodes.{id}");
    let spec = with_scene(spec, g.scene.as_ref(), kind);
    if let Err(e) = kind.validate(&spec.config) {
        ctx.diags.push(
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
        Some(r) if !kind.is_source() => ctx.diags.push(
            Diag::new(
                format!("{key}.rate_hz"),
                format!(
                    "only sources are paced, and `{}` has inputs (got {r})",
                    kind.name
                ),
            )
            .fix("remove `rate_hz:`"),
        ),
        Some(r) if !(r.is_finite() && r > 0.0) => ctx.diags.push(Diag::new(
            format!("{key}.rate_hz"),
            format!("must be a positive rate, got {r}"),
        )),
        _ => {}
    }
    let mut inputs = Vec::new();
    for (port_name, input) in &spec.inputs {
        let ikey = format!("{key}.inputs.{port_name}");
        if let Some(i) = plan_input(ctx, id, kind, &spec.queue, port_name, input, &ikey) {
            inputs.push(i);
        }
    }
    for port in kind
        .inputs
        .iter()
        .filter(|p| p.required && !spec.inputs.contains_key(&p.name))
    {
        ctx.diags.push(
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
    PlannedNode {
        id: id.to_string(),
        spec,
        kind: kind.clone(),
        inputs,
        output_keys,
    }
}

/// One wired input: the upstream exists and has the port, the schemas match, or it is a
/// subscribed ROS 2 topic. `None` when it is not (the problem is in `ctx.diags`).
fn plan_input(
    ctx: &mut Ctx<'_>,
    id: &str,
    kind: &Kind,
    node_queue: &QueueSpec,
    port_name: &str,
    input: &InputSpec,
    ikey: &str,
) -> Option<PlannedInput> {
    let g = ctx.g;
    let Some((port_index, port)) = kind.input(port_name) else {
        let d = Diag::new(
            ikey,
            format!("node kind `{}` has no input port `{port_name}`", kind.name),
        );
        ctx.diags.push(d.fix(format!(
            "its inputs: {}",
            list(kind.inputs.iter().map(|p| &p.name))
        )));
        return None;
    };
    let from = input.from();
    let Some((from_node, from_port)) = from.split_once('/') else {
        ctx.diags.push(
            Diag::new(ikey, format!("`{from}` is not `node/port`"))
                .fix("write the upstream as `node_id/output_port`"),
        );
        return None;
    };
    let queue = input.queue(node_queue).clone();
    let planned = |ros2: bool| PlannedInput {
        port_index,
        port: port.clone(),
        from_node: from_node.to_string(),
        from_port: from_port.to_string(),
        key: link_key(&g.name, &g.instance, from_node, from_port),
        queue: queue.clone(),
        ros2,
    };
    if crate::ros2::plan::is_subscribed(g, from) {
        return match crate::ros2::plan::check_consumer(from, port, ikey) {
            Ok(()) => Some(planned(true)),
            Err(d) => {
                ctx.diags.push(d);
                None
            }
        };
    }
    let out = upstream_output(ctx, from_node, from_port, ikey)?;
    if !port.accepts_any() && (out.schema != port.schema || out.version != port.version) {
        ctx.diags.push(
            Diag::new(ikey, format!("schema mismatch: `{from}` sends {}, but input `{port_name}` of `{id}` takes {}", out.schema_id(), port.schema_id()))
                .fix("wire an output of the matching schema, or put a converting node between them"),
        );
        return None;
    }
    if queue.capacity == 0 {
        ctx.diags.push(Diag::new(
            format!("{ikey}.queue.capacity"),
            "must be at least 1",
        ));
    }
    Some(planned(false))
}

/// The output port `from_port` of node `from_node`, or a problem naming what is missing.
fn upstream_output<'k>(
    ctx: &mut Ctx<'k>,
    from_node: &str,
    from_port: &str,
    ikey: &str,
) -> Option<&'k PortInfo> {
    let g = ctx.g;
    let from = format!("{from_node}/{from_port}");
    let Some(up) = g.nodes.get(from_node) else {
        let mut d = Diag::new(
            ikey,
            format!("wired to `{from}`, but there is no node `{from_node}`"),
        );
        d = match suggest(from_node, g.nodes.keys().map(String::as_str)) {
            Some(s) => d.fix(format!("did you mean `{s}/{from_port}`?")),
            None => d.fix(format!("nodes: {}", list(g.nodes.keys()))),
        };
        ctx.diags.push(d);
        return None;
    };
    // An upstream of no kind already has its problem.
    let up_kind = ctx.kinds.get(from_node)?;
    let Some((_, out)) = up_kind.output(from_port) else {
        let d = Diag::new(
            ikey,
            format!(
                "wired to `{from}`, but node `{from_node}` ({}) has no output port `{from_port}`",
                up.plugin
            ),
        );
        ctx.diags.push(d.fix(format!(
            "its outputs: {}",
            list(up_kind.outputs.iter().map(|p| &p.name))
        )));
        return None;
    };
    Some(out)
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
