use super::{cloud, header, pt};
use crate::features::{
    CENTER_X, EXTENT_X, MEAN_POWER, MEAN_VELOCITY, N_POINTS, VELOCITY_SPREAD, features_of,
};
use crate::{Features, FeaturesConfig, robust_features_of};
use runtime_sdk::prelude::*;
use runtime_sdk::testing::assert_mentions;

fn assert_close(got: [f32; N_FEATURES], want: [f32; N_FEATURES]) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-6 * w.abs().max(1.0),
            "{}: got {g}, want {w}",
            FEATURE_NAMES[i]
        );
    }
}

/// Each index constant names its feature in `names`.
#[track_caller]
fn assert_indices(names: &[&str], indices: &[(usize, &str)]) {
    for &(index, name) in indices {
        assert_eq!(names[index], name, "index {index}");
    }
}

#[test]
fn index_constants_follow_the_contract() {
    assert_indices(
        &FEATURE_NAMES,
        &[
            (CENTER_X, "center_x"),
            (EXTENT_X, "extent_x"),
            (MEAN_POWER, "mean_power"),
            (MEAN_VELOCITY, "mean_velocity"),
            (N_POINTS, "n_points"),
            (VELOCITY_SPREAD, "velocity_spread"),
        ],
    );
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
    assert_close(
        features[0].values,
        [1.0, 2.0, -1.0, 2.0, 4.0, 2.0, 15.0, 2.0, 2.0, 1.0],
    );
    // Cluster 1: v −1, 0, 4 → mean 1, squared deviations 4 + 1 + 9 → spread √(14/3).
    let spread = (14.0f32 / 3.0).sqrt();
    assert_close(
        features[1].values,
        [1.0, 2.0, 2.0, 0.0, 2.0, 3.0, 7.0, 1.0, 3.0, spread],
    );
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
    assert_close(
        features[0].values,
        [1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 10.0, 2.0, 2.0, 0.0],
    );
}

#[test]
fn a_single_point_cluster_has_zero_extent_and_spread() {
    let features = features_of(&cloud(1, vec![pt(0.5, 3.0, 1.25, -0.75, 12.0)], &[4]));
    assert_eq!(features.len(), 1);
    assert_eq!(features[0].cluster_id, 4);
    assert_eq!(
        features[0].values,
        [0.5, 3.0, 1.25, 0.0, 0.0, 0.0, 12.0, -0.75, 1.0, 0.0]
    );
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
    assert_mentions(&err, &["seq 11", "2 labels", "1 points"]);
}

#[test]
fn features_config_defaults_to_the_paper_set_and_is_strict() {
    let c = runtime_sdk::testing::empty_config::<FeaturesConfig>();
    assert_eq!(c.set, FeatureSet::Paper);
    assert_eq!(
        serde_json::from_str::<FeaturesConfig>(r#"{"set": "robust"}"#)
            .unwrap()
            .set,
        FeatureSet::Robust
    );
    assert!(serde_json::from_str::<FeaturesConfig>(r#"{"eps": 1}"#).is_err());
    let err = runtime_sdk::testing::parse_error::<FeaturesConfig>(r#"{"set": "papr"}"#);
    assert_mentions(&err, &["papr", "paper", "robust"]);
    assert_eq!(
        Features::config_docs()
            .iter()
            .map(|(k, _)| *k)
            .collect::<Vec<_>>(),
        ["set"]
    );
}

#[test]
fn robust_index_constants_follow_the_contract() {
    use crate::robust::*;
    assert_indices(
        &ROBUST_FEATURE_NAMES,
        &[
            (RANGE_XY, "range_xy"),
            (HEIGHT_ABOVE_LOWEST, "height_above_lowest"),
            (EXTENT_Z, "extent_z"),
            (SPREAD_MAJOR, "spread_major"),
            (SPREAD_MINOR, "spread_minor"),
            (SPREAD_Z, "spread_z"),
            (POWER_RANK, "power_rank"),
            (MEAN_SPEED, "mean_speed"),
            (N_POINTS, "n_points"),
            (VELOCITY_SPREAD, "velocity_spread"),
        ],
    );
    assert_eq!(
        FeatureSet::from_names(&ROBUST_FEATURE_NAMES),
        Some(FeatureSet::Robust)
    );
    assert_eq!(
        FeatureSet::from_names(&FEATURE_NAMES),
        Some(FeatureSet::Paper)
    );
    assert_eq!(FeatureSet::from_names(&FEATURE_NAMES[..9]), None);
}

#[test]
fn robust_features_by_hand() {
    // Cluster 0: four points on a 0.2 × 0.1 m rectangle along x at (3, 4), z 1..2;
    // the noise point (power 0) takes part in the frame's power ranks only.
    let points = vec![
        pt(2.9, 3.95, 1.0, -1.0, 10.0),
        pt(3.1, 3.95, 1.0, 1.0, 20.0),
        pt(2.9, 4.05, 2.0, -2.0, 30.0),
        pt(3.1, 4.05, 2.0, 2.0, 40.0),
        pt(0.0, 0.0, 0.0, 0.0, 0.0),
    ];
    let features = robust_features_of(&cloud(1, points, &[0, 0, 0, 0, -1]));
    assert_eq!(features.len(), 1);
    let v = features[0].values;
    // Ranks of 10, 20, 30, 40 among five powers: 1.5/5 … 4.5/5, mean 0.6.
    let want = [5.0, 0.5, 1.0, 0.1, 0.05, 0.5, 0.6, 1.5, 4.0, 1.5811388];
    for (i, (g, w)) in v.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-5,
            "{}: got {g}, want {w}",
            ROBUST_FEATURE_NAMES[i]
        );
    }
}

/// What a board's configuration changes must not change the robust values: power units
/// (dB ↔ linear, scale, offset), mounting height, yaw, doppler sign.
#[test]
fn robust_features_ignore_units_mounting_and_doppler_sign() {
    let mut rng = 7u64;
    let mut next = move || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 40) as f32 / (1u64 << 24) as f32
    };
    let points: Vec<Point> = (0..60)
        .map(|_| {
            pt(
                2.0 + next(),
                1.0 + 0.5 * next(),
                2.0 * next(),
                4.0 * next() - 2.0,
                10.0 + 30.0 * next(),
            )
        })
        .collect();
    let labels: Vec<i32> = (0..60).map(|i: i32| (i % 3) - 1).collect();
    let base = robust_features_of(&cloud(1, points.clone(), &labels));
    let (c, s) = (0.6f32.cos(), 0.6f32.sin());
    let moved: Vec<Point> = points
        .iter()
        .map(|p| {
            pt(
                c * p.x - s * p.y,
                s * p.x + c * p.y,
                p.z + 0.8,
                -p.v,
                10f32.powf(p.power / 10.0) * 3.0 + 5.0,
            )
        })
        .collect();
    let other = robust_features_of(&cloud(1, moved.clone(), &labels));
    assert_eq!(base.len(), 2);
    for (a, b) in base.iter().zip(&other) {
        for (i, (x, y)) in a.values.iter().zip(b.values).enumerate() {
            assert!(
                (x - y).abs() <= 2e-4 * x.abs().max(1.0),
                "{}: {x} became {y}",
                ROBUST_FEATURE_NAMES[i]
            );
        }
    }
    // ... while the paper's set moves with them.
    let (paper, paper_moved) = (
        features_of(&cloud(1, points, &labels)),
        features_of(&cloud(1, moved, &labels)),
    );
    for i in [CENTER_X + 2, MEAN_POWER, MEAN_VELOCITY] {
        assert!(
            (paper[0].values[i] - paper_moved[0].values[i]).abs() > 0.1,
            "{}",
            FEATURE_NAMES[i]
        );
    }
}

#[test]
fn the_node_computes_the_configured_set_and_tags_it() {
    let c = cloud(
        4,
        vec![pt(1.0, 2.0, 3.0, 0.5, 5.0), pt(1.2, 2.0, 3.5, 0.7, 6.0)],
        &[0, 0],
    );
    let robust = Features::compute_set(&c, FeatureSet::Robust).unwrap();
    assert_eq!(
        (robust.feature_set, robust.clusters.clone()),
        (FeatureSet::Robust, robust_features_of(&c))
    );
    assert_eq!(
        Features::compute(&c).unwrap().feature_set,
        FeatureSet::Paper
    );
    // Same finite-point and cluster rules as the paper's set.
    let bad = cloud(
        5,
        vec![
            pt(f32::NAN, 0.0, 0.0, 0.0, 1.0),
            pt(1.0, 0.0, 0.0, 0.0, 1.0),
        ],
        &[0, 1],
    );
    assert_eq!(
        robust_features_of(&bad)
            .iter()
            .map(|f| f.cluster_id)
            .collect::<Vec<_>>(),
        [1]
    );
}
