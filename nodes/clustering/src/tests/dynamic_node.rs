use crate::DynamicDbscan;
use crate::dynamic::{DistanceMode, DynamicDbscanParams, HeightOf};
use runtime_sdk::prelude::*;
use runtime_sdk::testing;

fn validate_json(json: &str) -> Result<(), NodeError> {
    testing::validate_json::<DynamicDbscan>(json)
}

#[test]
fn config_defaults_and_unknown_keys() {
    let config = testing::empty_config::<DynamicDbscanParams>();
    // Defaults chosen by nodes/eval/examples/why_wrong/ (see the README).
    assert_eq!(
        (config.distances, config.alpha, config.beta, config.eps_low),
        (DistanceMode::AllPairs, 1.0, 2.0, 0.35)
    );
    assert_eq!(
        (
            config.min_pts,
            config.z_scale,
            config.eps_high,
            config.merge_in_2d
        ),
        (3, 0.5, 0.5, true)
    );
    assert_eq!(
        (config.height_of, config.merge_max_gap),
        (HeightOf::Clustered, Some(0.5))
    );
    let partial: DynamicDbscanParams = serde_json::from_str(
        r#"{"distances": "nearest", "merge_in_2d": false, "merge_max_gap": null, "height_of": "cloud"}"#,
    )
    .expect("partial config");
    assert_eq!(
        (partial.distances, partial.merge_in_2d, partial.min_pts),
        (DistanceMode::Nearest, false, 3)
    );
    assert_eq!(
        (partial.height_of, partial.merge_max_gap),
        (HeightOf::Cloud, None)
    );
    assert!(validate_json("{}").is_ok());
    let err = validate_json(r#"{"epsilon": 0.5}"#).expect_err("unknown key");
    assert!(err.0.contains("epsilon"), "{err:?}");
    let err = validate_json(r#"{"eps_low": 2.0}"#).expect_err("eps_low above eps_high");
    assert!(
        err.0.starts_with("config.eps_low: must be below eps_high"),
        "{err:?}"
    );
    assert!(
        DynamicDbscan::checked(DynamicDbscanParams {
            alpha: -1.0,
            ..Default::default()
        })
        .is_err()
    );
    // Every config key is documented.
    testing::assert_config_documented::<DynamicDbscan>();
}

#[test]
fn a_cloud_comes_back_labelled_with_header_points_and_the_final_eps() {
    let mut node = DynamicDbscan::new(DynamicDbscanParams::default()).expect("valid config");
    let at = |x: f32, y: f32| Point {
        x,
        y,
        z: 1.0,
        power: x,
        ..Point::default()
    };
    let mut points: Vec<Point> = (0..16)
        .map(|i| at((i % 4) as f32 * 0.1, (i / 4) as f32 * 0.1))
        .collect();
    points.push(at(9.0, 9.0));
    let cloud = PointCloud {
        header: Header {
            seq: 3,
            stamp_ns: 9,
            frame_id: "radar".into(),
        },
        points,
    };
    let out = node.cluster(cloud.clone()).expect("clusters");
    assert_eq!(
        (out.header.clone(), out.points.clone()),
        (cloud.header.clone(), cloud.points.clone())
    );
    assert_eq!(out.n_clusters, 1);
    assert_eq!(out.labels[16], -1);
    assert!(out.labels[..16].iter().all(|&l| l == 0));
    assert!(out.eps > 0.0 && out.eps <= 1.0);
    assert_eq!(
        node.cluster(cloud).expect("clusters"),
        out,
        "no state between frames"
    );
}
