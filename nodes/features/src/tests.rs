//! Shared builders for the unit tests of this crate.

mod dataset;
mod features;
mod labels;

use runtime_sdk::schemas::{Class, ClusteredCloud, GroundTruth, Header, Point, TruthObject};

pub fn pt(x: f32, y: f32, z: f32, v: f32, power: f32) -> Point {
    Point { x, y, z, v, power }
}

pub fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: seq * 100,
        frame_id: "radar".into(),
    }
}

pub fn cloud(seq: u64, points: Vec<Point>, labels: &[i32]) -> ClusteredCloud {
    ClusteredCloud {
        header: header(seq),
        points,
        labels: labels.to_vec(),
        n_clusters: 0,
        eps: 0.5,
    }
}

/// A cloud of `labels.len()` points along x, one unit apart.
pub fn line_cloud(seq: u64, labels: &[i32]) -> ClusteredCloud {
    let points = (0..labels.len())
        .map(|i| pt(i as f32, 0.0, 0.0, 1.0, 10.0))
        .collect();
    cloud(seq, points, labels)
}

pub fn object(id: u32, class: Class) -> TruthObject {
    TruthObject {
        id,
        class,
        ..TruthObject::default()
    }
}

pub fn truth(seq: u64, point_labels: &[i32], objects: Vec<TruthObject>) -> GroundTruth {
    GroundTruth {
        header: header(seq),
        scenario: "walk".into(),
        objects,
        point_labels: point_labels.to_vec(),
    }
}
