//! `runtime record` writes MCAP files; `mcap-source` replays them: record → replay →
//! record again gives the same messages byte for byte, and the file is complete (summary
//! and footer) after the graph ends and after Ctrl-C.

use e2e_tests::*;
use std::collections::BTreeMap;
use std::path::Path;

/// One recorded message: log time, sequence, data (JSON text).
type Msg = (u64, u32, Vec<u8>);

/// The file's summary (it must have one) and its messages per topic, in file order.
fn read_mcap(path: &Path) -> (mcap::Summary, BTreeMap<String, Vec<Msg>>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let summary = mcap::Summary::read(&bytes)
        .unwrap_or_else(|e| panic!("{}: not a complete MCAP file: {e}", path.display()))
        .unwrap_or_else(|| panic!("{}: no summary section", path.display()));
    let mut topics: BTreeMap<String, Vec<Msg>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        topics.entry(m.channel.topic.clone()).or_default().push((
            m.log_time,
            m.sequence,
            m.data.into_owned(),
        ));
    }
    (summary, topics)
}

fn sim_graph(dir: &Path, frames: u32, rate: &str, jsonl: &Path) -> std::path::PathBuf {
    graph(
        dir,
        "sim.yaml",
        &format!(
            "name: sim\nnodes:\n  source:\n    plugin: radar-sim\n{rate}    config: {{ scenario: multi-02, frames: {frames} }}\n  log:\n    plugin: recording-sink\n    inputs: {{ cloud: source/cloud, truth: source/truth }}\n    config: {{ path: {} }}\n  summary:\n    plugin: summary-sink\n    inputs: {{ in: source/cloud }}\n",
            jsonl.display()
        ),
    )
}

fn record(graph: &Path, links: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut cmd = runtime();
    cmd.args(["record", "--speed", "max", "--links", links, "-o"])
        .arg(out)
        .arg(graph)
        .args(extra);
    run_with_timeout(&mut cmd, 120)
}

#[test]
fn record_replay_record_gives_the_same_messages_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let (first, second) = (dir.path().join("run.mcap"), dir.path().join("run2.mcap"));
    let (first_jsonl, second_jsonl) = (dir.path().join("run.jsonl"), dir.path().join("run2.jsonl"));
    let sim = sim_graph(dir.path(), 40, "", &first_jsonl);
    let o = record(&sim, "source/cloud,source/truth", &first, &[]);
    assert!(o.status.success(), "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains(&format!("recorded {} (", first.display()))
            && out.contains("2 channels, 80 messages"),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.trim_start().starts_with("source/cloud")
                && l.contains("40 messages")
                && l.contains("PointCloud@v1")),
        "{out}"
    );

    let replay = graph(
        dir.path(),
        "replay.yaml",
        &format!(
            "name: replay\nnodes:\n  source:\n    plugin: mcap-source\n    config: {{ path: {}, speed: max }}\n  log:\n    plugin: recording-sink\n    inputs: {{ cloud: source/cloud, truth: source/truth }}\n    config: {{ path: {} }}\n",
            first.display(),
            second_jsonl.display()
        ),
    );
    let o = record(&replay, "source/cloud,source/truth", &second, &[]);
    assert!(o.status.success(), "{}", all(&o));
    assert!(stderr(&o).contains("80 messages replayed in log-time order (cloud 40 ← source/cloud, truth 40 ← source/truth)"), "{}", all(&o));

    let (summary, a) = read_mcap(&first);
    let (_, b) = read_mcap(&second);
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        ["source/cloud", "source/truth"]
    );
    for (topic, msgs) in &a {
        assert_eq!(msgs.len(), 40, "{topic}");
        assert!(
            *msgs == b[topic],
            "{topic}: the re-recorded messages differ from the recorded ones"
        );
    }
    // Through the decoder too: the JSON holds exactly the sent payloads.
    for (topic, schema) in [
        ("source/cloud", "PointCloud"),
        ("source/truth", "GroundTruth"),
    ] {
        for (i, (log_time, seq, data)) in a[topic].iter().enumerate() {
            let json = std::str::from_utf8(data).unwrap();
            let bytes = schemas::from_json_text(schema, 1, json).unwrap();
            assert_eq!(schemas::to_json_text(schema, 1, &bytes).unwrap(), json);
            let header = schemas::header_of(schema, &bytes).unwrap();
            assert_eq!(
                (header.seq, header.stamp_ns, *seq as u64, *log_time),
                (i as u64, *log_time, i as u64, header.stamp_ns)
            );
        }
    }
    // What Foxglove needs: JSON messages with a JSON Schema; and what mcap-source reads.
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!((stats.message_count, stats.channel_count), (80, 2));
    for ch in summary.channels.values() {
        assert_eq!(ch.message_encoding, "json");
        let schema = ch.schema.as_ref().expect("a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let body: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(body["title"], schema.name.as_str());
        assert_eq!(body["properties"]["header"]["type"], "object");
        assert_eq!(ch.metadata["runtime.schema"], schema.name);
        assert_eq!(ch.metadata["runtime.version"], "1");
        assert_eq!(ch.metadata["runtime.key"], format!("sim/main/{}", ch.topic));
    }
    // Downstream of the replay sees what it saw downstream of the simulator.
    let (x, y) = (
        std::fs::read_to_string(&first_jsonl).unwrap(),
        std::fs::read_to_string(&second_jsonl).unwrap(),
    );
    assert_eq!(x.lines().count(), 40);
    assert!(
        x == y,
        "the JSON Lines recording of the replay differs from the original's"
    );
}

#[test]
fn a_recording_replays_into_the_indoor_graph_with_two_sets() {
    let dir = tempfile::tempdir().unwrap();
    let (first, second) = (
        dir.path().join("indoor.mcap"),
        dir.path().join("replayed.mcap"),
    );
    let log = format!(
        "nodes.log.config.path={}",
        dir.path().join("indoor.jsonl").display()
    );
    let common = [
        "--set",
        "zenoh.listen=[]",
        "--set",
        &log,
        "--set",
        "nodes.viewer.config.port=0",
    ];
    let links = "source/cloud,source/truth,cluster/clusters";
    let mut args = common.to_vec();
    args.extend(["--set", "nodes.source.config.frames=30"]);
    let o = record(Path::new("graphs/indoor.yaml"), links, &first, &args);
    assert!(o.status.success(), "{}", all(&o));

    let path = format!("nodes.source.config.path={}", first.display());
    let mut args = common.to_vec();
    args.extend([
        "--set",
        "nodes.source.plugin=mcap-source",
        "--set",
        &path,
        "--set",
        "nodes.source.config.speed=max",
    ]);
    let o = record(Path::new("graphs/indoor.yaml"), links, &second, &args);
    assert!(o.status.success(), "{}", all(&o));
    let err = stderr(&o);
    // The runtime drops radar-sim's keys when the plugin changes (a note), so mcap-source
    // has none left over to warn about.
    assert!(
        err.contains("nodes.source: plugin `radar-sim` → `mcap-source`: the file's config for `radar-sim` (scenario, frames, seed) is not used"),
        "{err}"
    );
    assert!(
        !err.contains("mcap-source: warning: config keys"),
        "radar-sim's keys are left over: {err}"
    );
    // Every channel goes to the output of its schema; `clusters` is wired to nothing here.
    assert!(err.contains("90 messages replayed in log-time order (cloud 30 ← source/cloud, truth 30 ← source/truth, clusters 30 ← cluster/clusters)"), "{err}");
    let (_, a) = read_mcap(&first);
    let (_, b) = read_mcap(&second);
    assert_eq!(a["source/cloud"].len(), 30);
    assert_eq!(a["cluster/clusters"].len(), 30);
    for topic in links.split(',') {
        assert!(a[topic] == b[topic], "{topic}: differs after the replay");
    }
}

#[test]
fn record_refuses_links_that_are_not_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let sim = sim_graph(dir.path(), 3, "", &dir.path().join("x.jsonl"));
    let out = dir.path().join("x.mcap");
    let o = record(&sim, "sorce/cloud,source/clod,log/cloud,source", &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains(
            "`sorce/cloud`: there is no node `sorce`\n  fix: did you mean `source/cloud`?"
        ),
        "{err}"
    );
    assert!(err.contains("node `source` (radar-sim) has no output port `clod`\n  fix: did you mean `source/cloud`?"), "{err}");
    assert!(
        err.contains(
            "`cloud` is an input of `log`: record the output that feeds it, `source/cloud`"
        ),
        "{err}"
    );
    assert!(err.contains("`source` is not `node/port`"), "{err}");
    assert!(
        !out.exists(),
        "nothing is written before the links are valid"
    );

    let o = record(&sim, "all", &out, &[]);
    assert!(o.status.success(), "{}", all(&o));
    let (_, topics) = read_mcap(&out);
    assert_eq!(
        topics.keys().collect::<Vec<_>>(),
        ["source/cloud", "source/truth"]
    );
}

#[test]
fn ctrl_c_closes_the_recording() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cut.mcap");
    let sim = sim_graph(
        dir.path(),
        10_000,
        "    rate_hz: 20\n",
        &dir.path().join("x.jsonl"),
    );
    let mut cmd = runtime();
    cmd.args(["record", "--links", "source/cloud,source/truth", "-o"])
        .arg(&out)
        .arg(&sim);
    let child = spawn(&mut cmd);
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = wait_with_timeout(child, 30);
    assert_eq!(o.status.code(), Some(130), "{}", all(&o));
    let (summary, topics) = read_mcap(&out);
    let n = topics["source/cloud"].len();
    assert!((5..=60).contains(&n), "about 1.5 s at 20 Hz, got {n}");
    assert_eq!(topics["source/truth"].len(), n);
    assert_eq!(summary.stats.unwrap().message_count, 2 * n as u64);
    assert!(
        stdout(&o).contains(&format!("2 channels, {} messages", 2 * n)),
        "{}",
        all(&o)
    );
}
