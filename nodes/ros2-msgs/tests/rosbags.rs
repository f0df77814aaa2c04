//! Our CDR and ROS 2 bags, read by `rosbags` (PyPI), an independent implementation:
//! tests/rosbags_check.py deserialises each message, compares it with what we encoded,
//! serialises it back and compares the bytes, parses our ros2msg definitions against the
//! Humble ones rosbags ships, and reads a bag written with `ros2_msgs::bag`.
//!
//! Python: `$RUNTIME_PYTHON` (default `python3`). If it cannot `import rosbags` the test
//! says so on stderr and passes, unless `RUNTIME_REQUIRE_ROSBAGS=1`, then it fails.

use ros2_msgs::{bag, cloud, defs, detections, markers};
use schemas::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

fn header(seq: u64, stamp_ns: u64, frame: &str) -> Header {
    Header {
        seq,
        stamp_ns,
        frame_id: frame.into(),
    }
}

fn cloud(t: u64) -> PointCloud {
    PointCloud {
        header: header(t, 1_700_000_000_000_000_000 + t * 50_000_000, "radar"),
        points: (0..5)
            .map(|i| {
                let f = i as f32 + t as f32 * 0.37;
                Point {
                    x: 0.1 * f,
                    y: -1.3 + f,
                    z: 1e-7 * f,
                    v: -0.25 * f,
                    power: 10.0 + f,
                }
            })
            .collect(),
    }
}

fn tracks(t: u64) -> Tracks {
    let track = |id: u32, class, state| Track {
        id,
        class,
        state,
        position: [1.1 * id as f32, 2.0 + t as f32, 0.9],
        velocity: [0.1, 0.0, 0.0],
        position_std: [0.2; 3],
        age: 4,
        hits: 3,
    };
    Tracks {
        header: header(t, 1_700_000_000_000_000_000 + t * 50_000_000, "radar"),
        tracks: vec![
            track(3, Class::Human, TrackState::Confirmed),
            track(12, Class::NonHuman, TrackState::Coasting),
            track(40, Class::Unknown, TrackState::Tentative),
        ],
    }
}

fn detections(t: u64) -> Detections {
    Detections {
        header: header(t, 1_700_000_000_000_000_000 + t * 50_000_000, "radar"),
        detections: vec![
            Detection {
                cluster_id: 0,
                class: Class::Human,
                score: 0.93,
                position: [1.0, 2.0, 0.8],
                extent: [0.4, 0.5, 1.7],
            },
            Detection {
                cluster_id: 7,
                class: Class::Drone,
                score: 0.51,
                position: [-3.3, 0.1, 2.2],
                extent: [0.3, 0.3, 0.1],
            },
        ],
    }
}

fn write_bag(path: &Path) {
    let file = std::fs::File::create(path).unwrap();
    let mut w = bag::write_options()
        .create(std::io::BufWriter::new(file))
        .unwrap();
    let mut ids = BTreeMap::new();
    let meta = BTreeMap::new();
    let links = [
        ("source/cloud", "PointCloud"),
        ("tracker/tracks", "Tracks"),
        ("classify/detections", "Detections"),
    ];
    let channels: Vec<u16> = links
        .iter()
        .map(|(link, schema)| bag::add_channel(&mut w, &mut ids, link, schema, &meta).unwrap())
        .collect();
    for t in 0..2 {
        let payloads = [
            encode(&cloud(t)).unwrap(),
            encode(&tracks(t)).unwrap(),
            encode(&detections(t)).unwrap(),
        ];
        for (i, ((_, schema), payload)) in links.iter().zip(payloads).enumerate() {
            let stamp = cloud(t).header.stamp_ns;
            let h = mcap::records::MessageHeader {
                channel_id: channels[i],
                sequence: t as u32,
                log_time: stamp,
                publish_time: stamp,
            };
            w.write_to_known_channel(&h, &bag::to_cdr(schema, 1, &payload).unwrap())
                .unwrap();
        }
    }
    w.finish().unwrap();
}

#[test]
fn rosbags_reads_our_cdr_and_bag() {
    let Some(python) = runtime_sdk::testing::python_or_skip(
        "import rosbags",
        "`pip install rosbags`",
        "RUNTIME_REQUIRE_ROSBAGS",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let write = |name: &str, ty: &str, cdr: Vec<u8>, json: String| {
        std::fs::write(d.join(format!("{name}.cdr")), cdr).unwrap();
        std::fs::write(d.join(format!("{name}.json")), json).unwrap();
        std::fs::write(d.join(format!("{name}.msg")), defs::ros2msg(ty).unwrap()).unwrap();
    };
    write(
        "cloud",
        cloud::TYPE,
        cloud::encode(&cloud(0)).unwrap(),
        serde_json::to_string(&cloud(0)).unwrap(),
    );
    write(
        "tracks",
        markers::TYPE,
        markers::encode(&tracks(0)).unwrap(),
        serde_json::to_string(&tracks(0)).unwrap(),
    );
    write(
        "detections",
        detections::TYPE,
        detections::encode(&detections(0)).unwrap(),
        serde_json::to_string(&detections(0)).unwrap(),
    );
    write_bag(&d.join("bag.mcap"));

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rosbags_check.py");
    let out = Command::new(&python).arg(&script).arg(d).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "rosbags disagrees:\n{stdout}");
    assert_eq!(
        stdout.matches("ok: ").count(),
        8,
        "every check ran:\n{stdout}"
    );
}
