//! The `classify` node's load-time checks: the model file, its input, its metadata
//! (features, feature set, classes, normalisation, sequence length) and the config.
//! Needs the ONNX Runtime library that `cargo build` installs (see README.md).

mod common;
mod models;

use common::{
    assert_close, best, class_of_index, data, five, frame, load, ort_available, ort_scratch,
    scratch,
};
use models::{Linear, write};
use node_classify::{Classify, Config};
use runtime_sdk::Node;
use runtime_sdk::schemas::FeatureSet;
use runtime_sdk::testing::assert_mentions;
use std::path::Path;

/// The load error of `spec`, written to `dir` as `name`.
fn refused(dir: &Path, name: &str, spec: &Linear<'_>) -> String {
    load(&write(dir, name, spec)).err().unwrap()
}

/// As [`refused`], after checking that the error names the model file.
#[track_caller]
fn refused_naming_the_file(dir: &Path, name: &str, spec: &Linear<'_>) -> String {
    let err = refused(dir, name, spec);
    assert_mentions(&err, &[&dir.join(name).display().to_string()]);
    err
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
    assert_mentions(&err, &[&dir.join("lstm.onnx").display().to_string()]);
    assert!(err.contains("no such file"), "{err}");
    let err = load(&dir.join("nope.onnx")).err().unwrap();
    assert!(err.contains("nope.onnx: no such file"), "{err}");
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
    let Some(dir) = ort_scratch("garbage") else {
        return;
    };
    let path = dir.join("garbage.onnx");
    std::fs::write(&path, b"this is not a protobuf \xff\xfe\x00 model").unwrap();
    let err = load(&path).err().unwrap();
    assert_mentions(
        &err,
        &[&path.display().to_string(), "not a loadable ONNX model"],
    );
}

#[test]
fn wrong_input_width() {
    let Some(dir) = ort_scratch("width") else {
        return;
    };
    let narrow = Linear {
        width: 8,
        w: models::weights(8, 3),
        ..models::dense()
    };
    let err = refused_naming_the_file(&dir, "narrow.onnx", &narrow);
    assert_mentions(&err, &["width 8", "sends 10 features"]);
}

#[test]
fn feature_list_other_than_feature_names() {
    let Some(dir) = ort_scratch("features") else {
        return;
    };
    let mut spec = models::dense();
    spec.metadata[0].1 =
        "center_x,center_y,center_z,extent_x,extent_y,extent_z,mean_power,mean_velocity,n_points"
            .into();
    let err = refused_naming_the_file(&dir, "nine.onnx", &spec);
    assert_mentions(&err, &["lists 9 features", "sends 10", "velocity_spread"]);
    // Same names, other order: also refused.
    let mut spec = models::dense();
    spec.metadata[0].1 =
        models::FEATURE_NAMES_TEXT.replacen("center_x,center_y", "center_y,center_x", 1);
    let err = refused(&dir, "swapped.onnx", &spec);
    assert_mentions(&err, &["lists 10 features (center_y,center_x"]);
}

/// A model of the robust set takes robust features only, and places detections by the
/// features' `centre` / `extent` (the robust values hold no position); a paper frame fed
/// to it, or a robust frame fed to a paper model, is an error naming both sets.
#[test]
fn the_feature_set_of_model_and_message_must_agree() {
    let Some(dir) = ort_scratch("feature-set") else {
        return;
    };
    let mut spec = models::dense();
    spec.metadata[0].1 = FeatureSet::Robust.names().join(",");
    let path = write(&dir, "robust.onnx", &spec);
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
    assert_mentions(
        &err,
        &["seq 4", "`paper` set", "trained on the `robust` set"],
    );
    assert_mentions(&err, &["set: robust", &path.display().to_string()]);
    let mut paper = load(&data("dense.onnx")).unwrap();
    assert_eq!(paper.model().feature_set, Some(FeatureSet::Paper));
    let err = paper.classify(&features).err().unwrap().to_string();
    assert_mentions(
        &err,
        &["seq 3", "`robust` set", "trained on the `paper` set"],
    );
}

#[test]
fn missing_metadata_names_the_key() {
    let Some(dir) = ort_scratch("metadata") else {
        return;
    };
    for key in ["features", "classes"] {
        let mut spec = models::dense();
        spec.metadata.retain(|(k, _)| *k != key);
        let err = refused_naming_the_file(&dir, &format!("no-{key}.onnx"), &spec);
        assert_mentions(&err, &[&format!("lacks `{key}`")]);
    }
    let mut spec = models::dense();
    spec.metadata.clear();
    let err = refused(&dir, "none.onnx", &spec);
    assert_mentions(&err, &["lacks `features`", "present: none"]);
    let mut spec = models::dense();
    spec.metadata.retain(|(k, _)| *k != "std");
    let err = refused(&dir, "no-std.onnx", &spec);
    assert!(err.contains("lacks `std`"), "{err}");
    let mut spec = models::dense();
    spec.metadata[2].1 = "1,2,3".into();
    let err = refused(&dir, "short-mean.onnx", &spec);
    assert!(err.contains("`mean` has 3 values"), "{err}");
}

#[test]
fn normalised_in_graph_means_mean_and_std_are_not_applied_again() {
    let Some(dir) = ort_scratch("in-graph") else {
        return;
    };
    // The dense model's graph does not normalise, so with the flag the node must feed raw
    // features: the result is the reference without normalisation.
    let mut spec = models::dense_with([("normalised_in_graph", "true".into())]);
    let mut node = load(&write(&dir, "in-graph.onnx", &spec)).unwrap();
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
        load(&write(&dir, "not-in-graph.onnx", &spec))
            .unwrap()
            .model()
            .normalisation
            .is_some()
    );
    spec.metadata.last_mut().unwrap().1 = "maybe".into();
    let err = refused(&dir, "maybe.onnx", &spec);
    assert!(err.contains("normalised_in_graph"), "{err}");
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
    let Some(dir) = ort_scratch("sequence") else {
        return;
    };
    // A [batch, 10] model that claims sequence_length 3.
    let spec = models::dense_with([("sequence_length", "3".into())]);
    let err = refused(&dir, "flat-claims-seq.onnx", &spec);
    assert!(err.contains("[batch, 3, 10]"), "{err}");
    // A [batch, 3, 10] model that claims 4.
    let mut spec = models::sequence();
    spec.metadata.last_mut().unwrap().1 = "4".into();
    let err = refused(&dir, "seq-4.onnx", &spec);
    assert!(err.contains("sequence_length = 4"), "{err}");
    // A sequence model without sequence_length.
    let mut spec = models::sequence();
    spec.metadata.retain(|(k, _)| *k != "sequence_length");
    let err = refused(&dir, "seq-unsaid.onnx", &spec);
    assert!(err.contains("[batch, 10]"), "{err}");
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
