//! The node adapters, driven through the exported C declaration as the runtime drives
//! them.

use runtime_sdk::abi::{ABI_VERSION, STATUS_END, STATUS_OK};
use runtime_sdk::schemas::{self, Class, GroundTruth, PointCloud};
use runtime_sdk::testing::{Instance, Kind, Plugin};
use std::path::Path;

fn kind(name: &str) -> Kind {
    let plugin = Plugin::new(crate::runtime_plugin_declaration);
    assert_eq!(plugin.abi_version(), ABI_VERSION);
    plugin.kind(name)
}

fn create(kind: Kind, config: &serde_json::Value) -> Result<Instance, String> {
    kind.create(&config.to_string())
}

/// Runs a source to its end: its clouds, or the error `next` reported.
fn run(name: &str, config: serde_json::Value) -> Result<Vec<PointCloud>, String> {
    let (clouds, truth) = run_with_truth(name, config)?;
    assert!(truth.is_empty(), "no truth without config.labels");
    Ok(clouds)
}

/// Runs a source to its end: its clouds and truths (in the order sent), or the error.
fn run_with_truth(
    name: &str,
    config: serde_json::Value,
) -> Result<(Vec<PointCloud>, Vec<GroundTruth>), String> {
    let (clouds, truth, err) = run_until_error(name, config)?;
    match err {
        Some(err) => Err(err),
        None => Ok((clouds, truth)),
    }
}

/// What a source sent before it ended, and the error it ended with, if any.
#[allow(clippy::type_complexity)]
fn run_until_error(
    name: &str,
    config: serde_json::Value,
) -> Result<(Vec<PointCloud>, Vec<GroundTruth>, Option<String>), String> {
    let mut node = create(kind(name), &config)?;
    let mut clouds = Vec::new();
    let mut truth = Vec::new();
    loop {
        let (status, err, outputs) = node.next().parts();
        for (port, bytes) in &outputs {
            match port {
                0 => clouds.push(schemas::decode::<PointCloud>(bytes).unwrap()),
                1 => truth.push(schemas::decode::<GroundTruth>(bytes).unwrap()),
                _ => panic!("no port {port}"),
            }
        }
        match status {
            STATUS_OK => {}
            STATUS_END => break Ok((clouds, truth, None)),
            _ => break Ok((clouds, truth, Some(err))),
        }
    }
}

fn kitti_file(dir: &Path, name: &str, points: usize) {
    let bytes: Vec<u8> = (0..points * 4)
        .flat_map(|i| (i as f32).to_le_bytes())
        .collect();
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// Adds a file `name` that `kind` cannot read to the folder `dir`, and plays the folder:
/// the error it ends with.
fn error_once_added(kind: &str, dir: &Path, name: &str, bytes: &[u8]) -> String {
    std::fs::write(dir.join(name), bytes).unwrap();
    run(kind, serde_json::json!({ "path": dir })).unwrap_err()
}

#[test]
fn source_kinds_each_with_one_cloud_output() {
    for name in [
        "velodyne-pcap",
        "velodyne-udp",
        "kitti-bin",
        "pcd",
        "lidar-file",
    ] {
        let k = kind(name);
        assert!(k.inputs().is_empty());
        let ports: Vec<(&str, &str)> = k.outputs().into_iter().map(|(n, s, _)| (n, s)).collect();
        if matches!(name, "kitti-bin" | "lidar-file") {
            // `truth` is sent only with config.labels.
            assert_eq!(
                ports,
                [("cloud", "PointCloud"), ("truth", "GroundTruth")],
                "{name}"
            );
        } else {
            assert_eq!(ports, [("cloud", "PointCloud")], "{name}");
        }
        let defaults = k.config_defaults();
        assert_eq!(defaults["frame_id"], "lidar");
    }
}

#[test]
fn kitti_frames_play_in_name_order_with_seq_stamps_and_the_frames_limit() {
    let dir = tempfile::tempdir().unwrap();
    kitti_file(dir.path(), "000001.bin", 3);
    kitti_file(dir.path(), "000000.bin", 2);
    kitti_file(dir.path(), "000002.bin", 0);
    let clouds = run(
        "kitti-bin",
        serde_json::json!({ "path": dir.path(), "frame_rate_hz": 4.0 }),
    )
    .unwrap();
    let summary: Vec<(u64, u64, usize)> = clouds
        .iter()
        .map(|c| (c.header.seq, c.header.stamp_ns, c.points.len()))
        .collect();
    assert_eq!(
        summary,
        [(0, 0, 2), (1, 250_000_000, 3), (2, 500_000_000, 0)]
    );
    assert_eq!(clouds[1].points[0].power, 3.0);
    let two = run(
        "kitti-bin",
        serde_json::json!({ "path": dir.path(), "frames": 2, "frame_id": "velo" }),
    )
    .unwrap();
    assert_eq!(two.len(), 2);
    assert_eq!(two[0].header.frame_id, "velo");

    let err = error_once_added("kitti-bin", dir.path(), "000003.bin", &[0u8; 17]);
    assert!(
        err.contains("000003.bin: 17 bytes is not a multiple of 16"),
        "{err}"
    );
}

#[test]
fn pcd_files_play_and_a_bad_one_names_itself() {
    let dir = tempfile::tempdir().unwrap();
    let pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
    std::fs::write(dir.path().join("a.pcd"), pcd).unwrap();
    let clouds = run("pcd", serde_json::json!({ "path": dir.path() })).unwrap();
    assert_eq!(clouds.len(), 1);
    assert_eq!((clouds[0].points[0].x, clouds[0].points[0].z), (1.0, 3.0));
    let err = error_once_added("pcd", dir.path(), "b.pcd", b"not a pcd");
    assert!(
        err.ends_with("b.pcd: no DATA line: not a PCD file, or its header is cut"),
        "{err}"
    );
}

#[test]
fn missing_or_absent_paths_are_config_errors_naming_them() {
    for name in ["velodyne-pcap", "kitti-bin", "pcd"] {
        let err = create(kind(name), &serde_json::json!({})).unwrap_err();
        assert!(err.starts_with("config.path: missing"), "{name}: {err}");
        let err = create(kind(name), &serde_json::json!({ "path": "/nonexistent/x" })).unwrap_err();
        assert!(
            err.starts_with("config.path: cannot ") && err.contains("/nonexistent/x"),
            "{name}: {err}"
        );
    }
    let err = create(
        kind("kitti-bin"),
        &serde_json::json!({ "path": "d", "loop": true }),
    )
    .unwrap_err();
    assert!(err.contains("unknown field `loop`"), "{err}");
}

#[test]
fn the_real_capture_through_the_node_gives_two_clouds() {
    let Some(path) = crate::pcap_source::build::shared_capture_path() else {
        return;
    };
    let clouds = run("velodyne-pcap", serde_json::json!({ "path": path })).unwrap();
    let counts: Vec<usize> = clouds.iter().map(|c| c.points.len()).collect();
    println!("velodyne-pcap clouds: {counts:?}");
    assert_eq!(clouds.len(), 2);
    assert_eq!(
        (clouds[1].header.seq, clouds[1].header.frame_id.as_str()),
        (1, "lidar")
    );
    let none = run(
        "velodyne-pcap",
        serde_json::json!({ "path": path, "emit_partial": false }),
    )
    .unwrap();
    assert!(none.is_empty(), "both scans of 1.1 turns are partial");
    let one = run(
        "velodyne-pcap",
        serde_json::json!({ "path": path, "frames": 1 }),
    )
    .unwrap();
    assert_eq!(one.len(), 1);
}

#[test]
fn velodyne_udp_config_errors_name_the_key() {
    let err = |config: serde_json::Value| create(kind("velodyne-udp"), &config).unwrap_err();
    assert_eq!(
        err(serde_json::json!({ "port": "x" })),
        "config.port: invalid type: string \"x\", expected u16"
    );
    assert_eq!(
        err(serde_json::json!({ "port": 70000 })),
        "config.port: invalid value: integer `70000`, expected u16"
    );
    assert_eq!(
        err(serde_json::json!({ "bind": "localhost" })),
        "config.bind: `localhost` is not an IP address; use 0.0.0.0 (every interface) or this host's address on the sensor's network"
    );
    assert_eq!(
        err(serde_json::json!({ "no_data_warn_s": -1 })),
        "config.no_data_warn_s: must be a number of seconds >= 0 (0 = off; at most a year) (got -1)"
    );
    assert_eq!(
        err(serde_json::json!({ "timeout_s": 1e12 })),
        "config.timeout_s: must be a number of seconds >= 0 (0 = off; at most a year) (got 1000000000000)"
    );
    assert_eq!(
        err(serde_json::json!({ "min_range": 5, "max_range": 2 })),
        "config.max_range: must be finite and > min_range (got 2 with min_range 5)"
    );
    assert!(
        err(serde_json::json!({ "model": "hdl32" }))
            .starts_with("config.model: unknown variant `hdl32`"),
        "{}",
        err(serde_json::json!({ "model": "hdl32" }))
    );
}

/// A loopback socket on a free port, held so that the port stays taken.
fn taken_port() -> (std::net::UdpSocket, u16) {
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = socket.local_addr().unwrap().port();
    (socket, port)
}

#[test]
fn velodyne_udp_says_which_port_is_in_use() {
    let (_held, port) = taken_port();
    let err = create(
        kind("velodyne-udp"),
        &serde_json::json!({ "bind": "127.0.0.1", "port": port }),
    )
    .unwrap_err();
    assert!(
        err.starts_with(&format!(
            "config.port: cannot receive on 127.0.0.1:{port}: the port is in use by another program"
        )),
        "{err}"
    );
}

#[test]
fn velodyne_udp_without_a_sensor_returns_promptly_and_ends_at_timeout_s() {
    // The simulator's keys left over from `--set nodes.source.plugin=velodyne-udp` are ignored.
    let config = serde_json::json!({
        "bind": "127.0.0.1", "port": 0, "no_data_warn_s": 0.1, "timeout_s": 0.4,
        "scenario": "person-and-cart", "seed": 2
    });
    let t0 = std::time::Instant::now();
    let clouds = run("velodyne-udp", config).unwrap();
    let took = t0.elapsed();
    assert!(clouds.is_empty());
    assert!(
        (std::time::Duration::from_millis(400)..std::time::Duration::from_secs(2)).contains(&took),
        "{took:?}"
    );
}

fn kitti_points(dir: &Path, name: &str, points: &[[f32; 3]]) {
    let bytes: Vec<u8> = points
        .iter()
        .flat_map(|p| [p[0], p[1], p[2], 0.5])
        .flat_map(f32::to_le_bytes)
        .collect();
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// A KITTI-like set: velodyne/, label_2/, calib/ with two frames.
fn kitti_set(dir: &Path) {
    for sub in ["velodyne", "label_2", "calib"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    // Frame 0: a pedestrian standing at camera (1.0, 1.6, 8.0), 1.8 m tall = LiDAR centre
    // (8.27, −1.0, −0.78); a car at LiDAR (20.27, 4.0, −0.83); a DontCare region (no box).
    kitti_points(
        &dir.join("velodyne"),
        "000000.bin",
        &[
            [8.27, -1.0, -0.78],
            [8.27, -1.0, 0.2],
            [20.27, 4.0, -0.5],
            [3.0, 3.0, 0.0],
        ],
    );
    std::fs::write(
        dir.join("label_2/000000.txt"),
        "Pedestrian 0.00 0 -0.20 712.40 143.00 810.73 307.92 1.80 0.60 0.80 1.00 1.60 8.00 0.30\n\
         Car 0.00 0 1.0 1 2 3 4 1.50 1.60 4.00 -4.00 1.50 20.00 0.00\n\
         DontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10\n",
    )
    .unwrap();
    // Frame 1: a cyclist (don't care) only.
    kitti_points(&dir.join("velodyne"), "000001.bin", &[[5.27, 2.0, -0.7]]);
    std::fs::write(
        dir.join("label_2/000001.txt"),
        "Cyclist 0 0 0 1 2 3 4 1.7 0.6 1.8 -2.0 1.5 5.0 0\n",
    )
    .unwrap();
    for frame in ["000000", "000001"] {
        std::fs::write(
            dir.join(format!("calib/{frame}.txt")),
            crate::kitti_labels::tests::IDEAL_CALIB,
        )
        .unwrap();
    }
}

#[test]
fn kitti_labels_come_out_as_truth_with_the_clouds_header_and_point_labels() {
    let dir = tempfile::tempdir().unwrap();
    kitti_set(dir.path());
    let config = serde_json::json!({
        "path": dir.path().join("velodyne"),
        "labels": dir.path().join("label_2"),
        "calib": dir.path().join("calib"),
        "frame_id": "velo",
    });
    for kind in ["kitti-bin", "lidar-file"] {
        let (clouds, truth) = run_with_truth(kind, config.clone()).unwrap();
        assert_eq!((clouds.len(), truth.len()), (2, 2), "{kind}");
        for (c, t) in clouds.iter().zip(&truth) {
            assert_eq!(c.header, t.header, "{kind}");
            assert_eq!(c.points.len(), t.point_labels.len());
        }
        let t = &truth[0];
        assert_eq!(t.header.frame_id, "velo");
        let ids: Vec<(u32, Class)> = t.objects.iter().map(|o| (o.id, o.class)).collect();
        assert_eq!(ids, [(1, Class::Human), (2, Class::NonHuman)], "{kind}");
        let p = t.objects[0].position;
        assert!(
            (p[0] - 8.27).abs() < 1e-5 && (p[1] + 1.0).abs() < 1e-5 && (p[2] + 0.78).abs() < 1e-5,
            "{p:?}"
        );
        let q = t.objects[1].position;
        assert!(
            (q[0] - 20.27).abs() < 1e-5 && (q[1] - 4.0).abs() < 1e-5,
            "{q:?}"
        );
        // The car lies along LiDAR y (ry = 0): extent 1.6 × 4.0 × 1.5.
        let e = t.objects[1].extent;
        assert!((e[0] - 1.6).abs() < 1e-5 && (e[1] - 4.0).abs() < 1e-5 && e[2] == 1.5);
        // Points: the pedestrian's centre, 0.98 m above it (out: half height 0.9 + 0.05),
        // the car, clutter.
        assert_eq!(t.point_labels, [1, -1, 2, -1], "{kind}");
        assert_eq!(truth[1].objects[0].class, Class::Unknown);
        assert_eq!(truth[1].point_labels, [1]);
    }
    // A wider margin takes the point above the pedestrian's head too.
    let mut wide = config.clone();
    wide["label_margin"] = serde_json::json!(0.1);
    let (_, truth) = run_with_truth("kitti-bin", wide).unwrap();
    assert_eq!(truth[0].point_labels, [1, 1, 2, -1]);
    // One calibration file for every frame.
    let mut one = config.clone();
    one["calib"] = serde_json::json!(dir.path().join("calib/000000.txt"));
    let (_, truth) = run_with_truth("kitti-bin", one).unwrap();
    assert_eq!(truth.len(), 2);
}

#[test]
fn kitti_truth_errors_name_the_key_or_the_file() {
    let dir = tempfile::tempdir().unwrap();
    kitti_set(dir.path());
    let velo = dir.path().join("velodyne");
    let labels = dir.path().join("label_2");
    let calib = dir.path().join("calib");
    let err = |config: serde_json::Value| create(kind("kitti-bin"), &config).unwrap_err();
    assert!(
        err(serde_json::json!({ "path": velo, "labels": labels }))
            .starts_with("config.calib: missing"),
    );
    assert!(
        err(serde_json::json!({ "path": velo, "calib": calib }))
            .starts_with("config.labels: missing"),
    );
    assert_eq!(
        err(
            serde_json::json!({ "path": velo, "labels": labels, "calib": calib, "label_margin": -0.1 })
        ),
        "config.label_margin: must be a distance >= 0 m (got -0.1)"
    );
    let e =
        err(serde_json::json!({ "path": velo, "labels": dir.path().join("nope"), "calib": calib }));
    assert!(e.starts_with("config.labels:") && e.contains("nope"), "{e}");
    let e = err(
        serde_json::json!({ "path": velo, "labels": labels, "calib": dir.path().join("nope") }),
    );
    assert!(e.starts_with("config.calib: cannot read"), "{e}");
    // lidar-file: labels only for .bin frames.
    let pcd = dir.path().join("a.pcd");
    std::fs::write(&pcd, "").unwrap();
    let e = create(
        kind("lidar-file"),
        &serde_json::json!({ "path": pcd, "labels": labels, "calib": calib }),
    )
    .unwrap_err();
    assert!(
        e.starts_with("config.labels: only KITTI .bin frames"),
        "{e}"
    );

    // A frame without its label file: the stream stops there, naming it; frame 0 went out.
    kitti_points(&velo, "000002.bin", &[[1.0, 0.0, 0.0]]);
    std::fs::write(
        calib.join("000002.txt"),
        crate::kitti_labels::tests::IDEAL_CALIB,
    )
    .unwrap();
    let config = serde_json::json!({ "path": velo, "labels": labels, "calib": calib });
    let (clouds, truth, e) = run_until_error("kitti-bin", config.clone()).unwrap();
    let e = e.unwrap();
    assert_eq!((clouds.len(), truth.len()), (2, 2));
    assert!(
        e.contains("000002.bin: frame 000002: cannot read its label file")
            && e.contains("label_2/000002.txt"),
        "{e}"
    );
    // A bad line names the file and line, and no unlabelled cloud goes out for it.
    std::fs::write(
        labels.join("000002.txt"),
        "Pedestrian 0 0 0 1 2 3 4 1.8 0.6 x 1 1.6 8 0\n",
    )
    .unwrap();
    let (clouds, _, e) = run_until_error("kitti-bin", config).unwrap();
    let e = e.unwrap();
    assert_eq!(clouds.len(), 2);
    assert!(
        e.contains("000002.txt: line 1: length l: `x` is not a number"),
        "{e}"
    );
}
