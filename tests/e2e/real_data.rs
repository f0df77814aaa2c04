//! `graphs/indoor-real.yaml` on real recordings (../shared/data/radar-real/, not in the
//! repo): one `--set nodes.source.config.path=F` runs it on any of them, exit 0, a track
//! log with a line per frame. Skipped with a message where the data is missing.

use e2e_tests::*;
use std::path::{Path, PathBuf};

fn real_dir() -> Option<PathBuf> {
    shared_data("radar-real")
}

/// Runs the real-data graph on `file`; returns the track log's lines and the output.
fn run_real(file: &Path, extra: &[&str]) -> (Vec<serde_json::Value>, String) {
    let (_dir, [log]) = scratch(["tracks.jsonl"]);
    let path = format!("nodes.source.config.path={}", file.display());
    let log_path = format!("nodes.log.config.path={}", log.display());
    let sets = [&OFFLINE[..], &[path.as_str(), log_path.as_str()], extra].concat();
    let mut cmd = run_at_max("graphs/indoor-real.yaml", &sets);
    let o = run_with_timeout(&mut cmd, 120);
    assert!(o.status.success(), "{}: {}", file.display(), all(&o));
    (read_jsonl(&log), all(&o))
}

#[test]
fn every_real_recording_runs_through_the_real_data_graph_with_only_its_path_set() {
    let Some(dir) = real_dir() else { return };
    let files = [
        ("mars/subject1_radar_data_test.csv", 2362),
        ("mars/subject3_radar_data_test.csv", 1769),
        ("radhar/train_walk_1.txt", 600),
        ("radhar/test_walk_6.txt", 603),
        ("radhar/test_boxing_1.txt", 599),
    ];
    for (name, frames) in files {
        let (tracks, out) = run_real(&dir.join(name), &[]);
        assert_eq!(
            tracks.len(),
            frames,
            "{name}: one Tracks line per radar frame\n{out}"
        );
        let source = if name.ends_with(".csv") {
            "ti-csv-source"
        } else {
            "rostopic-source"
        };
        assert!(
            out.contains(&format!("{source}: ")),
            "{name}: the reader is picked from the file\n{out}"
        );
        assert!(
            !out.contains("not plausible dB"),
            "{name}: the default power units fit\n{out}"
        );
    }
}

#[test]
fn a_ti_export_with_a_blank_intensity_header_runs_with_only_its_path_set() {
    let Some(dir) = real_dir() else { return };
    let text = std::fs::read_to_string(dir.join("mars/subject1_radar_data_test.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().replace(",Intensity,", ",,");
    let body: Vec<&str> = lines.take(3000).collect();
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("blank-intensity.csv");
    std::fs::write(&file, format!("{header}\n{}\n", body.join("\n"))).unwrap();
    let (tracks, out) = run_real(&file, &[]);
    assert!(tracks.len() > 50, "{out}");
    assert!(
        out.contains("column 6 has no header name and is read as power"),
        "{out}"
    );
}

#[test]
fn a_plugin_swap_starts_from_the_new_kinds_defaults() {
    // indoor.yaml's source is the simulator (frames: 200, scenario, seed): swapping it for
    // a file reader must not carry those keys over.
    let Some(dir) = real_dir() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("t.jsonl");
    let mut cmd = runtime();
    cmd.args(["run", "graphs/indoor-real.yaml", "--speed", "max"]);
    for kv in [
        "zenoh.listen=[]".to_string(),
        "nodes.viewer.config.port=0".into(),
        "nodes.source.plugin=rostopic-source".into(),
        format!(
            "nodes.source.config.path={}",
            dir.join("radhar/test_walk_6.txt").display()
        ),
        format!("nodes.log.config.path={}", log.display()),
    ] {
        cmd.args(["--set", &kv]);
    }
    let o = run_with_timeout(&mut cmd, 120);
    assert!(o.status.success(), "{}", all(&o));
    assert_all_has(
        &o,
        "nodes.source: plugin `radar-file` → `rostopic-source`: the file's config for `radar-file` (path, sensor) is not used",
    );
    assert_eq!(read_jsonl(&log).len(), 603);
}

#[test]
fn the_real_dataset_graph_keeps_every_frame_and_warns_when_a_join_buffer_drops_one() {
    // kinect-truth reads its whole file at once while the clusters pass three stages: at
    // --speed max the truths wait, and a buffer too small for the recording dropped
    // frames from the training set with only a count in the summary.
    if real_dir().is_none() {
        return;
    }
    let run = |extra: &[&str]| {
        let (_tmp, [csv]) = scratch(["features-real.csv"]);
        let path = format!("nodes.dataset.config.path={}", csv.display());
        let sets = [&[path.as_str()][..], extra].concat();
        let o = run_with_timeout(
            &mut run_at_max("graphs/dataset-features-real.yaml", &sets),
            120,
        );
        assert!(o.status.success(), "{}", all(&o));
        let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
        (rows, all(&o))
    };
    let (all_rows, out) = run(&[]);
    assert!(
        out.contains(&format!("{all_rows} rows from 2362 frames")),
        "every radar frame of subject 1 is in the set:\n{out}"
    );
    assert!(!out.contains("join buffer is full"), "{out}");
    let (rows, out) = run(&["nodes.dataset.config.max_pending=50"]);
    assert!(rows < all_rows, "{out}");
    let warning = "a join buffer is full (max_pending 50): the oldest waiting message was dropped before its partner came";
    assert!(out.contains(warning), "{out}");
}

#[test]
fn the_radhar_dataset_graph_labels_the_walker_by_its_track_and_leaves_trackless_frames_out() {
    if real_dir().is_none() {
        return;
    }
    let (_tmp, [csv]) = scratch(["features-radhar.csv"]);
    let path = format!("nodes.dataset.config.path={}", csv.display());
    let o = run_with_timeout(
        &mut run_at_max("graphs/dataset-features-radhar.yaml", &[path.as_str()]),
        120,
    );
    let out = all(&o);
    assert!(o.status.success(), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let labels: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap())
        .collect();
    let human = labels.iter().filter(|&&l| l == "1").count();
    // Measured: 376 rows from 588 of the 600 frames, 355 of them the walker's. The frames
    // before the walker's track is confirmed send no truth: their clusters are not rows.
    assert!(labels.len() >= 340, "{} rows\n{out}", labels.len());
    assert!(
        human * 10 >= labels.len() * 9,
        "{human} of {}\n{out}",
        labels.len()
    );
    assert!(out.contains("rows from 588 frames"), "{out}");
}
