use crate::cluster::guarded;
use crate::node::Hdbscan;
use crate::{HdbscanNode, HdbscanParams, NOISE, hdbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use runtime_sdk::prelude::*;

fn blob(rng: &mut ChaCha8Rng, centre: [f32; 3], sigma: f32, n: usize) -> Vec<[f32; 3]> {
    let normal = Normal::new(0.0f32, sigma).expect("σ > 0");
    (0..n)
        .map(|_| centre.map(|c| c + normal.sample(rng)))
        .collect()
}

fn n_noise(labels: &[i32]) -> usize {
    labels.iter().filter(|&&l| l == NOISE).count()
}

/// Two person-sized blobs of 20 points, 3 m apart, then 6 isolated points, each twice as
/// far out as the one before (evenly spaced ones would be a sparse cluster of their own).
fn two_blobs_and_noise() -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut points = blob(&mut rng, [1.0, 2.0, 1.0], 0.1, 20);
    points.extend(blob(&mut rng, [4.0, 2.0, 1.0], 0.1, 20));
    points.extend((0..6).map(|i| [10.0 * 2f32.powi(i), -5.0, 1.0]));
    points
}

#[test]
fn config_defaults_unknown_keys_and_errors_name_the_key() {
    let config = runtime_sdk::testing::empty_config::<HdbscanParams>();
    assert_eq!(
        (
            config.min_cluster_size,
            config.min_samples(),
            config.z_scale
        ),
        (4, 4, 1.0)
    );
    let partial: HdbscanParams =
        serde_json::from_str(r#"{"min_samples": 2}"#).expect("partial config");
    assert_eq!((partial.min_cluster_size, partial.min_samples()), (4, 2));
    assert!(serde_json::from_str::<HdbscanParams>(r#"{"epsilon": 0.5}"#).is_err());
    let bad = |p: HdbscanParams| HdbscanNode::validate(&p).expect_err("invalid").0;
    let d = HdbscanParams::default;
    assert_eq!(
        bad(HdbscanParams {
            min_cluster_size: 1,
            ..d()
        }),
        "config.min_cluster_size: must be >= 2 (got 1)"
    );
    assert!(
        bad(HdbscanParams {
            min_samples: Some(0),
            ..d()
        })
        .starts_with("config.min_samples:")
    );
    assert!(
        bad(HdbscanParams {
            z_scale: f32::NAN,
            ..d()
        })
        .starts_with("config.z_scale:")
    );
    assert!(
        bad(HdbscanParams {
            cluster_selection_epsilon: -0.1,
            ..d()
        })
        .starts_with("config.cluster_selection_epsilon:")
    );
    assert!(
        HdbscanNode::checked(HdbscanParams {
            z_scale: 0.0,
            ..d()
        })
        .is_err()
    );
}

#[test]
fn two_separated_blobs_and_noise() {
    let points = two_blobs_and_noise();
    let out = hdbscan(&points, &HdbscanParams::default()).expect("clusters");
    assert_eq!(out.n_clusters, 2);
    assert!(out.labels[..20].iter().all(|&l| l == 0), "{:?}", out.labels);
    assert!(
        out.labels[20..40].iter().all(|&l| l == 1),
        "{:?}",
        out.labels
    );
    assert!(
        out.labels[40..].iter().all(|&l| l == NOISE),
        "{:?}",
        out.labels
    );
}

#[test]
fn variable_density_one_tight_one_loose_blob() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut points = blob(&mut rng, [0.0, 0.0, 1.0], 0.03, 25);
    points.extend(blob(&mut rng, [3.0, 0.0, 1.0], 0.4, 25));
    let out = hdbscan(&points, &HdbscanParams::default()).expect("clusters");
    assert_eq!(out.n_clusters, 2);
    assert!(out.labels[..25].iter().all(|&l| l == 0), "{:?}", out.labels);
    // The loose blob is one cluster, mostly clustered (its outskirts may be noise).
    assert!(
        out.labels[25..].iter().all(|&l| l == 1 || l == NOISE),
        "{:?}",
        out.labels
    );
    assert!(n_noise(&out.labels[25..]) <= 5, "{:?}", out.labels);
}

#[test]
fn tiny_frames_are_all_noise() {
    let params = HdbscanParams::default();
    let empty = hdbscan(&[], &params).expect("empty");
    assert_eq!((empty.labels.len(), empty.n_clusters), (0, 0));
    assert_eq!(
        hdbscan(&[[1.0, 2.0, 3.0]], &params)
            .expect("one point")
            .labels,
        [NOISE]
    );
    // 3 points: fewer than min_samples (5), though min_cluster_size (2) would fit.
    let few = HdbscanParams {
        min_cluster_size: 2,
        min_samples: Some(5),
        ..params
    };
    let out = hdbscan(&[[0.0; 3], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]], &few).expect("three points");
    assert_eq!((out.labels, out.n_clusters), (vec![NOISE; 3], 0));
}

#[test]
fn identical_points_never_panic() {
    for n in [4, 10, 300] {
        let points = vec![[1.0f32, 2.0, 1.0]; n];
        let single = hdbscan(&points, &HdbscanParams::default()).expect("duplicates");
        assert_eq!(
            (single.n_clusters, single.labels.clone()),
            (1, vec![0; n]),
            "n = {n}"
        );
        let none = hdbscan(
            &points,
            &HdbscanParams {
                allow_single_cluster: false,
                ..HdbscanParams::default()
            },
        )
        .expect("duplicates");
        assert_eq!(none.n_clusters, 0, "n = {n}");
    }
    // Two stacks of duplicates: two clusters.
    let mut points = vec![[0.0f32; 3]; 10];
    points.extend(vec![[5.0f32; 3]; 10]);
    assert_eq!(
        hdbscan(&points, &HdbscanParams::default())
            .expect("two stacks")
            .n_clusters,
        2
    );
}

#[test]
fn non_finite_points_are_noise_and_labels_map_back() {
    let clean = two_blobs_and_noise();
    let expected = hdbscan(&clean, &HdbscanParams::default()).expect("clean");
    let bad = [
        [f32::NAN, 0.0, 0.0],
        [0.0, f32::INFINITY, 0.0],
        [0.0, 0.0, f32::NEG_INFINITY],
    ];
    let mut points = Vec::new();
    let mut want = Vec::new();
    for (i, &p) in clean.iter().enumerate() {
        if i % 7 == 0 {
            points.push(bad[i % 3]);
            want.push(NOISE);
        }
        points.push(p);
        want.push(expected.labels[i]);
    }
    let out = hdbscan(&points, &HdbscanParams::default()).expect("with NaN");
    assert_eq!((out.labels, out.n_clusters), (want, 2));
    let all_bad = hdbscan(&[bad[0]; 10], &HdbscanParams::default()).expect("all NaN");
    assert_eq!(all_bad.labels, vec![NOISE; 10]);
    // Finite but extreme coordinates: no panic (f64 distances do not overflow).
    let mut huge = vec![[3e38f32, -3e38, 3e38]; 5];
    huge.extend(vec![[-3e38f32, 3e38, -3e38]; 5]);
    assert!(hdbscan(&huge, &HdbscanParams::default()).is_ok());
}

#[test]
fn clusters_are_numbered_by_lowest_point_index() {
    let points = two_blobs_and_noise();
    // Second blob first, noise in between, first blob last.
    let mut order: Vec<usize> = (20..40).collect();
    order.extend(40..46);
    order.extend(0..20);
    let shuffled: Vec<[f32; 3]> = order.iter().map(|&i| points[i]).collect();
    let out = hdbscan(&shuffled, &HdbscanParams::default()).expect("clusters");
    assert_eq!(out.labels[0], 0);
    assert_eq!(out.labels[26], 1);
    assert_eq!(
        hdbscan(&shuffled, &HdbscanParams::default()).expect("again"),
        out
    );
    // Interleaved: the first point's cluster is 0 whichever blob it is in.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let mut mixed = points.clone();
        for i in (1..mixed.len()).rev() {
            mixed.swap(i, rng.random_range(0..=i));
        }
        let out = hdbscan(&mixed, &HdbscanParams::default()).expect("clusters");
        let firsts: Vec<i32> =
            out.labels
                .iter()
                .copied()
                .filter(|&l| l >= 0)
                .fold(Vec::new(), |mut seen, l| {
                    if !seen.contains(&l) {
                        seen.push(l);
                    }
                    seen
                });
        assert_eq!(firsts, (0..out.n_clusters as i32).collect::<Vec<_>>());
    }
}

#[test]
fn a_thousand_points_use_the_kd_tree_path() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut points = Vec::new();
    for c in 0..4 {
        points.extend(blob(&mut rng, [1.5 * c as f32, 2.0, 1.0], 0.1, 200));
    }
    points.extend(vec![[9.0, 9.0, 9.0]; 50]);
    let out = hdbscan(&points, &HdbscanParams::default()).expect("clusters");
    assert!(out.n_clusters >= 5, "{}", out.n_clusters);
    // No cluster spans two blobs; the duplicates are one cluster.
    for label in 0..out.n_clusters as i32 {
        let blobs: Vec<usize> = (0..points.len())
            .filter(|&i| out.labels[i] == label)
            .map(|i| i / 200)
            .collect();
        assert!(
            blobs.iter().all(|&b| b == blobs[0]),
            "cluster {label} spans blobs"
        );
    }
    assert!(
        out.labels[800..]
            .iter()
            .all(|&l| l == out.labels[800] && l >= 0)
    );
}

#[test]
fn a_panic_becomes_an_error_and_the_node_names_the_frame() {
    let err = guarded(|| -> i32 { panic!("boom") }).expect_err("caught");
    assert_eq!(err, "hdbscan panicked: boom");
    // An invalid config slipped past `new`: the error names the frame.
    let mut node = HdbscanNode::from_clusterer(Hdbscan {
        params: HdbscanParams {
            min_cluster_size: 0,
            ..HdbscanParams::default()
        },
    });
    let cloud = PointCloud {
        header: Header {
            seq: 12,
            ..Header::default()
        },
        points: vec![Point::default(); 3],
    };
    let err = node.cluster(cloud).expect_err("invalid config");
    assert!(
        err.0.starts_with("frame 12: config.min_cluster_size"),
        "{err:?}"
    );
}

#[test]
fn a_cloud_comes_back_labelled_with_header_points_and_eps_zero() {
    let mut node = HdbscanNode::new(HdbscanParams::default()).expect("valid config");
    let points: Vec<Point> = two_blobs_and_noise()
        .iter()
        .map(|&[x, y, z]| Point {
            x,
            y,
            z,
            power: x,
            ..Point::default()
        })
        .collect();
    let cloud = PointCloud {
        header: Header {
            seq: 7,
            stamp_ns: 42,
            frame_id: "radar".into(),
        },
        points,
    };
    let out = node.cluster(cloud.clone()).expect("clusters");
    assert_eq!((&out.header, &out.points), (&cloud.header, &cloud.points));
    assert_eq!((out.n_clusters, out.eps, out.labels.len()), (2, 0.0, 46));
    assert_eq!(node.cluster(cloud).expect("clusters"), out);
}
