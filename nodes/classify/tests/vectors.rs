//! `classify-vectors` on tiny linear models written here (width 6, classes non-human,
//! human): inference against hand-worked results, one run per frame, and the load-time
//! and per-frame checks of width and layout. Needs the ONNX Runtime `cargo build` installs.

mod common;
mod models;

use common::{ort_available, ort_scratch};
use models::{Linear, bias, reference, weights, write};
use node_classify::vectors::{ClassifyVectors, VectorsConfig};
use runtime_sdk::Node;
use runtime_sdk::schemas::{Class, ClusterVector, ClusterVectors, Header};
use std::path::Path;

const WIDTH: usize = 6;

fn names(width: usize) -> String {
    (0..width)
        .map(|i| format!("v{i}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn spec<'a>(width: usize) -> Linear<'a> {
    Linear {
        width,
        seq: None,
        classes: 2,
        w: weights(width, 2),
        b: bias(2),
        softmax: true,
        metadata: vec![
            ("features", names(width)),
            ("classes", "non-human,human".into()),
            ("width", width.to_string()),
            ("vector", "t6".into()),
        ],
    }
}

fn config(path: &Path, width: usize) -> VectorsConfig {
    VectorsConfig {
        model: path.display().to_string(),
        width,
        ..VectorsConfig::default()
    }
}

fn frame(seq: u64, rows: &[[f32; WIDTH]]) -> ClusterVectors {
    ClusterVectors {
        header: Header {
            seq,
            stamp_ns: 1,
            frame_id: "lidar".into(),
        },
        names: "t6".into(),
        width: WIDTH as u32,
        clusters: rows
            .iter()
            .enumerate()
            .map(|(i, v)| ClusterVector {
                cluster_id: i as i32 + 4,
                position: [i as f32, 2.0, 0.9],
                extent: [0.5, 0.4, 1.7],
                values: v.to_vec(),
            })
            .collect(),
    }
}

#[test]
fn scores_match_the_hand_worked_model_in_one_run_per_frame() {
    let Some(dir) = ort_scratch("scores") else {
        return;
    };
    let model = spec(WIDTH);
    let mut node = ClassifyVectors::new(config(&write(&dir, "m.onnx", &model), WIDTH)).unwrap();
    let rows = [
        [1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        [0.25, 0.5, 0.75, 1.0, 0.0, 0.5],
    ];
    let out = node.classify(&frame(7, &rows)).unwrap();
    assert_eq!(
        (out.header.seq, out.detections.len(), node.inference_calls()),
        (7, 3, 1)
    );
    for (d, row) in out.detections.iter().zip(&rows) {
        let want = reference(&model, row);
        let (best, p) = if want[1] > want[0] {
            (Class::Human, want[1])
        } else {
            (Class::NonHuman, want[0])
        };
        assert_eq!(d.class, best, "{row:?}: {want:?}");
        assert!((d.score as f64 - p).abs() < 1e-5, "{} vs {p}", d.score);
    }
    assert_eq!(
        (
            out.detections[1].cluster_id,
            out.detections[1].position,
            out.detections[1].extent
        ),
        (5, [1.0, 2.0, 0.9], [0.5, 0.4, 1.7])
    );
    // An empty frame is answered without running the model.
    assert!(node.classify(&frame(8, &[])).unwrap().detections.is_empty());
    assert_eq!(node.inference_calls(), 1);
}

#[test]
fn below_min_score_a_cluster_is_unknown_and_counted() {
    let Some(dir) = ort_scratch("min-score") else {
        return;
    };
    let model = spec(WIDTH);
    let rows = [
        [1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        [0.25, 0.5, 0.75, 1.0, 0.0, 0.5],
    ];
    let best: Vec<f64> = rows
        .iter()
        .map(|r| reference(&model, r).into_iter().fold(0.0, f64::max))
        .collect();
    // A threshold between the least and the most confident cluster.
    let mut sorted = best.clone();
    sorted.sort_by(f64::total_cmp);
    let threshold = ((sorted[0] + sorted[1]) / 2.0) as f32;
    let path = write(&dir, "m.onnx", &model);
    let mut node = ClassifyVectors::new(VectorsConfig {
        min_score: threshold,
        ..config(&path, WIDTH)
    })
    .unwrap();
    let out = node.classify(&frame(1, &rows)).unwrap();
    for (d, b) in out.detections.iter().zip(&best) {
        assert_eq!(
            d.class == Class::Unknown,
            *b < threshold as f64,
            "{d:?} best {b}"
        );
        assert!(
            (d.score as f64 - b).abs() < 1e-5,
            "the score is kept: {d:?}"
        );
    }
    assert_eq!((node.classified, node.unsure), (3, 1));
    let err = ClassifyVectors::validate(&VectorsConfig {
        min_score: 1.5,
        ..VectorsConfig::default()
    })
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "config.min_score: must be within 0..=1 (got 1.5)"
    );
}

#[test]
fn wrong_widths_and_layouts_are_refused_at_load_or_per_frame() {
    let Some(dir) = ort_scratch("checks") else {
        return;
    };
    let good = write(&dir, "m.onnx", &spec(WIDTH));
    let err = ClassifyVectors::new(config(&good, 1560)).err().unwrap().0;
    assert!(
        err.contains("width 6") && err.contains("config.width is 1560"),
        "{err}"
    );

    let refused = |path: &Path| ClassifyVectors::new(config(path, WIDTH)).err().unwrap().0;
    let mut no_width = spec(WIDTH);
    no_width.metadata.retain(|(k, _)| *k != "width");
    let mut no_layout = spec(WIDTH);
    no_layout.metadata.retain(|(k, _)| *k != "vector");
    let mut names_off = spec(WIDTH);
    names_off.metadata[0].1 = names(5);
    // Metadata says 6 but the graph's input takes 4.
    let mut graph_off = spec(4);
    graph_off.metadata = spec(WIDTH).metadata;
    for (file, model, expected) in [
        ("nw.onnx", no_width, "lacks `width`"),
        ("nl.onnx", no_layout, "lacks `vector`"),
        ("nn.onnx", names_off, "lists 5 names"),
        ("g.onnx", graph_off, "input `features` has width 4"),
    ] {
        let err = refused(&write(&dir, file, &model));
        assert!(err.contains(expected), "{file}: {err}");
    }

    let missing = refused(&dir.join("none.onnx"));
    assert!(missing.contains("no such file"), "{missing}");
    assert!(
        ClassifyVectors::validate(&VectorsConfig {
            width: 0,
            ..VectorsConfig::default()
        })
        .unwrap_err()
        .0
        .starts_with("config.width")
    );

    let mut node = ClassifyVectors::new(config(&good, WIDTH)).unwrap();
    let mut other = frame(3, &[[0.0; WIDTH]]);
    other.names = "xz52x30".into();
    let err = node.classify(&other).unwrap_err().0;
    assert!(
        err.contains("seq 3") && err.contains("`xz52x30`") && err.contains("takes `t6`"),
        "{err}"
    );
    let mut short = frame(4, &[[0.0; WIDTH]]);
    short.clusters[0].values.pop();
    let err = node.classify(&short).unwrap_err().0;
    assert!(err.contains("cluster 4 has 5 values"), "{err}");
}

#[test]
fn the_committed_mlp_loads_with_the_xz_projection_contract() {
    if !ort_available() {
        return;
    }
    let node =
        ClassifyVectors::new(VectorsConfig::default()).expect("models/mlp.onnx (train --vectors)");
    let m = node.model();
    assert_eq!((m.width, m.vector.as_deref()), (1560, Some("xz52x30")));
    let classes: Vec<Class> = m.classes.iter().map(|(_, c)| *c).collect();
    assert_eq!(classes, [Class::NonHuman, Class::Human]);
}
