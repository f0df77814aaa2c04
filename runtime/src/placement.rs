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
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// How often a finished process repeats its nodes' end of stream while it lingers.
const EOS_REPEAT: Duration = Duration::from_millis(250);

/// One more end of stream on each key. `Drop` congestion control: a repeat must never hold
/// the lingering process on a stalled link (the first one, a node's own, was `Block`).
fn repeat_end_of_stream(session: &zenoh::Session, outputs: &[String]) {
    for key in outputs {
        let put = session
            .put(key.as_str(), crate::envelope::end_of_stream())
            .congestion_control(zenoh::qos::CongestionControl::Drop)
            .express(true)
            .wait();
        if let Err(e) = put {
            tracing::debug!("cannot repeat the end of stream on `{key}`: {e}");
        }
    }
}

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

/// Which node tokens are alive now, and which were ever seen (a fast remote node may come
/// and go before this process looks).
#[derive(Default)]
struct Seen {
    alive: BTreeSet<String>,
    ever: BTreeSet<String>,
    /// Nodes announced with another wiring fingerprint: a differently wired graph.
    foreign: BTreeMap<String, String>,
    /// Our own nodes announced by another process: (node, its process id).
    duplicates: BTreeMap<String, String>,
    /// The Zenoh id of the process running each remote node (last part of its process id).
    zids: BTreeMap<String, String>,
}

pub struct Presence {
    state: Arc<Mutex<Seen>>,
    _sub: zenoh::pubsub::Subscriber<()>,
}

impl Presence {
    pub fn watch(session: &zenoh::Session, placement: &Placement) -> Result<Presence, String> {
        let state: Arc<Mutex<Seen>> = Default::default();
        let st = state.clone();
        let ours = placement.wiring.clone();
        let (local, me) = (placement.local.clone(), placement.process.clone());
        let key = format!("{}/*/*/*", placement.prefix);
        let sub = session
            .liveliness()
            .declare_subscriber(key.clone())
            .history(true)
            .callback(move |s: zenoh::sample::Sample| {
                let mut parts = s.key_expr().as_str().rsplit('/');
                let (Some(process), Some(wiring), Some(node)) =
                    (parts.next(), parts.next(), parts.next())
                else {
                    return;
                };
                let node = node.to_string();
                let mut st = st.lock().unwrap();
                if local.contains(&node) {
                    if process != me && s.kind() == zenoh::sample::SampleKind::Put {
                        st.duplicates.insert(node, process.to_string());
                    }
                    return;
                }
                if wiring != ours {
                    if s.kind() == zenoh::sample::SampleKind::Put {
                        st.foreign.insert(node, wiring.to_string());
                    }
                    return;
                }
                match s.kind() {
                    zenoh::sample::SampleKind::Put => {
                        if let Some(zid) = process.split('-').nth(2) {
                            st.zids.insert(node.clone(), zid.to_string());
                        }
                        st.alive.insert(node.clone());
                        st.ever.insert(node);
                    }
                    zenoh::sample::SampleKind::Delete => {
                        st.alive.remove(&node);
                    }
                }
            })
            .wait()
            .map_err(|e| format!("cannot watch the liveliness of `{key}`: {e}"))?;
        Ok(Presence { state, _sub: sub })
    }

    fn seen(&self, node: &str) -> bool {
        self.state.lock().unwrap().ever.contains(node)
    }

    fn alive(&self, node: &str) -> bool {
        self.state.lock().unwrap().alive.contains(node)
    }

    /// The Zenoh id of the process that runs `node` (a remote node seen alive).
    pub fn zid_of(&self, node: &str) -> Option<String> {
        self.state.lock().unwrap().zids.get(node).cloned()
    }

    fn foreign(&self, node: &str) -> Option<String> {
        self.state.lock().unwrap().foreign.get(node).cloned()
    }

    /// Another process runs one of our nodes: Err when it is the older one (we refuse to
    /// run), a warning (once) when we are. Ids compare by start time first.
    pub fn check_duplicates(&self, placement: &Placement, warned: &mut bool) -> Result<(), String> {
        let dups = self.state.lock().unwrap().duplicates.clone();
        let age = |p: &str| -> (u128, String) {
            (
                p.split('-')
                    .next()
                    .and_then(|ms| ms.parse().ok())
                    .unwrap_or(0),
                p.to_string(),
            )
        };
        for (node, other) in &dups {
            let pid = other.split('-').nth(1).unwrap_or("?");
            if age(other) < age(&placement.process) {
                return Err(format!(
                    "error: node `{node}` of `{}` already runs on {} in another process (pid {pid}, started earlier); \
                     two copies would both consume and both publish\n  fix: stop the other process, or run this copy with another --instance",
                    placement.prefix, placement.host
                ));
            }
            if !*warned {
                tracing::warn!(
                    "a second process (pid {pid}) started node `{node}` of `{}` on {}; it refuses to run, this one goes on",
                    placement.prefix,
                    placement.host
                );
                *warned = true;
            }
        }
        Ok(())
    }

    /// Ask the network for tokens of our own nodes held by another process: the
    /// subscriber's history may still be on its way when the peers are all there.
    pub fn query_duplicates(
        &self,
        session: &zenoh::Session,
        placement: &Placement,
    ) -> Result<(), String> {
        for node in &placement.local {
            let key = format!("{}/{node}/*/*", placement.prefix);
            let replies = session
                .liveliness()
                .get(key.clone())
                .timeout(Duration::from_secs(2))
                .wait()
                .map_err(|e| format!("cannot query the liveliness of `{key}`: {e}"))?;
            while let Ok(reply) = replies.recv() {
                let Ok(sample) = reply.result() else { continue };
                if let Some(process) = sample.key_expr().as_str().rsplit('/').next()
                    && process != placement.process
                {
                    self.state
                        .lock()
                        .unwrap()
                        .duplicates
                        .insert(node.clone(), process.to_string());
                }
            }
        }
        self.check_duplicates(placement, &mut false)
    }

    /// Upstream peers whose token is gone now (finished, died or cut off).
    pub fn gone_upstreams<'p>(&self, placement: &'p Placement) -> Vec<&'p Peer> {
        placement
            .peers
            .iter()
            .filter(|p| p.upstream && self.seen(&p.node) && !self.alive(&p.node))
            .collect()
    }

    /// Wait until every remote peer has been seen. Err names the ones still missing.
    pub fn wait_for_peers(
        &self,
        placement: &Placement,
        stop: &std::sync::atomic::AtomicBool,
    ) -> Result<(), String> {
        let started = Instant::now();
        let missing = |ps: &[Peer]| -> Vec<Peer> {
            ps.iter().filter(|p| !self.seen(&p.node)).cloned().collect()
        };
        let mut told = false;
        let mut warned = false;
        loop {
            self.check_duplicates(placement, &mut warned)?;
            let left = missing(&placement.peers);
            if let Some((p, theirs)) = left
                .iter()
                .find_map(|p| self.foreign(&p.node).map(|w| (p, w)))
            {
                return Err(format!(
                    "error: node `{}` on {} runs a differently wired copy of the graph (links, schemas or placement; wiring {theirs}, ours {})\n  \
                     fix: start every host with the same graph file and the same overrides of `inputs`, `host` and plugins' ports, or give this run another --instance",
                    p.node, p.host, placement.wiring
                ));
            }
            if left.is_empty() {
                if told {
                    tracing::info!(
                        "every linked node on other hosts is there after {:.1} s",
                        started.elapsed().as_secs_f64()
                    );
                }
                return Ok(());
            }
            // Say it only when it is not instant, so that a quick start stays quiet.
            if !told && started.elapsed() > Duration::from_millis(300) {
                for p in &left {
                    let role = if p.upstream { "upstream" } else { "downstream" };
                    tracing::info!(
                        "waiting for {role} `{}` on {} (up to {:.1} s)",
                        p.node,
                        p.host,
                        placement.timeout.as_secs_f64()
                    );
                }
                told = true;
            }
            if stop.load(std::sync::atomic::Ordering::SeqCst) {
                return Err("runtime: stopped while waiting for nodes on other hosts".into());
            }
            if started.elapsed() > placement.timeout {
                let names: Vec<String> = left
                    .iter()
                    .map(|p| {
                        format!(
                            "{} `{}` on {}",
                            if p.upstream { "upstream" } else { "downstream" },
                            p.node,
                            p.host
                        )
                    })
                    .collect();
                return Err(format!(
                    "error: gave up after {:.1} s waiting for {}\n  fix: start the other hosts' processes (`runtime run GRAPH --host NAME`, same graph and instance `{}`), \
                     check that their endpoints (`hosts:` listen/connect) reach each other, or raise --wait-timeout",
                    placement.timeout.as_secs_f64(),
                    names.join(", "),
                    placement.prefix
                ));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// After the local nodes finished: wait (bounded) until the remote consumers of their
    /// outputs have finished too, so that closing the session cannot cut off the last
    /// messages or the end of stream still on their way. Meanwhile the end of stream is
    /// repeated on `outputs` (our nodes' keys) every [`EOS_REPEAT`]: through a TLS router
    /// one was seen lost while the data before it and our token's removal got through
    /// (deploy/README.md, "Known problems"); receivers take the first one only.
    pub fn linger(&self, placement: &Placement, session: &zenoh::Session, outputs: &[String]) {
        let deadline = Instant::now() + placement.timeout;
        let downs: Vec<&Peer> = placement.peers.iter().filter(|p| !p.upstream).collect();
        let mut repeat_at = Instant::now() + EOS_REPEAT;
        while Instant::now() < deadline {
            if !downs.iter().any(|p| self.alive(&p.node)) {
                return;
            }
            if Instant::now() >= repeat_at {
                repeat_end_of_stream(session, outputs);
                repeat_at = Instant::now() + EOS_REPEAT;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let left: Vec<String> = downs
            .iter()
            .filter(|p| self.alive(&p.node))
            .map(|p| format!("`{}` on {}", p.node, p.host))
            .collect();
        tracing::warn!(
            "downstream {} still running after {:.1} s; leaving",
            left.join(", "),
            placement.timeout.as_secs_f64()
        );
    }
}

#[cfg(test)]
mod linger_tests {
    use super::*;

    #[test]
    fn a_lingering_process_repeats_its_end_of_stream_until_its_consumer_is_gone() {
        let session = crate::transport::open(&crate::graph::ZenohSpec::default()).unwrap();
        let placement = Placement {
            prefix: "linger/t".into(),
            wiring: "w".into(),
            peers: vec![Peer {
                node: "sink".into(),
                host: "host `b`".into(),
                upstream: false,
            }],
            timeout: Duration::from_secs(10),
            local: ["source".to_string()].into(),
            process: "1-1-me".into(),
            host: "host `a`".into(),
        };
        let presence = Presence::watch(&session, &placement).unwrap();
        let consumer = session
            .liveliness()
            .declare_token("linger/t/sink/w/2-2-other")
            .wait()
            .unwrap();
        let got = Arc::new(Mutex::new(0usize));
        let g = got.clone();
        let _sub = session
            .declare_subscriber("linger/t/source/out")
            .callback(move |s: zenoh::sample::Sample| {
                if let Ok(crate::envelope::Envelope::EndOfStream) =
                    crate::envelope::decode(&s.payload().to_bytes())
                {
                    *g.lock().unwrap() += 1;
                }
            })
            .wait()
            .unwrap();
        let started = Instant::now();
        std::thread::scope(|scope| {
            scope.spawn(|| presence.linger(&placement, &session, &["linger/t/source/out".into()]));
            while *got.lock().unwrap() < 2 {
                assert!(started.elapsed() < Duration::from_secs(5), "no repeats");
                std::thread::sleep(Duration::from_millis(10));
            }
            consumer.undeclare().wait().unwrap();
        });
        // It left once the consumer's token went, long before the 10 s timeout.
        assert!(started.elapsed() < Duration::from_secs(6));
        assert!(*got.lock().unwrap() >= 2);
    }
}
