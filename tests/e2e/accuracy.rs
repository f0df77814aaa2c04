//! Accuracy regression tests: the README's headline figures (simulated and real), each on
//! the README's own run (they take seconds), with a threshold just below what it gives
//! today, so that a change that breaks detection, classification or tracking fails CI.

use e2e_tests::*;
use std::path::Path;

/// Runs `graph` with `sets`; panics with the output on failure.
fn run(graph: &str, sets: &[String]) -> String {
    let o = run_with_timeout(&mut run_at_max(graph, sets), 600);
    assert!(o.status.success(), "{graph}: {}", all(&o));
    all(&o)
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// The `all` row of an evaluator's JSON report.
fn all_row(path: &Path) -> serde_json::Value {
    json(path)["rows"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone()
}

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no figure `{key}` in {v}"))
}

/// The node-id prefixes of graphs/eval-real.yaml's recordings.
const RECORDINGS: [&str; 5] = ["mars1", "mars3", "walk1", "walk6", "boxing1"];

/// A folder for a run's reports when the real recordings are there (None: skipped, said
/// on stderr; CI refuses the skip).
fn real_data_scratch() -> Option<tempfile::TempDir> {
    shared_data("radar-real").map(|_| tempfile::tempdir().unwrap())
}

/// `--set`s that send eval-real's JSON reports into `d`: `<n>-count.json` for every
/// recording, `<n>-detections.json`, `<n>-labelled.json` and `<n>-tracks.json` for MARS,
/// `<n>-detection-count.json` and `<n>-labelled-count.json` for RadHAR.
fn report_sets(d: &Path) -> Vec<String> {
    let report = |n: &str, key: &str, file: &str| {
        format!(
            "nodes.{n}-{key}={}",
            d.join(format!("{n}-{file}.json")).display()
        )
    };
    let mut sets = Vec::new();
    for n in RECORDINGS {
        sets.push(report(n, "count.config.report", "count"));
        if n.starts_with("mars") {
            sets.push(report(n, "detections.config.report", "detections"));
            sets.push(report(n, "labelled.config.report", "labelled"));
            sets.push(report(n, "tracks.config.report", "tracks"));
        } else {
            sets.push(report(
                n,
                "detection-count.config.report",
                "detection-count",
            ));
            sets.push(report(n, "labelled-count.config.report", "labelled-count"));
        }
    }
    sets
}

/// The `all` row of `<n>-<file>.json` (a detection-eval report) holds at least `exact`
/// exact frames and at most `err` mean error; `context` follows the row in the message.
fn assert_detection_row(d: &Path, n: &str, file: &str, exact: f64, err: f64, context: &str) {
    let det = all_row(&d.join(format!("{n}-{file}.json")));
    assert!(f(&det, "exact_ratio") >= exact, "{n}: {det}{context}");
    assert!(f(&det, "mean_error_m") <= err, "{n}: {det}");
}

#[test]
fn real_recordings_keep_their_readme_figures() {
    let Some(dir) = real_data_scratch() else {
        return;
    };
    let d = dir.path();
    let sets = report_sets(d);
    let out = run("graphs/eval-real.yaml", &sets);
    // (recording, exact-one-Human-detection share ≥, mean error ≤, Human ids ≤, one-track share ≥, coverage ≥)
    for (n, exact, err, ids, one, coverage) in THRESHOLDS_REAL {
        let count = json(&d.join(format!("{n}-count.json")));
        assert!(f(&count, "human_ids") <= ids, "{n}: {count}\n{out}");
        assert!(f(&count, "exact_ratio_after_start") >= one, "{n}: {count}");
        assert!(f(&count, "coverage") >= coverage, "{n}: {count}");
        assert_eq!(
            f(&count, "drone_ids"),
            0.0,
            "{n}: no Drone track on a recording of one person: {count}"
        );
        if n.starts_with("mars") {
            assert_detection_row(d, n, "detections", exact, err, "");
        }
    }
    for (n, exact, err) in THRESHOLDS_LABELLED {
        assert_detection_row(d, n, "labelled", exact, err, "");
    }
    for (n, classify, labelled) in THRESHOLDS_ONE_DETECTION {
        let own = json(&d.join(format!("{n}-detection-count.json")));
        let count = json(&d.join(format!("{n}-labelled-count.json")));
        assert!(f(&own, "exact_ratio") >= classify, "{n}: {own}");
        assert!(f(&count, "exact_ratio") >= labelled, "{n}: {count}");
        assert!(f(&count, "more_ratio") <= 0.03, "{n}: {count}");
        assert_eq!(f(&count, "drone_frames"), 0.0, "{n}: {count}");
    }
}

/// The robust feature set (README "Paper or robust features"): on MARS subject 3 read with
/// a wrong sensor block (raw intensity taken as dB, the radar declared 0.6 m higher) its
/// models still find the person, where the paper set's lose 17 points of exact frames.
/// Measured (exact / error): mars3 misconfigured 0.819 / 0.178 m, with the track's label
/// 0.923 / 0.186 m; mars1 as configured 0.793 / 0.213 m, with the track's label 0.871 /
/// 0.214 m; Human ids 1, coverage ≥ 0.99 on both.
#[test]
fn robust_features_hold_on_a_misconfigured_recording() {
    let Some(dir) = real_data_scratch() else {
        return;
    };
    let d = dir.path();
    let mut sets = vec![
        "nodes.mars3-source.config.sensor.power_units=db".to_string(),
        "nodes.mars3-source.config.sensor.height=1.6".to_string(),
    ];
    for n in RECORDINGS {
        sets.push(format!("nodes.{n}-features.config.set=robust"));
        sets.push(format!("nodes.{n}-classify.config.model=resnet-robust"));
    }
    sets.extend(report_sets(d));
    let out = run("graphs/eval-real.yaml", &sets);
    for (n, exact, err, labelled) in [("mars1", 0.78, 0.23, 0.86), ("mars3", 0.80, 0.19, 0.91)] {
        assert_detection_row(d, n, "detections", exact, err, &format!("\n{out}"));
        assert_detection_row(d, n, "labelled", labelled, err, "");
        let count = json(&d.join(format!("{n}-count.json")));
        assert_eq!(f(&count, "drone_ids"), 0.0, "{n}: {count}");
        assert!(
            f(&count, "human_ids") <= 2.0 && f(&count, "coverage") >= 0.97,
            "{n}: {count}"
        );
    }
}

/// Measured by this test's run; the README's "Accuracy on real recordings" has the same
/// run's figures.
/// Measured (exact / error / ids / one-track / coverage): mars1 0.886 / 0.206 m / 1 /
/// 1.000 / 1.000, mars3 0.943 / 0.180 m / 1 / 1.000 / 1.000, walk1 – / – / 1 / 1.000 /
/// 1.000, walk6 – / – / 1 / 1.000 / 1.000, boxing1 – / – / 1 / 1.000 / 1.000.
const THRESHOLDS_REAL: [(&str, f64, f64, f64, f64, f64); 5] = [
    ("mars1", 0.87, 0.22, 1.0, 0.98, 0.98),
    ("mars3", 0.93, 0.19, 1.0, 0.98, 0.98),
    ("walk1", 0.0, 9.0, 1.0, 0.98, 0.98),
    ("walk6", 0.0, 9.0, 1.0, 0.98, 0.98),
    ("boxing1", 0.0, 9.0, 1.0, 0.98, 0.98),
];

/// The tracker's detections (a Noise cluster an established track stands on carries the
/// track's class, `take_noise`): (recording, exact share ≥, mean error ≤). Measured by this
/// test's run: mars1 0.898 / 0.209 m, mars3 0.950 / 0.183 m (classify's own: 0.886 /
/// 0.206 m, 0.943 / 0.180 m).
const THRESHOLDS_LABELLED: [(&str, f64, f64); 2] = [("mars1", 0.89, 0.22), ("mars3", 0.945, 0.19)];

/// RadHAR, one person: frames with exactly one Human detection, classify's and the
/// tracker's (≥). Measured: walk1 0.475 / 0.582, walk6 0.403 / 0.577, boxing1 0.616 /
/// 0.776; frames with more than one 2.3 / 1.8 / 1.7 % (tracker's), no Drone detection.
const THRESHOLDS_ONE_DETECTION: [(&str, f64, f64); 3] = [
    ("walk1", 0.46, 0.57),
    ("walk6", 0.39, 0.56),
    ("boxing1", 0.60, 0.76),
];

#[test]
fn simulated_tracking_keeps_its_readme_figures() {
    // The README's run itself (the paper's 210 scenarios × 360 frames, seed 2): ~5 s.
    let (dir, [report]) = scratch(["tracking.json"]);
    let sets = vec![
        "nodes.source.config.progress=false".to_string(),
        format!("nodes.eval.config.report={}", report.display()),
        format!(
            "nodes.eval-greedy.config.report={}",
            dir.path().join("greedy.json").display()
        ),
        format!("compare.json={}", dir.path().join("compare.json").display()),
    ];
    run("graphs/eval-tracking.yaml", &sets);
    let rows = json(&report)["rows"].as_array().unwrap().clone();
    let row = |name: &str| {
        rows.iter()
            .find(|r| r["scenario"] == name)
            .unwrap_or_else(|| panic!("no row {name}"))
            .clone()
    };
    let (all, human) = (row("all"), row("human"));
    let (mota, idf1, human_mota, human_err) = SIM_TRACKING;
    assert!(f(&all, "mota") >= mota, "{all}");
    assert!(f(&all, "idf1") >= idf1, "{all}");
    assert!(f(&human, "mota") >= human_mota, "{human}");
    assert!(f(&human, "mean_error_m") <= human_err, "{human}");
}

/// (MOTA all, IDF1 all, MOTA one walker, mean error one walker m); measured 0.710, 0.753,
/// 0.985, 0.037 m (with the tracker's id recovery; 0.707 / 0.664 without).
const SIM_TRACKING: (f64, f64, f64, f64) = (0.69, 0.73, 0.97, 0.045);

#[test]
fn simulated_clustering_keeps_its_readme_figures() {
    // The README's run itself (210 scenarios × 360 frames, seed 2): ~8 s.
    let (dir, [cmp]) = scratch(["compare.json"]);
    let sets = vec![
        format!("compare.json={}", cmp.display()),
        format!("compare.chart={}", dir.path().join("c.png").display()),
    ];
    run("graphs/compare-clustering.yaml", &sets);
    let v = json(&cmp);
    let rows = v["rows"].as_array().unwrap_or_else(|| panic!("{v}"));
    let acc = |candidate: &str| {
        let r = rows
            .iter()
            .find(|r| r["node"] == candidate)
            .unwrap_or_else(|| panic!("no {candidate} in {v}"));
        let figures = r["figures"].as_array().unwrap();
        let pair = figures
            .iter()
            .find(|p| p[0] == "accuracy")
            .unwrap_or_else(|| panic!("{r}"));
        pair[1].as_f64().unwrap()
    };
    let (dynamic, denoised) = SIM_CLUSTERING;
    assert!(acc("dynamic") >= dynamic, "{v}");
    assert!(acc("denoised-dynamic") >= denoised, "{v}");
}

/// Frame accuracy % of `dynamic-dbscan` and `denoise → dynamic-dbscan`; measured 67.8, 81.9.
const SIM_CLUSTERING: (f64, f64) = (67.0, 81.0);

#[test]
fn the_indoor_graph_tracks_the_walker_where_the_simulator_put_it() {
    // Not a comparison with another run: the tracks against the simulator's own truth.
    let (_dir, [log]) = scratch(["tracks.jsonl"]);
    run(
        "graphs/indoor.yaml",
        &[
            "zenoh.listen=[]".into(),
            "nodes.viewer.config.port=0".into(),
            format!("nodes.log.config.path={}", log.display()),
        ],
    );
    let lines = read_jsonl(&log);
    assert_eq!(lines.len(), 200);
    assert_tracking_the_indoor_walker(&lines, 20, 0.95);
}

#[test]
fn simulated_outdoor_lidar_keeps_its_readme_figures() {
    // The README's run of graphs/eval-lidar-real.yaml (held-out seed 2, HDL-64 at 1.73 m),
    // 30 frames per scene instead of 100 to keep CI short.
    let dir = tempfile::tempdir().unwrap();
    let report = |name: &str| dir.path().join(format!("{name}.json"));
    let mut sets = vec!["nodes.source.config.frames=30".to_string()];
    for name in ["fixed", "aware", "varied"] {
        sets.push(format!(
            "nodes.{name}-eval.config.report={}",
            report(name).display()
        ));
    }
    run("graphs/eval-lidar-real.yaml", &sets);
    let (fixed, varied) = (all_row(&report("fixed")), all_row(&report("varied")));
    let (precision, recall, fixed_precision) = SIM_OUTDOOR_LIDAR;
    assert!(f(&varied, "precision") >= precision, "{varied}");
    assert!(f(&varied, "recall") >= recall, "{varied}");
    // Side by side: today's room chain stays far behind on the street.
    assert!(f(&fixed, "precision") <= fixed_precision, "{fixed}");
}

/// graphs/eval-lidar-real.yaml with 30 frames per scene: mlp-varied's precision and recall
/// (at least), the fixed room chain's precision (at most). Measured 0.954, 0.898, 0.325
/// (the README's 100-frame run: 0.955, 0.910, 0.329).
const SIM_OUTDOOR_LIDAR: (f64, f64, f64) = (0.94, 0.88, 0.40);

/// The README's real-recording rows are `graphs/indoor-real.yaml`'s pipeline: every stage of
/// every recording in `graphs/eval-real.yaml` has the plugin and config of its stage there,
/// so tuning one graph and not the other fails here.
#[test]
fn eval_real_runs_the_stages_of_indoor_real() {
    let graph = |name: &str| -> serde_yaml::Value {
        let path = root().join("graphs").join(name);
        serde_yaml::from_str(&std::fs::read_to_string(&path).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    let (indoor, eval) = (graph("indoor-real.yaml"), graph("eval-real.yaml"));
    let null = serde_yaml::Value::Null;
    for stage in ["denoise", "cluster", "features", "classify", "track"] {
        let want = &indoor["nodes"][stage];
        assert!(want.is_mapping(), "indoor-real has no node `{stage}`");
        for n in RECORDINGS {
            let got = &eval["nodes"][format!("{n}-{stage}").as_str()];
            assert_eq!(got["plugin"], want["plugin"], "{n}-{stage}: plugin");
            let config = |v: &serde_yaml::Value| {
                if v["config"].is_null() {
                    null.clone()
                } else {
                    v["config"].clone()
                }
            };
            assert_eq!(
                config(got),
                config(want),
                "{n}-{stage}: config differs from indoor-real's `{stage}`"
            );
        }
    }
}
