//! The links into this process's nodes: a subscriber per input that checks and enqueues,
//! the watch on links from other hosts (gaps, upstreams that go away), and which transport
//! each link takes.

//! Running a plan: one Zenoh session, one thread per node, a bounded queue per input,
//! end-of-stream through the graph, statistics at the end.

use super::{Control, Item};
use crate::envelope::{self, Envelope};
use crate::graph::QueuePolicy;
use crate::placement::{Placement, Presence};
use crate::plugin::PortInfo;
use crate::stats::NodeStats;
use crossbeam_channel::{Receiver, Sender, TrySendError};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// Say, once every linked node on other hosts is there, which path each of those links
/// takes: shared memory (a Zenoh transport that negotiated it: same machine, both sides
/// with `zenoh.shared_memory`) or the network.
pub(super) fn say_link_paths(
    session: &zenoh::Session,
    presence: &Presence,
    placement: &Placement,
    shared_memory: bool,
) {
    let (shm, net) = crate::transport::transports(session);
    for peer in &placement.peers {
        let zid = presence.zid_of(&peer.node);
        let path = match zid {
            _ if !shared_memory => "network (zenoh.shared_memory is off here)".to_string(),
            Some(z) if shm.contains(&z) => format!(
                "shared memory (messages from {} B; smaller ones inline)",
                crate::transport::SHM_THRESHOLD
            ),
            Some(z) if net.contains(&z) => {
                "network (no shared memory with that process: another machine, or zenoh.shared_memory off there)".to_string()
            }
            _ => "network (through another Zenoh node: no direct transport)".to_string(),
        };
        let dir = if peer.upstream { "from" } else { "to" };
        tracing::info!("link {dir} `{}` on {}: {path}", peer.node, peer.host);
    }
}

/// Where a link's messages go: the input queue, its policy, the node's counters, and for a
/// link from another host what the runtime watches on it.
pub(super) struct Wire {
    pub(super) policy: QueuePolicy,
    pub(super) what: String,
    pub(super) queue: (Sender<Item>, Receiver<Item>),
    pub(super) stats: Arc<NodeStats>,
    pub(super) remote: Option<Arc<RemoteLink>>,
}

/// Deliver a link's messages into an input queue. Runs on Zenoh's (or, in-process, the
/// publisher's) thread: only checks and enqueues, never computes.
pub(super) fn subscribe(
    session: &zenoh::Session,
    key: &str,
    expected: PortInfo,
    wire: Wire,
) -> Result<zenoh::pubsub::Subscriber<()>, String> {
    let Wire {
        policy,
        what,
        queue: (tx, rx),
        stats,
        remote,
    } = wire;
    let warned = Mutex::new(std::collections::BTreeSet::<String>::new());
    let context = what.clone();
    let ended = AtomicBool::new(false);
    let callback = move |sample: zenoh::sample::Sample| {
        let payload = sample.payload().clone();
        let bytes = payload.to_bytes();
        // Logged once per kind of foreign message (Zenoh does not name the publisher).
        let reject = |kind: String, why: String| {
            stats.rejected.fetch_add(1, Ordering::Relaxed);
            if warned.lock().unwrap().insert(kind) {
                tracing::warn!(
                    "{context}: rejected a message: {why} (further ones like it are only counted)"
                );
            }
        };
        match envelope::decode(&bytes) {
            Err(e) => reject("no envelope".into(), e),
            Ok(Envelope::EndOfStream) => {
                // A lingering upstream repeats it (`Presence::linger`): the first one ends
                // the input, and the rest must not pile up in a queue nobody reads.
                if ended.swap(true, Ordering::SeqCst) {
                    return;
                }
                if let Some(link) = &remote {
                    link.eos.store(true, Ordering::SeqCst);
                }
                let _ = tx.send(Item::EndOfStream);
            }
            Ok(Envelope::Data {
                schema,
                version,
                payload: body,
                ..
            }) => {
                if let Some(why) = schema_mismatch(&expected, schema, version) {
                    return reject(format!("{schema}@v{version}"), why);
                }
                if let Some(link) = &remote
                    && let Ok(header) = schemas::peek_header(schema, body)
                {
                    link.saw(header.seq, &stats);
                }
                drop(bytes);
                enqueue(policy, &tx, &rx, Item::Data(payload), &stats);
            }
        }
    };
    session
        .declare_subscriber(key.to_string())
        .callback(callback)
        .wait()
        .map_err(|e| format!("{what}: cannot subscribe: {e}"))
}

/// Why a data message of `schema`@v`version` does not fit the input `expected`, if it
/// does not. An input that takes any schema takes this runtime's version of a known one.
fn schema_mismatch(expected: &PortInfo, schema: &str, version: u32) -> Option<String> {
    let ok = if expected.accepts_any() {
        schemas::find(schema).is_none_or(|ours| ours.version == version)
    } else {
        schema == expected.schema && version == expected.version
    };
    if ok {
        return None;
    }
    let want = if expected.accepts_any() {
        "this runtime's version".to_string()
    } else {
        expected.schema_id()
    };
    Some(format!(
        "it carries {schema}@v{version}, the input takes {want}"
    ))
}

/// Put `item` on an input queue by its policy: wait for room, or make room by dropping
/// the oldest item.
fn enqueue(
    policy: QueuePolicy,
    tx: &Sender<Item>,
    rx: &Receiver<Item>,
    item: Item,
    stats: &NodeStats,
) {
    match policy {
        QueuePolicy::Block => {
            let _ = tx.send(item);
        }
        QueuePolicy::DropOldest => push_dropping_oldest(tx, rx, item, stats),
    }
}

/// An input fed by a node on another host: whether its end of stream came, and the seq
/// gaps in what arrived (frames lost while that host or the network was down).
pub(super) struct RemoteLink {
    pub(super) from: String,
    pub(super) input: String,
    pub(super) what: String,
    pub(super) tx: Sender<Item>,
    pub(super) eos: AtomicBool,
    /// Set when this process ended the input itself after losing its upstream.
    pub(super) cut: AtomicBool,
    pub(super) last_seq: AtomicU64,
}

pub(super) const NO_SEQ: u64 = u64::MAX;

impl RemoteLink {
    pub(super) fn new(from: &str, input: &str, what: String, tx: Sender<Item>) -> RemoteLink {
        RemoteLink {
            from: from.into(),
            input: input.into(),
            what,
            tx,
            eos: AtomicBool::new(false),
            cut: AtomicBool::new(false),
            last_seq: AtomicU64::new(NO_SEQ),
        }
    }

    pub(super) fn ended(&self) -> bool {
        self.eos.load(Ordering::SeqCst) || self.cut.load(Ordering::SeqCst)
    }

    /// Count the frames between the last seq seen and this one (sources number frames
    /// 0, 1, 2, …; every node keeps its input's seq). A seq that goes back is not a gap.
    pub(super) fn saw(&self, seq: u64, stats: &NodeStats) {
        let last = self.last_seq.swap(seq, Ordering::SeqCst);
        if last != NO_SEQ && seq > last + 1 {
            let lost = seq - last - 1;
            if stats.add_missing(&self.input, lost) {
                tracing::warn!(
                    "{}: {lost} frames missing (seq {}..={}), lost on the way from `{}`; further gaps are only counted",
                    self.what,
                    last + 1,
                    seq - 1,
                    self.from
                );
            }
        }
    }
}

/// While the local nodes run: notice a remote upstream that vanished before its end of
/// stream (its process died or the network is cut), say so, and say when it is back —
/// Zenoh reconnects by itself and its messages flow again. If it stays away longer than
/// the wait timeout, end its inputs here so that the local nodes finish and flush, and
/// fail the run. Also refuses a duplicate of this host that started later.
pub(super) fn watch_upstreams(
    presence: &Presence,
    placement: &Placement,
    links: &[Arc<RemoteLink>],
    control: &Control,
    done: &AtomicBool,
) {
    // A finished upstream's token may vanish just before its end of stream arrives.
    const GRACE: Duration = Duration::from_millis(500);
    let mut gone_since: std::collections::BTreeMap<String, Instant> = Default::default();
    let mut told = std::collections::BTreeSet::new();
    let mut warned_duplicate = false;
    while !done.load(Ordering::SeqCst) {
        if let Err(e) = presence.check_duplicates(placement, &mut warned_duplicate) {
            tracing::info!("{e}");
            control.fail(e);
        }
        let gone = presence.gone_upstreams(placement);
        for peer in placement.peers.iter().filter(|p| p.upstream) {
            let open: Vec<&Arc<RemoteLink>> = links
                .iter()
                .filter(|l| l.from == peer.node && !l.ended())
                .collect();
            if open.is_empty() || !gone.contains(&peer) {
                if gone_since.remove(&peer.node).is_some() && told.remove(&peer.node) {
                    tracing::info!(
                        "upstream `{}` on {} is back; its messages flow again",
                        peer.node,
                        peer.host
                    );
                }
                continue;
            }
            let since = *gone_since
                .entry(peer.node.clone())
                .or_insert_with(Instant::now);
            if since.elapsed() > GRACE && told.insert(peer.node.clone()) {
                tracing::info!(
                    "upstream `{}` on {} is gone before its end of stream (its process stopped or the network is cut); \
                     waiting up to {:.1} s for it to come back",
                    peer.node,
                    peer.host,
                    placement.timeout.as_secs_f64()
                );
            }
            if since.elapsed() > placement.timeout.max(GRACE) {
                let msg = format!(
                    "upstream `{}` on {} did not come back within {:.1} s; its inputs were ended here so that the local nodes finish",
                    peer.node,
                    peer.host,
                    placement.timeout.as_secs_f64()
                );
                tracing::error!("{msg}");
                control.fail(msg);
                for link in open {
                    link.cut.store(true, Ordering::SeqCst);
                    let _ = link.tx.send(Item::EndOfStream);
                }
                gone_since.remove(&peer.node);
            }
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

pub(super) fn push_dropping_oldest(
    tx: &Sender<Item>,
    rx: &Receiver<Item>,
    mut item: Item,
    stats: &NodeStats,
) {
    loop {
        match tx.try_send(item) {
            Ok(()) => return,
            Err(TrySendError::Disconnected(_)) => return,
            Err(TrySendError::Full(back)) => {
                item = back;
                if let Ok(Item::Data(_)) = rx.try_recv() {
                    stats.drops.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }
}
