use crate::dbscan::DbscanParams;
use crate::{Dbscan, DbscanConfig, dbscan, scenes};
use runtime_sdk::prelude::*;
use runtime_sdk::testing::Plugin;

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
    // The node's config: the same keys plus `threads`, default 1.
    let config: DbscanConfig = serde_json::from_str("{}").expect("empty config");
    assert_eq!(config, DbscanConfig::from(DbscanParams::default()));
    assert_eq!(config.threads, 1);
    let config: DbscanConfig =
        serde_json::from_str(r#"{"eps": 0.5, "threads": 0}"#).expect("all cores");
    assert_eq!((config.eps, config.min_pts, config.threads), (0.5, 4, 0));
}

#[test]
fn the_threads_key_through_the_abi() {
    let kind = Plugin::new(crate::runtime_plugin_declaration).kind("dbscan");
    assert_eq!(kind.config_defaults()["threads"], 1);
    assert!(
        kind.config_docs()["threads"]
            .as_str()
            .expect("doc")
            .contains("0 = all cores")
    );
    for ok in [
        r#"{"threads": 0}"#,
        r#"{"threads": 2}"#,
        r#"{"threads": 256}"#,
    ] {
        kind.validate(ok).expect(ok);
    }
    let err = kind.validate(r#"{"threads": 257}"#).expect_err("too many");
    assert_eq!(err, "config.threads: at most 256 (got 257); 0 = all cores");
    for bad in [
        r#"{"threads": -1}"#,
        r#"{"threads": "two"}"#,
        r#"{"threads": 1.5}"#,
    ] {
        let err = kind.validate(bad).expect_err(bad);
        assert!(err.starts_with("config.threads: "), "{bad}: {err}");
    }
    let err = kind.validate(r#"{"thread": 2}"#).expect_err("misspelt");
    assert!(err.starts_with("config.thread: unknown field"), "{err}");
    kind.create(r#"{"threads": 2, "eps": 0.3}"#)
        .expect("a node on 2 threads");
}

#[test]
fn threads_give_the_same_labels() {
    let points = scenes::scene(60_000, 4);
    let cloud = PointCloud {
        header: Header::default(),
        points: points
            .iter()
            .map(|&[x, y, z]| Point {
                x,
                y,
                z,
                ..Point::default()
            })
            .collect(),
    };
    let expected = dbscan(&points, &DbscanParams::default()).expect("valid");
    for threads in [0, 1, 2, 3] {
        let mut node = Dbscan::new(DbscanConfig {
            threads,
            ..DbscanConfig::default()
        })
        .expect("valid config");
        let out = node.cluster(cloud.clone()).expect("clusters");
        assert_eq!(
            (&out.labels, out.n_clusters as usize),
            (&expected.labels, expected.n_clusters)
        );
    }
}

#[test]
fn validate_rejects_bad_configs() {
    assert!(Dbscan::validate(&DbscanConfig::default()).is_ok());
    let err = Dbscan::validate(&DbscanConfig {
        eps: -1.0,
        ..DbscanConfig::default()
    })
    .expect_err("invalid eps");
    assert!(err.0.contains("config.eps"), "{err:?}");
    assert!(
        Dbscan::checked(DbscanConfig {
            min_pts: 0,
            ..DbscanConfig::default()
        })
        .is_err()
    );
    let err = Dbscan::checked(DbscanConfig {
        threads: 1000,
        ..DbscanConfig::default()
    })
    .err()
    .expect("too many threads");
    assert!(err.0.contains("config.threads"), "{err:?}");
}

#[test]
fn a_cloud_comes_back_labelled_with_header_points_and_eps() {
    let mut node = Dbscan::new(
        DbscanParams {
            eps: 0.3,
            min_pts: 2,
            z_scale: 1.0,
        }
        .into(),
    )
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
