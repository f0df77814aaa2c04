//! The node driven through its exported C declaration, as the runtime drives it.

use runtime_sdk::abi::{STATUS_END, STATUS_OK};
use runtime_sdk::schemas::{self, GroundTruth, PointCloud};
use runtime_sdk::testing::Plugin;

#[test]
fn a_source_of_cloud_and_truth_that_ends() {
    let k = Plugin::new(crate::runtime_plugin_declaration).only_kind("lidar-sim");
    assert!(k.inputs().is_empty());
    let names: Vec<_> = k.outputs().into_iter().map(|(n, s, _)| (n, s)).collect();
    assert_eq!(names, [("cloud", "PointCloud"), ("truth", "GroundTruth")]);

    let err = k.create(r#"{"dropout": 2}"#).expect_err("refused");
    assert!(err.contains("config.dropout"), "{err}");
    let mut node = k
        .create(r#"{"frames": 2, "azimuth_resolution_deg": 2}"#)
        .expect("a valid config");
    let mut statuses = Vec::new();
    let mut outputs: Vec<(u32, Vec<u8>)> = Vec::new();
    for _ in 0..3 {
        let mut c = node.next();
        statuses.push(c.status);
        outputs.append(&mut c.outputs);
    }
    assert_eq!(statuses, [STATUS_OK, STATUS_OK, STATUS_END]);
    assert_eq!(
        outputs.iter().map(|(p, _)| *p).collect::<Vec<_>>(),
        [0, 1, 0, 1]
    );
    let cloud: PointCloud = schemas::decode(&outputs[2].1).expect("a cloud");
    let truth: GroundTruth = schemas::decode(&outputs[3].1).expect("a truth");
    assert_eq!(
        (cloud.header.seq, truth.header.seq, truth.scenario.as_str()),
        (1, 1, "person-crossing")
    );
    assert_eq!(
        (cloud.header.stamp_ns, cloud.header.frame_id.as_str()),
        (100_000_000, "lidar")
    );
    assert_eq!(cloud.points.len(), truth.point_labels.len());
}
