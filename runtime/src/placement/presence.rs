//! [`Presence`]: the liveliness tokens of the nodes on other hosts, seen from this process.

use super::{Peer, Placement};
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
