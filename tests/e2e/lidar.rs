//! `graphs/lidar.yaml` end to end: the simulated scene gives a tracked person, and the
//! same graph takes a real VLP-16 capture through `lidar-file`.

use e2e_tests::*;
use std::path::Path;

/// Runs graphs/lidar.yaml with each of `sets` as a `--set`; it must succeed. Its output
/// text.
fn run_lidar(out: &Path, sets: &[&str]) -> String {
    let args: Vec<&str> = sets.iter().flat_map(|s| ["--set", s]).collect();
    let o = run_logged("graphs/lidar.yaml", out, &args, 120);
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    text
}

#[test]
fn the_lidar_graph_tracks_the_person_and_not_the_cart() {
    let (_dir, [out, truth]) = scratch(["tracks.jsonl", "truth.jsonl"]);
    let truth_path = format!("nodes.truth-log.config.path={}", truth.display());
    let text = run_lidar(
        &out,
        &[
            "nodes.source.config.frames=80",
            // The simulator's truth beside the tracks, to compare positions.
            "nodes.truth-log.plugin=jsonl-sink",
            "nodes.truth-log.inputs.in=source/truth",
            &truth_path,
        ],
    );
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
    // Where the truth puts them: a track within 0.5 m (x-y) of the person in the late
    // scans where one is tracked, never one within 1 m of the cart, and a track far from
    // both (measured: a 5-scan one at the room's edge, scans 39–43) in at most 5 scans.
    let truths = read_jsonl(&truth);
    assert_eq!(seqs(&truths), seqs(&lines), "a truth per scan");
    let xy = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let (mut on_person, mut stray) = (0, 0);
    for (l, t) in late.iter().zip(&truths[40..]) {
        let objects = t["msg"]["objects"].as_array().unwrap();
        let of = |class: &str| {
            let o: Vec<_> = objects.iter().filter(|o| o["class"] == class).collect();
            assert_eq!(o.len(), 1, "one {class} in person-and-cart: {t}");
            xy(&o[0]["position"])
        };
        let (person, cart) = (of("Human"), of("NonHuman"));
        let tracks = l["msg"]["tracks"].as_array().unwrap();
        let near = |p: [f64; 2], to: [f64; 2], d: f64| dist(p, to) <= d;
        on_person += tracks
            .iter()
            .any(|tr| near(xy(&tr["position"]), person, 0.5)) as usize;
        stray += tracks
            .iter()
            .any(|tr| !near(xy(&tr["position"]), person, 0.5)) as usize;
        for tr in tracks {
            assert!(
                !near(xy(&tr["position"]), cart, 1.0),
                "track {tr} is on the cart at {cart:?}"
            );
        }
    }
    assert!(
        on_person >= 35,
        "a track within 0.5 m of the person in {on_person} of the last 40 scans\n{text}"
    );
    assert!(
        stray <= 5,
        "a track away from the person in {stray} of the last 40 scans\n{text}"
    );
    assert!(text.contains("xz-projection: 80 frames"), "{text}");
}

#[test]
fn the_lidar_graph_takes_a_real_vlp16_capture_through_lidar_file() {
    let Some(pcap) = shared_data("velodyne_vlp16.pcap") else {
        return;
    };
    let (_dir, [out]) = scratch(["tracks.jsonl"]);
    let path = format!("nodes.source.config.path={}", pcap.display());
    let text = run_lidar(
        &out,
        &[
            "nodes.source.plugin=lidar-file",
            &path,
            "nodes.cluster.inputs.cloud=ground/cloud",
        ],
    );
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

/// `graphs/lidar-real.yaml` with its outputs in `dir`; it must succeed. Its output text.
fn run_lidar_real(dir: &Path, extra: &[&str]) -> String {
    let detections = format!(
        "nodes.detections-log.config.path={}",
        dir.join("detections.jsonl").display()
    );
    let tracks = format!(
        "nodes.log.config.path={}",
        dir.join("tracks.jsonl").display()
    );
    let sets = [&OFFLINE[..], &[detections.as_str(), tracks.as_str()], extra].concat();
    let o = run_with_timeout(&mut run_at_max("graphs/lidar-real.yaml", &sets), 180);
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    text
}

fn humans(line: &serde_json::Value) -> Vec<serde_json::Value> {
    line["msg"]["detections"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["class"] == "Human")
        .cloned()
        .collect()
}

#[test]
fn the_real_lidar_graph_runs_the_shared_capture_as_it_stands() {
    if shared_data("velodyne_vlp16.pcap").is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // The graph's default path is the shared capture: nothing to set but the outputs.
    let text = run_lidar_real(dir.path(), &[]);
    assert!(text.contains("2 scans (2 partial), 19577 points"), "{text}");
    assert!(text.contains("person-candidates: "), "{text}");
    let detections = read_jsonl(&dir.path().join("detections.jsonl"));
    assert_eq!(seqs(&detections), vec![0, 1], "a Detections line per scan");
    assert_eq!(
        seqs(&read_jsonl(&dir.path().join("tracks.jsonl"))),
        vec![0, 1]
    );
    // What the README reports for this capture (no labels: looked at by hand). A change
    // that makes the street's walls and posts people again fails here.
    let n: usize = detections.iter().map(|l| humans(l).len()).sum();
    assert!(
        n <= MAX_HUMANS_IN_SHARED_CAPTURE,
        "{n} Human detections\n{text}"
    );
}

/// Human detections `graphs/lidar-real.yaml` makes in the shared 2-scan VLP-16 capture
/// (README "LiDAR on real scenes").
const MAX_HUMANS_IN_SHARED_CAPTURE: usize = 1;

#[test]
fn the_real_lidar_graph_finds_the_simulated_street_walkers_with_the_source_swapped() {
    let dir = tempfile::tempdir().unwrap();
    let text = run_lidar_real(
        dir.path(),
        &[
            "nodes.source.plugin=lidar-sim",
            "nodes.source.config={scenario: street-walkers, frames: 20, seed: 3, preset: hdl64, sensor_height: 1.73}",
        ],
    );
    let detections = read_jsonl(&dir.path().join("detections.jsonl"));
    assert_eq!(detections.len(), 20, "{text}");
    // Seven people walk the street; within 25 m most frames see several of them.
    let near: Vec<usize> = detections
        .iter()
        .map(|l| {
            humans(l)
                .iter()
                .filter(|d| {
                    let p = d["position"].as_array().unwrap();
                    p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap()) <= 25.0
                })
                .count()
        })
        .collect();
    let mean = near.iter().sum::<usize>() as f64 / near.len() as f64;
    assert!(
        (2.0..=9.0).contains(&mean),
        "mean {mean} people within 25 m per frame: {near:?}\n{text}"
    );
}

/// A KITTI-format set the test writes: `frames` velodyne frames of a street (ground at
/// z = −1.73 m, KITTI's sensor height) with one person ahead in the camera's view and one
/// 56° to the right (outside it), their `label_2` files and one calibration file.
fn write_kitti_set(dir: &Path, frames: usize) {
    for sub in ["velodyne", "label_2"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    let mut points: Vec<[f32; 4]> = Vec::new();
    for i in 0..100 {
        for j in 0..70 {
            points.push([-5.0 + 0.3 * i as f32, -10.0 + 0.3 * j as f32, -1.73, 0.2]);
        }
    }
    for (px, py) in [(8.0f32, 1.0f32), (8.0, -12.0)] {
        for ring in 0..30 {
            for k in 0..12 {
                let a = std::f32::consts::PI * (0.25 + 0.5 * k as f32 / 11.0);
                let z = -1.70 + 1.7 * ring as f32 / 29.0;
                let r = if z > -0.25 { 0.1 } else { 0.22 };
                points.push([px - r * a.sin(), py + r * a.cos() * 1.2, z, 0.3]);
            }
        }
    }
    let bytes: Vec<u8> = points
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    // Camera x = −LiDAR y, y = −LiDAR z − 0.08, z = LiDAR x − 0.27; a box's location is its
    // bottom centre: the person at LiDAR (8, 1, −1.73) is at camera (−1, 1.65, 7.73).
    let labels = "Pedestrian 0.00 0 -0.1 600 150 640 250 1.75 0.6 0.5 -1.00 1.65 7.73 0.0\n\
                  Pedestrian 0.00 0 -0.9 10 150 40 250 1.75 0.6 0.5 12.00 1.65 7.73 0.0\n\
                  DontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10\n";
    for f in 0..frames {
        std::fs::write(dir.join(format!("velodyne/{f:06}.bin")), &bytes).unwrap();
        std::fs::write(dir.join(format!("label_2/{f:06}.txt")), labels).unwrap();
    }
    std::fs::write(
        dir.join("calib.txt"),
        "P2: 721.5 0 609.6 44.9 0 721.5 172.9 0.2 0 0 1 0.003\n\
         R0_rect: 1 0 0 0 1 0 0 0 1\n\
         Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\n",
    )
    .unwrap();
}

#[test]
fn a_kitti_format_set_is_scored_in_the_cameras_view_within_25_m() {
    let dir = tempfile::tempdir().unwrap();
    write_kitti_set(dir.path(), 3);
    let report = dir.path().join("eval.json");
    let mut cmd = runtime();
    cmd.args(["run", "graphs/eval-kitti.yaml", "--speed", "max"]);
    for kv in [
        format!(
            "nodes.source.config.path={}",
            dir.path().join("velodyne").display()
        ),
        format!(
            "nodes.source.config.labels={}",
            dir.path().join("label_2").display()
        ),
        format!(
            "nodes.source.config.calib={}",
            dir.path().join("calib.txt").display()
        ),
        format!("nodes.eval.config.report={}", report.display()),
        format!(
            "nodes.log.config.path={}",
            dir.path().join("d.jsonl").display()
        ),
    ] {
        cmd.args(["--set", &kv]);
    }
    let o = run_with_timeout(&mut cmd, 120);
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let all_row = v["rows"].as_array().unwrap().last().unwrap().clone();
    // One scored pedestrian per frame: the one at −56° is outside the view, DontCare has
    // no box (KITTI writes −1 dimensions).
    assert_eq!(all_row["frames"], 3, "{v}");
    assert_eq!(all_row["truth"], 3, "{v}");
    assert_eq!(all_row["outside_truth"], 3, "{v}");
    let bands: Vec<&str> = v["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["band"].as_str().unwrap())
        .collect();
    assert_eq!(bands, ["0-10", "10-20", "20-25"], "{v}");
    let near = &v["bands"][0];
    assert_eq!(
        near["tp"].as_u64().unwrap() + near["fn"].as_u64().unwrap(),
        3,
        "the person at 8.1 m is in 0-10: {v}"
    );
}
