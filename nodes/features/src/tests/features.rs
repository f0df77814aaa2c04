use super::{cloud, header, pt};
use crate::features::{CENTER_X, EXTENT_X, MEAN_POWER, MEAN_VELOCITY, N_POINTS, VELOCITY_SPREAD, features_of};
use crate::{Features, FeaturesConfig};
use runtime_sdk::prelude::*;

fn assert_close(got: [f32; N_FEATURES], want: [f32; N_FEATURES]) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= 1e-6 * w.abs().max(1.0), "{}: got {g}, want {w}", FEATURE_NAMES[i]);
    }
}

#[test]
fn index_constants_follow_the_contract() {
    let at = |i: usize| FEATURE_NAMES[i];
    assert_eq!((at(CENTER_X), at(EXTENT_X), at(MEAN_POWER)), ("center_x", "extent_x", "mean_power"));
    assert_eq!((at(MEAN_VELOCITY), at(N_POINTS), at(VELOCITY_SPREAD)), ("mean_velocity", "n_points", "velocity_spread"));
}

#[test]
fn hand_computed_clusters_in_ascending_label_order() {
    // Label 1 comes first in the cloud; noise points (−1) are ignored.
    let points = vec![
        pt(1.0, 1.0, 1.0, -1.0, 5.0),
        pt(0.0, 0.0, 0.0, 1.0, 10.0),
        pt(9.0, 9.0, 9.0, 9.0, 99.0),
        pt(1.0, 2.0, 1.0, 0.0, 7.0),
        pt(2.0, 4.0, -2.0, 3.0, 20.0),
        pt(1.0, 3.0, 4.0, 4.0, 9.0),
    ];
    let features = features_of(&cloud(3, points, &[1, 0, -1, 1, 0, 1]));
    let ids: Vec<i32> = features.iter().map(|f| f.cluster_id).collect();
    assert_eq!(ids, [0, 1]);
    // Cluster 0: mean (1, 2, −1), extent (2, 4, 2), power 15, v 1 and 3 → mean 2, spread 1.
    assert_close(features[0].values, [1.0, 2.0, -1.0, 2.0, 4.0, 2.0, 15.0, 2.0, 2.0, 1.0]);
    // Cluster 1: v −1, 0, 4 → mean 1, squared deviations 4 + 1 + 9 → spread √(14/3).
    let spread = (14.0f32 / 3.0).sqrt();
    assert_close(features[1].values, [1.0, 2.0, 2.0, 0.0, 2.0, 3.0, 7.0, 1.0, 3.0, spread]);
}

#[test]
fn non_finite_points_are_skipped_and_empty_clusters_omitted() {
    let points = vec![
        pt(0.0, 0.0, 0.0, 2.0, 10.0),
        pt(5.0, 0.0, 0.0, f32::NAN, 10.0),
        pt(4.0, 0.0, 0.0, 2.0, f32::INFINITY),
        pt(2.0, 0.0, 0.0, 2.0, 10.0),
        pt(f32::NAN, 0.0, 0.0, 1.0, 1.0),
        pt(0.0, f32::NEG_INFINITY, 0.0, 1.0, 1.0),
    ];
    // Cluster 7 has only non-finite points: no feature at all.
    let features = features_of(&cloud(1, points, &[0, 0, 0, 0, 7, 7]));
    assert_eq!(features.len(), 1);
    assert_close(features[0].values, [1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 10.0, 2.0, 2.0, 0.0]);
}

#[test]
fn a_single_point_cluster_has_zero_extent_and_spread() {
    let features = features_of(&cloud(1, vec![pt(0.5, 3.0, 1.25, -0.75, 12.0)], &[4]));
    assert_eq!(features.len(), 1);
    assert_eq!(features[0].cluster_id, 4);
    assert_eq!(features[0].values, [0.5, 3.0, 1.25, 0.0, 0.0, 0.0, 12.0, -0.75, 1.0, 0.0]);
}

#[test]
fn noise_only_and_empty_frames_have_no_features() {
    let points = vec![pt(0.0, 0.0, 0.0, 0.0, 1.0), pt(1.0, 0.0, 0.0, 0.0, 1.0)];
    assert!(features_of(&cloud(1, points, &[-1, -1])).is_empty());
    assert!(features_of(&cloud(2, vec![], &[])).is_empty());
}

#[test]
fn node_copies_the_header_and_refuses_mismatched_labels() {
    let c = cloud(9, vec![pt(1.0, 2.0, 3.0, 0.0, 5.0)], &[0]);
    let out = Features::compute(&c).expect("features");
    assert_eq!(out.header, header(9));
    assert_eq!(out.clusters, features_of(&c));
    let bad = cloud(11, vec![pt(1.0, 2.0, 3.0, 0.0, 5.0)], &[0, 0]);
    let err = Features::compute(&bad).expect_err("mismatch").to_string();
    assert!(err.contains("seq 11") && err.contains("2 labels") && err.contains("1 points"), "{err}");
}

#[test]
fn features_config_is_empty_and_strict() {
    let c: FeaturesConfig = serde_json::from_str("{}").expect("empty config");
    assert_eq!(c, FeaturesConfig::default());
    assert!(serde_json::from_str::<FeaturesConfig>(r#"{"eps": 1}"#).is_err());
    assert!(Features::config_docs().is_empty());
}
