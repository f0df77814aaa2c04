//! The `foxglove` node in a real graph run by the `runtime` binary: a Python Foxglove client
//! (nodes/foxglove/tests/foxglove_client.py) connects while the graph runs and decodes a
//! cloud, which must equal the same frame logged by `jsonl-sink`; and the config errors a
//! graph author sees from `check` and `run`, naming the key.
//!
//! The client half needs `$RUNTIME_PYTHON` with `websockets` and `protobuf`; without them
//! it is skipped with a message, unless `RUNTIME_REQUIRE_FOXGLOVE_CLIENT=1`.

use e2e_tests::*;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

fn fox_graph(dir: &Path, foxglove_config: &str, jsonl: &Path) -> PathBuf {
    graph(
        dir,
        "fox.yaml",
        &format!(
            r#"
name: fox
nodes:
  source:
    plugin: cloud-source
    rate_hz: 20
    config: {{ frames: 100, seed: 3 }}
  log:
    plugin: jsonl-sink
    inputs: {{ in: source/cloud }}
    config: {{ path: {} }}
  foxglove:
    plugin: foxglove
    inputs: {{ cloud: source/cloud }}
    config: {foxglove_config}
"#,
            jsonl.display()
        ),
    )
}

fn python_with_client() -> Option<String> {
    python_or_skip(
        "import websockets.sync.client, google.protobuf",
        "websockets and protobuf",
        "RUNTIME_REQUIRE_FOXGLOVE_CLIENT",
    )
}

#[test]
fn a_foxglove_client_decodes_the_clouds_of_a_running_graph() {
    let Some(python) = python_with_client() else {
        return;
    };
    let (dir, [jsonl]) = scratch(["cloud.jsonl"]);
    let g = fox_graph(dir.path(), "{ port: 0 }", &jsonl);
    let mut child = spawn(runtime().arg("run").arg(&g));
    // The URL (with the port the OS chose) is on stderr; keep reading both pipes so that
    // neither fills.
    let stderr = child.stderr.take().unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let out_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stdout, &mut v).ok();
        v
    });
    let (url_tx, url_rx) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            // The node's log line: `… INFO node{id=foxglove}: foxglove: ws://… (…)`.
            if let Some(url) = line
                .split_once("foxglove: ws://")
                .and_then(|(_, r)| r.split(' ').next())
                .map(|r| format!("ws://{r}"))
            {
                url_tx.send(url).ok();
            }
            all += &line;
            all.push('\n');
        }
        all
    });
    let url = url_rx.recv_timeout(Duration::from_secs(60));
    let client = url.as_ref().ok().map(|url| {
        Command::new(&python)
            .arg(root().join("nodes/foxglove/tests/foxglove_client.py"))
            .args([url.as_str(), "/cloud"])
            .output()
            .unwrap()
    });
    let status = wait_for_exit(&mut child, 60);
    let log = reader.join().unwrap();
    let stdout = String::from_utf8_lossy(&out_reader.join().unwrap()).into_owned();
    assert!(url.is_ok(), "no `foxglove: ws://…` line: {log}");
    assert!(status.is_some_and(|s| s.success()), "{stdout}{log}");
    let client = client.unwrap();
    assert!(
        client.status.success(),
        "client: {}",
        String::from_utf8_lossy(&client.stderr)
    );
    let seen: serde_json::Value = serde_json::from_slice(&client.stdout).unwrap();
    let cloud = &seen["/cloud"];
    let stamp_ns = cloud["timestamp"][0].as_u64().unwrap() * 1_000_000_000
        + cloud["timestamp"][1].as_u64().unwrap();

    // The frame with that stamp, as jsonl-sink logged it from the same link.
    let logged = std::fs::read_to_string(&jsonl).unwrap();
    let frame: serde_json::Value = logged
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .find(|v| v["msg"]["header"]["stamp_ns"].as_u64() == Some(stamp_ns))
        .unwrap_or_else(|| panic!("no logged frame with stamp {stamp_ns}"));
    let want: Vec<[f32; 5]> = frame["msg"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| ["x", "y", "z", "v", "power"].map(|k| p[k].as_f64().unwrap() as f32))
        .collect();
    let got: Vec<[f32; 5]> = serde_json::from_value(cloud["points"].clone()).unwrap();
    assert!(!want.is_empty());
    assert_eq!(got, want, "the client's points are the graph's");
    assert_eq!(cloud["frame_id"], frame["msg"]["header"]["frame_id"]);
}

#[test]
fn foxglove_config_errors_name_the_key() {
    let (dir, [jsonl]) = scratch(["cloud.jsonl"]);

    let g = fox_graph(dir.path(), "{ bind: 0.0.0.0 }", &jsonl);
    let out = runtime_on("check", &g, &[], 60);
    assert_fails_with(&out, &["config.bind", "allow_remote: true"]);

    let g = fox_graph(dir.path(), "{ bind: my-laptop }", &jsonl);
    let text = all(&runtime_on("check", &g, &[], 60));
    assert!(text.contains("`my-laptop` is not an IP address"), "{text}");

    let g = fox_graph(dir.path(), "{ port: 70000 }", &jsonl);
    let text = all(&runtime_on("check", &g, &[], 60));
    assert!(
        text.contains("config.port") && text.contains("70000"),
        "{text}"
    );

    // A port that is taken only shows when the server starts: at `run`.
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port();
    let g = fox_graph(dir.path(), &format!("{{ port: {port} }}"), &jsonl);
    assert_fails_with(
        &runtime_on("run", &g, &[], 60),
        &[&format!(
            "config.port: port {port} on 127.0.0.1 is already in use"
        )],
    );
}
