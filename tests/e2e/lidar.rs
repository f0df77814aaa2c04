//! `graphs/lidar.yaml` end to end: the simulated scene gives a tracked person, and the
//! same graph takes a real VLP-16 capture through `lidar-file`.

use e2e_tests::*;
use std::path::Path;

fn run_lidar(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut cmd = runtime();
    cmd.args([
        "run",
        "graphs/lidar.yaml",
        "--speed",
        "max",
        "--set",
        "zenoh.listen=[]",
        "--set",
        "nodes.viewer.config.port=0",
    ])
    .arg("--set")
    .arg(format!("nodes.log.config.path={}", out.display()))
    .args(extra);
    run_with_timeout(&mut cmd, 120)
}

#[test]
fn the_lidar_graph_tracks_the_person_and_not_the_cart() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tracks.jsonl");
    let o = run_lidar(&out, &["--set", "nodes.source.config.frames=80"]);
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    let lines = read_jsonl(&out);
    assert_eq!(
        seqs(&lines),
        (0..80).collect::<Vec<_>>(),
        "one Tracks message per scan, in order"
    );
    // person-and-cart: after background learning (10 scans) and confirmation, one person
    // is tracked — and never the cart (the tracker keeps Human detections only).
    let late = &lines[40..];
    let with_person = late
        .iter()
        .filter(|l| {
            l["msg"]["tracks"]
                .as_array()
                .unwrap()
                .iter()
                .any(|t| t["class"] == "Human")
        })
        .count();
    assert!(
        with_person >= 35,
        "a person is tracked in {with_person} of the last 40 scans\n{text}"
    );
    for l in &lines {
        for t in l["msg"]["tracks"].as_array().unwrap() {
            assert_eq!(t["class"], "Human", "{t}");
        }
    }
    assert!(text.contains("xz-projection: 80 frames"), "{text}");
}

#[test]
fn the_lidar_graph_takes_a_real_vlp16_capture_through_lidar_file() {
    let pcap = root().join("../shared/data/velodyne_vlp16.pcap");
    if !pcap.exists() {
        eprintln!("skipped: {} is not here", pcap.display());
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tracks.jsonl");
    let path = format!("nodes.source.config.path={}", pcap.display());
    let o = run_lidar(
        &out,
        &[
            "--set",
            "nodes.source.plugin=lidar-file",
            "--set",
            &path,
            "--set",
            "nodes.cluster.inputs.cloud=ground/cloud",
        ],
    );
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    // The simulator's keys are dropped by the runtime when the plugin changes (a note), so
    // lidar-file has nothing to ignore.
    assert!(
        text.contains("is read as VelodynePcap")
            && !text.contains("ignoring config keys it does not have"),
        "{text}"
    );
    assert!(text.contains("nodes.source: plugin `lidar-sim` → `lidar-file`: the file's config for `lidar-sim` (scenario, frames, seed) is not used"), "{text}");
    assert!(text.contains("2 scans (2 partial), 19577 points"), "{text}");
    assert_eq!(
        seqs(&read_jsonl(&out)),
        vec![0, 1],
        "both scans went through the whole pipeline"
    );
}
