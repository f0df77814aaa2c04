//! The rows within one process: raw Zenoh put → callback (same thread, and through a
//! channel to a thread) and the runtime's hop between two plugin nodes.

use super::{Figures, hist, pace_hz, paced_count, plan_of};
use crate::exec::{self, Speed};
use hdrhistogram::Histogram;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// Raw Zenoh: one session, a publisher and a callback subscriber on the same key. The
/// callback runs on the publisher's thread, so put → callback is measured directly.
pub(super) fn raw_zenoh(messages: usize, size: usize) -> Result<Figures, String> {
    let session = crate::transport::open(&Default::default())?;
    let base = Instant::now();
    let seen = Arc::new(AtomicU64::new(0));
    let seen_cb = seen.clone();
    let calls = Arc::new(AtomicU64::new(0));
    let calls_cb = calls.clone();
    let _sub = session
        .declare_subscriber("bench-raw/hop")
        .callback(move |s| {
            // Touch the payload as our subscriber does (contiguous view).
            std::hint::black_box(s.payload().to_bytes().len());
            seen_cb.store(base.elapsed().as_nanos() as u64, Ordering::Release);
            calls_cb.fetch_add(1, Ordering::Relaxed);
        })
        .wait()
        .map_err(|e| e.to_string())?;
    let publisher = crate::transport::publisher(&session, "bench-raw/hop")?;
    let template = vec![7u8; size];
    let mut h = hist();
    for _ in 0..messages / 10 {
        publisher
            .put(template.clone())
            .wait()
            .map_err(|e| e.to_string())?;
    }
    let start = Instant::now();
    for _ in 0..messages {
        // The copy into a fresh buffer is part of the cost, as it is for a node's output.
        let t0 = base.elapsed().as_nanos() as u64;
        publisher
            .put(template.clone())
            .wait()
            .map_err(|e| e.to_string())?;
        h.record(seen.load(Ordering::Acquire).saturating_sub(t0).max(1))
            .ok();
    }
    let rate = messages as f64 / start.elapsed().as_secs_f64();
    let expected = (messages + messages / 10) as u64;
    if calls.load(Ordering::Relaxed) != expected {
        return Err(format!(
            "raw zenoh: {} callbacks for {expected} puts",
            calls.load(Ordering::Relaxed)
        ));
    }
    let q = |x| Duration::from_nanos(h.value_at_quantile(x));
    Ok(Figures {
        p50: q(0.5),
        p99: q(0.99),
        rate,
    })
}

/// Raw Zenoh between two threads: Zenoh's own default subscriber (a FIFO channel) drained
/// by a receiving thread, the raw equivalent of a node → node hop. Paced at 1 kHz for
/// latency, back to back for throughput, as the runtime hop is.
pub(super) fn raw_zenoh_threads(messages: usize, size: usize) -> Result<Figures, String> {
    let session = crate::transport::open(&Default::default())?;
    let base = Instant::now();
    let measure =
        |count: usize, pace: Option<Duration>| -> Result<(Histogram<u64>, Duration), String> {
            let sub = session
                .declare_subscriber("bench-raw/threads")
                .wait()
                .map_err(|e| e.to_string())?;
            let publisher = crate::transport::publisher(&session, "bench-raw/threads")?;
            let receiver = std::thread::spawn(move || {
                let mut h = hist();
                let mut first = None;
                for _ in 0..count {
                    let Ok(sample) = sub.recv() else { break };
                    let now = base.elapsed().as_nanos() as u64;
                    let bytes = sample.payload().to_bytes();
                    let sent = u64::from_le_bytes(bytes[..8].try_into().unwrap());
                    h.record(now.saturating_sub(sent).max(1)).ok();
                    first.get_or_insert_with(Instant::now);
                }
                (h, first.map_or(Duration::ZERO, |f| f.elapsed()))
            });
            let mut template = vec![7u8; size.max(8)];
            let mut due = Instant::now();
            for _ in 0..count {
                if let Some(p) = pace {
                    due += p;
                    while Instant::now() < due {
                        std::thread::sleep(Duration::from_micros(50).min(due - Instant::now()));
                    }
                }
                template[..8].copy_from_slice(&(base.elapsed().as_nanos() as u64).to_le_bytes());
                publisher
                    .put(template.clone())
                    .wait()
                    .map_err(|e| e.to_string())?;
            }
            receiver
                .join()
                .map_err(|_| "receiver thread panicked".to_string())
        };
    let (paced, _) = measure(
        paced_count(messages),
        Some(Duration::from_secs_f64(1.0 / pace_hz(size))),
    )?;
    let (_, active) = measure(messages, None)?;
    let q = |x| Duration::from_nanos(paced.value_at_quantile(x));
    Ok(Figures {
        p50: q(0.5),
        p99: q(0.99),
        rate: (messages as f64 - 1.0) / active.as_secs_f64().max(1e-9),
    })
}

/// The runtime's own path through `graphs/bench-hop.yaml`: paced for latency (an idle
/// receiver, as at sensor rates), then back to back for throughput.
pub(super) fn runtime_hop(
    graph: &std::path::Path,
    messages: usize,
    size: usize,
) -> Result<Figures, String> {
    let run = |msgs: usize,
               rate_hz: Option<f64>,
               speed: Speed|
     -> Result<crate::stats::NodeReport, String> {
        let mut sets = vec![
            format!("nodes.source.config.messages={msgs}"),
            format!("nodes.source.config.size={size}"),
        ];
        if let Some(hz) = rate_hz {
            sets.push(format!("nodes.source.rate_hz={hz}"));
        }
        let plan = plan_of(graph, sets)?;
        let outcome = exec::run(&plan, speed, exec::Control::new())?;
        if let Some(f) = outcome.failures.first() {
            return Err(f.clone());
        }
        outcome
            .reports
            .into_iter()
            .find(|r| r.id == "sink")
            .ok_or("graphs/bench-hop.yaml needs a node `sink`".into())
    };
    let paced = run(
        paced_count(messages),
        Some(pace_hz(size)),
        Speed::Factor(1.0),
    )?;
    let flat_out = run(messages, None, Speed::Max)?;
    if flat_out.calls != messages as u64 {
        return Err(format!(
            "the sink received {} of {messages} messages",
            flat_out.calls
        ));
    }
    let rate = (messages as f64 - 1.0) / flat_out.active.as_secs_f64().max(1e-9);
    Ok(Figures {
        p50: paced.link_p50,
        p99: paced.link_p99,
        rate,
    })
}
