//! Running a plan: one Zenoh session, one thread per node, a bounded queue per input,
//! end-of-stream through the graph, statistics at the end.

use crate::check::{Plan, PlannedNode};
use crate::envelope::{self, Envelope};
use crate::graph::{QueuePolicy, RestartPolicy};
use crate::placement::{Placement, Presence};
use crate::plugin::{Failure, Instance, PortInfo};
use crate::stats::{NodeReport, NodeStats};
use crossbeam_channel::{Receiver, Select, Sender, TrySendError};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;
use zenoh::bytes::ZBytes;

/// How fast sources run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// `rate_hz` multiplied by this factor (1.0 = real time).
    Factor(f64),
    /// Ignore `rate_hz`: as fast as downstream allows.
    Max,
}

impl std::str::FromStr for Speed {
    type Err = String;
    fn from_str(s: &str) -> Result<Speed, String> {
        match s {
            "max" => Ok(Speed::Max),
            "realtime" | "real-time" => Ok(Speed::Factor(1.0)),
            f => match f.trim_end_matches('x').parse::<f64>() {
                Ok(x) if x.is_finite() && x > 0.0 => Ok(Speed::Factor(x)),
                _ => Err(format!(
                    "`{s}` is not a speed: use realtime, max, or a factor like 2 or 0.5"
                )),
            },
        }
    }
}

/// What ended the run.
pub struct Outcome {
    pub reports: Vec<NodeReport>,
    /// Nodes that failed for good, with the reason.
    pub failures: Vec<String>,
    pub interrupted: bool,
    pub elapsed: Duration,
    /// Every `Metrics` message a node sent, with the sending node's id, in order.
    pub metrics: Vec<(String, schemas::Metrics)>,
}

enum Item {
    Data(ZBytes),
    EndOfStream,
}

/// Shared between the node threads and the Ctrl-C handler.
pub struct Control {
    /// Sources stop producing when set; the rest of the graph drains and finishes.
    pub stop: AtomicBool,
    pub interrupted: AtomicBool,
    failures: Mutex<Vec<String>>,
    metrics: Mutex<Vec<(String, schemas::Metrics)>>,
}

impl Control {
    pub fn new() -> Arc<Control> {
        Arc::new(Control {
            stop: AtomicBool::new(false),
            interrupted: AtomicBool::new(false),
            failures: Mutex::new(Vec::new()),
            metrics: Mutex::new(Vec::new()),
        })
    }
    fn fail(&self, msg: String) {
        self.failures.lock().unwrap().push(msg);
        self.stop.store(true, Ordering::SeqCst);
    }
}

struct OutputPort {
    schema: String,
    version: u32,
    publisher: zenoh::pubsub::Publisher<'static>,
    /// This process's shared-memory pool (`zenoh.shared_memory` and a consumer on another host).
    shm: Option<Arc<crate::transport::ShmPool>>,
}

/// A tap on a link, for `runtime record`: sees every raw message published on `key`
/// (envelope included), on the publisher's thread. Declared before any node starts, so
/// it misses nothing; keep the callback short (hand the bytes to another thread).
pub struct Tap {
    pub key: String,
    pub on_message: OnMessage,
}

pub type OnMessage = Box<dyn Fn(&[u8]) + Send + Sync>;

pub fn run(plan: &Plan, speed: Speed, control: Arc<Control>) -> Result<Outcome, String> {
    run_placed(
        plan,
        speed,
        control,
        Vec::new(),
        &Placement::everything(plan),
    )
}

/// [`run`] of the nodes `placement` kept in `plan` (the others run in other processes),
/// with taps on links.
pub fn run_placed(
    plan: &Plan,
    speed: Speed,
    control: Arc<Control>,
    taps: Vec<Tap>,
    placement: &Placement,
) -> Result<Outcome, String> {
    let started = Instant::now();
    let zenoh_spec = &plan.graph.graph.zenoh;
    let session = crate::transport::open(zenoh_spec)?;
    // Our Zenoh id in our liveliness tokens: the other hosts tell which transport (shared
    // memory or network) reaches each of our nodes.
    let mut placed = placement.clone();
    placed.process = format!("{}-{}", placement.process, session.zid());
    let placement = &placed;
    // Only processes linked to other hosts take part in the liveliness handshake.
    let presence = if placement.peers.is_empty() {
        None
    } else {
        Some(Presence::watch(&session, placement)?)
    };
    // Only a process that feeds another host writes into shared memory: in one process,
    // Zenoh hands the message over by reference anyway.
    let shm = if zenoh_spec.shared_memory && placement.peers.iter().any(|p| !p.upstream) {
        Some(Arc::new(crate::transport::ShmPool::new()?))
    } else {
        None
    };

    // Create every instance before anything flows: a rejected config stops the run here.
    let mut instances = Vec::new();
    for node in &plan.nodes {
        let _span = crate::logging::node_span(&node.id).entered();
        let inst = Instance::create(&node.kind, &node.spec.config)
            .map_err(|e| format!("node `{}` ({}): cannot start: {e}", node.id, node.kind.name))?;
        instances.push(inst);
    }

    // Wire every node before any thread starts: subscribers exist before the first put.
    let mut subscribers = Vec::new();
    let mut stats = Vec::new();
    let mut ready = Vec::new();
    let mut remote_links = Vec::new();
    for (node, inst) in plan.nodes.iter().zip(instances) {
        let st = Arc::new(NodeStats::new(&node.id, &node.kind.name));
        let mut rxs = Vec::new();
        for input in &node.inputs {
            let (tx, rx) = crossbeam_channel::bounded(input.queue.capacity);
            let what = format!(
                "node `{}` input `{}` (from `{}`)",
                node.id, input.port.name, input.key
            );
            let remote = (!input.ros2 && !placement.local.contains(&input.from_node)).then(|| {
                let link = Arc::new(RemoteLink::new(
                    &input.from_node,
                    &input.port.name,
                    what.clone(),
                    tx.clone(),
                ));
                remote_links.push(link.clone());
                link
            });
            let wire = Wire {
                policy: input.queue.policy,
                what,
                queue: (tx, rx.clone()),
                stats: st.clone(),
                remote,
            };
            let sub = subscribe(&session, &input.key, input.port.clone(), wire)?;
            subscribers.push(sub);
            rxs.push(rx);
        }
        let mut outputs = Vec::new();
        for (port, key) in node.kind.outputs.iter().zip(&node.output_keys) {
            let publisher = crate::transport::publisher(&session, key)
                .map_err(|e| format!("node `{}`: {e}", node.id))?;
            outputs.push(OutputPort {
                schema: port.schema.clone(),
                version: port.version,
                publisher,
                shm: shm.clone(),
            });
        }
        let period = match (speed, node.spec.rate_hz) {
            (Speed::Factor(f), Some(hz)) => Some(Duration::from_secs_f64(1.0 / (hz * f))),
            _ => None,
        };
        let ctx = NodeCtx {
            _token: None,
            id: node.id.clone(),
            emit_time: Default::default(),
            node: NodeInfo::of(node),
            outputs,
            stats: st.clone(),
            control: control.clone(),
        };
        stats.push(st);
        ready.push((node.kind.is_source(), ctx, inst, rxs, period));
    }

    for tap in taps {
        let Tap { key, on_message } = tap;
        let sub = session
            .declare_subscriber(key.clone())
            .callback(move |sample: zenoh::sample::Sample| on_message(&sample.payload().to_bytes()))
            .wait()
            .map_err(|e| format!("cannot tap `{key}`: {e}"))?;
        subscribers.push(sub);
    }

    // Before any source starts: the bridge's link subscribers miss nothing.
    let bridge = crate::ros2::bridge::start(
        &session,
        plan.ros2.as_ref(),
        zenoh_spec,
        &placement.local,
        control.clone(),
    )?;

    // Everything of ours is wired: tell the other hosts, then wait for theirs.
    if let Some(presence) = &presence {
        for (_, ctx, ..) in ready.iter_mut() {
            let key = placement.token_key(&ctx.id);
            let token = session.liveliness().declare_token(key.clone()).wait();
            ctx._token = Some(
                token.map_err(|e| format!("cannot declare the liveliness token `{key}`: {e}"))?,
            );
        }
        presence.wait_for_peers(placement, &control.stop)?;
        presence.query_duplicates(&session, placement)?;
        say_link_paths(&session, presence, placement, zenoh_spec.shared_memory);
    }

    // Downstream threads first, sources last.
    ready.sort_by_key(|(is_source, ..)| *is_source);
    let mut handles = Vec::new();
    for (is_source, ctx, inst, rxs, period) in ready {
        let thread = std::thread::Builder::new().name(format!("node-{}", ctx.id));
        let span = crate::logging::node_span(&ctx.id);
        let handle = if is_source {
            thread.spawn(move || span.in_scope(|| ctx.run_source(inst, period)))
        } else {
            thread.spawn(move || span.in_scope(|| ctx.run_node(inst, rxs)))
        };
        handles.push(handle.map_err(|e| format!("cannot start a thread: {e}"))?);
    }
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        if let Some(presence) = &presence {
            scope.spawn(|| watch_upstreams(presence, placement, &remote_links, &control, &done));
        }
        for h in handles {
            if h.join().is_err() {
                control.fail("a node thread of the runtime panicked (a runtime bug)".into());
            }
        }
        done.store(true, Ordering::SeqCst);
    });
    // Also after Ctrl-C: it drains the graph, remote consumers included (a second Ctrl-C aborts).
    if let Some(presence) = &presence {
        presence.linger(placement);
    }
    if let Some(bridge) = bridge {
        bridge.finish();
    }
    drop(subscribers);
    let _ = session.close().wait();
    if zenoh_spec.shared_memory {
        drop(shm);
        // Segments of a linked process that was killed go now if no live process maps
        // them; ours, and the rest, once this process has exited
        // (`transport::clean_shm_after_exit`).
        zenoh::shm::cleanup_orphaned_shm_segments();
    }
    let failures = control.failures.lock().unwrap().clone();
    let metrics = std::mem::take(&mut *control.metrics.lock().unwrap());
    Ok(Outcome {
        reports: stats.iter().map(|s| s.report()).collect(),
        failures,
        interrupted: control.interrupted.load(Ordering::SeqCst),
        elapsed: started.elapsed(),
        metrics,
    })
}

/// Say, once every linked node on other hosts is there, which path each of those links
/// takes: shared memory (a Zenoh transport that negotiated it: same machine, both sides
/// with `zenoh.shared_memory`) or the network.
fn say_link_paths(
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
struct Wire {
    policy: QueuePolicy,
    what: String,
    queue: (Sender<Item>, Receiver<Item>),
    stats: Arc<NodeStats>,
    remote: Option<Arc<RemoteLink>>,
}

/// Deliver a link's messages into an input queue. Runs on Zenoh's (or, in-process, the
/// publisher's) thread: only checks and enqueues, never computes.
fn subscribe(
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
                let ok = if expected.accepts_any() {
                    schemas::find(schema).is_none_or(|ours| ours.version == version)
                } else {
                    schema == expected.schema && version == expected.version
                };
                if !ok {
                    let want = if expected.accepts_any() {
                        "this runtime's version".to_string()
                    } else {
                        expected.schema_id()
                    };
                    return reject(
                        format!("{schema}@v{version}"),
                        format!("it carries {schema}@v{version}, the input takes {want}"),
                    );
                }
                if let Some(link) = &remote
                    && let Ok(header) = schemas::peek_header(schema, body)
                {
                    link.saw(header.seq, &stats);
                }
                drop(bytes);
                let item = Item::Data(payload);
                match policy {
                    QueuePolicy::Block => {
                        let _ = tx.send(item);
                    }
                    QueuePolicy::DropOldest => push_dropping_oldest(&tx, &rx, item, &stats),
                }
            }
        }
    };
    session
        .declare_subscriber(key.to_string())
        .callback(callback)
        .wait()
        .map_err(|e| format!("{what}: cannot subscribe: {e}"))
}

/// An input fed by a node on another host: whether its end of stream came, and the seq
/// gaps in what arrived (frames lost while that host or the network was down).
struct RemoteLink {
    from: String,
    input: String,
    what: String,
    tx: Sender<Item>,
    eos: AtomicBool,
    /// Set when this process ended the input itself after losing its upstream.
    cut: AtomicBool,
    last_seq: AtomicU64,
}

const NO_SEQ: u64 = u64::MAX;

impl RemoteLink {
    fn new(from: &str, input: &str, what: String, tx: Sender<Item>) -> RemoteLink {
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

    fn ended(&self) -> bool {
        self.eos.load(Ordering::SeqCst) || self.cut.load(Ordering::SeqCst)
    }

    /// Count the frames between the last seq seen and this one (sources number frames
    /// 0, 1, 2, …; every node keeps its input's seq). A seq that goes back is not a gap.
    fn saw(&self, seq: u64, stats: &NodeStats) {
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
fn watch_upstreams(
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

fn push_dropping_oldest(tx: &Sender<Item>, rx: &Receiver<Item>, mut item: Item, stats: &NodeStats) {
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

/// What a node thread needs to know about its node.
struct NodeInfo {
    kind: String,
    restart: RestartPolicy,
    max_restarts: u32,
    config: serde_json::Value,
    /// Port index and name of each wired input, in receiver order.
    inputs: Vec<(u32, String)>,
}

impl NodeInfo {
    fn of(node: &PlannedNode) -> NodeInfo {
        NodeInfo {
            kind: node.kind.name.clone(),
            restart: node.spec.restart,
            max_restarts: node.spec.max_restarts,
            config: node.spec.config.clone(),
            inputs: node
                .inputs
                .iter()
                .map(|i| (i.port_index as u32, i.port.name.clone()))
                .collect(),
        }
    }
}

struct NodeCtx {
    /// This node's liveliness token (distributed runs): dropped when the thread ends,
    /// which tells remote upstreams that this node has finished.
    _token: Option<zenoh::liveliness::LivelinessToken>,
    id: String,
    /// Time spent publishing during the current call: not the node's processing time.
    emit_time: std::cell::Cell<Duration>,
    node: NodeInfo,
    outputs: Vec<OutputPort>,
    stats: Arc<NodeStats>,
    control: Arc<Control>,
}

impl NodeCtx {
    fn emit(&self, port: u32, data: &[u8]) -> bool {
        let Some(out) = self.outputs.get(port as usize) else {
            return false;
        };
        let t0 = Instant::now();
        if out.schema == <schemas::Metrics as schemas::Message>::SCHEMA.name {
            self.collect_metrics(data);
        }
        let in_shm = out.shm.as_ref().and_then(|pool| {
            pool.message(envelope::data_len(&out.schema, data.len()), |buf| {
                envelope::write_data(buf, &out.schema, out.version, data)
            })
        });
        let ok = match in_shm {
            Some(message) => out.publisher.put(message).wait().is_ok(),
            None => out
                .publisher
                .put(envelope::data(&out.schema, out.version, data))
                .wait()
                .is_ok(),
        };
        if ok {
            self.stats.msgs_out.fetch_add(1, Ordering::Relaxed);
        }
        self.emit_time.set(self.emit_time.get() + t0.elapsed());
        ok
    }

    /// Keep a copy of a node's figures for the end-of-run comparison (they also go out on
    /// the link as usual). The SDK has already checked the schema, so a decode error
    /// means a foreign encoder: warn, and the comparison will lack this node's figures.
    fn collect_metrics(&self, data: &[u8]) {
        match schemas::decode::<schemas::Metrics>(data) {
            Ok(m) => self
                .control
                .metrics
                .lock()
                .unwrap()
                .push((self.id.clone(), m)),
            Err(e) => tracing::warn!("node `{}` sent Metrics that do not decode: {e}", self.id),
        }
    }

    /// Record one call's processing time, excluding what its outputs spent in Zenoh.
    fn record_since(&self, t0: Instant) {
        self.stats
            .record(t0.elapsed().saturating_sub(self.emit_time.take()));
    }

    fn end_of_stream(&self) {
        for out in &self.outputs {
            if let Err(e) = out.publisher.put(envelope::end_of_stream()).wait() {
                tracing::info!("node `{}`: cannot send end of stream: {e}", self.id);
            }
        }
    }

    /// A call failed: restart the node or fail it. Returns the instance to go on with.
    fn on_failure(&self, inst: Instance, what: &str, failure: Failure) -> Option<Instance> {
        self.stats.errors.fetch_add(1, Ordering::Relaxed);
        let msg = format!(
            "node `{}` ({}) failed {what}: {failure}",
            self.id, self.node.kind
        );
        let restarts = self.stats.restarts.load(Ordering::Relaxed);
        if self.node.restart == RestartPolicy::Restart && restarts < self.node.max_restarts as u64 {
            tracing::info!(
                "{msg}; restarting it (restart {} of at most {})",
                restarts + 1,
                self.node.max_restarts
            );
            let kind = inst.kind.clone();
            drop(inst);
            match Instance::create(&kind, &self.node.config) {
                Ok(new) => {
                    self.stats.restarts.fetch_add(1, Ordering::Relaxed);
                    return Some(new);
                }
                Err(e) => {
                    self.control.fail(format!(
                        "node `{}` ({}) could not be restarted: {e}",
                        self.id, self.node.kind
                    ));
                    return None;
                }
            }
        }
        let why = if self.node.restart == RestartPolicy::Restart {
            " (no restarts left)"
        } else {
            ""
        };
        tracing::error!("{msg}{why}; stopping the graph");
        self.control.fail(msg);
        None
    }

    fn run_source(self, inst: Instance, period: Option<Duration>) {
        let mut inst = Some(inst);
        let mut due = Instant::now();
        while !self.control.stop.load(Ordering::SeqCst) {
            let Some(node) = inst.as_mut() else { break };
            if let Some(p) = period {
                if !sleep_until(due, &self.control.stop) {
                    break;
                }
                // Never burst to catch up after a stall: keep at most one period of slack.
                due = (due + p).max(Instant::now() - p);
            }
            let t0 = Instant::now();
            let result = node.next(&mut |port, data| self.emit(port, data));
            self.record_since(t0);
            match result {
                Ok(true) => {}
                Ok(false) => break,
                Err(f) => {
                    let n = self.stats.calls();
                    inst = self.on_failure(
                        inst.take().unwrap(),
                        &format!("producing message #{n}"),
                        f,
                    );
                }
            }
        }
        self.finish(inst);
    }

    fn run_node(self, inst: Instance, rxs: Vec<Receiver<Item>>) {
        let mut inst = Some(inst);
        let mut select = Select::new();
        for rx in &rxs {
            select.recv(rx);
        }
        let mut open = rxs.len();
        let mut warned_undecodable = vec![false; rxs.len()];
        while open > 0 {
            let op = wait_ready(&mut select);
            let i = op.index();
            let item = op.recv(&rxs[i]);
            let bytes = match item {
                Ok(Item::Data(bytes)) => bytes,
                Ok(Item::EndOfStream) | Err(_) => {
                    select.remove(i);
                    open -= 1;
                    continue;
                }
            };
            let Some(node) = inst.as_mut() else {
                // Failed for good: keep draining so that upstream is never blocked.
                self.stats.discarded.fetch_add(1, Ordering::Relaxed);
                continue;
            };
            let raw = bytes.to_bytes();
            let Ok(Envelope::Data {
                schema,
                payload,
                sent_ns,
                ..
            }) = envelope::decode(&raw)
            else {
                continue;
            };
            self.stats
                .record_link(envelope::now_ns().saturating_sub(sent_ns));
            let (port, ref port_name) = self.node.inputs[i];
            let t0 = Instant::now();
            let result = node.on_input(port, schema, payload, &mut |p, d| self.emit(p, d));
            self.record_since(t0);
            if let Err(f) = &result
                && let Some(why) = undecodable(schema, payload)
            {
                // A foreign publisher's payload, not the node's fault: count it, go on.
                self.stats.rejected.fetch_add(1, Ordering::Relaxed);
                if !std::mem::replace(&mut warned_undecodable[i], true) {
                    tracing::warn!(
                        "node `{}` input `{port_name}`: rejected a message whose {schema} payload does not decode ({why}; the node said: {f}); further ones are only counted",
                        self.id
                    );
                }
                continue;
            }
            if let Err(f) = result {
                let n = self.stats.calls();
                let seq = schemas::header_of(schema, payload)
                    .map(|h| format!(", seq {}", h.seq))
                    .unwrap_or_default();
                let what = format!("on message #{n} (input `{port_name}`{seq})");
                inst = self.on_failure(inst.take().unwrap(), &what, f);
            }
        }
        self.finish(inst);
    }

    fn finish(&self, inst: Option<Instance>) {
        if let Some(mut node) = inst
            && let Err(f) = node.finish(&mut |p, d| self.emit(p, d))
        {
            let msg = format!(
                "node `{}` ({}) failed at end of stream: {f}",
                self.id, self.node.kind
            );
            tracing::error!("{msg}");
            self.control.fail(msg);
        }
        self.end_of_stream();
    }
}

/// Why a payload of a registered schema does not decode (None: it does, or the schema is
/// not ours to check). Only asked after a node failed on it, so it costs nothing otherwise.
fn undecodable(schema: &str, payload: &[u8]) -> Option<String> {
    schemas::find(schema)?;
    schemas::header_of(schema, payload)
        .err()
        .map(|e| e.to_string())
}

/// Wait for an input. Spins briefly before parking: at sensor rates messages come in
/// bursts along the graph, and waking a parked thread costs more than the hop itself.
fn wait_ready<'a>(select: &mut Select<'a>) -> crossbeam_channel::SelectedOperation<'a> {
    const SPIN: Duration = Duration::from_micros(50);
    let start = Instant::now();
    loop {
        if let Ok(op) = select.try_select() {
            return op;
        }
        if start.elapsed() > SPIN {
            return select.select();
        }
        for _ in 0..64 {
            std::hint::spin_loop();
        }
    }
}

/// Sleep until `due`, waking early when `stop` is set. False when stopped.
fn sleep_until(due: Instant, stop: &AtomicBool) -> bool {
    loop {
        if stop.load(Ordering::SeqCst) {
            return false;
        }
        let now = Instant::now();
        if now >= due {
            return true;
        }
        std::thread::sleep((due - now).min(Duration::from_millis(20)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port(schema: &str, version: u32) -> PortInfo {
        PortInfo {
            name: "in".into(),
            schema: schema.into(),
            version,
            required: true,
        }
    }

    fn session() -> zenoh::Session {
        crate::transport::open(&crate::graph::ZenohSpec::default()).unwrap()
    }

    fn drain(rx: &Receiver<Item>) -> (usize, usize) {
        let (mut data, mut eos) = (0, 0);
        while let Ok(item) = rx.try_recv() {
            match item {
                Item::Data(_) => data += 1,
                Item::EndOfStream => eos += 1,
            }
        }
        (data, eos)
    }

    #[test]
    fn foreign_messages_of_another_schema_are_rejected_and_counted() {
        let s = session();
        let stats = Arc::new(NodeStats::new("n", "k"));
        let (tx, rx) = crossbeam_channel::bounded(16);
        let wire = Wire {
            policy: QueuePolicy::Block,
            what: "test".into(),
            queue: (tx, rx.clone()),
            stats: stats.clone(),
            remote: None,
        };
        let _sub = subscribe(&s, "t1/a/b", port("PointCloud", 1), wire).unwrap();
        s.put("t1/a/b", envelope::data("PointCloud", 1, b"x"))
            .wait()
            .unwrap();
        s.put("t1/a/b", envelope::data("Tracks", 1, b"x"))
            .wait()
            .unwrap();
        s.put("t1/a/b", envelope::data("PointCloud", 2, b"x"))
            .wait()
            .unwrap();
        s.put("t1/a/b", b"not an envelope".to_vec()).wait().unwrap();
        s.put("t1/a/b", envelope::end_of_stream()).wait().unwrap();
        assert_eq!(drain(&rx), (1, 1));
        assert_eq!(stats.rejected.load(Ordering::Relaxed), 3);
    }

    #[test]
    fn drop_oldest_keeps_the_newest_and_counts_drops() {
        let s = session();
        let stats = Arc::new(NodeStats::new("n", "k"));
        let (tx, rx) = crossbeam_channel::bounded(2);
        let wire = Wire {
            policy: QueuePolicy::DropOldest,
            what: "test".into(),
            queue: (tx, rx.clone()),
            stats: stats.clone(),
            remote: None,
        };
        let _sub = subscribe(&s, "t2/a/b", port("any", 0), wire).unwrap();
        for i in 0..5u8 {
            s.put("t2/a/b", envelope::data("Custom", 1, &[i]))
                .wait()
                .unwrap();
        }
        assert_eq!(stats.drops.load(Ordering::Relaxed), 3);
        let kept: Vec<u8> = rx
            .try_iter()
            .map(|item| match item {
                Item::Data(z) => match envelope::decode(&z.to_bytes()).unwrap() {
                    Envelope::Data { payload, .. } => payload[0],
                    _ => unreachable!(),
                },
                Item::EndOfStream => 255,
            })
            .collect();
        assert_eq!(kept, vec![3, 4]);
    }

    #[test]
    fn speed_parses() {
        assert_eq!("max".parse::<Speed>().unwrap(), Speed::Max);
        assert_eq!("2x".parse::<Speed>().unwrap(), Speed::Factor(2.0));
        assert!("fast".parse::<Speed>().unwrap_err().contains("fast"));
        assert!("0".parse::<Speed>().is_err());
    }
}
