//! The rows with a second process: the runtime's hop to a node of another host, and raw
//! Zenoh to `runtime bench-peer`, over TCP and over shared memory.

use super::{Figures, free_port, hist, pace_hz, paced_count, plan_of};
use crate::exec::{self, Speed};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};
use zenoh::Wait;

/// The same hop with the sink in a second `runtime` process (host `b`, started from this
/// binary) and the source here (host `a`), over loopback TCP, or with
/// `zenoh.shared_memory` on. The link latency is the sink's (publisher's clock →
/// `on_input`, one machine so one clock), read off the child's statistics table. Fails
/// unless the child said that the link takes the path asked for.
pub(super) fn cross_process_hop(
    graph: &std::path::Path,
    messages: usize,
    size: usize,
    shared_memory: bool,
) -> Result<Figures, String> {
    let port = free_port()?;
    let link = HopLink {
        graph,
        size,
        port,
        shared_memory,
    };
    let (_, p50, p99, _) = hop_run(&link, paced_count(messages), Some(pace_hz(size)))?;
    let (received, _, _, _) = hop_run(&link, messages, None)?;
    if received != messages as u64 {
        return Err(format!(
            "the sink on host b received {received} of {messages} messages"
        ));
    }
    // Back-to-back rate: not measured across processes (the two clocks of `active` differ
    // in start); report the paced rate's inverse instead would mislead, so leave it out.
    let us = |x: f64| Duration::from_secs_f64(x / 1e6);
    Ok(Figures {
        p50: us(p50),
        p99: us(p99),
        rate: f64::NAN,
    })
}

/// One run of the hop graph split over two processes: host `b` (the sink) a child
/// process, host `a` (the source) this one. Returns the sink's messages in, link p50 and
/// p99 (µs) and the source's active time.
fn hop_run(
    link: &HopLink<'_>,
    msgs: usize,
    rate_hz: Option<f64>,
) -> Result<(u64, f64, f64, Duration), String> {
    let HopLink {
        graph,
        size,
        port,
        shared_memory,
    } = *link;
    let mut sets = vec![
        format!("nodes.source.config.messages={msgs}"),
        format!("nodes.source.config.size={size}"),
        format!("hosts.a.listen=[tcp/127.0.0.1:{port}]"),
        format!("hosts.b.connect=[tcp/127.0.0.1:{port}]"),
        "nodes.source.host=a".into(),
        "nodes.sink.host=b".into(),
        format!("zenoh.shared_memory={shared_memory}"),
    ];
    if let Some(hz) = rate_hz {
        sets.push(format!("nodes.source.rate_hz={hz}"));
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut child = std::process::Command::new(exe);
    child.arg("run").arg(graph).args([
        "--host",
        "b",
        "--speed",
        if rate_hz.is_some() { "1" } else { "max" },
    ]);
    for s in &sets {
        child.args(["--set", s]);
    }
    let child = child
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let plan = plan_of(graph, sets)?;
    let (plan, placement) = crate::placement::select(plan, Some("a"), Some(30.0))?;
    let speed = if rate_hz.is_some() {
        Speed::Factor(1.0)
    } else {
        Speed::Max
    };
    let outcome = exec::run_placed(&plan, speed, exec::Control::new(), Vec::new(), &placement)?;
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    let text = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() || !outcome.failures.is_empty() {
        return Err(format!(
            "cross-process hop failed: {:?}\n{text}{log}",
            outcome.failures,
        ));
    }
    let path = if shared_memory && size >= crate::transport::SHM_THRESHOLD {
        "link from `source` on host `a`: shared memory"
    } else {
        "link from `source` on host `a`: network"
    };
    if !log.contains(path) {
        return Err(format!(
            "cross-process hop: host b did not say `{path}`:\n{log}"
        ));
    }
    let num = sink_row(&text)?;
    let elapsed = outcome
        .reports
        .iter()
        .map(|r| r.active)
        .max()
        .unwrap_or_default();
    Ok((num[2] as u64, num[6], num[7], elapsed))
}

/// The `sink` row of host b's statistics table: node kind in out p50 p99 link-p50 …,
/// the numbers by column (the first two, id and kind, as NaN).
fn sink_row(text: &str) -> Result<Vec<f64>, String> {
    let row: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("sink "))
        .ok_or("no `sink` row from host b")?
        .split_whitespace()
        .collect();
    let nums: Vec<f64> = row.iter().map(|c| c.parse().unwrap_or(f64::NAN)).collect();
    if nums.len() < 8 || [2, 6, 7].iter().any(|&i| nums[i].is_nan()) {
        return Err(format!("bad `sink` row: {row:?}"));
    }
    Ok(nums)
}

/// What every run of [`hop_run`] shares.
#[derive(Clone, Copy)]
struct HopLink<'a> {
    graph: &'a std::path::Path,
    size: usize,
    port: u16,
    shared_memory: bool,
}

/// How the raw cross-process row sends.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum RawPath {
    /// Over loopback TCP.
    Tcp,
    /// Stamped, then copied into a shared-memory buffer and put (a copying sender).
    ShmCopy,
    /// Written into a shared-memory buffer, then stamped and put (a zero-copy sender: the
    /// runtime's nodes since ABI 3).
    ShmInPlace,
}

/// Raw Zenoh put → callback in a second process (`runtime bench-peer`, started from this
/// binary) over loopback TCP, or over shared memory (see [`RawPath`]). Paced like the
/// runtime's rows; the latency is the callback's clock minus the send time in the message
/// (one machine, one clock), as the runtime's link latency is. Fails unless every timed
/// message took the path asked for.
pub(super) fn raw_cross_process(
    messages: usize,
    size: usize,
    path: RawPath,
) -> Result<Figures, String> {
    let shared_memory = path != RawPath::Tcp;
    let port = free_port()?;
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let session = crate::transport::open(&crate::graph::ZenohSpec {
        listen: vec![endpoint.clone()],
        shared_memory,
        ..Default::default()
    })?;
    let count = paced_count(messages);
    let warmup = 20;
    let child = spawn_peer(&endpoint, count, warmup, shared_memory)?;
    let publisher = crate::transport::publisher(&session, "bench-raw/cross")?;
    wait_for_subscriber(&publisher)?;
    let pool = if shared_memory {
        Some(crate::transport::ShmPool::new()?)
    } else {
        None
    };
    let in_place = path == RawPath::ShmInPlace;
    publish_paced(&publisher, pool.as_ref(), size, warmup + count, in_place)?;
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    let (p50, p99) = peer_report(
        &out,
        count,
        shared_memory && size >= crate::transport::SHM_THRESHOLD,
    )?;
    drop(publisher);
    let _ = session.close().wait();
    Ok(Figures {
        p50: Duration::from_nanos(p50),
        p99: Duration::from_nanos(p99),
        rate: f64::NAN,
    })
}

/// `runtime bench-peer` as a child process, connected to `endpoint`.
fn spawn_peer(
    endpoint: &str,
    count: usize,
    warmup: usize,
    shared_memory: bool,
) -> Result<std::process::Child, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut child = std::process::Command::new(exe);
    child.args(["bench-peer", "--connect", endpoint]);
    child.args([
        "--count",
        &count.to_string(),
        "--warmup",
        &warmup.to_string(),
    ]);
    if shared_memory {
        child.arg("--shared-memory");
    }
    child
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())
}

/// Wait (up to 20 s) until the second process subscribed.
fn wait_for_subscriber(publisher: &zenoh::pubsub::Publisher<'_>) -> Result<(), String> {
    let started = Instant::now();
    while !publisher
        .matching_status()
        .wait()
        .map_err(|e| e.to_string())?
        .matching()
    {
        if started.elapsed() > Duration::from_secs(20) {
            return Err(
                "raw cross-process: the second process did not subscribe within 20 s".into(),
            );
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}

/// `n` messages of `size` bytes at the paced rate, each stamped with its send time:
/// before the payload is copied into the buffer, or after it (`in_place`).
fn publish_paced(
    publisher: &zenoh::pubsub::Publisher<'_>,
    pool: Option<&crate::transport::ShmPool>,
    size: usize,
    n: usize,
    in_place: bool,
) -> Result<(), String> {
    let template = vec![7u8; size.max(8)];
    let period = Duration::from_secs_f64(1.0 / pace_hz(size));
    let mut due = Instant::now();
    for _ in 0..n {
        due += period;
        while Instant::now() < due {
            std::thread::sleep(
                Duration::from_micros(50).min(due.saturating_duration_since(Instant::now())),
            );
        }
        // Like a node's output: a copying sender is stamped before the payload is copied
        // into the buffer (as the runtime's `emit`), a zero-copy one after it is written
        // (as the runtime's `commit`).
        let stamp = |buf: &mut [u8]| {
            let before = (!in_place).then(schemas::envelope::now_ns);
            buf.copy_from_slice(&template);
            let sent = before.unwrap_or_else(schemas::envelope::now_ns);
            buf[..8].copy_from_slice(&sent.to_le_bytes());
        };
        let message = match pool.and_then(|p| p.message(template.len(), stamp)) {
            Some(message) => message,
            None => {
                let sent = schemas::envelope::now_ns();
                let mut buf = template.clone();
                buf[..8].copy_from_slice(&sent.to_le_bytes());
                buf.into()
            }
        };
        publisher.put(message).wait().map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The peer's `timed p50_ns p99_ns in_shm`, checked: every timed message arrived, all of
/// them in shared memory when `want_shm`, none otherwise.
fn peer_report(
    out: &std::process::Output,
    count: usize,
    want_shm: bool,
) -> Result<(u64, u64), String> {
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "raw cross-process peer failed:\n{text}{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    // `timed p50_ns p99_ns in_shm`
    let nums: Vec<u64> = text
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let [timed, p50, p99, in_shm] = nums[..] else {
        return Err(format!("raw cross-process peer: bad report `{text}`"));
    };
    if timed != count as u64 {
        return Err(format!(
            "raw cross-process: {timed} of {count} messages arrived"
        ));
    }
    let want = if want_shm { timed } else { 0 };
    if in_shm != want {
        return Err(format!(
            "raw cross-process: {in_shm} of {timed} messages arrived in shared memory, expected {want}"
        ));
    }
    Ok((p50, p99))
}

/// `runtime bench-peer`: the second process of [`raw_cross_process`]. Prints
/// `timed p50_ns p99_ns in_shm` once `warmup + count` messages arrived (or after 120 s).
pub fn peer(
    connect: &str,
    count: usize,
    warmup: usize,
    shared_memory: bool,
) -> Result<ExitCode, String> {
    let session = crate::transport::open(&crate::graph::ZenohSpec {
        connect: vec![connect.to_string()],
        shared_memory,
        ..Default::default()
    })?;
    let state = Arc::new(std::sync::Mutex::new((hist(), 0usize, 0u64)));
    let (done_tx, done_rx) = crossbeam_channel::bounded(1);
    let st = state.clone();
    let _sub = session
        .declare_subscriber("bench-raw/cross")
        .callback(move |s| {
            let now = schemas::envelope::now_ns();
            let payload = s.payload();
            let shm = payload.as_shm().is_some();
            let bytes = payload.to_bytes();
            let sent = u64::from_le_bytes(bytes[..8].try_into().unwrap());
            let mut st = st.lock().unwrap();
            st.1 += 1;
            if st.1 > warmup {
                st.0.record(now.saturating_sub(sent).max(1)).ok();
                st.2 += shm as u64;
            }
            if st.1 == warmup + count {
                let _ = done_tx.try_send(());
            }
        })
        .wait()
        .map_err(|e| e.to_string())?;
    let _ = done_rx.recv_timeout(Duration::from_secs(120));
    let (h, _, in_shm) = &*state.lock().unwrap();
    println!(
        "{} {} {} {in_shm}",
        h.len(),
        h.value_at_quantile(0.5),
        h.value_at_quantile(0.99)
    );
    Ok(ExitCode::SUCCESS)
}
