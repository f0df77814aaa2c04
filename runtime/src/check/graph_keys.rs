//! The graph file's own keys: its name, instance, hosts, timeouts and `compare:` section.

use super::{Diag, bad_key_chars, list, suggest};
use crate::graph::LoadedGraph;
use std::collections::BTreeSet;

/// `name` and `instance` are the first segments of every Zenoh key of the graph.
fn key_segment(key: &str, value: &str, diags: &mut Vec<Diag>) {
    if bad_key_chars(value) {
        diags.push(
            Diag::new(key, format!("`{value}` cannot be a Zenoh key segment"))
                .fix("use letters, digits, `-` or `_`"),
        );
    }
}

/// Problems with the graph's top-level keys.
pub(super) fn check_graph_keys(loaded: &LoadedGraph, diags: &mut Vec<Diag>) {
    let g = &loaded.graph;
    key_segment("name", &g.name, diags);
    if g.nodes.is_empty() {
        diags.push(
            Diag::new("nodes", "the graph has no nodes")
                .fix("add at least a source and a sink under `nodes:`"),
        );
    }
    key_segment("instance", &g.instance, diags);
    if let Some(host) = &g.default_host {
        check_host(g, "default_host".into(), host, diags);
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
    check_candidates(loaded, diags);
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
pub(super) fn check_host(g: &crate::graph::Graph, key: String, host: &str, diags: &mut Vec<Diag>) {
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
