//! Both kinds driven through the exported C declaration, as the runtime drives them.

use super::board::Board;
use super::live::{CFG, write_cfg};
use crate::frames::{self, QObject};
use runtime_sdk::abi::{ABI_VERSION, STATUS_END, STATUS_ERROR, STATUS_OK};
use runtime_sdk::schemas::{self, PointCloud};
use runtime_sdk::testing::{Kind, Plugin};
use std::time::{Duration, Instant};

fn kind(name: &str) -> Kind {
    let plugin = Plugin::new(crate::runtime_plugin_declaration);
    assert_eq!(plugin.abi_version(), ABI_VERSION);
    plugin.kind(name)
}

fn clouds(outputs: &[(u32, Vec<u8>)]) -> Vec<PointCloud> {
    outputs
        .iter()
        .map(|(port, bytes)| {
            assert_eq!(*port, 0);
            schemas::decode(bytes).unwrap()
        })
        .collect()
}

#[test]
fn the_library_declares_both_kinds_with_a_cloud_output() {
    for name in ["ti-mmwave", "ti-tlv-file"] {
        let k = kind(name);
        assert!(k.inputs().is_empty());
        assert_eq!(k.outputs(), [("cloud", "PointCloud", true)]);
        let docs = k.config_docs();
        assert!(docs.get("sensor").is_some() && docs.get("layout").is_some(), "{docs}");
    }
    let defaults = kind("ti-mmwave").config_defaults();
    assert_eq!((defaults["cli_baud"].as_u64(), defaults["data_baud"].as_u64()), (Some(115_200), Some(921_600)));
    assert_eq!(defaults["no_data_warn_s"].as_f64(), Some(5.0));
}

#[test]
fn config_errors_through_the_abi_name_the_key() {
    let err = kind("ti-mmwave").create(r#"{"data_port":"/dev/ttyUSB1","cfg":"a.cfg"}"#).unwrap_err();
    assert!(err.starts_with("config.cli_port: missing;"), "{err}");
    let err = kind("ti-mmwave").create(r#"{"cli_baud":"fast"}"#).unwrap_err();
    assert!(err.starts_with("config.cli_baud:"), "{err}");
    let err = kind("ti-tlv-file").create(r#"{"path":"x.dat","sensor":{"hieght":1}}"#).unwrap_err();
    assert!(err.starts_with("config.sensor.hieght") || err.contains("hieght"), "{err}");
}

#[test]
fn a_rejected_cfg_line_reaches_the_runtime_with_the_boards_error_and_line_number() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_cfg(&dir, CFG);
    let board = Board::start(|l| {
        Some(if l.starts_with("frameCfg") {
            "Error: Invalid usage of the CLI command\nError -1".into()
        } else {
            "Done".into()
        })
    });
    let config =
        serde_json::json!({"cli_port": board.cli_path, "data_port": board.data_path, "cfg": cfg, "cli_timeout_s": 1.0});
    let k = kind("ti-mmwave");
    let mut node = k.create(&config.to_string()).unwrap();
    let (status, err, _) = node.next().parts();
    assert_eq!(status, STATUS_ERROR);
    assert!(err.contains("profile.cfg:4: the board rejected `frameCfg 0 2 16 0 100 1 0`"), "{err}");
    assert!(err.contains("Error: Invalid usage of the CLI command | Error -1"), "{err}");
    drop(node);
}

#[test]
fn a_live_node_returns_promptly_without_data_and_stops_the_board_at_finish() {
    let dir = tempfile::tempdir().unwrap();
    let mut board = Board::obliging();
    let config =
        serde_json::json!({"cli_port": board.cli_path, "data_port": board.data_path, "cfg": write_cfg(&dir, CFG)});
    let k = kind("ti-mmwave");
    let mut node = k.create(&config.to_string()).unwrap();
    let (status, err, _) = node.next().parts(); // sends the cfg
    assert_eq!(status, STATUS_OK, "{err}");
    for _ in 0..5 {
        let t = Instant::now();
        let (status, _, outputs) = node.next().parts();
        assert_eq!((status, outputs.len()), (STATUS_OK, 0));
        assert!(t.elapsed() < Duration::from_millis(250), "next took {:?}: Ctrl-C would wait", t.elapsed());
    }
    board.send(&frames::sdk3(1, &[[1.0, 2.0, 0.0, 0.5]], &[150]).bytes());
    let t0 = Instant::now();
    let mut got = Vec::new();
    while got.is_empty() && t0.elapsed() < Duration::from_secs(5) {
        got = clouds(&node.next().parts().2);
    }
    assert_eq!(got[0].points.len(), 1);
    let (status, err, _) = node.finish().parts();
    assert_eq!(status, STATUS_OK, "{err}");
    assert_eq!(board.heard().last().map(String::as_str), Some("sensorStop"));
    drop(node);
}

#[test]
fn a_capture_file_replays_through_the_same_decoder_with_period_stamps() {
    let dir = tempfile::tempdir().unwrap();
    let o = QObject { doppler_idx: 2, peak_val: 99, x: 128, y: 512, z: 0, ..Default::default() };
    let capture =
        [&b"\x07garbage"[..], &frames::iwr1443(1, 7, &[o]).bytes(), &frames::iwr1443(2, 7, &[o, o]).bytes()].concat();
    let path = dir.path().join("capture.dat");
    std::fs::write(&path, capture).unwrap();
    let cfg = write_cfg(
        &dir,
        "channelCfg 15 5 0\nprofileCfg 0 77 7 7 58 0 0 68 1 256 5500 0 0 30\nframeCfg 0 1 16 0 50 1 0\n",
    );
    let config = serde_json::json!({"path": path, "cfg": cfg, "sensor": {"height": 2.0, "yaw": 90.0}});
    let k = kind("ti-tlv-file");
    let mut node = k.create(&config.to_string()).unwrap();
    let mut all = Vec::new();
    loop {
        let (status, err, outputs) = node.next().parts();
        all.extend(clouds(&outputs));
        match status {
            STATUS_OK => {}
            STATUS_END => break,
            _ => panic!("next failed: {err}"),
        }
    }
    assert_eq!(node.finish().parts().0, STATUS_OK);
    drop(node);
    assert_eq!(all.iter().map(|c| (c.header.seq, c.header.stamp_ns)).collect::<Vec<_>>(), [(0, 0), (1, 50_000_000)]);
    // Q7: (1, 4, 0) m in TI axes; yawed 90° left: (−4, 1); 2 m up.
    let p = all[1].points[1];
    assert!((p.x + 4.0).abs() < 1e-5 && (p.y - 1.0).abs() < 1e-5 && (p.z - 2.0).abs() < 1e-6, "{p:?}");
    // 2 Tx, 2 chirps × 16 loops / 2 Tx = 16 bins at 77 GHz, 65 µs: 2 bins.
    let resolution = 3e8 / (2.0 * 77e9 * 65e-6 * 16.0 * 2.0);
    assert!((f64::from(p.v) - 2.0 * resolution).abs() < 1e-5, "{}", p.v);
    assert!((p.power - 20.0).abs() < 1e-4, "10·log10(99 + 1)");
}
