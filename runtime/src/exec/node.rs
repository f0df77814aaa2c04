//! A node's thread: calls into its plugin instance, publishes what it emits, applies its
//! restart policy, and ends its outputs when it is done.

//! Running a plan: one Zenoh session, one thread per node, a bounded queue per input,
//! end-of-stream through the graph, statistics at the end.

use super::{Control, Item, OutputPort};
use crate::check::PlannedNode;
use crate::envelope::{self, Envelope};
use crate::graph::RestartPolicy;
use crate::plugin::{Emit, Failure, Instance};
use crate::stats::NodeStats;
use crossbeam_channel::{Receiver, Select};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// What a node thread needs to know about its node.
pub(super) struct NodeInfo {
    pub(super) kind: String,
    pub(super) restart: RestartPolicy,
    pub(super) max_restarts: u32,
    pub(super) config: serde_json::Value,
    /// Port index and name of each wired input, in receiver order.
    pub(super) inputs: Vec<(u32, String)>,
}

impl NodeInfo {
    pub(super) fn of(node: &PlannedNode) -> NodeInfo {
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

pub(super) struct NodeCtx {
    /// This node's liveliness token (distributed runs): dropped when the thread ends,
    /// which tells remote upstreams that this node has finished.
    pub(super) _token: Option<zenoh::liveliness::LivelinessToken>,
    pub(super) id: String,
    /// Time spent publishing during the current call: not the node's processing time.
    pub(super) emit_time: std::cell::Cell<Duration>,
    pub(super) node: NodeInfo,
    pub(super) outputs: Vec<OutputPort>,
    pub(super) stats: Arc<NodeStats>,
    pub(super) control: Arc<Control>,
    /// The node's zero-copy buffer between `reserve` and `commit` (ABI 3).
    pub(super) reserved: std::cell::RefCell<Option<Reserved>>,
    /// Messages the node wrote in place into shared memory (said at the end).
    pub(super) zero_copy_sent: std::cell::Cell<u64>,
    /// More node threads in this process than cores (see `wait_ready`).
    pub(super) crowded: bool,
}

/// A shared-memory buffer a node is encoding a message into: its envelope written, the
/// payload to come, the send time stamped at `commit`.
pub(super) struct Reserved {
    port: u32,
    buf: zenoh::shm::ZShmMut,
}

/// A node's outputs as its entry points see them: `emit` (a copy) everywhere, and
/// zero-copy `reserve` / `commit` when one of its outputs goes through shared memory.
pub(super) struct Outputs<'a>(pub(super) &'a NodeCtx);

impl Emit for Outputs<'_> {
    fn emit(&mut self, port: u32, data: &[u8]) -> bool {
        self.0.emit(port, data)
    }
    fn zero_copy(&self) -> bool {
        self.0.outputs.iter().any(|o| o.shm.is_some())
    }
    fn reserve(&mut self, port: u32, len: usize) -> Option<*mut u8> {
        self.0.reserve(port, len)
    }
    fn commit(&mut self, port: u32) -> bool {
        self.0.commit(port)
    }
}

impl NodeCtx {
    /// A buffer in this process's shared-memory pool for a `len`-byte payload on `port`,
    /// its envelope already written; None when the port has no shared memory, the message
    /// is small or the pool is full (the node then emits as usual).
    fn reserve(&self, port: u32, len: usize) -> Option<*mut u8> {
        let out = self.outputs.get(port as usize)?;
        let pool = out.shm.as_ref()?;
        let mut buf = pool.buffer(envelope::data_len(&out.schema, len))?;
        let payload = envelope::data_head(&mut buf[..], &out.schema, out.version, len);
        let ptr = payload.as_mut_ptr();
        // The buffer's memory does not move with the handle; a previous, uncommitted
        // reservation is dropped (freed back to the pool).
        *self.reserved.borrow_mut() = Some(Reserved { port, buf });
        Some(ptr)
    }

    /// Send the reserved buffer: stamped now, then put like any message.
    fn commit(&self, port: u32) -> bool {
        let Some(Reserved {
            port: reserved,
            mut buf,
        }) = self.reserved.borrow_mut().take()
        else {
            return false;
        };
        if reserved != port {
            return false;
        }
        let out = &self.outputs[port as usize];
        let t0 = Instant::now();
        self.collect_metrics(out, &buf[envelope::data_len(&out.schema, 0)..]);
        envelope::stamp_sent(&mut buf[..]);
        let ok = self.publish(out, buf.into(), t0);
        if ok {
            self.zero_copy_sent.set(self.zero_copy_sent.get() + 1);
        }
        ok
    }

    pub(super) fn emit(&self, port: u32, data: &[u8]) -> bool {
        let Some(out) = self.outputs.get(port as usize) else {
            return false;
        };
        let t0 = Instant::now();
        self.collect_metrics(out, data);
        let message = out
            .shm
            .as_ref()
            .and_then(|pool| {
                pool.message(envelope::data_len(&out.schema, data.len()), |buf| {
                    envelope::write_data(buf, &out.schema, out.version, data)
                })
            })
            .unwrap_or_else(|| envelope::data(&out.schema, out.version, data).into());
        self.publish(out, message, t0)
    }

    /// Put one message on `out`, counted; the time since `t0` was spent publishing, not
    /// in the node.
    fn publish(&self, out: &OutputPort, message: zenoh::bytes::ZBytes, t0: Instant) -> bool {
        let ok = out.publisher.put(message).wait().is_ok();
        if ok {
            self.stats.msgs_out.fetch_add(1, Ordering::Relaxed);
        }
        self.emit_time.set(self.emit_time.get() + t0.elapsed());
        ok
    }

    /// Keep a copy of a node's figures for the end-of-run comparison (they also go out on
    /// the link as usual). The SDK has already checked the schema, so a decode error
    /// means a foreign encoder: warn, and the comparison will lack this node's figures.
    pub(super) fn collect_metrics(&self, out: &OutputPort, data: &[u8]) {
        if out.schema != <schemas::Metrics as schemas::Message>::SCHEMA.name {
            return;
        }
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
    pub(super) fn record_since(&self, t0: Instant) {
        self.stats
            .record(t0.elapsed().saturating_sub(self.emit_time.take()));
    }

    pub(super) fn end_of_stream(&self) {
        let n = self.zero_copy_sent.get();
        if n > 0 {
            tracing::info!(
                "node `{}`: {n} messages written in place in shared memory (zero-copy)",
                self.id
            );
        }
        for out in &self.outputs {
            if let Err(e) = out.publisher.put(envelope::end_of_stream()).wait() {
                tracing::info!("node `{}`: cannot send end of stream: {e}", self.id);
            }
        }
    }

    /// A call failed: restart the node or fail it. Returns the instance to go on with.
    pub(super) fn on_failure(
        &self,
        inst: Instance,
        what: &str,
        failure: Failure,
    ) -> Option<Instance> {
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

    pub(super) fn run_source(self, inst: Instance, period: Option<Duration>) {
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
            let result = node.next(&mut Outputs(&self));
            self.reserved.take();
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

    pub(super) fn run_node(self, inst: Instance, rxs: Vec<Receiver<Item>>) {
        let mut inst = Some(inst);
        let mut select = Select::new();
        for rx in &rxs {
            select.recv(rx);
        }
        let mut open = rxs.len();
        let mut warned_undecodable = vec![false; rxs.len()];
        while open > 0 {
            let op = wait_ready(&mut select, self.crowded);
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
            let result = node.on_input(port, schema, payload, &mut Outputs(&self));
            self.reserved.take();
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

    pub(super) fn finish(&self, inst: Option<Instance>) {
        if let Some(mut node) = inst
            && let Err(f) = node.finish(&mut Outputs(self))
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
pub(super) fn undecodable(schema: &str, payload: &[u8]) -> Option<String> {
    schemas::find(schema)?;
    schemas::header_of(schema, payload)
        .err()
        .map(|e| e.to_string())
}

/// Wait for an input. Polls briefly before parking: at sensor rates messages come in
/// bursts along the graph, and waking a parked thread costs more than the hop itself.
/// Between polls the thread spins when every node thread of this process can have a core
/// of its own, and yields its core when there are more (`crowded`): there a spinning
/// waiter holds the core its producer needs. Measured on 2 cores: the indoor graph (11
/// node threads, 72,000 frames at `--speed max`) took 11.5–12.2 s of user CPU spinning and
/// 8.5–9.8 s yielding; `runtime bench`'s two-thread hop moves 2.4 MB messages at 3,854 msg/s
/// spinning and 2,702 yielding (README Performance).
pub(super) fn wait_ready<'a>(
    select: &mut Select<'a>,
    crowded: bool,
) -> crossbeam_channel::SelectedOperation<'a> {
    const POLL: Duration = Duration::from_micros(50);
    let start = Instant::now();
    loop {
        if let Ok(op) = select.try_select() {
            return op;
        }
        if start.elapsed() > POLL {
            return select.select();
        }
        if crowded {
            std::thread::yield_now();
        } else {
            for _ in 0..64 {
                std::hint::spin_loop();
            }
        }
    }
}

/// Sleep until `due`, waking early when `stop` is set. False when stopped.
pub(super) fn sleep_until(due: Instant, stop: &AtomicBool) -> bool {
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
