//! The live source against a fake board on pseudo-terminals: the cfg exchange, decoded
//! frames with drops counted, silences, and the ways the stream ends.

use super::board::Board;
use crate::config::TiMmwaveConfig;
use crate::emit::Log;
use crate::frames;
use crate::live::Live;
use crate::tlv::Reason;
use runtime_sdk::schemas::PointCloud;
use std::time::{Duration, Instant};

pub const CFG: &str = "% test profile\nsensorStop\nflushCfg\nframeCfg 0 2 16 0 100 1 0\nsensorStart\n";

pub fn write_cfg(dir: &tempfile::TempDir, text: &str) -> std::path::PathBuf {
    let path = dir.path().join("profile.cfg");
    std::fs::write(&path, text).unwrap();
    path
}

fn config(board: &Board, cfg: std::path::PathBuf) -> TiMmwaveConfig {
    TiMmwaveConfig {
        cli_port: board.cli_path.clone(),
        data_port: board.data_path.clone(),
        cfg,
        cli_timeout_s: 1.0,
        ..Default::default()
    }
}

/// An obliging board and a live source on it with the profile `cfg` and the config
/// changed by `edit`, past its first poll (the cfg exchange).
fn started(dir: &tempfile::TempDir, cfg: &str, edit: impl FnOnce(&mut TiMmwaveConfig)) -> (Board, Live) {
    let board = Board::obliging();
    let mut c = config(&board, write_cfg(dir, cfg));
    edit(&mut c);
    let mut live = Live::open(c, Log::quiet()).unwrap();
    live.poll().unwrap();
    (board, live)
}

/// Polls until `n` clouds came or `limit` passed.
fn collect(live: &mut Live, n: usize, limit: Duration) -> Vec<PointCloud> {
    let t0 = Instant::now();
    let mut clouds = Vec::new();
    while clouds.len() < n && t0.elapsed() < limit {
        clouds.extend(live.poll().unwrap().expect("the stream goes on"));
    }
    clouds
}

fn frame(n: u32) -> Vec<u8> {
    frames::sdk3(n, &[[0.5, 2.0, -0.25, -1.5]], &[215]).bytes()
}

#[test]
fn the_board_gets_the_cfg_then_its_frames_decode_with_drops_counted() {
    let dir = tempfile::tempdir().unwrap();
    let mut board = Board::start(|l| {
        Some(if l == "sensorStop" { "Ignored: Sensor is already stopped\nDone".into() } else { "Done".into() })
    });
    let mut c = config(&board, write_cfg(&dir, CFG));
    c.sensor.height = 1.0;
    let mut live = Live::open(c, Log::quiet()).unwrap();
    assert!(live.poll().unwrap().unwrap().is_empty(), "configured, nothing streamed yet");
    assert_eq!(board.heard(), ["sensorStop", "flushCfg", "frameCfg 0 2 16 0 100 1 0", "sensorStart"]);
    let t0 = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() as u64;
    let cut = &frame(2)[..30];
    board.send(&[&b"\xff\xffjunk"[..], &frame(1), cut, &frame(3), &frame(4)].concat());
    let clouds = collect(&mut live, 3, Duration::from_secs(5));
    assert_eq!(clouds.iter().map(|c| c.header.seq).collect::<Vec<_>>(), [0, 1, 2]);
    let p = clouds[0].points[0];
    assert_eq!((p.x, p.y, p.z, p.v), (0.5, 2.0, 0.75, -1.5), "z from the floor: sensor.height added once");
    assert!((p.power - 21.5).abs() < 1e-5);
    assert!(clouds.iter().all(|c| c.header.stamp_ns >= t0 && c.header.frame_id == "radar"));
    let stats = live.stats().clone();
    assert_eq!((stats.garbage_bytes, stats.dropped.get(&Reason::Cut)), (6, Some(&(1, 30))));
    assert_eq!(stats.skipped_numbers, 1, "frame 2 never arrived whole");
    assert!(
        live.log.lines().iter().any(|l| l.ends_with(":2: Ignored: Sensor is already stopped")),
        "{:?}",
        live.log.lines()
    );
    let summary = live.finish();
    assert!(summary.contains("3 frames (3 points)") && summary.contains("1 cut"), "{summary}");
    assert!(summary.contains("stopped (Ctrl-C or the graph ended); sensorStop: Done"), "{summary}");
    assert_eq!(board.heard().last().map(String::as_str), Some("sensorStop"));
}

#[test]
fn without_data_polls_return_promptly_warn_once_and_note_the_resumption() {
    let dir = tempfile::tempdir().unwrap();
    let (mut board, mut live) = started(&dir, CFG, |c| c.no_data_warn_s = 0.3);
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_millis(700) {
        let t = Instant::now();
        assert!(live.poll().unwrap().unwrap().is_empty());
        assert!(t.elapsed() < Duration::from_millis(250), "a poll took {:?}", t.elapsed());
    }
    let warnings: Vec<_> = live.log.lines().iter().filter(|l| l.starts_with("no frame")).cloned().collect();
    assert_eq!(warnings.len(), 1, "one warning per silence: {warnings:?}");
    assert!(warnings[0].contains(&format!("`{}`", board.data_path)) && warnings[0].contains("nothing arrived"));
    assert!(warnings[0].contains("sensorStart") && warnings[0].contains("data_baud"), "{}", warnings[0]);
    board.send(&frame(1));
    assert_eq!(collect(&mut live, 1, Duration::from_secs(5)).len(), 1);
    assert!(live.log.lines().iter().any(|l| l.starts_with("frames resumed on")), "{:?}", live.log.lines());
    let summary = live.finish();
    assert!(summary.contains("1 silences of 0.3 s or more"), "{summary}");
}

#[test]
fn bytes_that_form_no_frame_are_told_apart_from_silence() {
    let dir = tempfile::tempdir().unwrap();
    let (mut board, mut live) = started(&dir, CFG, |c| c.no_data_warn_s = 0.2);
    board.send(&[0x55; 300]); // what a wrong baud rate looks like
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_millis(400) {
        live.poll().unwrap();
    }
    let warning = live.log.lines().iter().find(|l| l.starts_with("no frame")).cloned().unwrap();
    assert!(warning.contains("300 bytes arrived but formed no frame: a wrong `data_baud`"), "{warning}");
}

#[test]
fn timeout_s_and_max_frames_end_the_stream() {
    let dir = tempfile::tempdir().unwrap();
    let board = Board::obliging();
    let c = TiMmwaveConfig { timeout_s: 0.3, ..config(&board, write_cfg(&dir, CFG)) };
    let mut live = Live::open(c, Log::quiet()).unwrap();
    let t0 = Instant::now();
    while live.poll().unwrap().is_some() {
        assert!(t0.elapsed() < Duration::from_secs(3), "timeout_s did not end the stream");
    }
    assert!(t0.elapsed() >= Duration::from_millis(300));
    assert!(live.finish().contains("no frame for 0.3 s (timeout_s)"));

    let (mut board, mut live) = started(&dir, CFG, |c| c.max_frames = 2);
    board.send(&[frame(1), frame(2), frame(3)].concat());
    let mut clouds = Vec::new();
    while let Some(batch) = live.poll().unwrap() {
        clouds.extend(batch);
    }
    assert_eq!(clouds.len(), 2);
    assert!(live.finish().contains("max_frames 2 reached"));
}

#[test]
fn a_cfg_with_configdataport_moves_the_data_port_to_its_baud() {
    let dir = tempfile::tempdir().unwrap();
    let (mut board, mut live) = started(&dir, "configDataPort 460800 1\nsensorStart\n", |_| {});
    assert_eq!(board.heard(), ["configDataPort 460800 1", "sensorStart"]);
    board.send(&frame(9));
    assert_eq!(collect(&mut live, 1, Duration::from_secs(5)).len(), 1);
}

#[test]
fn ports_that_cannot_be_opened_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let board = Board::obliging();
    let c = TiMmwaveConfig { data_port: "/dev/does-not-exist".into(), ..config(&board, write_cfg(&dir, CFG)) };
    let err = Live::open(c, Log::quiet()).err().unwrap().0;
    assert!(err.starts_with("config.data_port: cannot open `/dev/does-not-exist` at 921600 baud"), "{err}");
    let c = TiMmwaveConfig { cfg: dir.path().join("missing.cfg"), ..config(&board, write_cfg(&dir, CFG)) };
    assert!(Live::open(c, Log::quiet()).err().unwrap().0.starts_with("config.cfg: cannot read"));
}
