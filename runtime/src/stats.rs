//! Per-node counters and processing-latency histograms, and the end-of-run table.

use hdrhistogram::Histogram;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Longest latency the histograms hold: one hour.
const MAX_NS: u64 = 3_600_000_000_000;

fn histogram() -> Histogram<u64> {
    // 1 ns .. 1 h at 3 significant digits.
    Histogram::new_with_bounds(1, MAX_NS, 3).expect("valid bounds")
}

pub struct NodeStats {
    pub id: String,
    pub kind: String,
    pub msgs_out: AtomicU64,
    /// Dropped by a full drop-oldest queue.
    pub drops: AtomicU64,
    /// Refused at the input: wrong schema or not a runtime message.
    pub rejected: AtomicU64,
    /// Thrown away after the node failed for good.
    pub discarded: AtomicU64,
    pub errors: AtomicU64,
    pub restarts: AtomicU64,
    /// Frames missing (seq gaps) per input fed from another host.
    pub missing: Mutex<std::collections::BTreeMap<String, u64>>,
    /// Time per `on_input` / `next` call, nanoseconds.
    latency: Mutex<Histogram<u64>>,
    /// Upstream emit → start of `on_input`: transport plus queueing, nanoseconds.
    link: Mutex<Histogram<u64>>,
    /// When the first and the latest input arrived.
    active: Mutex<Option<(Instant, Instant)>>,
}

/// A snapshot of one node's statistics.
#[derive(Clone, Debug)]
pub struct NodeReport {
    pub id: String,
    pub kind: String,
    /// Calls made (`on_input` for nodes, `next` for sources).
    pub calls: u64,
    pub msgs_out: u64,
    pub p50: Duration,
    pub p99: Duration,
    pub link_p50: Duration,
    pub link_p99: Duration,
    /// From the first to the last input (zero for sources).
    pub active: Duration,
    pub drops: u64,
    pub rejected: u64,
    pub discarded: u64,
    pub errors: u64,
    pub restarts: u64,
    /// Input → frames missing on it (inputs from other hosts with gaps only).
    pub missing: Vec<(String, u64)>,
}

impl NodeStats {
    pub fn new(id: &str, kind: &str) -> NodeStats {
        NodeStats {
            id: id.into(),
            kind: kind.into(),
            msgs_out: AtomicU64::new(0),
            drops: AtomicU64::new(0),
            rejected: AtomicU64::new(0),
            discarded: AtomicU64::new(0),
            errors: AtomicU64::new(0),
            restarts: AtomicU64::new(0),
            missing: Mutex::default(),
            // 1 ns .. 1 h at 3 significant digits.
            latency: Mutex::new(histogram()),
            link: Mutex::new(histogram()),
            active: Mutex::new(None),
        }
    }

    /// Add `n` frames missing on `input`; true if they are its first.
    pub fn add_missing(&self, input: &str, n: u64) -> bool {
        let mut m = self.missing.lock().unwrap();
        let count = m.entry(input.to_string()).or_insert(0);
        *count += n;
        *count == n
    }

    pub fn record_link(&self, ns: u64) {
        self.link.lock().unwrap().record(ns.clamp(1, MAX_NS)).ok();
        let now = Instant::now();
        let mut active = self.active.lock().unwrap();
        *active = Some(active.map_or((now, now), |(first, _)| (first, now)));
    }

    pub fn record(&self, d: Duration) {
        let ns = (d.as_nanos() as u64).clamp(1, MAX_NS);
        self.latency.lock().unwrap().record(ns).ok();
    }

    pub fn calls(&self) -> u64 {
        self.latency.lock().unwrap().len()
    }

    pub fn report(&self) -> NodeReport {
        let h = self.latency.lock().unwrap();
        let link = self.link.lock().unwrap();
        let q = |h: &Histogram<u64>, x: f64| {
            if h.is_empty() {
                Duration::ZERO
            } else {
                Duration::from_nanos(h.value_at_quantile(x))
            }
        };
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        NodeReport {
            id: self.id.clone(),
            kind: self.kind.clone(),
            calls: h.len(),
            msgs_out: get(&self.msgs_out),
            p50: q(&h, 0.5),
            p99: q(&h, 0.99),
            link_p50: q(&link, 0.5),
            link_p99: q(&link, 0.99),
            active: self
                .active
                .lock()
                .unwrap()
                .map_or(Duration::ZERO, |(a, b)| b - a),
            drops: get(&self.drops),
            rejected: get(&self.rejected),
            discarded: get(&self.discarded),
            errors: get(&self.errors),
            restarts: get(&self.restarts),
            missing: self
                .missing
                .lock()
                .unwrap()
                .iter()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
        }
    }
}

fn micros(d: Duration) -> String {
    format!("{:.1}", d.as_secs_f64() * 1e6)
}

/// The table `runtime run` prints at the end. `in` counts `on_input` calls (`-` for
/// sources); `p50/p99 µs` is the time a call spends in the node, publishing excluded
/// (`next` for sources); `link p50/p99` (µs) runs from the upstream node's emit to the
/// start of `on_input`: Zenoh plus time waiting in the input queue.
pub fn table(reports: &[NodeReport], sources: &[bool]) -> String {
    let header = [
        "node", "kind", "in", "out", "p50 µs", "p99 µs", "link p50", "link p99", "drops",
        "rejected", "errors", "restarts",
    ];
    let rows: Vec<Vec<String>> = reports
        .iter()
        .zip(sources)
        .map(|(r, &s)| row(r, s).to_vec())
        .collect();
    let mut out: Vec<String> = crate::compare::aligned(&header.map(String::from), &rows, 2)
        .lines()
        .map(String::from)
        .collect();
    out.extend(notes(reports));
    out.join("\n")
}

/// One node's row; a source has no inputs, so no input counts or link latencies.
fn row(r: &NodeReport, source: bool) -> [String; 12] {
    let unless_source = |text: String| if source { "-".into() } else { text };
    [
        r.id.clone(),
        r.kind.clone(),
        unless_source(r.calls.to_string()),
        r.msgs_out.to_string(),
        micros(r.p50),
        micros(r.p99),
        unless_source(micros(r.link_p50)),
        unless_source(micros(r.link_p99)),
        r.drops.to_string(),
        r.rejected.to_string(),
        r.errors.to_string(),
        r.restarts.to_string(),
    ]
}

/// The lines under the table: messages discarded after a failure, frames lost on the way.
fn notes(reports: &[NodeReport]) -> Vec<String> {
    let mut out = Vec::new();
    for r in reports.iter().filter(|r| r.discarded > 0) {
        out.push(format!(
            "{}: {} messages discarded after the node failed",
            r.id, r.discarded
        ));
    }
    for r in reports.iter().filter(|r| !r.missing.is_empty()) {
        let per_input: Vec<String> = r
            .missing
            .iter()
            .map(|(input, n)| format!("{n} on `{input}`"))
            .collect();
        out.push(format!(
            "{}: frames missing from other hosts (seq gaps, lost while a host or the network was down): {}",
            r.id,
            per_input.join(", ")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_and_table() {
        let s = NodeStats::new("cluster", "dbscan");
        for us in 1..=100 {
            s.record(Duration::from_micros(us));
        }
        s.drops.fetch_add(3, Ordering::Relaxed);
        let r = s.report();
        assert_eq!(r.calls, 100);
        assert!(
            (49..=51).contains(&(r.p50.as_micros() as u64)),
            "{:?}",
            r.p50
        );
        assert!(
            (98..=100).contains(&(r.p99.as_micros() as u64)),
            "{:?}",
            r.p99
        );
        let t = table(&[r], &[false]);
        assert!(
            t.lines().nth(1).unwrap().starts_with("cluster  dbscan"),
            "{t}"
        );
        assert!(t.contains("drops"));
    }
}
