//! `runtime bench`: the cost of one hop (plugin node → Zenoh → plugin node, in one process)
//! next to raw Zenoh put → callback, measured in the same run on the same machine.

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
        (messages / 4).clamp(100, 1000),
        Some(Duration::from_millis(1)),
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
        let plan = crate::plan(&crate::GraphArgs {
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
        (messages / 4).clamp(100, 1000),
        Some(1000.0),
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
/// binary) and the source here (host `a`), over loopback TCP. The link latency is the
/// sink's (publisher's clock → `on_input`, one machine so one clock), read off the
/// child's statistics table.
fn cross_process_hop(
    graph: &std::path::Path,
    messages: usize,
    size: usize,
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
        let mut plan = crate::plan(&crate::GraphArgs {
            graph: graph.to_path_buf(),
            sets,
            instance: None,
            no_build: false,
        })?;
        let placement = crate::placement::select(&mut plan, Some("a"), Some(30.0))?;
        let speed = if rate_hz.is_some() {
            Speed::Factor(1.0)
        } else {
            Speed::Max
        };
        let outcome = exec::run_placed(&plan, speed, exec::Control::new(), Vec::new(), &placement)?;
        let out = child.wait_with_output().map_err(|e| e.to_string())?;
        let text = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() || !outcome.failures.is_empty() {
            return Err(format!(
                "cross-process hop failed: {:?}\n{text}{}",
                outcome.failures,
                String::from_utf8_lossy(&out.stderr)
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
    let (_, p50, p99, _) = run((messages / 4).clamp(100, 1000), Some(1000.0))?;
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

pub fn run(messages: usize, size: usize, graph: PathBuf) -> Result<ExitCode, String> {
    if messages < 100 || size == 0 {
        return Err("runtime bench: use --messages ≥ 100 and --size ≥ 1".into());
    }
    eprintln!(
        "runtime bench: {messages} messages of {size} B, 2 measurements each (the last row with a second process)"
    );
    let mut rounds = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for round in 0..ROUNDS {
        eprintln!("runtime bench: round {} of {ROUNDS}", round + 1);
        rounds[0].push(raw_zenoh(messages, size)?);
        rounds[1].push(raw_zenoh_threads(messages, size)?);
        rounds[2].push(runtime_hop(&graph, messages, size)?);
        rounds[3].push(cross_process_hop(&graph, messages, size)?);
    }
    let [raw, threads, hop, cross] = rounds.map(median);
    let (raw, threads, hop, cross) = (&raw, &threads, &hop, &cross);
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "one hop, {size} B messages: latency paced at 1 kHz, msg/s back to back ({messages} messages); medians of {ROUNDS} rounds"
    );
    println!(
        "{:<40} {:>9} {:>9} {:>11} {:>9}",
        "", "p50 µs", "p99 µs", "msg/s", "µs/msg"
    );
    let rows = [
        ("raw zenoh put → callback (same thread)", raw),
        ("raw zenoh put → channel → thread", threads),
        ("runtime node → zenoh → node (plugins)", hop),
        ("the same, sink in a 2nd process (TCP)", cross),
    ];
    for (name, f) in rows {
        if f.rate.is_nan() {
            println!(
                "{name:<40} {:>9.1} {:>9.1} {:>11} {:>9}",
                us(f.p50),
                us(f.p99),
                "-",
                "-"
            );
        } else {
            println!(
                "{name:<40} {:>9.1} {:>9.1} {:>11.0} {:>9.2}",
                us(f.p50),
                us(f.p99),
                f.rate,
                1e6 / f.rate
            );
        }
    }
    println!(
        "cross-process hop vs same-process hop: {:.2}× p50 latency",
        us(cross.p50) / us(hop.p50)
    );
    let verdict = |x: f64| if x <= 2.0 { "met" } else { "NOT met" };
    for (name, base) in [("same-thread callback", raw), ("channel → thread", threads)] {
        let cost = base.rate / hop.rate;
        let latency = us(hop.p50) / us(base.p50);
        println!(
            "hop vs raw {name}: {cost:.2}× per-message cost ({}), {latency:.2}× p50 latency",
            verdict(cost)
        );
    }
    Ok(ExitCode::SUCCESS)
}
