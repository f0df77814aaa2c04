//! `runtime run` on real graphs: output, overrides, failure policies, queues, Ctrl-C.

use e2e_tests::*;
use std::path::Path;

fn indoor_source_config() -> node_radar_sim::SimConfig {
    let text = std::fs::read_to_string(root().join("graphs/indoor.yaml")).unwrap();
    let yaml: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    let config = serde_json::to_value(&yaml["nodes"]["source"]["config"]).unwrap();
    serde_json::from_value(config).unwrap()
}

fn run_indoor(out: &Path, extra: &[&str]) -> std::process::Output {
    run_logged("graphs/indoor.yaml", out, extra, 60)
}

#[test]
fn indoor_graph_clusters_every_frame_the_source_produced_in_order() {
    let (_dir, [out]) = scratch(["indoor.jsonl"]);
    // `log` records the tracks; point it at the clusters for this test.
    let o = run_indoor(&out, &["--set", "nodes.log.inputs.in=cluster/clusters"]);
    assert!(o.status.success(), "{}", all(&o));
    let config = indoor_source_config();
    let sim = node_radar_sim::Simulator::new(config.clone()).unwrap();
    let lines = read_jsonl(&out);
    assert_eq!(lines.len() as u64, sim.total_frames());
    let (mut kept, mut total) = (0, 0);
    for (k, line) in lines.iter().enumerate() {
        let source = sim.frame(k as u64).unwrap().cloud;
        assert_eq!(line["schema"], "ClusteredCloud");
        assert_eq!(line["seq"], k as u64, "frame {k} out of order");
        let points = line["msg"]["points"].as_array().unwrap();
        let labels = line["msg"]["labels"].as_array().unwrap();
        assert_eq!(points.len(), labels.len(), "frame {k}");
        // Denoise only removes: what is left is the source's points, in their order.
        let mut rest = source.points.iter();
        for p in points {
            let got = ["x", "y", "z", "v", "power"].map(|f| p[f].as_f64().unwrap() as f32);
            assert!(
                rest.any(|e| [e.x, e.y, e.z, e.v, e.power] == got),
                "frame {k}: {got:?} is not a source point (or out of order)"
            );
        }
        let clusters: std::collections::BTreeSet<i64> = labels
            .iter()
            .map(|l| l.as_i64().unwrap())
            .filter(|&l| l >= 0)
            .collect();
        assert_eq!(
            clusters.len() as u64,
            line["msg"]["n_clusters"].as_u64().unwrap(),
            "frame {k}"
        );
        assert_eq!(
            clusters.iter().copied().collect::<Vec<_>>(),
            (0..clusters.len() as i64).collect::<Vec<_>>(),
            "frame {k}"
        );
        kept += points.len();
        total += source.points.len();
    }
    assert!(
        kept > 0 && kept < total,
        "denoise kept {kept} of {total} points"
    );
    // The statistics table names every node, the evaluator prints its table, and the run
    // ends with a summary line.
    let text = stdout(&o);
    assert_lines_start_with(
        &text,
        &[
            "source",
            "denoise",
            "cluster",
            "eval",
            "features",
            "classify",
            "track",
            "track-eval",
            "viewer",
            "log",
            "summary",
        ],
    );
    assert!(text.contains("p99 µs") && text.contains("drops"), "{text}");
    assert!(
        text.contains("acc %")
            && text
                .lines()
                .any(|l| l.starts_with("all ") && l.contains(" 200 ")),
        "{text}"
    );
    let last = sim.total_frames() - 1;
    assert!(
        stderr(&o).contains(&format!(
            "summary: {} messages (Tracks), seq 0..={last}, 0 missing",
            last + 1
        )),
        "{}",
        all(&o)
    );
}

#[test]
fn indoor_graph_classifies_the_walker_and_the_drone() {
    // A sink added from the command line taps the classifier's output.
    let (_dir, [out, detections]) = scratch(["indoor.jsonl", "detections.jsonl"]);
    let extra = [
        "--set".to_string(),
        "nodes.dlog.plugin=jsonl-sink".to_string(),
        "--set".to_string(),
        "nodes.dlog.inputs.in=classify/detections".to_string(),
        "--set".to_string(),
        format!("nodes.dlog.config.path={}", detections.display()),
    ];
    let o = run_indoor(&out, &extra.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", all(&o));
    let (mut human, mut drone, mut other) = (0, 0, 0);
    for line in read_jsonl(&detections) {
        assert_eq!(line["schema"], "Detections");
        for d in line["msg"]["detections"].as_array().unwrap() {
            let score = d["score"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&score), "{d}");
            // The scene: a walker with a drone 2 m in front of it; humans stand taller.
            match d["class"].as_str().unwrap() {
                "Human" => human += 1,
                "Drone" => drone += 1,
                _ => other += 1,
            }
        }
    }
    assert!(
        human > 100 && drone > 50,
        "humans {human}, drones {drone}, other {other}"
    );
    assert!(
        other * 20 < human + drone,
        "humans {human}, drones {drone}, other {other}"
    );
}

#[test]
fn set_and_environment_override_any_key_and_set_wins() {
    let (_dir, [out]) = scratch(["a.jsonl"]);
    let o = run_indoor(&out, &["--set", "nodes.source.config.frames=7"]);
    assert!(o.status.success(), "{}", all(&o));
    assert_eq!(seqs(&read_jsonl(&out)), (0..7).collect::<Vec<_>>());

    let mut cmd = logged_at_max("graphs/indoor.yaml", &out);
    cmd.env("RUNTIME_GRAPH__NODES__SOURCE__CONFIG__FRAMES", "5");
    let o = run_with_timeout(&mut cmd, 60);
    assert!(o.status.success(), "{}", all(&o));
    assert_eq!(read_jsonl(&out).len(), 5);

    cmd.args(["--set", "nodes.source.config.frames=3"]);
    let o = run_with_timeout(&mut cmd, 60);
    assert!(o.status.success(), "{}", all(&o));
    assert_eq!(
        read_jsonl(&out).len(),
        3,
        "--set must override the environment"
    );
}

fn fault_graph(dir: &Path, fault: &str, extra: &str) -> std::path::PathBuf {
    let out = dir.join("out.jsonl");
    graph(
        dir,
        "fault.yaml",
        &format!(
            "name: fault-test\nnodes:\n  source:\n    plugin: cloud-source\n    config: {{ frames: 20 }}\n  faulty:\n    plugin: fault\n    config: {fault}\n    inputs: {{ in: source/cloud }}\n{extra}\n  log:\n    plugin: jsonl-sink\n    config: {{ path: {} }}\n    inputs: {{ in: faulty/out }}\n",
            out.display()
        ),
    )
}

/// Runs `fault_graph` at full speed in a new folder: the folder (its `out.jsonl` is the
/// sink's), the output and all its text.
fn run_fault(fault: &str, extra: &str) -> (tempfile::TempDir, std::process::Output, String) {
    let dir = tempfile::tempdir().unwrap();
    let g = fault_graph(dir.path(), fault, extra);
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 60);
    let text = all(&o);
    (dir, o, text)
}

#[test]
fn a_panic_on_the_fifth_message_stops_the_graph_under_policy_stop() {
    let (dir, o, text) = run_fault("{ panic_at: 5 }", "");
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("node `faulty` (fault) failed on message #5 (input `in`, seq 4): panicked: fault injected on message 5"), "{text}");
    // Downstream still got end of stream and flushed what came before the failure.
    assert_eq!(
        seqs(&read_jsonl(&dir.path().join("out.jsonl"))),
        vec![0, 1, 2, 3]
    );
}

#[test]
fn a_node_error_is_reported_with_the_node_id() {
    let (_dir, o, text) = run_fault("{ error_at: 3 }", "");
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("node `faulty` (fault) failed on message #3 (input `in`, seq 2): error: error injected on message 3"), "{text}");
}

#[test]
fn policy_restart_keeps_the_graph_running_and_loses_only_the_failed_messages() {
    let (dir, o, text) = run_fault("{ panic_at: 5 }", "    restart: restart");
    assert!(o.status.success(), "{text}");
    // Each new instance panics on its own 5th message: overall messages 5, 10, 15, 20.
    assert!(
        text.contains("restarting it (restart 4 of at most 10)"),
        "{text}"
    );
    let expected: Vec<u64> = (0..20).filter(|s| (s + 1) % 5 != 0).collect();
    assert_eq!(seqs(&read_jsonl(&dir.path().join("out.jsonl"))), expected);
    let row = stats_row(&stdout(&o), "faulty");
    assert_eq!(
        (row[10].as_str(), row[11].as_str()),
        ("4", "4"),
        "errors, restarts: {row:?}"
    );
}

#[test]
fn restarts_are_bounded_by_max_restarts() {
    let (_dir, o, text) = run_fault(
        "{ panic_at: 2 }",
        "    restart: restart\n    max_restarts: 2",
    );
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("(no restarts left)"), "{text}");
}

fn slow_graph(dir: &Path, queue: &str) -> std::path::PathBuf {
    let out = dir.join("out.jsonl");
    graph(
        dir,
        "slow.yaml",
        &format!(
            "name: slow-test\nnodes:\n  source:\n    plugin: cloud-source\n    config: {{ frames: 40 }}\n  slow:\n    plugin: fault\n    config: {{ delay_ms: 5 }}\n    queue: {queue}\n    inputs: {{ in: source/cloud }}\n  log:\n    plugin: jsonl-sink\n    config: {{ path: {} }}\n    inputs: {{ in: slow/out }}\n",
            out.display()
        ),
    )
}

#[test]
fn drop_oldest_queues_drop_and_count_block_queues_lose_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let g = slow_graph(dir.path(), "{ capacity: 2, policy: drop-oldest }");
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 60);
    assert!(o.status.success(), "{}", all(&o));
    let got = seqs(&read_jsonl(&dir.path().join("out.jsonl")));
    let drops: usize = stats_row(&stdout(&o), "slow")[8].parse().unwrap();
    assert!(
        drops > 0,
        "a 5 ms stage behind a 2-slot queue must drop:\n{}",
        all(&o)
    );
    assert_eq!(
        got.len() + drops,
        40,
        "every frame is either delivered or counted as dropped"
    );
    assert!(got.windows(2).all(|w| w[0] < w[1]), "order kept: {got:?}");
    assert_eq!(got.last(), Some(&39), "drop-oldest keeps the newest frame");

    let g = slow_graph(dir.path(), "{ capacity: 2, policy: block }");
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 60);
    assert!(o.status.success(), "{}", all(&o));
    assert_eq!(
        seqs(&read_jsonl(&dir.path().join("out.jsonl"))),
        (0..40).collect::<Vec<_>>()
    );
    assert_eq!(stats_row(&stdout(&o), "slow")[8], "0");
}

#[test]
fn ctrl_c_stops_cleanly_and_sinks_flush_complete_files() {
    let (_dir, [out]) = scratch(["endless.jsonl"]);
    let mut cmd = runtime();
    cmd.args([
        "run",
        "graphs/indoor.yaml",
        "--set",
        "zenoh.listen=[]",
        "--set",
        "nodes.viewer.config.port=0",
        "--set",
        "nodes.source.config.frames=100000",
        "--set",
    ])
    .arg(format!("nodes.log.config.path={}", out.display()));
    let o = interrupt_after(spawn(&mut cmd), std::time::Duration::from_millis(1500));
    let text = all(&o);
    assert_eq!(o.status.code(), Some(130), "{text}");
    assert!(text.contains("stopped by Ctrl-C"), "{text}");
    let got = seqs(&read_jsonl(&out));
    assert!(
        got.len() >= 5,
        "20 Hz for 1.5 s should give frames: {got:?}"
    );
    assert_eq!(
        got,
        (0..got.len() as u64).collect::<Vec<_>>(),
        "no frame lost or reordered"
    );
    assert!(
        text.contains(&format!("summary: {} messages", got.len())),
        "{text}"
    );
}

#[test]
fn nodes_lists_every_kind_with_ports_and_config_defaults() {
    let o = run_with_timeout(runtime().arg("nodes"), 30);
    let text = stdout(&o);
    assert!(o.status.success(), "{}", all(&o));
    assert_lines_start_with(
        &text,
        &[
            "cloud-source",
            "cloud-stats",
            "jsonl-sink",
            "summary-sink",
            "fault",
            "detections-source",
        ],
    );
    assert!(text.contains("outputs: cloud: PointCloud@v1"), "{text}");
    assert!(text.contains("inputs:  in: any@v0"), "{text}");
    assert!(
        text.lines()
            .any(|l| l.trim_start().starts_with("frames") && l.contains("= 100")),
        "{text}"
    );
    let one = run_with_timeout(runtime().args(["nodes", "jsonl-sink"]), 30);
    assert!(
        stdout(&one).contains("path") && !stdout(&one).contains("cloud-source"),
        "{}",
        all(&one)
    );
    let unknown = run_with_timeout(runtime().args(["nodes", "nope"]), 30);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(stderr(&unknown).contains("unknown node kind `nope`"));
}

#[test]
fn graph_prints_mermaid_and_dot() {
    let o = run_with_timeout(runtime().args(["graph", "graphs/indoor.yaml"]), 30);
    let text = stdout(&o);
    assert!(text.starts_with("flowchart LR"), "{text}");
    assert!(
        text.contains("source -->|\"cloud → cloud<br/>PointCloud\"| denoise"),
        "{text}"
    );
    let o = run_with_timeout(runtime().args(["graph", "graphs/indoor.yaml", "--dot"]), 30);
    let text = stdout(&o);
    assert!(text.starts_with("digraph \"indoor\""), "{text}");
    assert!(
        text.contains("\"denoise\" -> \"cluster\"") && text.contains("\"track\" -> \"log\""),
        "{text}"
    );
}

/// The indoor graph with `RUST_LOG` set to `filter` (or unset).
fn run_indoor_logging(filter: Option<&str>) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = runtime();
    cmd.args(["run", "graphs/indoor.yaml", "--speed", "max"])
        .args([
            "--set",
            "zenoh.listen=[]",
            "--set",
            "nodes.viewer.config.port=0",
        ])
        .arg("--set")
        .arg(format!(
            "nodes.log.config.path={}",
            dir.path().join("t.jsonl").display()
        ))
        .env_remove("RUNTIME_LOG");
    match filter {
        Some(f) => cmd.env("RUST_LOG", f),
        None => cmd.env_remove("RUST_LOG"),
    };
    let o = run_with_timeout(&mut cmd, 60);
    assert!(o.status.success(), "{}", all(&o));
    (stdout(&o), stderr(&o))
}

#[test]
fn log_lines_carry_the_node_id_and_rust_log_filters_them() {
    let (out, err) = run_indoor_logging(None);
    // A node's line, written with `tracing` inside its library, in its node's span.
    assert!(
        err.lines()
            .any(|l| l.contains(" INFO node{id=summary}: summary: 200 messages (Tracks)")),
        "{err}"
    );
    assert!(err.contains("node{id=classify}: classify: "), "{err}");
    assert!(
        err.contains(" INFO graph `indoor` from graphs/indoor.yaml: 11 nodes"),
        "{err}"
    );
    // The report is not a log line: plain text on stdout whatever the filter.
    assert!(out.contains("graph `indoor` finished in"), "{out}");

    let (out, err) = run_indoor_logging(Some("warn"));
    assert!(
        !err.contains("summary: 200 messages") && !err.contains(" INFO "),
        "{err}"
    );
    assert!(
        out.contains("graph `indoor` finished in") && out.contains("summary"),
        "{out}"
    );

    // One node's lines only.
    let (_, err) = run_indoor_logging(Some("error,[node{id=summary}]=info"));
    assert!(
        err.contains("node{id=summary}: summary: 200 messages"),
        "{err}"
    );
    assert!(
        !err.contains("node{id=denoise}") && !err.contains("graph `indoor` from"),
        "{err}"
    );

    let (_, err) = run_indoor_logging(Some("runtime=[="));
    assert_mentions(
        &err,
        &[
            "runtime: RUST_LOG=\"runtime=[=\" is not a log filter",
            "using \"error,runtime=info,node=info\"",
            "node{id=summary}: summary: 200 messages",
        ],
    );
}
