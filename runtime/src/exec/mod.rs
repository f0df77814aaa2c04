//! Running a plan: one Zenoh session, one thread per node, a bounded queue per input,
//! end-of-stream through the graph, statistics at the end.

mod links;
mod node;

use links::{RemoteLink, Wire, say_link_paths, subscribe, watch_upstreams};
use node::{NodeCtx, NodeInfo};

use crate::check::{Plan, PlannedNode};
use crate::placement::{Placement, Presence};
use crate::plugin::Instance;
use crate::stats::{NodeReport, NodeStats};
use crossbeam_channel::Receiver;
use std::sync::atomic::{AtomicBool, Ordering};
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
    let feeds_a_peer = placement.peers.iter().any(|p| !p.upstream);
    let shm = (zenoh_spec.shared_memory && feeds_a_peer)
        .then(crate::transport::ShmPool::new)
        .transpose()?
        .map(Arc::new);

    let instances = create_instances(plan)?;
    let wired = Wiring {
        session: &session,
        placement,
        shm: &shm,
        control: &control,
        speed,
    };
    let mut graph = wired.wire(plan, instances)?;
    for tap in taps {
        graph.subscribers.push(attach_tap(&session, tap)?);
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
        announce(&session, presence, placement, &mut graph.ready, &control)?;
        say_link_paths(&session, presence, placement, zenoh_spec.shared_memory);
    }
    let handles = start_threads(std::mem::take(&mut graph.ready))?;
    join_nodes(
        handles,
        presence.as_ref(),
        placement,
        &graph.remote_links,
        &control,
    );
    if let Some(presence) = &presence {
        // Also after Ctrl-C: it drains the graph, remote consumers included (a second
        // Ctrl-C aborts).
        let outputs: Vec<String> = plan
            .nodes
            .iter()
            .flat_map(|n| n.output_keys.iter().cloned())
            .collect();
        presence.linger(placement, &session, &outputs);
    }
    if let Some(bridge) = bridge {
        bridge.finish();
    }
    drop(graph.subscribers);
    close(session, shm, zenoh_spec.shared_memory);
    Ok(Outcome::of(&graph.stats, &control, started.elapsed()))
}

impl Outcome {
    /// What a finished run reports: each node's statistics, the control's failures and
    /// metrics, whether it was interrupted.
    fn of(stats: &[Arc<NodeStats>], control: &Control, elapsed: Duration) -> Outcome {
        Outcome {
            reports: stats.iter().map(|s| s.report()).collect(),
            failures: control.failures.lock().unwrap().clone(),
            interrupted: control.interrupted.load(Ordering::SeqCst),
            elapsed,
            metrics: std::mem::take(&mut *control.metrics.lock().unwrap()),
        }
    }
}

/// Waits for every node thread; meanwhile, with peers, watches the upstream hosts (a
/// lost one ends its links).
fn join_nodes(
    handles: Vec<std::thread::JoinHandle<()>>,
    presence: Option<&Presence>,
    placement: &Placement,
    links: &[Arc<RemoteLink>],
    control: &Control,
) {
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        if let Some(presence) = presence {
            scope.spawn(|| watch_upstreams(presence, placement, links, control, &done));
        }
        for h in handles {
            if h.join().is_err() {
                control.fail("a node thread of the runtime panicked (a runtime bug)".into());
            }
        }
        done.store(true, Ordering::SeqCst);
    });
}

/// Close the session; with shared memory, remove the segments no live process maps.
fn close(
    session: zenoh::Session,
    shm: Option<Arc<crate::transport::ShmPool>>,
    shared_memory: bool,
) {
    let _ = session.close().wait();
    if shared_memory {
        drop(shm);
        // Segments of a linked process that was killed go now if no live process maps
        // them; ours, and the rest, once this process has exited
        // (`transport::clean_shm_after_exit`).
        zenoh::shm::cleanup_orphaned_shm_segments();
    }
}

/// Create every instance before anything flows: a rejected config stops the run here.
fn create_instances(plan: &Plan) -> Result<Vec<Instance>, String> {
    plan.nodes
        .iter()
        .map(|node| {
            let _span = crate::logging::node_span(&node.id).entered();
            Instance::create(&node.kind, &node.spec.config)
                .map_err(|e| format!("node `{}` ({}): cannot start: {e}", node.id, node.kind.name))
        })
        .collect()
}

/// A node ready to start: is it a source, its context, instance, input queues, pacing.
type Ready = (
    bool,
    NodeCtx,
    Instance,
    Vec<Receiver<Item>>,
    Option<Duration>,
);

/// The wired graph of this process, before any thread starts.
struct Wired {
    subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    stats: Vec<Arc<NodeStats>>,
    ready: Vec<Ready>,
    remote_links: Vec<Arc<RemoteLink>>,
}

/// What wiring a node needs of the run.
struct Wiring<'a> {
    session: &'a zenoh::Session,
    placement: &'a Placement,
    shm: &'a Option<Arc<crate::transport::ShmPool>>,
    control: &'a Arc<Control>,
    speed: Speed,
}

impl Wiring<'_> {
    /// Wire every node before any thread starts: subscribers exist before the first put.
    fn wire(&self, plan: &Plan, instances: Vec<Instance>) -> Result<Wired, String> {
        let mut graph = Wired {
            subscribers: Vec::new(),
            stats: Vec::new(),
            ready: Vec::new(),
            remote_links: Vec::new(),
        };
        for (node, inst) in plan.nodes.iter().zip(instances) {
            let st = Arc::new(NodeStats::new(&node.id, &node.kind.name));
            let rxs = self.inputs(node, &st, &mut graph)?;
            let ctx = NodeCtx {
                _token: None,
                id: node.id.clone(),
                emit_time: Default::default(),
                node: NodeInfo::of(node),
                outputs: self.outputs(node)?,
                stats: st.clone(),
                control: self.control.clone(),
                reserved: Default::default(),
                zero_copy_sent: Default::default(),
                crowded: false,
            };
            let period = match (self.speed, node.spec.rate_hz) {
                (Speed::Factor(f), Some(hz)) => Some(Duration::from_secs_f64(1.0 / (hz * f))),
                _ => None,
            };
            graph.stats.push(st);
            graph
                .ready
                .push((node.kind.is_source(), ctx, inst, rxs, period));
        }
        Ok(graph)
    }

    /// A bounded queue and a subscriber per wired input; links from other hosts watched.
    fn inputs(
        &self,
        node: &PlannedNode,
        st: &Arc<NodeStats>,
        graph: &mut Wired,
    ) -> Result<Vec<Receiver<Item>>, String> {
        let mut rxs = Vec::new();
        for input in &node.inputs {
            let (tx, rx) = crossbeam_channel::bounded(input.queue.capacity);
            let what = format!(
                "node `{}` input `{}` (from `{}`)",
                node.id, input.port.name, input.key
            );
            let remote =
                (!input.ros2 && !self.placement.local.contains(&input.from_node)).then(|| {
                    let link = Arc::new(RemoteLink::new(
                        &input.from_node,
                        &input.port.name,
                        what.clone(),
                        tx.clone(),
                    ));
                    graph.remote_links.push(link.clone());
                    link
                });
            let wire = Wire {
                policy: input.queue.policy,
                what,
                queue: (tx, rx.clone()),
                stats: st.clone(),
                remote,
            };
            graph.subscribers.push(subscribe(
                self.session,
                &input.key,
                input.port.clone(),
                wire,
            )?);
            rxs.push(rx);
        }
        Ok(rxs)
    }

    /// A publisher per output port.
    fn outputs(&self, node: &PlannedNode) -> Result<Vec<OutputPort>, String> {
        node.kind
            .outputs
            .iter()
            .zip(&node.output_keys)
            .map(|(port, key)| {
                let publisher = crate::transport::publisher(self.session, key)
                    .map_err(|e| format!("node `{}`: {e}", node.id))?;
                Ok(OutputPort {
                    schema: port.schema.clone(),
                    version: port.version,
                    publisher,
                    shm: self.shm.clone(),
                })
            })
            .collect()
    }
}

fn attach_tap(session: &zenoh::Session, tap: Tap) -> Result<zenoh::pubsub::Subscriber<()>, String> {
    let Tap { key, on_message } = tap;
    session
        .declare_subscriber(key.clone())
        .callback(move |sample: zenoh::sample::Sample| on_message(&sample.payload().to_bytes()))
        .wait()
        .map_err(|e| format!("cannot tap `{key}`: {e}"))
}

/// Declare our nodes' liveliness tokens, then wait for the linked nodes of other hosts.
fn announce(
    session: &zenoh::Session,
    presence: &Presence,
    placement: &Placement,
    ready: &mut [Ready],
    control: &Control,
) -> Result<(), String> {
    for (_, ctx, ..) in ready.iter_mut() {
        let key = placement.token_key(&ctx.id);
        let token = session.liveliness().declare_token(key.clone()).wait();
        ctx._token =
            Some(token.map_err(|e| format!("cannot declare the liveliness token `{key}`: {e}"))?);
    }
    presence.wait_for_peers(placement, &control.stop)?;
    presence.query_duplicates(session, placement)
}

/// One thread per node, downstream threads first, sources last.
fn start_threads(mut ready: Vec<Ready>) -> Result<Vec<std::thread::JoinHandle<()>>, String> {
    ready.sort_by_key(|(is_source, ..)| *is_source);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let crowded = ready.len() > cores;
    let mut handles = Vec::new();
    for (is_source, mut ctx, inst, rxs, period) in ready {
        ctx.crowded = crowded;
        let thread = std::thread::Builder::new().name(format!("node-{}", ctx.id));
        let span = crate::logging::node_span(&ctx.id);
        let handle = if is_source {
            thread.spawn(move || span.in_scope(|| ctx.run_source(inst, period)))
        } else {
            thread.spawn(move || span.in_scope(|| ctx.run_node(inst, rxs)))
        };
        handles.push(handle.map_err(|e| format!("cannot start a thread: {e}"))?);
    }
    Ok(handles)
}

#[cfg(test)]
mod tests;
