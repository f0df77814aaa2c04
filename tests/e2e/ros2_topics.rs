//! Graph links as ROS 2 topics over rmw_zenoh, checked from the outside: a Python
//! eclipse-zenoh peer (tests/e2e/ros2_topics.py, no ROS) connects to a running graph and
//! (a) finds exactly the node (`NN`) and publisher (`MP`) liveliness tokens rmw_zenoh's
//! docs/design.md prescribes, (b) receives CDR PointCloud2 samples on the exact key
//! expression and decodes them to the points the graph logged, (c) finds rmw_zenoh's
//! 33-byte attachment (seq from 1, timestamp, GID = XXH3-128 of the MP token). And the
//! reverse: Python publishes PointCloud2 samples as rmw_zenoh would, and a `ros2.subscribe`
//! link feeds `jsonl-sink`. The expected strings are written out here, not computed with
//! the runtime's code.
//!
//! Needs `$RUNTIME_PYTHON` with `zenoh` (eclipse-zenoh 1.10.2) and `xxhash`; without them
//! the tests are skipped with a message, unless `RUNTIME_REQUIRE_ZENOH_PY=1`.

use e2e_tests::*;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

const POINTCLOUD2: &str = "sensor_msgs::msg::dds_::PointCloud2_/RIHS01_9198cabf7da3796ae6fe19c4cb3bdd3525492988c70522628af5daa124bae2b5";

fn python_with_zenoh() -> Option<String> {
    python_or_skip(
        "import zenoh, xxhash",
        "pip install eclipse-zenoh==1.10.2 xxhash",
        "RUNTIME_REQUIRE_ZENOH_PY",
    )
}

fn script() -> String {
    root()
        .join("tests/e2e/ros2_topics.py")
        .display()
        .to_string()
}

/// A graph listening on a free port for the Python peer; `LOG` in its nodes stands for
/// `log`, a file in its own folder.
struct Rig {
    _dir: tempfile::TempDir,
    python: String,
    port: u16,
    log: std::path::PathBuf,
    graph: std::path::PathBuf,
}

impl Rig {
    /// `body`: the graph's nodes (and its `ros2:` section) below `nodes:`. `None` (the
    /// test skips) without a Python that has zenoh.
    fn new(name: &str, body: &str) -> Option<Rig> {
        let python = python_with_zenoh()?;
        let (dir, [log]) = scratch(["log.jsonl"]);
        let port = free_port();
        let text = format!(
            "name: {name}\nzenoh: {{ listen: [tcp/127.0.0.1:{port}] }}\nnodes:{}",
            body.replace("LOG", &log.display().to_string())
        );
        let graph = graph(dir.path(), &format!("{name}.yaml"), &text);
        Some(Rig {
            _dir: dir,
            python,
            port,
            log,
            graph,
        })
    }

    /// tests/e2e/ros2_topics.py `mode`, connected to the graph.
    fn python(&self, mode: &str, args: &[&str]) -> std::process::Output {
        let endpoint = format!("tcp/127.0.0.1:{}", self.port);
        Command::new(&self.python)
            .args([script().as_str(), mode, &endpoint])
            .args(args)
            .output()
            .unwrap()
    }
}

/// One JSON value per line of the process's stdout.
fn json_lines(o: &std::process::Output) -> Vec<serde_json::Value> {
    stdout(o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Start the graph; return it with the Zenoh id the bridge announced (read from stderr,
/// which a thread keeps draining into the returned channel's string).
fn start(g: &Path) -> (std::process::Child, String, std::thread::JoinHandle<String>) {
    let mut child = spawn(runtime().arg("run").arg(g));
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if let Some(i) = line.find("(Zenoh id ") {
                let zid = line[i + 10..].trim_end_matches(')').to_string();
                let _ = tx.send(zid);
            }
            all += &line;
            all.push('\n');
        }
        all
    });
    let zid = match rx.recv_timeout(Duration::from_secs(30)) {
        Ok(z) => z,
        Err(_) => {
            child.kill().ok();
            panic!(
                "the graph never announced its ROS node:\n{}",
                reader.join().unwrap()
            );
        }
    };
    (child, zid, reader)
}

fn finish(mut child: std::process::Child, reader: std::thread::JoinHandle<String>) -> String {
    let status = wait_for_exit(&mut child, 60);
    let mut out = String::new();
    if let Some(mut o) = child.stdout.take() {
        std::io::Read::read_to_string(&mut o, &mut out).ok();
    }
    let err = reader.join().unwrap();
    assert!(
        status.is_some_and(|s| s.success()),
        "graph failed ({status:?}):\n{out}{err}"
    );
    err
}

#[test]
fn a_zenoh_peer_sees_the_topic_tokens_and_clouds_as_rmw_zenoh_writes_them() {
    let Some(rig) = Rig::new(
        "rospub",
        r#"
  source:
    plugin: cloud-source
    rate_hz: 10
    config: { frames: 60, seed: 3 }
  log:
    plugin: jsonl-sink
    inputs: { in: source/cloud }
    config: { path: LOG }
ros2:
  domain_id: 3
  namespace: /radar
  node_name: runtime
  qos: { depth: 5 }
  publish:
    - { from: source/cloud, topic: points }
"#,
    ) else {
        return;
    };
    let (child, zid, reader) = start(&rig.graph);
    let key = format!("3/radar/points/{POINTCLOUD2}");
    let nn = format!("@ros2_lv/3/{zid}/0/0/NN/%/%radar/runtime");
    let mp =
        format!("@ros2_lv/3/{zid}/0/1/MP/%/%radar/runtime/%radar%points/{POINTCLOUD2}/::,5:,:,:,,");
    let py = rig.python("listen", &[&key, &nn, &mp]);
    let err = finish(child, reader);
    assert!(py.status.success(), "python: {}\n{err}", all(&py));
    assert!(
        err.contains("published 60 messages on /radar/points"),
        "{err}"
    );

    let logged = read_jsonl(&rig.log);
    assert_eq!(logged.len(), 60);
    let samples = json_lines(&py);
    // Python connects while the source runs: it may miss the first frames, not the rest.
    assert!(
        samples.len() >= 20,
        "only {} samples: {}",
        samples.len(),
        all(&py)
    );
    let mut last_seq = 0;
    for s in &samples {
        // rmw_zenoh numbers a publisher's samples from 1: sample n is frame n - 1.
        let seq = s["seq"].as_u64().unwrap();
        assert!(
            seq > last_seq,
            "sequence numbers go up: {seq} after {last_seq}"
        );
        last_seq = seq;
        assert!(s["gid_checked"].as_bool().unwrap());
        let sent = s["source_timestamp"].as_i64().unwrap();
        assert!(
            sent > 1_600_000_000_000_000_000,
            "source timestamp {sent} is ns since 1970"
        );
        let frame = &logged[seq as usize - 1]["msg"];
        assert_eq!(s["stamp_ns"], frame["header"]["stamp_ns"]);
        assert_eq!(s["frame_id"], frame["header"]["frame_id"]);
        assert_eq!(
            s["fields"],
            serde_json::json!([
                ["x", 0, 7, 1],
                ["y", 4, 7, 1],
                ["z", 8, 7, 1],
                ["doppler", 12, 7, 1],
                ["power", 16, 7, 1]
            ])
        );
        let (got, want) = (
            s["points"].as_array().unwrap(),
            frame["points"].as_array().unwrap(),
        );
        assert_eq!(got.len(), want.len(), "seq {seq}");
        assert!(!got.is_empty());
        for (g, w) in got.iter().zip(want) {
            for (ros, ours) in [
                ("x", "x"),
                ("y", "y"),
                ("z", "z"),
                ("doppler", "v"),
                ("power", "power"),
            ] {
                let (a, b) = (g[ros].as_f64().unwrap(), w[ours].as_f64().unwrap());
                assert!(
                    (a - b).abs() <= 1e-6 * b.abs().max(1.0),
                    "seq {seq} {ros}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn a_pointcloud2_topic_published_as_rmw_zenoh_does_feeds_a_graph() {
    let Some(rig) = Rig::new(
        "rossub",
        r#"
  log:
    plugin: jsonl-sink
    inputs: { in: ros/points }
    config: { path: LOG }
ros2:
  subscribe:
    - { topic: /velodyne_points, as: ros/points, timeout_s: 8 }
"#,
    ) else {
        return;
    };
    let (child, zid, reader) = start(&rig.graph);
    let key = format!("0/velodyne_points/{POINTCLOUD2}");
    let ms =
        format!("@ros2_lv/0/{zid}/0/1/MS/%/%/runtime/%velodyne_points/{POINTCLOUD2}/::,10:,:,:,,");
    let py = rig.python("publish", &[&key, &ms, "5"]);
    let err = finish(child, reader);
    assert!(py.status.success(), "python: {}\n{err}", all(&py));
    assert!(
        err.contains("received 5 messages on /velodyne_points into `ros/points`"),
        "{err}"
    );
    let sent = json_lines(&py);
    let logged = read_jsonl(&rig.log);
    assert_eq!(
        seqs(&logged),
        vec![1, 2, 3, 4, 5],
        "seq is the attachment's"
    );
    for (s, l) in sent.iter().zip(&logged) {
        let msg = &l["msg"];
        assert_eq!(msg["header"]["stamp_ns"], s["stamp_ns"]);
        assert_eq!(msg["header"]["frame_id"], "velodyne");
        let (got, want) = (
            msg["points"].as_array().unwrap(),
            s["points"].as_array().unwrap(),
        );
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            // (x, y, z, intensity, ring): intensity is the power, no doppler field.
            for (ours, i) in [("x", 0), ("y", 1), ("z", 2), ("power", 3)] {
                assert_eq!(g[ours].as_f64().unwrap(), w[i].as_f64().unwrap(), "{ours}");
            }
            assert_eq!(g["v"].as_f64().unwrap(), 0.0);
        }
    }
}

#[test]
fn check_names_the_key_of_a_bad_ros2_section() {
    let dir = tempfile::tempdir().unwrap();
    let g = graph(
        dir.path(),
        "bad.yaml",
        r#"
name: rosbad
nodes:
  source: { plugin: cloud-source, config: { frames: 1 } }
  log: { plugin: jsonl-sink, inputs: { in: source/cloud }, config: { path: out/x.jsonl } }
ros2:
  domain_id: 300
  publish:
    - { from: source/clod, topic: points }
    - { from: source/cloud, topic: 2d/points }
"#,
    );
    assert_fails_with(
        &runtime_on("check", &g, &[], 60),
        &[
            "ros2.domain_id: 300 is out of range: ROS 2 domain ids are 0..=232",
            "ros2.publish[0].from: node `source` has no output port `clod`",
            "ros2.publish[1].topic: `2d/points`: `2d` starts with a digit",
        ],
    );
}
