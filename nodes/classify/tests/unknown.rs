//! When the `classify` node answers `unknown`: class names it does not know, and features
//! far outside the model's training ranges (with the ranges' and margin's checks).
//! Needs the ONNX Runtime library that `cargo build` installs (see README.md).

mod common;
mod models;

use common::{config, five, frame, load, ort_scratch};
use models::{Linear, write};
use node_classify::{Classify, Config};
use runtime_sdk::Node;
use runtime_sdk::schemas::Class;

#[test]
fn classes_map_and_unknown_names_become_unknown() {
    let Some(dir) = ort_scratch("classes") else {
        return;
    };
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
    let mut node = load(&write(&dir, "cat.onnx", &spec)).unwrap();
    let classes: Vec<Class> = node.model().classes.iter().map(|(_, c)| *c).collect();
    assert_eq!(classes, [Class::Human, Class::Unknown, Class::Noise]);
    assert_eq!(node.model().warnings.len(), 1);
    assert!(node.model().warnings[0].contains("`cat`"));
    let out = node.classify(&frame(1, vec![[0.0; 10]])).unwrap();
    assert_eq!(out.detections[0].class, Class::Unknown);
    // More classes in the metadata than the model outputs.
    let mut spec = models::dense();
    spec.metadata[1].1 = "drone,human,noise,bird".into();
    let err = load(&write(&dir, "four.onnx", &spec)).err().unwrap();
    assert!(err.contains("[batch, 4]"), "{err}");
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
    with_ranges(&[("feature_min", &lo), ("feature_max", &hi)])
}

/// `dense` with these `feature_min` / `feature_max` entries added to its metadata.
fn with_ranges(ranges: &[(&'static str, &[f32])]) -> Linear<'static> {
    models::dense_with(
        ranges
            .iter()
            .map(|&(key, values)| (key, models::join(values))),
    )
}

#[test]
fn features_far_outside_the_training_ranges_are_unknown() {
    let Some(dir) = ort_scratch("ranged") else {
        return;
    };
    let path = write(&dir, "ranged.onnx", &ranged());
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
    // Off, the model answers whatever comes; a margin wide enough takes them in.
    for (seq, unknown_margin) in [(2, None), (3, Some(20.0))] {
        let mut c = Classify::new(Config {
            unknown_margin,
            ..config(&path)
        })
        .unwrap();
        let mut scaled = five();
        scaled[0][6] *= 10.0;
        assert_ne!(
            c.classify(&frame(seq, scaled)).unwrap().detections[0].class,
            Class::Unknown,
            "unknown_margin {unknown_margin:?}"
        );
    }
}

#[test]
fn bad_training_ranges_and_margins_are_refused() {
    let Some(dir) = ort_scratch("bad-ranges") else {
        return;
    };
    let one_sided: &[(&str, &[f32])] = &[("feature_min", &[0.0; 10])];
    let crossed: &[(&str, &[f32])] = &[("feature_min", &[1.0; 10]), ("feature_max", &[0.0; 10])];
    for (file, ranges, expected) in [
        (
            "one.onnx",
            one_sided,
            "has one of `feature_min` / `feature_max` but not the other",
        ),
        (
            "crossed.onnx",
            crossed,
            "metadata `feature_min` > `feature_max` for center_x (1 > 0)",
        ),
    ] {
        let err = load(&write(&dir, file, &with_ranges(ranges)))
            .err()
            .unwrap();
        assert!(err.contains(expected), "{file}: {err}");
    }
    let bad = Config {
        unknown_margin: Some(-1.0),
        ..Config::default()
    };
    assert_eq!(
        Classify::validate(&bad).unwrap_err().0,
        "config.unknown_margin: -1 must be a finite number >= 0, or null (off)"
    );
    let bad: Config = serde_json::from_str(r#"{"radial_offset": {"human": 3}}"#).unwrap();
    assert_eq!(
        Classify::validate(&bad).unwrap_err().0,
        "config.radial_offset.human: must be a finite number within ±2 m, got 3"
    );
}
