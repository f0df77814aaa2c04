//! Placement: which nodes of a (whole, validated) plan this process runs (`--host`), the
//! Zenoh endpoints it uses, and the nodes on other hosts it is linked to.
//!
//! Readiness across hosts uses Zenoh liveliness tokens, one per node, at
//! `<graph>/<instance>/<node>/<wiring>/<process>` (the liveliness space is separate from the data keys, so
//! `runtime echo` never sees them). A process declares its nodes' tokens once every
//! subscriber and publisher of theirs exists, then waits until it has seen the token of
//! every remote node it is linked to, both ways, before any node starts. So a source never
//! publishes before its remote consumers subscribe, whatever order the processes start in.
//! A node's token goes away when the node has finished (or its process dies), which lets
//! a producer linger until its remote consumers have taken their end of stream.
//! `<wiring>` fingerprints the links, their schemas and the placement, so that a host
//! started with a differently wired copy of the graph is refused instead of joined.
//! `<process>` (start time, pid and Zenoh id) tells two processes running the same nodes
//! apart: the later one of a duplicated host refuses to run. The Zenoh id also tells which
//! transport (shared memory or network) reaches a remote node.

use crate::check::{Plan, list, suggest};
use std::collections::{BTreeMap, BTreeSet};
use std::time::Duration;

mod presence;
pub use presence::Presence;

/// A node on another host that a local node is linked to.
#[derive(Clone, Debug, PartialEq)]
pub struct Peer {
    pub node: String,
    /// Where it runs, for messages: `host `edge`` or `the process without --host`.
    pub host: String,
    /// True: it feeds a local node. False: a local node feeds it.
    pub upstream: bool,
}

/// What this process runs and whom it waits for.
#[derive(Clone)]
pub struct Placement {
    /// Graph and instance, the first two segments of every key.
    pub prefix: String,
    /// Fingerprint of the whole graph's wiring (hex), the last segment of our tokens.
    pub wiring: String,
    pub peers: Vec<Peer>,
    pub timeout: Duration,
    /// The nodes this process runs.
    pub local: BTreeSet<String>,
    /// `<start ms>-<pid>`: this process among others running the same graph (`-<zenoh id>`
    /// appended once the session is open).
    pub process: String,
    /// Where this process runs, for messages.
    pub host: String,
}

impl Placement {
    /// Every node in this process: nothing to wait for (`compare`, `sweep`, `bench`).
    pub fn everything(plan: &Plan) -> Placement {
        let g = &plan.graph.graph;
        Placement {
            prefix: format!("{}/{}", g.name, g.instance),
            wiring: wiring(plan),
            peers: Vec::new(),
            timeout: Duration::ZERO,
            local: plan.nodes.iter().map(|n| n.id.clone()).collect(),
            process: process_id(),
            host: where_(None),
        }
    }

    pub fn token_key(&self, node: &str) -> String {
        format!("{}/{node}/{}/{}", self.prefix, self.wiring, self.process)
    }
}

/// Start time (ms since the Unix epoch) and pid: orders two copies of one host by age.
fn process_id() -> String {
    let ms = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis());
    format!("{ms}-{}", std::process::id())
}

/// FNV-1a over every link (key, receiving port, schema) and every node's host: what the
/// hosts must agree on. Node kinds and configs may differ per host (a swapped stage with
/// the same ports, a local output path). FNV, not std's hasher: stable across builds.
fn wiring(plan: &Plan) -> String {
    let g = &plan.graph.graph;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |s: &str| {
        for b in s.bytes().chain([0u8]) {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for n in &plan.nodes {
        feed(&n.id);
        feed(
            n.spec
                .host
                .as_deref()
                .or(g.default_host.as_deref())
                .unwrap_or(""),
        );
        for i in &n.inputs {
            feed(&i.key);
            feed(&i.port.name);
            feed(&i.port.schema_id());
        }
    }
    format!("{h:016x}")
}

fn where_(host: Option<&str>) -> String {
    match host {
        Some(h) => format!("host `{h}`"),
        None => "the process without --host".into(),
    }
}

/// This host's part of a plan: the nodes placed on `host` (`None`: no `--host`, i.e.
/// `default_host` or the unplaced nodes), the Zenoh session pointed at that host's
/// endpoints, and the remote nodes linked to the local ones. The whole plan, validated
/// before this, is consumed; the part is a new plan.
pub fn select(
    whole: Plan,
    host: Option<&str>,
    timeout_override: Option<f64>,
) -> Result<(Plan, Placement), String> {
    let mut plan = whole;
    let file = plan.graph.file.display().to_string();
    let g = &plan.graph.graph;
    if let Some(h) = host
        && !g.hosts.contains_key(h)
    {
        let fix = match suggest(h, g.hosts.keys().map(String::as_str)) {
            Some(s) => format!("did you mean `--host {s}`?"),
            None if g.hosts.is_empty() => {
                "this graph places no nodes on hosts; run it without --host".into()
            }
            None => format!("the graph's hosts: {}", list(g.hosts.keys())),
        };
        return Err(format!(
            "error: {file}: --host {h}: the graph has no host `{h}` (under `hosts:`)\n  fix: {fix}"
        ));
    }
    let me = host.or(g.default_host.as_deref());
    let host_of: BTreeMap<&str, Option<&str>> = plan
        .nodes
        .iter()
        .map(|n| {
            (
                n.id.as_str(),
                n.spec.host.as_deref().or(g.default_host.as_deref()),
            )
        })
        .collect();
    let local: BTreeSet<String> = host_of
        .iter()
        .filter(|(_, h)| **h == me)
        .map(|(id, _)| id.to_string())
        .collect();
    if local.is_empty() {
        let used: BTreeSet<&str> = host_of.values().flatten().copied().collect();
        return Err(format!(
            "error: {file}: no node is placed on {}\n  fix: start one process per host with --host NAME (hosts with nodes: {})",
            where_(me),
            list(used)
        ));
    }
    let peers = peers_of(&plan, &local, &host_of);
    let timeout = Duration::from_secs_f64(timeout_override.unwrap_or(g.wait_timeout_s));
    let where_me = where_(me);
    let prefix = format!("{}/{}", g.name, g.instance);
    let wiring = wiring(&plan);
    let me = me.map(str::to_string);
    if let Some(spec) = me.and_then(|h| plan.graph.graph.hosts.get(&h).cloned()) {
        use_host_endpoints(&mut plan.graph.graph.zenoh, spec);
    }
    plan.nodes.retain(|n| local.contains(&n.id));
    let placement = Placement {
        prefix,
        wiring,
        peers,
        timeout,
        local,
        process: process_id(),
        host: where_me,
    };
    Ok((plan, placement))
}

/// The nodes of other hosts linked to ours: upstreams we wait for, downstreams that wait
/// for us. A ROS 2 subscription is bridged in the process of its consumers (`ros2::plan`).
fn peers_of(
    plan: &Plan,
    local: &BTreeSet<String>,
    host_of: &BTreeMap<&str, Option<&str>>,
) -> Vec<Peer> {
    let mut peers = Vec::new();
    let mut add = |p: Peer| {
        if !peers.contains(&p) {
            peers.push(p);
        }
    };
    for n in &plan.nodes {
        for i in n.inputs.iter().filter(|i| !i.ros2) {
            let (down, up) = (local.contains(&n.id), local.contains(&i.from_node));
            if down && !up {
                add(Peer {
                    node: i.from_node.clone(),
                    host: where_(host_of[i.from_node.as_str()]),
                    upstream: true,
                });
            } else if up && !down {
                add(Peer {
                    node: n.id.clone(),
                    host: where_(host_of[n.id.as_str()]),
                    upstream: false,
                });
            }
        }
    }
    peers
}

/// A named host's endpoints replace `zenoh.listen` / `zenoh.connect` (the rest of
/// `zenoh:` — mode, config file, scouting — is shared by every host).
fn use_host_endpoints(zenoh: &mut crate::graph::ZenohSpec, spec: crate::graph::HostSpec) {
    zenoh.listen = spec.listen;
    zenoh.connect = spec.connect;
    if let Some(on) = spec.shared_memory {
        zenoh.shared_memory = on;
    }
    if spec.config.is_some() {
        zenoh.config = spec.config;
    }
}

#[cfg(test)]
mod tests;
