//! The node on the tiny models of tests/data (and variants written here): inference
//! against hand-worked results, batching, sequences, and the load-time checks.
//! Needs the ONNX Runtime library that `cargo build` installs (see README.md).

mod models;

use models::Linear;
use node_classify::library::Lookup;
use node_classify::{Classify, Config};
use runtime_sdk::Node;
use runtime_sdk::schemas::{Class, ClusterFeature, ClusterFeatures, FeatureSet, Header};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("node-classify-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The library this process uses; `None` (test skipped) only when the install was
/// turned off on purpose.
fn ort_available() -> bool {
    match Lookup::from_process(None).resolve() {
        Ok(_) => true,
        Err(why) if std::env::var("RUNTIME_NO_ORT_INSTALL").is_ok_and(|v| v == "1") => {
            eprintln!("skipped: RUNTIME_NO_ORT_INSTALL=1 and {why}");
            false
        }
        Err(why) => panic!("{why}"),
    }
}

fn config(model: &Path) -> Config {
    Config {
        model: model.display().to_string(),
        ..Config::default()
    }
}

fn load(model: &Path) -> Result<Classify, String> {
    Classify::new(config(model)).map_err(|e| e.0)
}

fn write_model(dir: &Path, name: &str, model: &Linear<'_>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, model.encode()).unwrap();
    path
}

fn frame(seq: u64, clusters: Vec<[f32; 10]>) -> ClusterFeatures {
    ClusterFeatures {
        header: Header {
            seq,
            stamp_ns: seq * 50_000_000,
            frame_id: "radar".into(),
        },
        clusters: clusters
            .into_iter()
            .enumerate()
            .map(|(i, values)| ClusterFeature {
                cluster_id: i as i32 + 1,
                values,
                ..Default::default()
            })
            .collect(),
        feature_set: FeatureSet::Paper,
    }
}

/// Five plausible clusters (position, extent, power, velocity, points, spread).
fn five() -> Vec<[f32; 10]> {
    vec![
        [0.5, 3.0, 1.2, 0.4, 0.3, 1.5, 18.0, 0.8, 12.0, 0.6],
        [-1.0, 4.5, 2.1, 0.2, 0.2, 0.2, 9.0, -2.5, 3.0, 3.1],
        [1.8, 2.2, 0.2, 0.1, 0.1, 0.1, 4.0, 0.0, 1.0, 0.0],
        [0.0, 6.0, 1.0, 0.6, 0.5, 1.7, 22.0, 1.2, 20.0, 0.9],
        [-2.0, 1.5, 2.5, 0.3, 0.3, 0.3, 11.0, 3.3, 5.0, 2.2],
    ]
}

fn assert_close(got: f32, want: f64, what: &str) {
    assert!(
        (got as f64 - want).abs() <= 1e-5,
        "{what}: got {got}, want {want}"
    );
}

fn class_of_index(i: usize) -> Class {
    [Class::Drone, Class::Human, Class::Noise][i]
}

fn best(scores: &[f64]) -> (usize, f64) {
    scores
        .iter()
        .copied()
        .enumerate()
        .fold(
            (0, f64::NEG_INFINITY),
            |b, (i, v)| if v > b.1 { (i, v) } else { b },
        )
}

#[test]
fn committed_models_match_the_generator() {
    for (name, bytes) in models::all() {
        let committed =
            std::fs::read(data(name)).unwrap_or_else(|e| panic!("tests/data/{name}: {e}"));
        assert!(
            committed == bytes,
            "tests/data/{name} differs from tests/models/mod.rs; run `cargo run --release -p node-classify --example make_test_models`"
        );
        assert!(bytes.len() < 4096, "{name}: {} bytes", bytes.len());
    }
}

#[test]
fn literal_results_worked_out_by_hand() {
    if !ort_available() {
        return;
    }
    let dir = scratch("literal");
    let zero = vec![0.0; 30];
    // z = b = (0, ln 2, ln 3) whatever the input: softmax = (1, 2, 3) / 6.
    let constant = Linear {
        w: zero.clone(),
        b: vec![0.0, 2f32.ln(), 3f32.ln()],
        metadata: vec![
            ("features", models::FEATURE_NAMES_TEXT.into()),
            ("classes", "drone,human,noise".into()),
        ],
        ..models::dense()
    };
    let mut node = load(&write_model(&dir, "constant.onnx", &constant)).unwrap();
    let out = node.classify(&frame(1, vec![[7.0; 10]])).unwrap();
    assert_eq!(out.detections.len(), 1);
    assert_eq!(out.detections[0].class, Class::Noise);
    assert_close(out.detections[0].score, 0.5, "P(noise)");

    // z_0 = (x_0 - mean_0) / std_0 with mean_0 = 1, std_0 = 2; x_0 = 1 + 2 ln 3 gives
    // z = (ln 3, 0, 0): softmax = (3, 1, 1) / 5, class drone, score 0.6.
    let mut w = zero;
    w[0] = 1.0;
    let mut mean = vec![0.0; 10];
    let mut std = vec![1.0; 10];
    mean[0] = 1.0;
    std[0] = 2.0;
    let normalised = Linear {
        w,
        b: vec![0.0; 3],
        metadata: vec![
            ("features", models::FEATURE_NAMES_TEXT.into()),
            ("classes", "drone,human,noise".into()),
            ("mean", models::join(&mean)),
            ("std", models::join(&std)),
        ],
        ..models::dense()
    };
    let mut node = load(&write_model(&dir, "normalised.onnx", &normalised)).unwrap();
    let mut x = [0.0; 10];
    x[0] = 1.0 + 2.0 * 3f32.ln();
    let out = node.classify(&frame(1, vec![x])).unwrap();
    assert_eq!(out.detections[0].class, Class::Drone);
    assert_close(out.detections[0].score, 0.6, "P(drone)");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dense_model_matches_the_reference_for_a_batch_of_five() {
    if !ort_available() {
        return;
    }
    let mut node = load(&data("dense.onnx")).unwrap();
    let clusters = five();
    let features = frame(42, clusters.clone());
    let out = node.classify(&features).unwrap();
    assert_eq!(out.header, features.header);
    assert_eq!(out.detections.len(), 5);
    assert_eq!(node.inference_calls(), 1, "one session.run per frame");
    let spec = models::dense();
    for (d, (c, raw)) in out
        .detections
        .iter()
        .zip(features.clusters.iter().zip(&clusters))
    {
        let want = models::reference(&spec, raw);
        let (i, p) = best(&want);
        assert_eq!(
            d.class,
            class_of_index(i),
            "cluster {}: {want:?}",
            c.cluster_id
        );
        assert_close(d.score, p, "score");
        assert_eq!(d.cluster_id, c.cluster_id);
        assert_eq!(d.position, [raw[0], raw[1], raw[2]]);
        assert_eq!(d.extent, [raw[3], raw[4], raw[5]]);
    }
    // Every class appears somewhere in a varied batch of this model? Not required; but
    // the scores must differ between clusters (the rows are not mixed up).
    let scores: Vec<f32> = out.detections.iter().map(|d| d.score).collect();
    assert!(scores.windows(2).any(|w| w[0] != w[1]), "{scores:?}");
}

#[test]
fn batched_and_one_by_one_agree() {
    if !ort_available() {
        return;
    }
    let mut node = load(&data("dense.onnx")).unwrap();
    let all = node.classify(&frame(1, five())).unwrap();
    for (i, values) in five().into_iter().enumerate() {
        let one = node.classify(&frame(2, vec![values])).unwrap();
        assert_eq!(one.detections[0].class, all.detections[i].class);
        assert!((one.detections[0].score - all.detections[i].score).abs() < 1e-6);
    }
    assert_eq!(node.inference_calls(), 6);
}

#[test]
fn logits_are_turned_into_probabilities() {
    if !ort_available() {
        return;
    }
    let mut node = load(&data("logits.onnx")).unwrap();
    assert_eq!(
        node.model().output,
        node_classify::model::OutputKind::Logits
    );
    assert!(node.model().normalisation.is_none());
    let out = node.classify(&frame(1, five())).unwrap();
    let spec = models::logits();
    for (d, raw) in out.detections.iter().zip(five()) {
        let (i, p) = best(&models::reference(&spec, &raw));
        assert_eq!(d.class, class_of_index(i));
        assert_close(d.score, p, "softmax of the logits");
        assert!(d.score > 1.0 / 3.0 - 1e-6 && d.score <= 1.0);
    }
}

#[test]
fn a_frame_without_clusters_gives_empty_detections_without_inference() {
    if !ort_available() {
        return;
    }
    for model in ["dense.onnx", "lstm.onnx"] {
        let mut node = load(&data(model)).unwrap();
        let empty = frame(7, vec![]);
        let out = node.classify(&empty).unwrap();
        assert!(out.detections.is_empty());
        assert_eq!(out.header, empty.header);
        assert_eq!(
            node.inference_calls(),
            0,
            "{model}: no session.run for an empty frame"
        );
        node.classify(&frame(8, five())).unwrap();
        assert_eq!(
            node.inference_calls(),
            1,
            "{model}: one run for five clusters"
        );
    }
}

#[test]
fn sequence_model_sees_each_objects_history_oldest_first() {
    if !ort_available() {
        return;
    }
    let mut node = load(&data("lstm.onnx")).unwrap();
    assert_eq!(node.model().sequence_length, Some(3));
    let spec = models::sequence();
    // Two objects 3 m apart, moving 0.1 m per frame; listed in alternating order.
    let a = |k: usize| {
        let mut v = five()[0];
        v[0] += 0.1 * k as f32;
        v[6] += k as f32;
        v
    };
    let b = |k: usize| {
        let mut v = five()[3];
        v[1] -= 0.1 * k as f32;
        v[7] -= k as f32;
        v
    };
    let window = |f: &dyn Fn(usize) -> [f32; 10], k: usize| -> Vec<f32> {
        // Last three vectors up to frame k, front-padded with frame 0's.
        (k as i64 - 2..=k as i64)
            .flat_map(|j| f(j.max(0) as usize))
            .collect()
    };
    for k in 0..5 {
        let clusters = if k % 2 == 0 {
            vec![a(k), b(k)]
        } else {
            vec![b(k), a(k)]
        };
        let out = node.classify(&frame(k as u64, clusters)).unwrap();
        let (wa, wb) = (window(&a, k), window(&b, k));
        let (da, db) = if k % 2 == 0 {
            (&out.detections[0], &out.detections[1])
        } else {
            (&out.detections[1], &out.detections[0])
        };
        for (d, w, name) in [(da, &wa, "a"), (db, &wb, "b")] {
            let (i, p) = best(&models::reference(&spec, w));
            assert_eq!(d.class, class_of_index(i), "frame {k}, object {name}");
            assert_close(d.score, p, &format!("frame {k}, object {name}"));
        }
        assert_eq!(node.followed_objects(), 2);
    }
    assert_eq!(node.inference_calls(), 5);
    // Both objects vanish; after forget_frames (5) empty frames they are gone.
    for k in 5..10 {
        node.classify(&frame(k, vec![])).unwrap();
    }
    assert_eq!(node.followed_objects(), 0);
    assert_eq!(node.inference_calls(), 5);
}

#[test]
fn missing_model_file() {
    let dir = scratch("missing");
    let err = Classify::new(Config {
        model: "lstm".into(),
        models_dir: Some(dir.display().to_string()),
        ..Config::default()
    })
    .err()
    .unwrap()
    .0;
    assert!(
        err.contains(&dir.join("lstm.onnx").display().to_string()),
        "{err}"
    );
    assert!(err.contains("no such file"), "{err}");
    let err = load(&dir.join("nope.onnx")).err().unwrap();
    assert!(err.contains("nope.onnx: no such file"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn named_models_resolve_to_the_copy_beside_the_build_not_the_source_tree() {
    let c = Config::default();
    assert_eq!(c.model, "resnet");
    // This executable is <target>/release/deps/…; the build copied models/ to <target>/release/models.
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(Path::parent).unwrap();
    if std::env::var_os("RUNTIME_MODELS_DIR").is_none() {
        assert_eq!(c.model_path(), profile.join("models/resnet.onnx"));
        assert_eq!(
            std::fs::read(c.model_path()).unwrap(),
            std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/resnet.onnx"))
                .unwrap()
        );
    }
    let c = Config {
        model: "dnn".into(),
        models_dir: Some("/m".into()),
        ..Config::default()
    };
    assert_eq!(c.model_path(), Path::new("/m/dnn.onnx"));
    let c = Config {
        model: "x/y.onnx".into(),
        ..Config::default()
    };
    assert_eq!(c.model_path(), Path::new("x/y.onnx"));
}

#[test]
fn a_file_that_is_not_onnx() {
    if !ort_available() {
        return;
    }
    let dir = scratch("garbage");
    let path = dir.join("garbage.onnx");
    std::fs::write(&path, b"this is not a protobuf \xff\xfe\x00 model").unwrap();
    let err = load(&path).err().unwrap();
    assert!(err.contains(&path.display().to_string()), "{err}");
    assert!(err.contains("not a loadable ONNX model"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wrong_input_width() {
    if !ort_available() {
        return;
    }
    let dir = scratch("width");
    let narrow = Linear {
        width: 8,
        w: models::weights(8, 3),
        ..models::dense()
    };
    let path = write_model(&dir, "narrow.onnx", &narrow);
    let err = load(&path).err().unwrap();
    assert!(err.contains(&path.display().to_string()), "{err}");
    assert!(err.contains("width 8"), "{err}");
    assert!(err.contains("sends 10 features"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn feature_list_other_than_feature_names() {
    if !ort_available() {
        return;
    }
    let dir = scratch("features");
    let mut spec = models::dense();
    spec.metadata[0].1 =
        "center_x,center_y,center_z,extent_x,extent_y,extent_z,mean_power,mean_velocity,n_points"
            .into();
    let path = write_model(&dir, "nine.onnx", &spec);
    let err = load(&path).err().unwrap();
    assert!(err.contains(&path.display().to_string()), "{err}");
    assert!(err.contains("lists 9 features"), "{err}");
    assert!(err.contains("sends 10"), "{err}");
    assert!(err.contains("velocity_spread"), "{err}");
    // Same names, other order: also refused.
    let mut spec = models::dense();
    spec.metadata[0].1 =
        models::FEATURE_NAMES_TEXT.replacen("center_x,center_y", "center_y,center_x", 1);
    let err = load(&write_model(&dir, "swapped.onnx", &spec))
        .err()
        .unwrap();
    assert!(
        err.contains("lists 10 features (center_y,center_x"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A model of the robust set takes robust features only, and places detections by the
/// features' `centre` / `extent` (the robust values hold no position); a paper frame fed
/// to it, or a robust frame fed to a paper model, is an error naming both sets.
#[test]
fn the_feature_set_of_model_and_message_must_agree() {
    if !ort_available() {
        return;
    }
    let dir = scratch("feature-set");
    let mut spec = models::dense();
    spec.metadata[0].1 = FeatureSet::Robust.names().join(",");
    let path = write_model(&dir, "robust.onnx", &spec);
    let mut robust = load(&path).unwrap();
    assert_eq!(robust.model().feature_set, Some(FeatureSet::Robust));
    let mut features = frame(3, five());
    features.feature_set = FeatureSet::Robust;
    for (i, c) in features.clusters.iter_mut().enumerate() {
        c.centre = [i as f32, 2.0, 1.0];
        c.extent = [0.5, 0.4, 1.7];
    }
    let out = robust.classify(&features).unwrap();
    let spec_out = models::dense();
    for (i, (d, raw)) in out.detections.iter().zip(five()).enumerate() {
        assert_eq!(
            (d.position, d.extent),
            ([i as f32, 2.0, 1.0], [0.5, 0.4, 1.7])
        );
        let (k, p) = best(&models::reference(&spec_out, &raw));
        assert_eq!(d.class, class_of_index(k));
        assert_close(d.score, p, "score");
    }
    let err = robust
        .classify(&frame(4, five()))
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("seq 4")
            && err.contains("`paper` set")
            && err.contains("trained on the `robust` set"),
        "{err}"
    );
    assert!(
        err.contains("set: robust") && err.contains(&path.display().to_string()),
        "{err}"
    );
    let mut paper = load(&data("dense.onnx")).unwrap();
    assert_eq!(paper.model().feature_set, Some(FeatureSet::Paper));
    let err = paper.classify(&features).err().unwrap().to_string();
    assert!(
        err.contains("seq 3")
            && err.contains("`robust` set")
            && err.contains("trained on the `paper` set"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_metadata_names_the_key() {
    if !ort_available() {
        return;
    }
    let dir = scratch("metadata");
    for key in ["features", "classes"] {
        let mut spec = models::dense();
        spec.metadata.retain(|(k, _)| *k != key);
        let path = write_model(&dir, &format!("no-{key}.onnx"), &spec);
        let err = load(&path).err().unwrap();
        assert!(err.contains(&path.display().to_string()), "{err}");
        assert!(err.contains(&format!("lacks `{key}`")), "{err}");
    }
    let mut spec = models::dense();
    spec.metadata.clear();
    let err = load(&write_model(&dir, "none.onnx", &spec)).err().unwrap();
    assert!(
        err.contains("lacks `features`") && err.contains("present: none"),
        "{err}"
    );
    let mut spec = models::dense();
    spec.metadata.retain(|(k, _)| *k != "std");
    let err = load(&write_model(&dir, "no-std.onnx", &spec))
        .err()
        .unwrap();
    assert!(err.contains("lacks `std`"), "{err}");
    let mut spec = models::dense();
    spec.metadata[2].1 = "1,2,3".into();
    let err = load(&write_model(&dir, "short-mean.onnx", &spec))
        .err()
        .unwrap();
    assert!(err.contains("`mean` has 3 values"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn normalised_in_graph_means_mean_and_std_are_not_applied_again() {
    if !ort_available() {
        return;
    }
    let dir = scratch("in-graph");
    // The dense model's graph does not normalise, so with the flag the node must feed raw
    // features: the result is the reference without normalisation.
    let mut spec = models::dense();
    spec.metadata.push(("normalised_in_graph", "true".into()));
    let mut node = load(&write_model(&dir, "in-graph.onnx", &spec)).unwrap();
    assert!(node.model().normalisation.is_none());
    let out = node.classify(&frame(1, five())).unwrap();
    let raw_spec = Linear {
        metadata: vec![],
        ..models::dense()
    };
    for (d, raw) in out.detections.iter().zip(five()) {
        let (i, p) = best(&models::reference(&raw_spec, &raw));
        assert_eq!(d.class, class_of_index(i));
        assert_close(d.score, p, "raw features");
    }
    spec.metadata.last_mut().unwrap().1 = "false".into();
    assert!(
        load(&write_model(&dir, "not-in-graph.onnx", &spec))
            .unwrap()
            .model()
            .normalisation
            .is_some()
    );
    spec.metadata.last_mut().unwrap().1 = "maybe".into();
    let err = load(&write_model(&dir, "maybe.onnx", &spec)).err().unwrap();
    assert!(err.contains("normalised_in_graph"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_trained_models_load_when_present() {
    if !ort_available() {
        return;
    }
    // Written by tools/train; skipped while they do not exist yet.
    for name in node_classify::NAMED_MODELS {
        let config = Config {
            model: name.into(),
            // One detection per cluster: five() places its clusters close together.
            merge: node_classify::merge::MergeDistance {
                human: 0.0,
                drone: 0.0,
                other: 0.0,
            },
            ..Config::default()
        };
        if !config.model_path().is_file() {
            eprintln!("skipped: {} not there", config.model_path().display());
            continue;
        }
        let mut node = Classify::new(config).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut features = frame(1, five());
        features.feature_set = node.model().feature_set.expect("a feature model");
        if features.feature_set == FeatureSet::Robust {
            // five() is a paper row; robust rows from the middle of the training ranges.
            let ranges = node
                .model()
                .ranges
                .clone()
                .expect("trained models state their ranges");
            for (k, c) in features.clusters.iter_mut().enumerate() {
                c.values = std::array::from_fn(|i| {
                    ranges[i].0 + (ranges[i].1 - ranges[i].0) * (0.3 + 0.1 * k as f32)
                });
            }
        }
        assert_eq!(
            features.feature_set.name(),
            if name.ends_with("-robust") {
                "robust"
            } else {
                "paper"
            },
            "{name}"
        );
        let out = node.classify(&features).unwrap();
        assert_eq!(out.detections.len(), 5);
        for d in &out.detections {
            assert!(
                d.score.is_finite() && d.score > 0.0 && d.score <= 1.0 + 1e-6,
                "{name}: {d:?}"
            );
        }
    }
}

#[test]
fn sequence_metadata_must_match_the_input() {
    if !ort_available() {
        return;
    }
    let dir = scratch("sequence");
    // A [batch, 10] model that claims sequence_length 3.
    let mut spec = models::dense();
    spec.metadata.push(("sequence_length", "3".into()));
    let err = load(&write_model(&dir, "flat-claims-seq.onnx", &spec))
        .err()
        .unwrap();
    assert!(err.contains("[batch, 3, 10]"), "{err}");
    // A [batch, 3, 10] model that claims 4.
    let mut spec = models::sequence();
    spec.metadata.last_mut().unwrap().1 = "4".into();
    let err = load(&write_model(&dir, "seq-4.onnx", &spec)).err().unwrap();
    assert!(err.contains("sequence_length = 4"), "{err}");
    // A sequence model without sequence_length.
    let mut spec = models::sequence();
    spec.metadata.retain(|(k, _)| *k != "sequence_length");
    let err = load(&write_model(&dir, "seq-unsaid.onnx", &spec))
        .err()
        .unwrap();
    assert!(err.contains("[batch, 10]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn classes_map_and_unknown_names_become_unknown() {
    if !ort_available() {
        return;
    }
    let dir = scratch("classes");
    // Constant output favouring the second class, named `cat`.
    let spec = Linear {
        w: vec![0.0; 30],
        b: vec![0.0, 1.0, 0.0],
        metadata: vec![
            ("features", models::FEATURE_NAMES_TEXT.into()),
            ("classes", "Human,cat,NOISE".into()),
        ],
        ..models::dense()
    };
    let mut node = load(&write_model(&dir, "cat.onnx", &spec)).unwrap();
    let classes: Vec<Class> = node.model().classes.iter().map(|(_, c)| *c).collect();
    assert_eq!(classes, [Class::Human, Class::Unknown, Class::Noise]);
    assert_eq!(node.model().warnings.len(), 1);
    assert!(node.model().warnings[0].contains("`cat`"));
    let out = node.classify(&frame(1, vec![[0.0; 10]])).unwrap();
    assert_eq!(out.detections[0].class, Class::Unknown);
    // More classes in the metadata than the model outputs.
    let mut spec = models::dense();
    spec.metadata[1].1 = "drone,human,noise,bird".into();
    let err = load(&write_model(&dir, "four.onnx", &spec)).err().unwrap();
    assert!(err.contains("[batch, 4]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn config_is_validated_without_side_effects() {
    let ok = Config::default();
    assert!(Classify::validate(&ok).is_ok());
    for bad in [
        Config {
            match_distance: 0.0,
            ..Config::default()
        },
        Config {
            match_distance: f32::NAN,
            ..Config::default()
        },
        Config {
            forget_frames: 0,
            ..Config::default()
        },
        Config {
            threads: 0,
            ..Config::default()
        },
        Config {
            model: " ".into(),
            ..Config::default()
        },
    ] {
        assert!(Classify::validate(&bad).is_err(), "{bad:?}");
    }
    let parsed: Result<Config, _> = serde_json::from_str(r#"{"modle": "dnn"}"#);
    assert!(parsed.is_err(), "unknown keys are refused");
}

/// `dense` with the training ranges of `five()`'s clusters in its metadata.
fn ranged() -> Linear<'static> {
    let clusters = five();
    let lo: Vec<f32> = (0..10)
        .map(|i| clusters.iter().map(|c| c[i]).fold(f32::INFINITY, f32::min))
        .collect();
    let hi: Vec<f32> = (0..10)
        .map(|i| {
            clusters
                .iter()
                .map(|c| c[i])
                .fold(f32::NEG_INFINITY, f32::max)
        })
        .collect();
    let mut model = models::dense();
    model.metadata.push(("feature_min", models::join(&lo)));
    model.metadata.push(("feature_max", models::join(&hi)));
    model
}

#[test]
fn features_far_outside_the_training_ranges_are_unknown() {
    if !ort_available() {
        return;
    }
    let dir = scratch("ranged");
    let path = write_model(&dir, "ranged.onnx", &ranged());
    let mut c = load(&path).unwrap();
    // Inside: the model's own answers.
    let inside = c.classify(&frame(0, five())).unwrap();
    assert!(
        inside.detections.iter().all(|d| d.class != Class::Unknown),
        "{inside:?}"
    );
    // A board's raw intensity (×10) and a sensor 3 m higher than declared.
    let mut scaled = five();
    scaled[0][6] *= 10.0;
    scaled[1][2] += 3.0;
    let out = c.classify(&frame(1, scaled)).unwrap();
    let classes: Vec<Class> = out.detections.iter().map(|d| d.class).collect();
    assert_eq!(classes[..2], [Class::Unknown, Class::Unknown]);
    assert!(classes[2..].iter().all(|c| *c != Class::Unknown));
    assert_eq!(
        (out.detections[0].score, out.detections[1].score),
        (0.0, 0.0)
    );
    // Off: the model answers whatever comes.
    let mut off = Classify::new(Config {
        unknown_margin: None,
        ..config(&path)
    })
    .unwrap();
    let mut scaled = five();
    scaled[0][6] *= 10.0;
    assert_ne!(
        off.classify(&frame(2, scaled)).unwrap().detections[0].class,
        Class::Unknown
    );
    // A margin wide enough takes them in.
    let mut wide = Classify::new(Config {
        unknown_margin: Some(20.0),
        ..config(&path)
    })
    .unwrap();
    let mut scaled = five();
    scaled[0][6] *= 10.0;
    assert_ne!(
        wide.classify(&frame(3, scaled)).unwrap().detections[0].class,
        Class::Unknown
    );
}

#[test]
fn bad_training_ranges_and_margins_are_refused() {
    if !ort_available() {
        return;
    }
    let dir = scratch("bad-ranges");
    let mut one_sided = models::dense();
    one_sided
        .metadata
        .push(("feature_min", models::join(&[0.0; 10])));
    let err = load(&write_model(&dir, "one.onnx", &one_sided))
        .err()
        .unwrap();
    assert!(
        err.contains("has one of `feature_min` / `feature_max` but not the other"),
        "{err}"
    );
    let mut crossed = models::dense();
    crossed
        .metadata
        .push(("feature_min", models::join(&[1.0; 10])));
    crossed
        .metadata
        .push(("feature_max", models::join(&[0.0; 10])));
    let err = load(&write_model(&dir, "crossed.onnx", &crossed))
        .err()
        .unwrap();
    assert!(
        err.contains("metadata `feature_min` > `feature_max` for center_x (1 > 0)"),
        "{err}"
    );
    let bad = Config {
        unknown_margin: Some(-1.0),
        ..Config::default()
    };
    assert_eq!(
        Classify::validate(&bad).unwrap_err().0,
        "config.unknown_margin: -1 must be a finite number >= 0, or null (off)"
    );
}
