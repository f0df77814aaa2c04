//! Faults of a distributed run on loopback: a host's process killed and restarted, a slow
//! remote consumer, foreign publishers on a graph key, a host started twice. Each test
//! starts its own `runtime` processes on free ports and finishes in seconds.

use e2e_tests::*;
use std::path::Path;
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

const GRAPH: &str = "graphs/indoor-distributed.yaml";

/// One host of the indoor graph at 5× real time (100 frames/s), `frames` frames, its
/// tracks logged to `out`.
fn host(
    name: &str,
    ports: &[(&str, u16, &[&str])],
    out: &Path,
    frames: u32,
    extra: &[&str],
) -> Command {
    let mut cmd = runtime();
    cmd.args([
        "run",
        GRAPH,
        "--speed",
        "5",
        "--host",
        name,
        "--wait-timeout",
        "20",
    ]);
    set_hosts(&mut cmd, ports);
    set(&mut cmd, "nodes.viewer.config.port=0");
    set(&mut cmd, format!("nodes.source.config.frames={frames}"));
    set(&mut cmd, format!("nodes.log.config.path={}", out.display()));
    for kv in extra {
        set(&mut cmd, kv);
    }
    cmd
}

/// The viewer, compute and edge hosts of [`host`] started in that order, without extras.
fn spawn_hosts(ports: &[(&str, u16, &[&str])], out: &Path, frames: u32) -> [Child; 3] {
    ["viewer", "compute", "edge"].map(|h| spawn(&mut host(h, ports, out, frames, &[])))
}

fn ok(name: &str, child: Child) -> Output {
    let o = wait_with_timeout(child, 60);
    assert!(o.status.success(), "host {name} failed:\n{}", all(&o));
    o
}

/// The number in `node: frames missing from other hosts (…): N on `input``.
fn missing(text: &str, node: &str, input: &str) -> Option<u64> {
    let line = text
        .lines()
        .find(|l| l.starts_with(&format!("{node}: frames missing")))?;
    let at = line.find(&format!(" on `{input}`"))?;
    line[..at].rsplit([' ', ',']).next()?.parse().ok()
}

/// Frames lost in one outage of a sink's `seqs` (0..frames expected): every gap lies
/// within `window` frames of where the first one starts (the outage and the reconnection,
/// whose links may come back one after the other), none after it. Returns the frames lost.
fn one_outage(seqs: &[u64], frames: u64, window: u64) -> u64 {
    assert_eq!(
        (seqs[0], *seqs.last().unwrap()),
        (0, frames - 1),
        "first and last frames arrive"
    );
    let gaps: Vec<(u64, u64)> = seqs
        .windows(2)
        .filter(|w| w[1] != w[0] + 1)
        .map(|w| (w[0], w[1]))
        .collect();
    assert!(!gaps.is_empty(), "the outage lost frames");
    let start = gaps[0].0;
    assert!(
        gaps.iter().all(|g| g.1 <= start + window),
        "gaps after the outage: {gaps:?}"
    );
    let lost: u64 = gaps.iter().map(|g| g.1 - g.0 - 1).sum();
    assert_eq!(seqs.len() as u64 + lost, frames, "{gaps:?}");
    lost
}

fn wait_for_lines(path: &Path, n: usize, secs: u64) {
    let deadline = Instant::now() + Duration::from_secs(secs);
    while Instant::now() < deadline {
        if std::fs::read_to_string(path).is_ok_and(|t| t.lines().count() >= n) {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("{} has fewer than {n} lines after {secs} s", path.display());
}

#[test]
fn killing_and_restarting_the_middle_host_loses_only_the_frames_of_the_outage() {
    let (_dir, out, ports) = hosts_run();
    const FRAMES: usize = 700;
    let [viewer, compute, edge] = spawn_hosts(&ports, &out, FRAMES as u32);
    // Tracks are flowing: kill the middle host hard (no end of stream), restart it later.
    wait_for_lines(&out, 50, 30);
    signal(&compute, "-KILL");
    let killed = wait_with_timeout(compute, 10);
    assert!(!killed.status.success());
    std::thread::sleep(Duration::from_millis(800));
    let compute = spawn(&mut host("compute", &ports, &out, FRAMES as u32, &[]));

    let e = ok("edge", edge);
    ok("compute (restarted)", compute);
    let v = ok("viewer", viewer);
    let (edge_text, text) = (all(&e), all(&v));
    // The source side kept producing every frame.
    let row = stats_row(&edge_text, "source");
    assert_eq!(
        row[3],
        (2 * FRAMES).to_string(),
        "clouds and truths out: {row:?}"
    );
    assert!(
        text.contains("upstream `track` on host `compute` is gone before its end of stream"),
        "{text}"
    );
    assert!(
        text.contains("upstream `track` on host `compute` is back"),
        "{text}"
    );

    // The sink kept every frame it got; what it lacks went in the outage, none after it
    // (0.8 s down + a restart: within 4 s = 400 frames at 100 frames/s).
    let got = seqs(&read_jsonl(&out));
    let lost = one_outage(&got, FRAMES as u64, 400);
    // Counted and reported by every viewer-side consumer of the middle host.
    assert_eq!(missing(&text, "log", "in"), Some(lost), "{text}");
    assert_eq!(missing(&text, "viewer", "tracks"), Some(lost), "{text}");
    // cluster → features → classify run in the killed process: the frames in flight
    // between them at the kill make the two gaps differ by a frame or two, never more.
    let (clusters, detections) = (
        missing(&text, "eval", "clusters").unwrap_or_else(|| panic!("{text}")),
        missing(&text, "viewer", "detections").unwrap_or_else(|| panic!("{text}")),
    );
    assert!(
        clusters.abs_diff(detections) <= 3,
        "{clusters} vs {detections}:\n{text}"
    );
    // Inputs straight from the edge host lost nothing.
    assert_eq!(missing(&text, "viewer", "cloud"), None, "{text}");
    assert!(
        text.contains(&format!(
            "summary: {} messages (Tracks), seq 0..={}, {lost} missing",
            got.len(),
            FRAMES - 1
        )),
        "{text}"
    );
}

#[test]
fn a_host_that_stays_away_ends_the_downstream_run_with_an_error_after_the_timeout() {
    let (_dir, out, ports) = hosts_run();
    let short = ["wait_timeout_s=2"];
    let start = |h: &str| {
        let cmd = host(h, &ports, &out, 2000, &short);
        spawn(&mut without_args(&cmd, &["--wait-timeout", "20"]))
    };
    let viewer = start("viewer");
    let compute = start("compute");
    let edge = start("edge");
    wait_for_lines(&out, 30, 30);
    signal(&compute, "-KILL");
    let _ = wait_with_timeout(compute, 10);
    let v = wait_with_timeout(viewer, 30);
    let text = all(&v);
    assert_eq!(v.status.code(), Some(1), "{text}");
    assert!(
        text.contains("upstream `track` on host `compute` did not come back within 2.0 s"),
        "{text}"
    );
    // The sink flushed what it had: every line is a whole message.
    let lines = read_jsonl(&out);
    assert!(lines.len() >= 30 && lines.len() < 2000, "{}", lines.len());
    signal(&edge, "-INT");
    let _ = wait_with_timeout(edge, 30);
}

#[test]
fn ctrl_c_on_the_sink_host_leaves_a_complete_readable_recording() {
    let (_dir, out, ports) = hosts_run();
    let [viewer, compute, edge] = spawn_hosts(&ports, &out, 2000);
    wait_for_lines(&out, 40, 30);
    signal(&viewer, "-INT");
    let v = wait_with_timeout(viewer, 30);
    assert_eq!(v.status.code(), Some(130), "{}", all(&v));
    let text = all(&v);
    // Every message the sink took is in the file, whole, in order.
    let lines = read_jsonl(&out);
    let took: usize = text
        .lines()
        .find(|l| l.starts_with("log ") && l.contains("jsonl-sink"))
        .and_then(|l| l.split_whitespace().nth(2)?.parse().ok())
        .unwrap_or_else(|| panic!("no stats row for `log`:\n{text}"));
    assert_eq!(lines.len(), took, "{text}");
    assert_eq!(seqs(&lines), (0..took as u64).collect::<Vec<_>>());
    for (name, child) in [("compute", compute), ("edge", edge)] {
        signal(&child, "-INT");
        let o = wait_with_timeout(child, 30);
        assert!(
            matches!(o.status.code(), Some(0) | Some(130)),
            "host {name}:\n{}",
            all(&o)
        );
    }
}

#[test]
fn a_slow_remote_consumer_keeps_producer_memory_bounded_and_counts_its_drops() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    // 3,000 messages of 100 kB (300 MB in all) into a consumer that takes 2 ms each.
    let yaml = format!(
        "name: slow\nhosts:\n  a: {{ listen: [tcp/127.0.0.1:{port}] }}\n  b: {{ connect: [tcp/127.0.0.1:{port}] }}\nnodes:\n  \
         source: {{ host: a, plugin: bench-source, config: {{ messages: 3000, size: 100000 }} }}\n  \
         slow:\n    host: b\n    plugin: fault\n    config: {{ delay_ms: 2 }}\n    \
         inputs: {{ in: {{ from: source/cloud, queue: {{ capacity: 4, policy: drop-oldest }} }} }}\n  \
         sink: {{ host: b, plugin: null-sink, inputs: {{ in: slow/out }} }}\n"
    );
    let g = graph(dir.path(), "slow.yaml", &yaml);
    let mut b = runtime();
    b.args(["run"])
        .arg(&g)
        .args(["--host", "b", "--speed", "max"]);
    let consumer = spawn(&mut b);
    let mut a = runtime();
    a.args(["run"])
        .arg(&g)
        .args(["--host", "a", "--speed", "max"]);
    let producer = spawn(&mut a);
    // Peak resident memory of the producer, sampled while it runs.
    let status = format!("/proc/{}/status", producer.id());
    let mut peak_kb = 0u64;
    let started = Instant::now();
    while let Ok(s) = std::fs::read_to_string(&status) {
        if s.contains("State:\tZ") || started.elapsed() > Duration::from_secs(60) {
            break;
        }
        if let Some(kb) = s
            .lines()
            .find(|l| l.starts_with("VmHWM:"))
            .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        {
            peak_kb = peak_kb.max(kb);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let p = ok("a (producer)", producer);
    let c = ok("b (consumer)", consumer);
    let text = all(&c);
    let row = stats_row(&text, "slow");
    let (took, drops): (u64, u64) = (row[2].parse().unwrap(), row[8].parse().unwrap());
    assert!(
        drops > 0,
        "a 2 ms consumer of a flat-out producer must drop: {row:?}"
    );
    assert!(took + drops <= 3000 && took >= 4, "{row:?}");
    // 300 MB went through; the producer never held more than a bounded queue of it.
    assert!(
        peak_kb > 0 && peak_kb < 200_000,
        "producer peak RSS {peak_kb} kB\n{}",
        all(&p)
    );
    eprintln!(
        "slow consumer: took {took}, dropped {drops}; producer peak RSS {} MB",
        peak_kb / 1000
    );
}

#[test]
fn a_host_started_twice_is_refused_by_the_later_process() {
    let (_dir, out, ports) = hosts_run();
    let [viewer, compute, edge] = spawn_hosts(&ports, &out, 800);
    wait_for_lines(&out, 20, 30);
    // Same host again (another listen port, so Zenoh itself does not refuse it).
    let mut again = host(
        "compute",
        &ports,
        &out,
        800,
        &[&format!(
            "hosts.compute.listen=[tcp/127.0.0.1:{}]",
            free_port()
        )],
    );
    let o = run_with_timeout(&mut again, 30);
    let text = all(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("already runs on host `compute` in another process"),
        "{text}"
    );
    for (name, child) in [("edge", edge), ("compute", compute), ("viewer", viewer)] {
        let o = ok(name, child);
        if name == "compute" {
            assert!(
                all(&o).contains("a second process"),
                "the first one is told:\n{}",
                all(&o)
            );
        }
    }
    assert_eq!(
        seqs(&read_jsonl(&out)),
        (0..800).collect::<Vec<_>>(),
        "the duplicate took no part"
    );
}

mod foreign;
mod netns;
