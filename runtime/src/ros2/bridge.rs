//! The running bridge: on the process's Zenoh session, one ROS node (its `NN` token), a
//! Zenoh publisher + `MP` token per published link and a Zenoh subscriber + `MS` token per
//! subscribed topic, each with a thread that converts (CDR is never encoded on a node's
//! thread). Tokens are declared after the publisher or subscriber they announce exists,
//! as rmw_zenoh does, and withdrawn when the bridge finishes.

use super::plan::{PlannedPublish, PlannedSubscribe, Ros2Plan};
use super::wire::{Attachment, DEFAULT_ENCLAVE, EntityKind, NodeInfo};
use super::{History, Reliability};
use crate::exec::Control;
use crossbeam_channel::{Receiver, RecvTimeoutError, Sender, TrySendError};
use schemas::envelope::{self, Envelope};
use schemas::{Message, PointCloud};
use std::collections::BTreeSet;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::qos::CongestionControl;

/// How often the bridge threads look at the stop flag.
const POLL: Duration = Duration::from_millis(50);
/// After a stop, how long a publisher thread waits for its link's end of stream.
const DRAIN: Duration = Duration::from_secs(2);

pub struct Bridge {
    threads: Vec<JoinHandle<String>>,
    _subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    /// The node's token first, then its entities'.
    _tokens: Vec<LivelinessToken>,
}

impl Bridge {
    /// Wait for every bridge thread, say what each carried, withdraw the tokens.
    pub fn finish(self) {
        for t in self.threads {
            match t.join() {
                Ok(summary) => tracing::info!("ros2: {summary}"),
                Err(_) => {
                    tracing::error!("a ROS 2 bridge thread panicked (a runtime bug)")
                }
            }
        }
    }
}

enum Item {
    Data(Vec<u8>, Option<Vec<u8>>),
    End,
}

/// Start the bridge for the entries this process runs: the topics published from its
/// nodes' outputs and the subscriptions its nodes consume. None when there are none.
pub fn start(
    session: &zenoh::Session,
    plan: Option<&Ros2Plan>,
    zenoh: &crate::graph::ZenohSpec,
    local: &BTreeSet<String>,
    control: Arc<Control>,
) -> Result<Option<Bridge>, String> {
    let Some(plan) = plan else { return Ok(None) };
    let publish: Vec<(u32, &PlannedPublish)> = (1..)
        .zip(&plan.publish)
        .filter(|(_, p)| local.contains(&p.from_node))
        .collect();
    let first_sub = 1 + plan.publish.len() as u32;
    let subscribe: Vec<(u32, &PlannedSubscribe)> = (first_sub..)
        .zip(&plan.subscribe)
        .filter(|(_, s)| s.consumers.iter().all(|c| local.contains(c)))
        .collect();
    if publish.is_empty() && subscribe.is_empty() {
        return Ok(None);
    }
    let node = NodeInfo {
        domain: plan.domain_id,
        zid: session.zid().to_string(),
        node_id: 0,
        enclave: DEFAULT_ENCLAVE.into(),
        namespace: plan.namespace.clone(),
        name: plan.node_name.clone(),
    };
    let bridge = Bridge {
        threads: Vec::new(),
        _subscribers: Vec::new(),
        _tokens: vec![token(session, &node.node_token())?],
    };
    let fq_node = super::names::resolve(&plan.node_name, &plan.namespace, "");
    tracing::info!(
        "ros2: node {fq_node} on ROS domain {} (Zenoh id {})",
        plan.domain_id,
        node.zid
    );
    if zenoh.connect.is_empty() && zenoh.listen.is_empty() && zenoh.config.is_none() {
        tracing::info!(
            "ros2: note: zenoh.connect and zenoh.listen are empty, so no ROS 2 machine reaches these topics; \
             connect to its router, e.g. `zenoh: {{ connect: [tcp/localhost:7447] }}` (rmw_zenohd's default)"
        );
    }
    let mut start = Starter {
        session,
        node,
        control,
        bridge,
    };
    for (id, p) in publish {
        start.publisher(id, p)?;
        tracing::info!(
            "ros2:   publishing {} ({}) from `{}`",
            p.topic.fqn,
            p.topic.ros_type,
            p.from
        );
    }
    for (id, s) in subscribe {
        start.subscription(id, s)?;
        tracing::info!(
            "ros2:   subscribed to {} ({}) as `{}`",
            s.topic.fqn,
            s.topic.ros_type,
            s.link
        );
    }
    Ok(Some(start.bridge))
}

fn token(session: &zenoh::Session, key: &str) -> Result<LivelinessToken, String> {
    session
        .liveliness()
        .declare_token(key.to_string())
        .wait()
        .map_err(|e| format!("ros2: cannot declare the liveliness token `{key}`: {e}"))
}

/// keep_last: a queue of `depth` that drops its oldest; keep_all: no limit.
fn queue(history: History, depth: u32) -> (Sender<Item>, Receiver<Item>) {
    match history {
        History::KeepLast => crossbeam_channel::bounded(depth.max(1) as usize),
        History::KeepAll => crossbeam_channel::unbounded(),
    }
}

fn push(tx: &Sender<Item>, rx: &Receiver<Item>, mut item: Item) -> bool {
    let mut dropped = false;
    loop {
        match tx.try_send(item) {
            Ok(()) | Err(TrySendError::Disconnected(_)) => return dropped,
            Err(TrySendError::Full(back)) => {
                item = back;
                dropped |= matches!(rx.try_recv(), Ok(Item::Data(..)));
            }
        }
    }
}

/// Starts the bridge's entities on the session, as entities of one ROS node, stopped by
/// the run's control; each adds its subscriber, token and thread to `bridge`.
struct Starter<'a> {
    session: &'a zenoh::Session,
    node: NodeInfo,
    control: Arc<Control>,
    bridge: Bridge,
}

impl Bridge {
    /// Runs an entity's forwarding loop on a thread named `name`; `finish` joins it.
    fn spawn(
        &mut self,
        name: String,
        control: &Arc<Control>,
        run: impl FnOnce(&Control) -> String + Send + 'static,
    ) -> Result<(), String> {
        let control = control.clone();
        let thread = std::thread::Builder::new()
            .name(name)
            .spawn(move || run(&control))
            .map_err(|e| format!("cannot start a thread: {e}"))?;
        self.threads.push(thread);
        Ok(())
    }
}

impl Starter<'_> {
    fn publisher(&mut self, entity_id: u32, p: &PlannedPublish) -> Result<(), String> {
        let (session, node, bridge) = (self.session, &self.node, &mut self.bridge);
        let qos = p.topic.qos;
        let publisher = ros_publisher(session, &p.topic.keyexpr(node.domain), qos)?;
        let (tx, rx) = queue(qos.history, qos.depth);
        let rx2 = rx.clone();
        // A lingering upstream host repeats its end of stream (`Presence::linger`).
        let ended = std::sync::atomic::AtomicBool::new(false);
        let sub = session
            .declare_subscriber(p.link_key.clone())
            .callback(move |sample: zenoh::sample::Sample| {
                let bytes = sample.payload().to_bytes();
                let item = match envelope::decode(&bytes) {
                    Ok(Envelope::EndOfStream) => {
                        if ended.swap(true, std::sync::atomic::Ordering::SeqCst) {
                            return;
                        }
                        Item::End
                    }
                    Ok(Envelope::Data { .. }) => Item::Data(bytes.into_owned(), None),
                    Err(_) => return,
                };
                if qos.history == History::KeepAll {
                    let _ = tx.send(item);
                } else {
                    push(&tx, &rx2, item);
                }
            })
            .wait()
            .map_err(|e| format!("ros2: cannot subscribe to `{}`: {e}", p.link_key))?;
        bridge._subscribers.push(sub);
        let mp = node.entity_token(entity_id, EntityKind::Publisher, &p.topic);
        let out = Outgoing {
            publisher,
            gid: super::wire::gid(&mp),
            from: p.from.clone(),
            fqn: p.topic.fqn.clone(),
            ros_type: p.topic.ros_type.clone(),
        };
        bridge._tokens.push(token(session, &mp)?);
        bridge.spawn(format!("ros2-pub-{entity_id}"), &self.control, move |c| {
            out.run(&rx, c)
        })
    }
}

/// The Zenoh publisher of a ROS topic, with rmw_zenoh's congestion control (drop, except
/// reliable + keep_all, which blocks) and reliability.
fn ros_publisher(
    session: &zenoh::Session,
    keyexpr: &str,
    qos: super::wire::Qos,
) -> Result<zenoh::pubsub::Publisher<'static>, String> {
    let congestion = if qos.reliability == Reliability::Reliable && qos.history == History::KeepAll
    {
        CongestionControl::Block
    } else {
        CongestionControl::Drop
    };
    let reliability = match qos.reliability {
        Reliability::Reliable => zenoh::qos::Reliability::Reliable,
        Reliability::BestEffort => zenoh::qos::Reliability::BestEffort,
    };
    session
        .declare_publisher(keyexpr.to_string())
        .congestion_control(congestion)
        .reliability(reliability)
        .wait()
        .map_err(|e| format!("ros2: cannot publish on `{keyexpr}`: {e}"))
}

/// One published link: its messages as CDR on the ROS topic.
struct Outgoing {
    publisher: zenoh::pubsub::Publisher<'static>,
    gid: [u8; 16],
    from: String,
    fqn: String,
    ros_type: String,
}

impl Outgoing {
    /// Until the link's end of stream (or `DRAIN` after a stop): returns the summary.
    fn run(self, rx: &Receiver<Item>, control: &Control) -> String {
        let (mut seq, mut failed) = (1i64, 0u64);
        let mut stopped: Option<Instant> = None;
        loop {
            let item = match rx.recv_timeout(POLL) {
                Ok(item) => item,
                Err(RecvTimeoutError::Disconnected) => break,
                Err(RecvTimeoutError::Timeout) => {
                    if control.stop.load(Ordering::SeqCst) {
                        let since = *stopped.get_or_insert_with(Instant::now);
                        if since.elapsed() > DRAIN {
                            break;
                        }
                    }
                    continue;
                }
            };
            let Item::Data(bytes, _) = item else { break };
            match self.publish(&bytes, seq) {
                Ok(true) => seq += 1,
                Ok(false) => {}
                Err(e) => {
                    failed += 1;
                    if failed == 1 {
                        tracing::warn!(
                            "ros2: {}: a message from `{}` cannot be written as {}: {e} (further ones are only counted)",
                            self.fqn,
                            self.from,
                            self.ros_type
                        );
                    }
                }
            }
        }
        let failed = match failed {
            0 => String::new(),
            n => format!(", {n} not convertible"),
        };
        let (fqn, ros_type, from) = (&self.fqn, &self.ros_type, &self.from);
        format!(
            "published {} messages on {fqn} ({ros_type}) from `{from}`{failed}",
            seq - 1
        )
    }

    /// One enveloped message as CDR with its attachment: `Ok(false)` for what is no data
    /// message, an error when it has no ROS 2 form.
    fn publish(&self, bytes: &[u8], seq: i64) -> Result<bool, String> {
        let Some((schema, version, payload)) = envelope::decode_data(bytes) else {
            return Ok(false);
        };
        let cdr = ros2_msgs::bag::to_cdr(schema, version, payload)?;
        let attachment = Attachment {
            sequence_number: seq,
            source_timestamp: envelope::now_ns() as i64,
            source_gid: self.gid,
        };
        if let Err(e) = self
            .publisher
            .put(cdr)
            .attachment(attachment.encode())
            .wait()
        {
            tracing::warn!("ros2: {}: cannot publish: {e}", self.fqn);
        }
        Ok(true)
    }
}

impl Starter<'_> {
    fn subscription(&mut self, entity_id: u32, s: &PlannedSubscribe) -> Result<(), String> {
        let (session, node, bridge) = (self.session, &self.node, &mut self.bridge);
        let qos = s.topic.qos;
        let keyexpr = s.topic.keyexpr(node.domain);
        let link = crate::transport::publisher(session, &s.link_key)?;
        let (tx, rx) = queue(qos.history, qos.depth);
        let dropped = Arc::new(std::sync::atomic::AtomicU64::new(0));
        let (rx2, dropped2) = (rx.clone(), dropped.clone());
        let sub = session
            .declare_subscriber(keyexpr.clone())
            .callback(move |sample: zenoh::sample::Sample| {
                let payload = sample.payload().to_bytes().into_owned();
                let attachment = sample.attachment().map(|a| a.to_bytes().into_owned());
                if push(&tx, &rx2, Item::Data(payload, attachment)) {
                    dropped2.fetch_add(1, Ordering::Relaxed);
                }
            })
            .wait()
            .map_err(|e| format!("ros2: cannot subscribe to `{keyexpr}`: {e}"))?;
        bridge._subscribers.push(sub);
        bridge._tokens.push(token(
            session,
            &node.entity_token(entity_id, EntityKind::Subscription, &s.topic),
        )?);
        let incoming = Incoming {
            link,
            fqn: s.topic.fqn.clone(),
            name: s.link.clone(),
            timeout: s.timeout,
            dropped,
        };
        bridge.spawn(format!("ros2-sub-{entity_id}"), &self.control, move |c| {
            incoming.run(&rx, c)
        })
    }
}

/// One subscribed ROS topic: its PointCloud2 messages as clouds on the link.
struct Incoming {
    link: zenoh::pubsub::Publisher<'static>,
    fqn: String,
    /// The link's `name/port`.
    name: String,
    timeout: Option<Duration>,
    /// Messages the keep_last queue dropped (counted by the subscriber's callback).
    dropped: Arc<std::sync::atomic::AtomicU64>,
}

impl Incoming {
    /// Until a stop or `timeout` without a message; ends the link's stream and returns
    /// the summary.
    fn run(self, rx: &Receiver<Item>, control: &Control) -> String {
        let (mut received, mut rejected, mut own_seq) = (0u64, 0u64, 0u64);
        let mut warned_attachment = false;
        let mut last = Instant::now();
        let fqn = &self.fqn;
        while !control.stop.load(Ordering::SeqCst)
            && self.timeout.is_none_or(|t| last.elapsed() < t)
        {
            let Ok(Item::Data(cdr, attachment)) = rx.recv_timeout(POLL) else {
                continue;
            };
            last = Instant::now();
            // The publisher's sequence number numbers the frames (rmw_zenoh counts from 1).
            let seq = match attachment.as_deref().map(Attachment::decode) {
                Some(Ok(a)) if a.sequence_number >= 0 => a.sequence_number as u64,
                other => {
                    if !std::mem::replace(&mut warned_attachment, true) {
                        let why = match other {
                            Some(Err(e)) => e,
                            Some(Ok(a)) => format!("sequence number {}", a.sequence_number),
                            None => "none".into(),
                        };
                        tracing::warn!(
                            "ros2: {fqn}: no rmw_zenoh attachment ({why}); numbering the frames here"
                        );
                    }
                    own_seq
                }
            };
            own_seq += 1;
            let payload = ros2_msgs::cloud::to_cloud(&cdr, seq)
                .and_then(|c| schemas::encode(&c).map_err(|e| e.to_string()));
            match payload {
                Ok(p) => {
                    let message =
                        envelope::data(PointCloud::SCHEMA.name, PointCloud::SCHEMA.version, &p);
                    if self.link.put(message).wait().is_ok() {
                        received += 1;
                    }
                }
                Err(e) => {
                    rejected += 1;
                    if rejected == 1 {
                        tracing::warn!(
                            "ros2: {fqn}: rejected a message that is no PointCloud2 we can read: {e} (further ones are only counted)"
                        );
                    }
                }
            }
        }
        let _ = self.link.put(envelope::end_of_stream()).wait();
        let why = if control.stop.load(Ordering::SeqCst) {
            "stopped".to_string()
        } else {
            format!(
                "no message for {:.1} s",
                self.timeout.unwrap_or_default().as_secs_f64()
            )
        };
        let mut extra = String::new();
        for (n, what) in [
            (rejected, "rejected"),
            (
                self.dropped.load(Ordering::Relaxed),
                "dropped (keep_last queue full)",
            ),
        ] {
            if n > 0 {
                extra += &format!(", {n} {what}");
            }
        }
        format!(
            "received {received} messages on {fqn} into `{}`{extra}; ended: {why}",
            self.name
        )
    }
}
