use crate::Dbscan;
use crate::dbscan::DbscanParams;
use runtime_sdk::prelude::*;

#[test]
fn config_defaults_and_unknown_keys() {
    let config: DbscanParams = serde_json::from_str("{}").expect("empty config");
    assert_eq!(
        config,
        DbscanParams {
            eps: 0.2,
            min_pts: 4,
            z_scale: 1.0
        }
    );
    let partial: DbscanParams = serde_json::from_str(r#"{"eps": 0.5}"#).expect("partial config");
    assert_eq!((partial.eps, partial.min_pts), (0.5, 4));
    assert!(serde_json::from_str::<DbscanParams>(r#"{"epsilon": 0.5}"#).is_err());
}

#[test]
fn validate_rejects_bad_configs() {
    assert!(Dbscan::validate(&DbscanParams::default()).is_ok());
    let err = Dbscan::validate(&DbscanParams {
        eps: -1.0,
        ..DbscanParams::default()
    })
    .expect_err("invalid eps");
    assert!(err.0.contains("config.eps"), "{err:?}");
    assert!(
        Dbscan::new(DbscanParams {
            min_pts: 0,
            ..DbscanParams::default()
        })
        .is_err()
    );
}

#[test]
fn a_cloud_comes_back_labelled_with_header_points_and_eps() {
    let mut node = Dbscan::new(DbscanParams {
        eps: 0.3,
        min_pts: 2,
        z_scale: 1.0,
    })
    .expect("valid config");
    let at = |x: f32| Point {
        x,
        power: x,
        ..Point::default()
    };
    let cloud = PointCloud {
        header: Header {
            seq: 7,
            stamp_ns: 42,
            frame_id: "radar".into(),
        },
        points: vec![at(0.0), at(0.25), at(5.0), at(9.0), at(9.125)],
    };
    let out = node.cluster(cloud.clone()).expect("clusters");
    assert_eq!(out.header, cloud.header);
    assert_eq!(out.points, cloud.points);
    assert_eq!(out.labels, [0, 0, -1, 1, 1]);
    assert_eq!((out.n_clusters, out.eps), (2, 0.3));
    // The node keeps no state between frames.
    assert_eq!(node.cluster(cloud).expect("clusters"), out);
}
