//! The node adapters, driven through the exported C declaration as the runtime drives
//! them: recording-sink writes, jsonl-source replays, ti-csv-source and rostopic-source
//! read captures.

use runtime_sdk::abi::{ABI_VERSION, STATUS_END, STATUS_OK};
use runtime_sdk::schemas::{self, Class, GroundTruth, Header, Point, PointCloud, TruthObject};
use runtime_sdk::testing::{Instance, Kind, Plugin};

fn kind(name: &str) -> Kind {
    let plugin = Plugin::new(crate::runtime_plugin_declaration);
    assert_eq!(plugin.abi_version(), ABI_VERSION);
    plugin.kind(name)
}

/// Runs a source to its end: every output as (port index, payload).
fn drain_source(mut node: Instance) -> Vec<(u32, Vec<u8>)> {
    let (all, last) = node.drain(1_000_000);
    assert_eq!(last.status, STATUS_END, "next failed: {}", last.error);
    let finish = node.finish();
    assert_eq!(finish.status, STATUS_OK, "{}", finish.error);
    all
}

fn frame(seq: u64) -> (PointCloud, GroundTruth) {
    let header = Header { seq, stamp_ns: seq * 50_000_000, frame_id: "radar".into() };
    let points = vec![Point { x: 0.1 * seq as f32, y: 2.0, z: 1.0 / 3.0, v: -0.5, power: 17.25 }; 3];
    let truth = GroundTruth {
        header: header.clone(),
        scenario: "walk".into(),
        objects: vec![TruthObject { id: 1, class: Class::Human, position: [0.1, 2.0, 0.9], ..TruthObject::default() }],
        point_labels: vec![1, 1, -1],
    };
    (PointCloud { header, points }, truth)
}

#[test]
fn the_library_declares_four_kinds_with_their_ports() {
    let sink = kind("recording-sink");
    assert_eq!(sink.inputs(), [("cloud", "PointCloud", true), ("truth", "GroundTruth", false)]);
    let source = kind("jsonl-source");
    assert_eq!(source.outputs().len(), 2);
    assert_eq!(kind("ti-csv-source").outputs().len(), 1);
    let defaults = kind("ti-csv-source").config_defaults();
    assert_eq!(defaults["columns"]["v"], "Doppler");
    assert_eq!(defaults["columns"]["timestamp"], "auto");
    assert_eq!(defaults["max_points"], 100_000);
    assert_eq!(defaults["sensor"]["power_units"], "linear");
    let ros = kind("rostopic-source");
    assert_eq!(ros.outputs().len(), 1);
    let defaults = ros.config_defaults();
    assert_eq!((&defaults["sensor"]["axes"], &defaults["fields"]["power"]), (&"ros".into(), &"intensity".into()));
    let docs = ros.config_docs();
    assert!(docs["sensor"].as_str().unwrap().contains("axes ros"), "{docs}");
}

fn clouds_of(kind_name: &str, config: serde_json::Value) -> Vec<PointCloud> {
    let source = kind(kind_name);
    let node = source.create(&config.to_string()).unwrap();
    drain_source(node).iter().map(|(_, b)| schemas::decode(b).unwrap()).collect()
}

#[test]
fn every_source_puts_a_point_at_a_known_pose_where_the_sensor_block_says() {
    // Sensor 1.2 m up, turned 90° left (boresight along −x): a point 2 m ahead of it is
    // at (−2, 0, 1.2) in the pipeline frame.
    let dir = tempfile::tempdir().unwrap();
    let sensor = serde_json::json!({ "height": 1.2, "yaw": 90 });
    let close = |c: &[PointCloud]| {
        let p = c[0].points[0];
        (p.x + 2.0).abs() < 1e-5 && p.y.abs() < 1e-5 && (p.z - 1.2).abs() < 1e-5
    };

    let csv = dir.path().join("cap.csv");
    std::fs::write(&csv, "Frame #,# Obj,X,Y,Z,Doppler,Intensity\n1,1,0,2,0,0.5,100\n").unwrap();
    let clouds = clouds_of("ti-csv-source", serde_json::json!({ "path": csv, "sensor": sensor }));
    assert!(close(&clouds), "{:?}", clouds[0].points);
    assert!((clouds[0].points[0].power - 20.0).abs() < 1e-5, "linear 100 is 20 dB");

    let txt = dir.path().join("walk.txt");
    let block = "header:\n  stamp:\n    secs: 3\n    nsecs: 4\npoint_id: 0\nx: 2\ny: 0\nz: 0\nvelocity: 0.5\nintensity: 25\n---\n";
    std::fs::write(&txt, block).unwrap();
    let clouds =
        clouds_of("rostopic-source", serde_json::json!({ "path": txt, "sensor": sensor, "frame_id": "iwr1443" }));
    assert!(close(&clouds), "{:?}", clouds[0].points);
    assert_eq!(clouds[0].header, Header { seq: 0, stamp_ns: 3_000_000_004, frame_id: "iwr1443".into() });
    assert_eq!(clouds[0].points[0].power, 25.0);

    let jsonl = dir.path().join("rec.jsonl");
    std::fs::write(&jsonl, "{\"points\":[[0,2,0,0.5,17]]}\n").unwrap();
    let clouds = clouds_of("jsonl-source", serde_json::json!({ "path": jsonl, "sensor": sensor }));
    assert!(close(&clouds), "{:?}", clouds[0].points);
    assert_eq!(clouds[0].points[0].power, 17.0);
}

#[test]
fn recording_sink_output_replays_through_jsonl_source_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out/rec.jsonl");
    let sink = kind("recording-sink");
    let config = serde_json::json!({ "path": path, "progress_every": 0 }).to_string();
    let mut node = sink.create(&config).unwrap();
    let frames: Vec<_> = (0..4).map(frame).collect();
    // Truth of 0 before its cloud, the others after.
    let deliveries: Vec<(u32, &str, Vec<u8>)> =
        std::iter::once((1, "GroundTruth", schemas::encode(&frames[0].1).unwrap()))
            .chain(frames.iter().enumerate().flat_map(|(i, (c, t))| {
                let mut d = vec![(0, "PointCloud", schemas::encode(c).unwrap())];
                if i > 0 {
                    d.push((1, "GroundTruth", schemas::encode(t).unwrap()));
                }
                d
            }))
            .collect();
    for (port, schema, bytes) in &deliveries {
        let c = node.deliver_bytes(*port, schema, bytes);
        assert_eq!(c.status, STATUS_OK, "{}", c.error);
    }
    let c = node.finish();
    assert_eq!(c.status, STATUS_OK, "{}", c.error);
    drop(node);

    let source = kind("jsonl-source");
    let node = source.create(&serde_json::json!({ "path": path }).to_string()).unwrap();
    let outputs = drain_source(node);
    let clouds: Vec<PointCloud> =
        outputs.iter().filter(|(p, _)| *p == 0).map(|(_, b)| schemas::decode(b).unwrap()).collect();
    let truths: Vec<GroundTruth> =
        outputs.iter().filter(|(p, _)| *p == 1).map(|(_, b)| schemas::decode(b).unwrap()).collect();
    assert_eq!(clouds, frames.iter().map(|f| f.0.clone()).collect::<Vec<_>>());
    assert_eq!(truths, frames.iter().map(|f| f.1.clone()).collect::<Vec<_>>());
}

#[test]
fn sources_name_the_file_they_cannot_open_or_use() {
    let err = kind("jsonl-source").create(r#"{"path":"/nonexistent/rec.jsonl"}"#).unwrap_err();
    assert!(err.starts_with("config.path: cannot open /nonexistent/rec.jsonl for reading:"), "{err}");
    let err = kind("jsonl-source").create("{}").unwrap_err();
    assert!(err.starts_with("config.path: missing;"), "{err}");
    let err = kind("ti-csv-source").create(r#"{"max_pints":3}"#).unwrap_err();
    assert!(err.starts_with("config.max_pints: unknown field"), "{err}");
    let err = kind("rostopic-source").create(r#"{"path":"a.txt","sensor":{"roll":100}}"#).unwrap_err();
    assert!(err.starts_with("config.sensor.roll: must be within ±90 degrees"), "{err}");
    let err = kind("rostopic-source").create(r#"{"path":"/nonexistent/a.txt"}"#).unwrap_err();
    assert!(err.starts_with("config.path: cannot open /nonexistent/a.txt for reading:"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cap.csv");
    std::fs::write(&path, "Frame #,X,Y,Z,Velocity,Intensity\n1,1,1,1,1,1\n").unwrap();
    let err = kind("ti-csv-source").create(&serde_json::json!({ "path": path }).to_string()).unwrap_err();
    assert!(err.starts_with(&format!("{}: columns.v: `Doppler` not found;", path.display())), "{err}");
}

#[test]
fn ti_csv_source_emits_one_cloud_per_frame() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cap.csv");
    std::fs::write(&path, "Frame #,X,Y,Z,Velocity,Intensity\n1,1,1,1,1,1\n1,2,2,2,2,2\n2,0,0,0,0,0\n3,1,1,1,1,1\n")
        .unwrap();
    let source = kind("ti-csv-source");
    let config = serde_json::json!({ "path": path, "columns": { "v": "velocity" }, "frame_id": "iwr6843" });
    let node = source.create(&config.to_string()).unwrap();
    let clouds: Vec<PointCloud> = drain_source(node).iter().map(|(_, b)| schemas::decode(b).unwrap()).collect();
    let shape: Vec<(u64, usize, &str)> =
        clouds.iter().map(|c| (c.header.seq, c.points.len(), c.header.frame_id.as_str())).collect();
    assert_eq!(shape, vec![(0, 2, "iwr6843"), (1, 0, "iwr6843"), (2, 1, "iwr6843")]);
}

/// A two-frame TI CSV and its two skeleton rows (torso joints only).
fn kinect_pair(dir: &std::path::Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let radar = dir.join("radar.csv");
    std::fs::write(&radar, "Frame #,# Obj,X,Y,Z,Doppler,Intensity\n7,1,0,2,0,0.5,10\n8,1,0,2,0,0.5,10\n").unwrap();
    let kinect = dir.join("kinect.csv");
    std::fs::write(
        &kinect,
        "SpineBase_X,SpineMid_X,SpineShoulder_X,SpineBase_Y,SpineMid_Y,SpineShoulder_Y,SpineBase_Z,SpineMid_Z,SpineShoulder_Z\n\
         0.1,0.2,0.3,1.9,2.0,2.1,-0.3,0,0.3\n0,0,0,2,2,2,0,0,0\n",
    )
    .unwrap();
    (radar, kinect)
}

fn truths_of(config: serde_json::Value) -> Vec<GroundTruth> {
    let node = kind("kinect-truth").create(&config.to_string()).unwrap();
    drain_source(node).iter().map(|(_, b)| schemas::decode(b).unwrap()).collect()
}

#[test]
fn kinect_truth_is_the_torso_moved_by_the_offset_then_the_sensor_block() {
    let dir = tempfile::tempdir().unwrap();
    let (radar, kinect) = kinect_pair(dir.path());
    let radar = serde_json::json!({ "path": radar, "sensor": { "height": 1.0 } });
    let plain = truths_of(serde_json::json!({ "path": kinect, "radar": radar }));
    let moved = truths_of(serde_json::json!({ "path": kinect, "radar": radar, "offset": [-0.2, 0.05, 0.1] }));
    let at = |t: &[GroundTruth], i: usize| t[i].objects[0].position;
    let near = |p: [f32; 3], q: [f32; 3]| p.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-5);
    assert_eq!(plain.len(), 2);
    assert!(near(at(&plain, 0), [0.2, 2.0, 1.0]), "{:?}", at(&plain, 0));
    assert!(near(at(&moved, 0), [0.0, 2.05, 1.1]), "{:?}", at(&moved, 0));
    assert!(near(at(&moved, 1), [-0.2, 2.05, 1.1]), "{:?}", at(&moved, 1));
    assert_eq!((moved[1].header.seq, moved[1].scenario.as_str()), (1, "radar"));
}

#[test]
fn kinect_truth_refuses_a_bad_offset_or_extent_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let (radar, kinect) = kinect_pair(dir.path());
    let create = |extra: serde_json::Value| {
        let mut config = serde_json::json!({ "path": kinect, "radar": { "path": radar } });
        config.as_object_mut().unwrap().extend(extra.as_object().unwrap().clone());
        kind("kinect-truth").create(&config.to_string()).unwrap_err()
    };
    let err = create(serde_json::json!({ "offset": [0, 12, 0] }));
    assert_eq!(err, "config.offset: must be three finite distances within ±10 m, got [0.0, 12.0, 0.0]");
    let err = create(serde_json::json!({ "offset": [0, 0] }));
    assert!(err.starts_with("config.offset:"), "{err}");
    let err = create(serde_json::json!({ "extent": [0.5, 0, 1.8] }));
    assert!(err.starts_with("config.extent: must be three sizes > 0 m"), "{err}");
    let err = create(serde_json::json!({ "joints": ["Pelvis"] }));
    assert!(err.contains("no columns Pelvis_X/_Y/_Z"), "{err}");
}
