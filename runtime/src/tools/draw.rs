//! `runtime graph --format mermaid|dot`: a checked plan drawn as a flowchart.

use crate::check::{Plan, PlannedInput, PlannedNode};

fn label(id: &str, plan: &Plan) -> String {
    plan.nodes
        .iter()
        .find(|n| n.id == id)
        .map(|n| format!("{id}\\n{}", n.kind.name))
        .unwrap_or_else(|| id.to_string())
}

/// Nodes grouped by placement (`host:`, else `default_host:`), unplaced ones first, in plan order.
fn by_host(plan: &Plan) -> Vec<(Option<&str>, Vec<&PlannedNode>)> {
    let g = &plan.graph.graph;
    let mut groups: Vec<(Option<&str>, Vec<&PlannedNode>)> = Vec::new();
    for n in &plan.nodes {
        let host = n.spec.host.as_deref().or(g.default_host.as_deref());
        match groups.iter_mut().find(|(h, _)| *h == host) {
            Some((_, v)) => v.push(n),
            None => groups.push((host, vec![n])),
        }
    }
    groups.sort_by_key(|(h, _)| h.is_some());
    groups
}

/// `[source, sink, other]`'s pick for `n`: both formats draw the three differently.
fn by_role<T>(n: &PlannedNode, [source, sink, other]: [T; 3]) -> T {
    if n.kind.is_source() {
        source
    } else if n.kind.outputs.is_empty() {
        sink
    } else {
        other
    }
}

/// What `mermaid` and `dot` both draw: a subgraph per host (`open` and `close` around its
/// nodes; unplaced nodes outside any), `node` with whether it is in one, then an `edge`
/// per input, in plan order.
fn draw(
    plan: &Plan,
    open: impl Fn(&str) -> String,
    close: &str,
    node: impl Fn(&PlannedNode, bool) -> String,
    edge: impl Fn(&PlannedNode, &PlannedInput) -> String,
) -> String {
    let mut out = String::new();
    for (host, nodes) in by_host(plan) {
        if let Some(h) = host {
            out += &open(h);
        }
        for n in nodes {
            out += &node(n, host.is_some());
        }
        if host.is_some() {
            out += close;
        }
    }
    for n in &plan.nodes {
        for i in &n.inputs {
            out += &edge(n, i);
        }
    }
    out
}

pub fn mermaid(plan: &Plan) -> String {
    let body = draw(
        plan,
        |h| format!("    subgraph host_{h}[\"host {h}\"]\n"),
        "    end\n",
        |n, in_host| {
            let (open, close) = by_role(n, [("([", "])"), ("[[", "]]"), ("[", "]")]);
            format!(
                "{}{}{open}\"{}\"{close}\n",
                if in_host { "        " } else { "    " },
                n.id,
                label(&n.id, plan).replace("\\n", "<br/>"),
            )
        },
        |n, i| {
            format!(
                "    {} -->|\"{} → {}<br/>{}\"| {}\n",
                i.from_node, i.from_port, i.port.name, i.port.schema, n.id
            )
        },
    );
    format!("flowchart LR\n{body}")
}

pub fn dot(plan: &Plan) -> String {
    let body = draw(
        plan,
        |h| format!("    subgraph \"cluster_{h}\" {{\n    label=\"host {h}\";\n"),
        "    }\n",
        |n, _| {
            let shape = by_role(n, ["invhouse", "house", "box"]);
            format!(
                "    \"{}\" [label=\"{}\", shape={shape}];\n",
                n.id,
                label(&n.id, plan)
            )
        },
        |n, i| {
            format!(
                "    \"{}\" -> \"{}\" [label=\"{} → {}\\n{}\"];\n",
                i.from_node, n.id, i.from_port, i.port.name, i.port.schema
            )
        },
    );
    format!(
        "digraph \"{}\" {{\n    rankdir=LR;\n{body}}}\n",
        plan.graph.graph.name
    )
}
