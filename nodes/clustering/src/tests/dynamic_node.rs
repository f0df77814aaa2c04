use crate::DynamicDbscan;
use crate::dynamic::{DistanceMode, DynamicDbscanParams};
use runtime_sdk::export::parse_config;
use runtime_sdk::prelude::*;

/// What the runtime's validate glue does: parse the JSON config, then `Node::validate`.
fn validate_json(json: &str) -> Result<(), NodeError> {
    let config: DynamicDbscanParams = parse_config(json)?;
    DynamicDbscan::validate(&config)
}

#[test]
fn config_defaults_and_unknown_keys() {
    let config: DynamicDbscanParams = serde_json::from_str("{}").expect("empty config");
    assert_eq!(config, DynamicDbscanParams::default());
    assert_eq!((config.distances, config.alpha, config.beta, config.eps_low), (DistanceMode::Nearest, 1.0, 2.0, 0.05));
    let partial: DynamicDbscanParams =
        serde_json::from_str(r#"{"distances": "all-pairs", "merge_in_2d": true}"#).expect("partial config");
    assert_eq!((partial.distances, partial.merge_in_2d, partial.min_pts), (DistanceMode::AllPairs, true, 4));
    assert!(validate_json("{}").is_ok());
    let err = validate_json(r#"{"epsilon": 0.5}"#).expect_err("unknown key");
    assert!(err.0.contains("epsilon"), "{err:?}");
    let err = validate_json(r#"{"eps_low": 2.0}"#).expect_err("eps_low above eps_high");
    assert!(err.0.starts_with("config.eps_low: must be below eps_high"), "{err:?}");
    assert!(DynamicDbscan::new(DynamicDbscanParams { alpha: -1.0, ..Default::default() }).is_err());
    // Every config key is documented.
    let documented: Vec<&str> = DynamicDbscan::config_docs().into_iter().map(|(k, _)| k).collect();
    let value = serde_json::to_value(DynamicDbscanParams::default()).expect("serialisable");
    let keys: Vec<&str> = value.as_object().expect("an object").keys().map(String::as_str).collect();
    assert_eq!(documented.len(), keys.len());
    assert!(keys.iter().all(|k| documented.contains(k)), "{keys:?}");
}

#[test]
fn a_cloud_comes_back_labelled_with_header_points_and_the_final_eps() {
    let mut node = DynamicDbscan::new(DynamicDbscanParams::default()).expect("valid config");
    let at = |x: f32, y: f32| Point { x, y, z: 1.0, power: x, ..Point::default() };
    let mut points: Vec<Point> = (0..16).map(|i| at((i % 4) as f32 * 0.1, (i / 4) as f32 * 0.1)).collect();
    points.push(at(9.0, 9.0));
    let cloud = PointCloud { header: Header { seq: 3, stamp_ns: 9, frame_id: "radar".into() }, points };
    let out = node.cluster(cloud.clone()).expect("clusters");
    assert_eq!((out.header.clone(), out.points.clone()), (cloud.header.clone(), cloud.points.clone()));
    assert_eq!(out.n_clusters, 1);
    assert_eq!(out.labels[16], -1);
    assert!(out.labels[..16].iter().all(|&l| l == 0));
    assert!(out.eps > 0.0 && out.eps <= 1.0);
    assert_eq!(node.cluster(cloud).expect("clusters"), out, "no state between frames");
}
