//! The node's server, read by a Foxglove WebSocket client written independently in Python
//! (tests/foxglove_client.py: `websockets` + `protobuf`, decoding with the schemas the
//! server advertises; subprotocol `foxglove.sdk.v1`, the SDK's name for
//! `foxglove.websocket.v1`). It must see serverInfo and the three channels, subscribe, and decode
//! a `foxglove.PointCloud` whose points are exactly the ones given to the node, and the
//! track and detection `foxglove.SceneUpdate`s.
//!
//! Python: `$RUNTIME_PYTHON` (default `python3`). If it cannot import `websockets` and
//! `google.protobuf`, the test says so on stderr and passes, unless
//! `RUNTIME_REQUIRE_FOXGLOVE_CLIENT=1`, then it fails.

use node_foxglove::{Foxglove, FoxgloveConfig};
use runtime_sdk::Node;
use runtime_sdk::schemas::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CLIENT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/foxglove_client.py");

fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: 1_700_000_000_250_000_000,
        frame_id: "radar".into(),
    }
}

fn cloud() -> PointCloud {
    PointCloud {
        header: header(1),
        points: (0..6)
            .map(|i| {
                let f = i as f32;
                Point {
                    x: 0.1 * f - 1.0,
                    y: 2.0 + f / 3.0,
                    z: 1e-7 * f,
                    v: -0.25 * f,
                    power: 10.0 + f,
                }
            })
            .collect(),
    }
}

fn tracks() -> Tracks {
    let t = |id, class, state| Track {
        id,
        class,
        state,
        position: [1.5, 3.0, 1.0],
        velocity: [0.5, 0.0, 0.0],
        ..Default::default()
    };
    Tracks {
        header: header(1),
        tracks: vec![
            t(7, Class::Human, TrackState::Confirmed),
            t(12, Class::Drone, TrackState::Coasting),
        ],
    }
}

fn detections() -> Detections {
    Detections {
        header: header(1),
        detections: vec![Detection {
            cluster_id: 2,
            class: Class::Human,
            score: 0.93,
            position: [1.25, 3.5, 0.75],
            extent: [0.5, 0.5, 1.5],
        }],
    }
}

#[test]
fn python_foxglove_client_decodes_cloud_tracks_and_detections() {
    let Some(python) = runtime_sdk::testing::python_or_skip(
        "import websockets.sync.client, google.protobuf",
        "`pip install websockets protobuf`",
        "RUNTIME_REQUIRE_FOXGLOVE_CLIENT",
    ) else {
        return;
    };

    let config = FoxgloveConfig {
        port: 0,
        ..Default::default()
    };
    let mut node = Foxglove::new(config).expect("starts on a free port");
    let mut child = Command::new(&python)
        .arg(CLIENT)
        .arg(node.live().url())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The server keeps no last message, so log until the client has one of each and exits.
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            break;
        }
        node.live().cloud(&cloud());
        node.live_mut().tracks(&tracks());
        node.live().detections(&detections());
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "client failed: {stderr}");
    let seen: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("client printed no JSON ({e}): {stderr}"));
    node.end();

    assert_eq!(seen["server_name"], "runtime");
    assert_eq!(seen["subprotocol"], "foxglove.sdk.v1");
    // Clients that offer only the old name (older Foxglove Studio releases) cannot connect.
    assert_eq!(seen["old_subprotocol_refused"], true);
    assert_eq!(seen["schemas"]["/cloud"], "foxglove.PointCloud");
    assert_eq!(seen["schemas"]["/tracks"], "foxglove.SceneUpdate");
    assert_eq!(seen["schemas"]["/detections"], "foxglove.SceneUpdate");

    let c = &seen["/cloud"];
    assert_eq!(c["frame_id"], "radar");
    assert_eq!(
        c["timestamp"],
        serde_json::json!([1_700_000_000u64, 250_000_000])
    );
    assert_eq!(c["stride"], 20);
    assert_eq!(
        c["fields"],
        serde_json::json!(["x", "y", "z", "doppler", "power"])
    );
    assert_eq!(c["offsets"], serde_json::json!([0, 4, 8, 12, 16]));
    let got: Vec<[f32; 5]> = serde_json::from_value(c["points"].clone()).unwrap();
    let want: Vec<[f32; 5]> = cloud()
        .points
        .iter()
        .map(|p| [p.x, p.y, p.z, p.v, p.power])
        .collect();
    assert_eq!(got, want, "points decoded bit for bit");

    let t = &seen["/tracks"]["entities"];
    assert_eq!(t[0]["id"], "track/7");
    assert_eq!(t[0]["texts"], serde_json::json!(["#7 human"]));
    assert_eq!(t[0]["cubes"], serde_json::json!([[1.5, 3.0, 1.0]]));
    assert_eq!(t[1]["id"], "track/12");
    assert_eq!(t[1]["spheres"], 1);
    assert_eq!(t[1]["texts"], serde_json::json!(["#12 drone (coasting)"]));
    assert_eq!(t[1]["frame_id"], "radar");

    let d = &seen["/detections"];
    assert_eq!(
        d["deletions"],
        serde_json::json!([[1, ""]]),
        "delete all, then the boxes"
    );
    assert_eq!(d["entities"][0]["id"], "detection/0");
    assert_eq!(
        d["entities"][0]["cubes"],
        serde_json::json!([[1.25, 3.5, 0.75]])
    );
    assert_eq!(d["entities"][0]["texts"], serde_json::json!(["human 0.93"]));
}
