//! The node driven through its exported C declaration, as the runtime drives it.

use super::at;
use runtime_sdk::abi::{STATUS_ERROR, STATUS_OK};
use runtime_sdk::schemas::{ClusteredCloud, GroundTruth, Header, PointCloud};
use runtime_sdk::testing::{Kind, Plugin};

fn kind() -> Kind {
    Plugin::new(crate::runtime_plugin_declaration).only_kind("denoise")
}

#[test]
fn ports_are_declared_with_truth_optional() {
    let k = kind();
    assert_eq!(k.name(), "denoise");
    assert_eq!(
        k.inputs(),
        [
            ("cloud", "PointCloud", true),
            ("truth", "GroundTruth", false)
        ]
    );
    let outputs = [
        ("cloud", "PointCloud", true),
        ("labels", "ClusteredCloud", true),
        ("truth", "GroundTruth", true),
    ];
    assert_eq!(k.outputs(), outputs);
}

#[test]
fn cloud_then_truth_through_the_abi() {
    let mut node = kind()
        .create(r#"{"clutter": false}"#)
        .expect("a valid config");
    let header = Header {
        seq: 2,
        stamp_ns: 100,
        frame_id: "radar".into(),
    };
    let points = vec![
        at(0.0, 3.0, 1.0, 1.0),
        at(0.2, 3.0, 1.0, 1.0),
        at(0.0, 3.0, -1.0, 1.0),
    ];
    let c = node.deliver(
        0,
        &PointCloud {
            header: header.clone(),
            points,
        },
    );
    let out = &c.outputs;
    assert_eq!((c.status, c.error.as_str(), out.len()), (STATUS_OK, "", 2));
    let (cloud, labels) = (c.decoded::<PointCloud>(0), c.decoded::<ClusteredCloud>(1));
    assert_eq!(
        (
            out[0].0,
            out[1].0,
            cloud[0].points.len(),
            labels[0].labels.clone()
        ),
        (0, 1, 2, vec![0, 0, -1])
    );
    let truth = GroundTruth {
        header: header.clone(),
        point_labels: vec![1, 1, -1],
        ..GroundTruth::default()
    };
    let c = node.deliver(1, &truth);
    assert_eq!((c.status, c.outputs.len()), (STATUS_OK, 1));
    let aligned: Vec<GroundTruth> = c.decoded(2);
    assert_eq!(aligned[0].point_labels, [1, 1]);
    // A mismatching truth is an error naming the seq, reported through the ABI.
    node.deliver(
        0,
        &PointCloud {
            header: Header {
                seq: 3,
                ..header.clone()
            },
            points: Vec::new(),
        },
    );
    let c = node.deliver(
        1,
        &GroundTruth {
            header: Header { seq: 3, ..header },
            point_labels: vec![1],
            ..GroundTruth::default()
        },
    );
    assert_eq!(
        (c.status, c.error.as_str()),
        (
            STATUS_ERROR,
            "truth for seq 3 has 1 point_labels but its cloud has 0 points"
        )
    );
}
