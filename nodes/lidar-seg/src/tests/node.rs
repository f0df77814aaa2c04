//! The nodes driven through their exported C declarations, as the runtime drives them.

use super::at;
use runtime_sdk::abi::{STATUS_ERROR, STATUS_OK};
use runtime_sdk::schemas::{self, ClusteredCloud, GroundTruth, Header, Message, Point, PointCloud};
use runtime_sdk::testing::{Instance, Kind, Plugin};

fn kind(name: &str) -> Kind {
    Plugin::new(crate::runtime_plugin_declaration).kind(name)
}

/// A node of kind `name`, created with `config`.
fn create(name: &str, config: &str) -> Instance {
    let k = kind(name);
    k.create(config)
        .unwrap_or_else(|e| panic!("{}: {e}", k.name()))
}

/// A cloud message of `points` under `header`.
fn cloud(header: &Header, points: Vec<Point>) -> PointCloud {
    PointCloud {
        header: header.clone(),
        points,
    }
}

/// Deliver one message on input `port`: (status, error text, outputs as (port, bytes)).
fn deliver<T: Message>(
    node: &mut Instance,
    port: u32,
    msg: &T,
) -> (i32, String, Vec<(u32, Vec<u8>)>) {
    node.deliver(port, msg).parts()
}

#[test]
fn four_kinds_with_their_ports() {
    let inputs = [
        ("cloud", "PointCloud", true),
        ("truth", "GroundTruth", false),
    ];
    let filters = vec![
        ("cloud", "PointCloud", true),
        ("labels", "ClusteredCloud", true),
        ("truth", "GroundTruth", true),
    ];
    let clusterers = vec![
        ("clusters", "ClusteredCloud", true),
        ("truth", "GroundTruth", true),
    ];
    for (name, outputs) in [
        ("ground-ransac", &filters),
        ("background-subtract", &filters),
        ("euclidean-cluster", &clusterers),
        ("region-growing", &clusterers),
    ] {
        let k = kind(name);
        assert_eq!(k.inputs(), inputs, "{name}");
        assert_eq!(&k.outputs(), outputs, "{name}");
    }
}

#[test]
fn a_bad_config_is_refused_naming_the_key() {
    let err = kind("ground-ransac")
        .create(r#"{"max_angle_deg": -5}"#)
        .expect_err("refused");
    assert!(
        err.contains("config.max_angle_deg: must be within 0..=90 (got -5)"),
        "{err}"
    );
    let err = kind("euclidean-cluster")
        .create(r#"{"tolerence": 0.3}"#)
        .expect_err("refused");
    assert!(err.contains("unknown field `tolerence`"), "{err}");
}

#[test]
fn ground_ransac_truth_first_then_cloud_through_the_abi() {
    let mut node = create("ground-ransac", r#"{"max_distance": 0.05}"#);
    let header = Header {
        seq: 5,
        stamp_ns: 1,
        frame_id: "lidar".into(),
    };
    let mut points: Vec<_> = (0..25)
        .map(|i| at((i % 5) as f32, (i / 5) as f32, 0.0))
        .collect();
    points.push(at(2.0, 2.0, 1.5));
    let labels: Vec<i32> = (0..26).map(|i| if i == 25 { 3 } else { -1 }).collect();
    let truth = GroundTruth {
        header: header.clone(),
        point_labels: labels,
        ..GroundTruth::default()
    };
    let (status, err, out) = deliver(&mut node, 1, &truth);
    assert_eq!((status, err.as_str(), out.len()), (STATUS_OK, "", 0));
    let (status, err, out) = deliver(&mut node, 0, &cloud(&header, points));
    assert_eq!(
        (
            status,
            err.as_str(),
            out.iter().map(|o| o.0).collect::<Vec<_>>()
        ),
        (STATUS_OK, "", vec![0, 1, 2])
    );
    let kept: PointCloud = schemas::decode(&out[0].1).unwrap();
    let labels: ClusteredCloud = schemas::decode(&out[1].1).unwrap();
    let aligned: GroundTruth = schemas::decode(&out[2].1).unwrap();
    assert_eq!(
        (kept.points, labels.labels.len(), aligned.point_labels),
        (vec![at(2.0, 2.0, 1.5)], 26, vec![3])
    );
    // A truth that does not fit its cloud is an error naming the seq.
    let header = Header { seq: 6, ..header };
    deliver(&mut node, 0, &cloud(&header, vec![at(0.0, 0.0, 0.0)]));
    let bad = GroundTruth {
        header,
        point_labels: vec![1, 2],
        ..GroundTruth::default()
    };
    let (status, err, _) = deliver(&mut node, 1, &bad);
    assert_eq!(
        (status, err.as_str()),
        (
            STATUS_ERROR,
            "truth for seq 6 has 2 point_labels but its cloud has 1 points"
        )
    );
}

#[test]
fn euclidean_cluster_passes_truth_through_and_refuses_a_wrong_schema() {
    let mut node = create("euclidean-cluster", r#"{"min_size": 2}"#);
    let header = Header {
        seq: 1,
        ..Header::default()
    };
    let points = vec![at(0.0, 0.0, 0.0), at(0.1, 0.0, 0.0), at(9.0, 0.0, 0.0)];
    let (status, _, out) = deliver(&mut node, 0, &cloud(&header, points));
    assert_eq!((status, out.len(), out[0].0), (STATUS_OK, 1, 0));
    let clusters: ClusteredCloud = schemas::decode(&out[0].1).unwrap();
    assert_eq!((clusters.labels, clusters.n_clusters), (vec![0, 0, -1], 1));
    let (status, _, out) = deliver(
        &mut node,
        1,
        &GroundTruth {
            header,
            point_labels: vec![7, 7, -1],
            ..GroundTruth::default()
        },
    );
    assert_eq!((status, out[0].0), (STATUS_OK, 1));
    assert_eq!(
        schemas::decode::<GroundTruth>(&out[0].1)
            .unwrap()
            .point_labels,
        [7, 7, -1]
    );
    // A GroundTruth on the cloud port is refused with the port named.
    let (status, err, _) = deliver(&mut node, 0, &GroundTruth::default());
    assert_eq!(
        (status, err.as_str()),
        (
            STATUS_ERROR,
            "input `cloud` carries `GroundTruth`, not `PointCloud`"
        )
    );
}
