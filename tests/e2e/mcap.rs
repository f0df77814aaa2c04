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

/// Files `a` and `b` hold the same text, `lines` lines long; `differ` says what differs.
fn assert_same_texts(a: &Path, b: &Path, lines: usize, differ: &str) {
    let (x, y) = (
        std::fs::read_to_string(a).unwrap(),
        std::fs::read_to_string(b).unwrap(),
    );
    assert_eq!(x.lines().count(), lines);
    assert!(x == y, "{differ}:\n{x}\n---\n{y}");
}

/// The `--set`s of a recorded run of graphs/indoor.yaml: offline, its log in `dir`.
fn indoor_sets(dir: &Path) -> Vec<String> {
    let log = format!(
        "nodes.log.config.path={}",
        dir.join("indoor.jsonl").display()
    );
    [
        "--set",
        "zenoh.listen=[]",
        "--set",
        &log,
        "--set",
        "nodes.viewer.config.port=0",
    ]
    .map(String::from)
    .to_vec()
}

/// The stdout of the rosbags `script` run by `python` on `bag`, which it must read.
fn read_bag(python: &str, script: &str, bag: &Path) -> String {
    let o = std::process::Command::new(python)
        .args(["-c", script])
        .arg(bag)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "rosbags cannot read the bag: {}",
        all(&o)
    );
    stdout(&o)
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
    let (dir, [first, second, first_jsonl, second_jsonl]) =
        scratch(["run.mcap", "run2.mcap", "run.jsonl", "run2.jsonl"]);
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
    assert_stderr_has(
        &o,
        "80 messages replayed in log-time order (cloud 40 ← source/cloud, truth 40 ← source/truth)",
    );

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
    assert_same_texts(
        &first_jsonl,
        &second_jsonl,
        40,
        "the JSON Lines recording of the replay differs from the original's",
    );
}

#[test]
fn a_recording_replays_into_the_indoor_graph_with_two_sets() {
    let (dir, [first, second]) = scratch(["indoor.mcap", "replayed.mcap"]);
    let sets = indoor_sets(dir.path());
    let common: Vec<&str> = sets.iter().map(String::as_str).collect();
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
        !err.contains("mcap-source: config keys"),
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
    // Not only the same as the recorded run: the replayed run's tracks follow the walker.
    let tracks = read_jsonl(&dir.path().join("indoor.jsonl"));
    assert_eq!(tracks.len(), 30);
    assert_tracking_the_indoor_walker(&tracks, 10, 0.9);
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
    let (dir, [out]) = scratch(["cut.mcap"]);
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
    let o = interrupt_after(spawn(&mut cmd), std::time::Duration::from_millis(1500));
    assert_eq!(o.status.code(), Some(130), "{}", all(&o));
    let (summary, topics) = read_mcap(&out);
    let n = topics["source/cloud"].len();
    assert!((5..=60).contains(&n), "about 1.5 s at 20 Hz, got {n}");
    assert_eq!(topics["source/truth"].len(), n);
    assert_eq!(summary.stats.unwrap().message_count, 2 * n as u64);
    assert_stdout_has(&o, &format!("2 channels, {} messages", 2 * n));
}

/// `--format ros2`: a ROS 2 bag of the simulator's clouds. rosbags (when the Python of
/// `RUNTIME_PYTHON` has it; required with `RUNTIME_REQUIRE_ROSBAGS=1`) reads it, and
/// `mcap-source` replays it into the same JSON Lines as the simulator's (radar-sim's seq
/// counts from 0 like a bag's message index, so even seq matches).
#[test]
fn a_ros2_bag_is_read_by_rosbags_and_replays_into_the_same_clouds() {
    let (dir, [bag, a, b]) = scratch(["sim-ros2.mcap", "a.jsonl", "b.jsonl"]);
    let sim = graph(
        dir.path(),
        "sim.yaml",
        &format!(
            "name: sim\nnodes:\n  source:\n    plugin: radar-sim\n    config: {{ scenario: multi-02, frames: 20 }}\n  log:\n    plugin: jsonl-sink\n    inputs: {{ in: source/cloud }}\n    config: {{ path: {} }}\n",
            a.display()
        ),
    );
    let o = record(&sim, "source/truth", &bag, &["--format", "ros2"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("`GroundTruth`, which has no ROS 2 message")
            && stderr(&o).contains("--format json"),
        "{}",
        all(&o)
    );
    let o = record(&sim, "source/cloud", &bag, &["--format", "ros2"]);
    assert!(o.status.success(), "{}", all(&o));
    assert_stdout_has(&o, "PointCloud@v1 as sensor_msgs/msg/PointCloud2");

    let (summary, topics) = read_mcap(&bag);
    assert_eq!(summary.channels.len(), 1);
    let ch = summary.channels.values().next().unwrap();
    assert_eq!(
        (ch.topic.as_str(), ch.message_encoding.as_str()),
        ("/source/cloud", "cdr")
    );
    let schema = ch.schema.as_ref().unwrap();
    assert_eq!(
        (schema.name.as_str(), schema.encoding.as_str()),
        ("sensor_msgs/msg/PointCloud2", "ros2msg")
    );
    assert!(ch.metadata.contains_key("offered_qos_profiles"));
    assert_eq!(topics["/source/cloud"].len(), 20);

    let script = "import sys\nfrom rosbags.highlevel import AnyReader\nfrom pathlib import Path\nwith AnyReader([Path(sys.argv[1])]) as r:\n    for c, t, d in r.messages():\n        m = r.deserialize(d, c.msgtype)\n        print(c.topic, c.msgtype, t, m.width, m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)\n";
    if let Some(python) = python_or_skip("import rosbags", "rosbags", "RUNTIME_REQUIRE_ROSBAGS") {
        let lines: Vec<String> = read_bag(&python, script, &bag)
            .lines()
            .map(String::from)
            .collect();
        assert_eq!(lines.len(), 20, "{lines:?}");
        for (line, (log_time, _, _)) in lines.iter().zip(&topics["/source/cloud"]) {
            let f: Vec<&str> = line.split(' ').collect();
            assert_eq!(f[..2], ["/source/cloud", "sensor_msgs/msg/PointCloud2"]);
            assert_eq!(
                (f[2].parse::<u64>().unwrap(), f[4].parse::<u64>().unwrap()),
                (*log_time, *log_time)
            );
        }
    }

    let replay = graph(
        dir.path(),
        "replay.yaml",
        &format!(
            "name: replay\nnodes:\n  source:\n    plugin: mcap-source\n    config: {{ path: {}, speed: max }}\n  log:\n    plugin: jsonl-sink\n    inputs: {{ in: source/cloud }}\n    config: {{ path: {} }}\n",
            bag.display(),
            b.display()
        ),
    );
    let mut cmd = runtime();
    cmd.args(["run", "--speed", "max"]).arg(&replay);
    let o = run_with_timeout(&mut cmd, 120);
    assert!(o.status.success(), "{}", all(&o));
    assert_stderr_has(
        &o,
        "20 messages replayed in log-time order (cloud 20 ← /source/cloud)",
    );
    assert_same_texts(
        &a,
        &b,
        20,
        "the replayed bag's clouds differ from the simulator's",
    );
}

/// The indoor graph's clouds, tracks and detections as a ROS 2 bag: three ROS types,
/// every message decoded by rosbags with the bag's own definitions.
#[test]
fn the_indoor_graph_records_clouds_markers_and_detections_as_a_ros2_bag() {
    let (dir, [bag]) = scratch(["indoor-ros2.mcap"]);
    let sets = indoor_sets(dir.path());
    let mut args = vec!["--format", "ros2"];
    args.extend(sets.iter().map(String::as_str));
    args.extend(["--set", "nodes.source.config.frames=30"]);
    let links = "source/cloud,track/tracks,classify/detections";
    let o = record(Path::new("graphs/indoor.yaml"), links, &bag, &args);
    assert!(o.status.success(), "{}", all(&o));
    let (summary, topics) = read_mcap(&bag);
    let mut types: Vec<(String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().unwrap();
            (c.topic.clone(), s.name.clone(), s.encoding.clone())
        })
        .collect();
    types.sort();
    let want = [
        ("/classify/detections", "vision_msgs/msg/Detection3DArray"),
        ("/source/cloud", "sensor_msgs/msg/PointCloud2"),
        ("/track/tracks", "visualization_msgs/msg/MarkerArray"),
    ];
    for ((topic, name, encoding), (t, n)) in types.iter().zip(want) {
        assert_eq!(
            (topic.as_str(), name.as_str(), encoding.as_str()),
            (t, n, "ros2msg")
        );
        assert_eq!(topics[topic].len(), 30, "{topic}");
    }

    let Some(python) = python_or_skip("import rosbags", "rosbags", "RUNTIME_REQUIRE_ROSBAGS")
    else {
        return;
    };
    // Per topic: messages, and markers / detections in all of them.
    let script = "import sys\nfrom collections import Counter\nfrom pathlib import Path\nfrom rosbags.highlevel import AnyReader\nn, items = Counter(), Counter()\nwith AnyReader([Path(sys.argv[1])]) as r:\n    for c, t, d in r.messages():\n        m = r.deserialize(d, c.msgtype)\n        n[c.topic] += 1\n        items[c.topic] += len(getattr(m, 'markers', getattr(m, 'detections', [])))\nfor t in sorted(n):\n    print(t, n[t], items[t])\n";
    let lines: Vec<Vec<String>> = read_bag(&python, script, &bag)
        .lines()
        .map(|l| l.split(' ').map(String::from).collect())
        .collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    for l in &lines {
        assert_eq!(l[1], "30", "{lines:?}");
    }
    // At least the DELETEALL marker per frame, and some tracks and detections.
    assert!(
        lines[0][2].parse::<u32>().unwrap() > 0,
        "no detections: {lines:?}"
    );
    assert!(
        lines[2][2].parse::<u32>().unwrap() > 30,
        "no track markers: {lines:?}"
    );
}
