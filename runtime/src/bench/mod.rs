//! `runtime bench`: the cost of one hop (plugin node → Zenoh → plugin node, in one process
//! and to a second process over TCP and over shared memory) next to raw Zenoh put →
//! callback in the same places, measured in the same run on the same machine.

mod cross;
mod local;

pub use cross::peer;
use cross::{RawPath, cross_process_hop, raw_cross_process};
use hdrhistogram::Histogram;
use local::{raw_zenoh, raw_zenoh_threads, runtime_hop};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

pub(super) struct Figures {
    p50: Duration,
    p99: Duration,
    /// Messages per second when sending back to back.
    rate: f64,
}

pub(super) const ROUNDS: usize = 5;

/// Each figure's median over the rounds (taken separately per figure).
pub(super) fn median(mut rounds: Vec<Figures>) -> Figures {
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
pub(super) fn pace_hz(size: usize) -> f64 {
    if size > 200_000 { 100.0 } else { 1000.0 }
}

/// Messages in a paced measurement.
pub(super) fn paced_count(messages: usize) -> usize {
    (messages / 4).clamp(100, 1000)
}

pub(super) fn hist() -> Histogram<u64> {
    Histogram::new_with_bounds(1, 60_000_000_000, 3).expect("valid bounds")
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
    let mut rounds: [Vec<Figures>; 8] = Default::default();
    for round in 0..ROUNDS {
        tracing::info!("{size} B, round {} of {ROUNDS}", round + 1);
        rounds[0].push(raw_zenoh(messages, size)?);
        rounds[1].push(raw_zenoh_threads(messages, size)?);
        rounds[2].push(runtime_hop(graph, messages, size)?);
        rounds[3].push(raw_cross_process(messages, size, RawPath::Tcp)?);
        rounds[4].push(cross_process_hop(graph, messages, size, false)?);
        rounds[5].push(raw_cross_process(messages, size, RawPath::ShmCopy)?);
        rounds[6].push(raw_cross_process(messages, size, RawPath::ShmInPlace)?);
        rounds[7].push(cross_process_hop(graph, messages, size, true)?);
    }
    let [raw, threads, hop, raw_tcp, tcp, raw_shm, raw_in_place, shm] = rounds.map(median);
    println!(
        "one hop, {size} B messages: latency paced at {hz} Hz, msg/s back to back ({messages} messages); medians of {ROUNDS} rounds"
    );
    print_rows(&[
        ("raw zenoh put → callback (same thread)", &raw),
        ("raw zenoh put → channel → thread", &threads),
        ("runtime node → zenoh → node (plugins)", &hop),
        ("raw zenoh put → callback, 2nd process, TCP", &raw_tcp),
        ("runtime hop, sink in a 2nd process, TCP", &tcp),
        ("raw zenoh put → callback, 2nd process, SHM", &raw_shm),
        (
            "raw zenoh, 2nd process, SHM written in place",
            &raw_in_place,
        ),
        ("runtime hop, sink in a 2nd process, SHM", &shm),
    ]);
    for (name, base) in [
        ("same-thread callback", &raw),
        ("channel → thread", &threads),
    ] {
        let cost = base.rate / hop.rate;
        let latency = us(hop.p50) / us(base.p50);
        println!(
            "hop vs raw {name}: {cost:.2}× per-message cost ({} ≤ 2×), {latency:.2}× p50 latency",
            met(cost <= 2.0)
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
    // Over shared memory a node encodes its message in place (zero-copy, ABI 3): the raw
    // baseline that does the same is the in-place row.
    for (name, ours, base) in [("TCP", &tcp, &raw_tcp), ("SHM", &shm, &raw_in_place)] {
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

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn met(ok: bool) -> &'static str {
    if ok { "met" } else { "NOT met" }
}

/// The table: p50, p99, and (for back-to-back rows) msg/s and µs per message.
fn print_rows(rows: &[(&str, &Figures)]) {
    println!(
        "{:<46} {:>9} {:>9} {:>11} {:>9}",
        "", "p50 µs", "p99 µs", "msg/s", "µs/msg"
    );
    for (name, f) in rows {
        let (rate, per) = if f.rate.is_nan() {
            ("-".to_string(), "-".to_string())
        } else {
            (format!("{:.0}", f.rate), format!("{:.2}", 1e6 / f.rate))
        };
        println!(
            "{name:<46} {:>9.1} {:>9.1} {rate:>11} {per:>9}",
            us(f.p50),
            us(f.p99)
        );
    }
}

/// A loopback TCP port nobody listens on (for the second process's link).
pub(super) fn free_port() -> Result<u16, String> {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .map_err(|e| e.to_string())
}

/// The hop graph's plan with these overrides.
pub(super) fn plan_of(
    graph: &std::path::Path,
    sets: Vec<String>,
) -> Result<crate::check::Plan, String> {
    crate::pipeline::plan(&crate::cli::GraphArgs {
        graph: graph.to_path_buf(),
        sets,
        instance: None,
        no_build: false,
    })
}
