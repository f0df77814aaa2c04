//! `runtime bench`: the cost of one hop (plugin node → Zenoh → plugin node, in one process
//! and to a second process over TCP and over shared memory) next to raw Zenoh put →
//! callback in the same places, measured in the same run on the same machine.

use crate::exec::{self, Speed};
use hdrhistogram::Histogram;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};
use zenoh::Wait;

struct Figures {
    p50: Duration,
    p99: Duration,
    /// Messages per second when sending back to back.
    rate: f64,
}

const ROUNDS: usize = 5;

/// Each figure's median over the rounds (taken separately per figure).
fn median(mut rounds: Vec<Figures>) -> Figures {
    let mid = rounds.len() / 2;
    let mut pick = |key: fn(&Figures) -> f64| {
        rounds.sort_by(|a, b| key(a).total_cmp(&key(b)));
        key(&rounds[mid])
    };
    let p50 = pick(|f| f.p50.as_secs_f64());
    let p99 = pick(|f| f.p99.as_secs_f64());
    let rate = pick(|f| f.rate);
    Figures {
        p50: Duration::from_secs_f64(p50),
        p99: Duration::from_secs_f64(p99),
        rate,
    }
}

/// Latency rows are paced, as at sensor rates: 1 kHz, or 100 Hz for messages over 200 kB
/// (2.4 MB at 1 kHz would be 2.4 GB/s, more than a TCP hop carries: a backlog, not latency).
fn pace_hz(size: usize) -> f64 {
    if size > 200_000 { 100.0 } else { 1000.0 }
}

/// Messages in a paced measurement.
fn paced_count(messages: usize) -> usize {
    (messages / 4).clamp(100, 1000)
}

fn hist() -> Histogram<u64> {
    Histogram::new_with_bounds(1, 60_000_000_000, 3).expect("valid bounds")
}

/// Raw Zenoh: one session, a publisher and a callback subscriber on the same key. The
/// callback runs on the publisher's thread, so put → callback is measured directly.
fn raw_zenoh(messages: usize, size: usize) -> Result<Figures, String> {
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
fn raw_zenoh_threads(messages: usize, size: usize) -> Result<Figures, String> {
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
fn runtime_hop(graph: &std::path::Path, messages: usize, size: usize) -> Result<Figures, String> {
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
        let plan = crate::pipeline::plan(&crate::cli::GraphArgs {
            graph: graph.to_path_buf(),
            sets,
            instance: None,
            no_build: false,
        })?;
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

/// The same hop with the sink in a second `runtime` process (host `b`, started from this
/// binary) and the source here (host `a`), over loopback TCP, or with
/// `zenoh.shared_memory` on. The link latency is the sink's (publisher's clock →
/// `on_input`, one machine so one clock), read off the child's statistics table. Fails
/// unless the child said that the link takes the path asked for.
fn cross_process_hop(
    graph: &std::path::Path,
    messages: usize,
    size: usize,
    shared_memory: bool,
) -> Result<Figures, String> {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map_err(|e| e.to_string())?
        .port();
    let run = |msgs: usize, rate_hz: Option<f64>| -> Result<(u64, f64, f64, Duration), String> {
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
        let plan = crate::pipeline::plan(&crate::cli::GraphArgs {
            graph: graph.to_path_buf(),
            sets,
            instance: None,
            no_build: false,
        })?;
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
        // node kind in out p50 p99 link-p50 link-p99 …
        let row: Vec<&str> = text
            .lines()
            .find(|l| l.starts_with("sink "))
            .ok_or("no `sink` row from host b")?
            .split_whitespace()
            .collect();
        let num = |i: usize| {
            row.get(i)
                .and_then(|c| c.parse::<f64>().ok())
                .ok_or(format!("bad `sink` row: {row:?}"))
        };
        let elapsed = outcome
            .reports
            .iter()
            .map(|r| r.active)
            .max()
            .unwrap_or_default();
        Ok((num(2)? as u64, num(6)?, num(7)?, elapsed))
    };
    let (_, p50, p99, _) = run(paced_count(messages), Some(pace_hz(size)))?;
    let (received, _, _, _) = run(messages, None)?;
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

/// Raw Zenoh put → callback in a second process (`runtime bench-peer`, started from this
/// binary) over loopback TCP, or over shared memory: the publisher writes each message
/// into a shared-memory buffer as the runtime does. Paced like the runtime's rows; the
/// latency is the callback's clock minus the send time in the message (one machine, one
/// clock), as the runtime's link latency is. Fails unless every timed message took the
/// path asked for.
fn raw_cross_process(messages: usize, size: usize, shared_memory: bool) -> Result<Figures, String> {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map_err(|e| e.to_string())?
        .port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let session = crate::transport::open(&crate::graph::ZenohSpec {
        listen: vec![endpoint.clone()],
        shared_memory,
        ..Default::default()
    })?;
    let count = paced_count(messages);
    let warmup = 20;
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut child = std::process::Command::new(exe);
    child.args(["bench-peer", "--connect", &endpoint]);
    child.args([
        "--count",
        &count.to_string(),
        "--warmup",
        &warmup.to_string(),
    ]);
    if shared_memory {
        child.arg("--shared-memory");
    }
    let child = child
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let publisher = crate::transport::publisher(&session, "bench-raw/cross")?;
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
    let pool = if shared_memory {
        Some(crate::transport::ShmPool::new()?)
    } else {
        None
    };
    let template = vec![7u8; size.max(8)];
    let period = Duration::from_secs_f64(1.0 / pace_hz(size));
    let mut due = Instant::now();
    for _ in 0..warmup + count {
        due += period;
        while Instant::now() < due {
            std::thread::sleep(
                Duration::from_micros(50).min(due.saturating_duration_since(Instant::now())),
            );
        }
        // Like a node's output: stamped, written into a fresh buffer, then put (the
        // runtime's envelope takes its send time before copying the payload, too).
        let stamp = |buf: &mut [u8]| {
            let sent = schemas::envelope::now_ns();
            buf.copy_from_slice(&template);
            buf[..8].copy_from_slice(&sent.to_le_bytes());
        };
        let message = match pool.as_ref().and_then(|p| p.message(template.len(), stamp)) {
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
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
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
    let want = if shared_memory && size >= crate::transport::SHM_THRESHOLD {
        timed
    } else {
        0
    };
    if in_shm != want {
        return Err(format!(
            "raw cross-process: {in_shm} of {timed} messages arrived in shared memory, expected {want}"
        ));
    }
    drop(publisher);
    let _ = session.close().wait();
    Ok(Figures {
        p50: Duration::from_nanos(p50),
        p99: Duration::from_nanos(p99),
        rate: f64::NAN,
    })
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

pub fn run(messages: usize, sizes: &[usize], graph: PathBuf) -> Result<ExitCode, String> {
    if sizes.is_empty() {
        return Err("runtime bench: --size needs at least one size".into());
    }
    for &size in sizes {
        // At most 2 GB of payload per back-to-back measurement.
        let n = messages.min((2_000_000_000 / size.max(1)).max(100));
        run_size(n, size, &graph)?;
        println!();
    }
    Ok(ExitCode::SUCCESS)
}

fn run_size(messages: usize, size: usize, graph: &std::path::Path) -> Result<(), String> {
    if messages < 100 || size == 0 {
        return Err("runtime bench: use --messages ≥ 100 and --size ≥ 1".into());
    }
    let hz = pace_hz(size);
    tracing::info!(
        "{messages} messages of {size} B (paced rows: {} at {hz} Hz); the last four rows with a second process",
        paced_count(messages)
    );
    let mut rounds: [Vec<Figures>; 7] = Default::default();
    for round in 0..ROUNDS {
        tracing::info!("{size} B, round {} of {ROUNDS}", round + 1);
        rounds[0].push(raw_zenoh(messages, size)?);
        rounds[1].push(raw_zenoh_threads(messages, size)?);
        rounds[2].push(runtime_hop(graph, messages, size)?);
        rounds[3].push(raw_cross_process(messages, size, false)?);
        rounds[4].push(cross_process_hop(graph, messages, size, false)?);
        rounds[5].push(raw_cross_process(messages, size, true)?);
        rounds[6].push(cross_process_hop(graph, messages, size, true)?);
    }
    let [raw, threads, hop, raw_tcp, tcp, raw_shm, shm] = rounds.map(median);
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "one hop, {size} B messages: latency paced at {hz} Hz, msg/s back to back ({messages} messages); medians of {ROUNDS} rounds"
    );
    println!(
        "{:<46} {:>9} {:>9} {:>11} {:>9}",
        "", "p50 µs", "p99 µs", "msg/s", "µs/msg"
    );
    let rows = [
        ("raw zenoh put → callback (same thread)", &raw),
        ("raw zenoh put → channel → thread", &threads),
        ("runtime node → zenoh → node (plugins)", &hop),
        ("raw zenoh put → callback, 2nd process, TCP", &raw_tcp),
        ("runtime hop, sink in a 2nd process, TCP", &tcp),
        ("raw zenoh put → callback, 2nd process, SHM", &raw_shm),
        ("runtime hop, sink in a 2nd process, SHM", &shm),
    ];
    for (name, f) in rows {
        if f.rate.is_nan() {
            println!(
                "{name:<46} {:>9.1} {:>9.1} {:>11} {:>9}",
                us(f.p50),
                us(f.p99),
                "-",
                "-"
            );
        } else {
            println!(
                "{name:<46} {:>9.1} {:>9.1} {:>11.0} {:>9.2}",
                us(f.p50),
                us(f.p99),
                f.rate,
                1e6 / f.rate
            );
        }
    }
    let met = |ok: bool| if ok { "met" } else { "NOT met" };
    let verdict = |x: f64| met(x <= 2.0);
    for (name, base) in [
        ("same-thread callback", &raw),
        ("channel → thread", &threads),
    ] {
        let cost = base.rate / hop.rate;
        let latency = us(hop.p50) / us(base.p50);
        println!(
            "hop vs raw {name}: {cost:.2}× per-message cost ({} ≤ 2×), {latency:.2}× p50 latency",
            verdict(cost)
        );
    }
    // Issue #17's targets: ≤ 1.5× raw Zenoh across processes for 20 kB messages; for a
    // 2.4 MB cloud over shared memory, p50 ≤ 400 µs and ≥ 5× better than TCP. Other sizes
    // get the ratios without a verdict.
    let target = |applies: bool, text: String| {
        if applies {
            text
        } else {
            "no target at this size".to_string()
        }
    };
    let small = size <= 100_000;
    let large = size >= 1_000_000;
    for (name, ours, base) in [("TCP", &tcp, &raw_tcp), ("SHM", &shm, &raw_shm)] {
        let x = us(ours.p50) / us(base.p50);
        println!(
            "cross-process hop vs raw zenoh cross-process, {name}: {x:.2}× p50 latency ({})",
            target(small, format!("{} ≤ 1.5×", met(x <= 1.5)))
        );
    }
    let gain = us(tcp.p50) / us(shm.p50);
    println!(
        "cross-process hop, SHM vs TCP: {gain:.1}× lower p50 ({}), SHM p50 {:.0} µs ({})",
        target(large, format!("{} ≥ 5×", met(gain >= 5.0))),
        us(shm.p50),
        target(large, format!("{} ≤ 400 µs", met(us(shm.p50) <= 400.0)))
    );
    Ok(())
}
