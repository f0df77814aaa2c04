//! Unit tests, one file per module. Helpers shared by several live here.

use runtime_sdk::schemas::Point;

/// A point at (x, y, z), v 0, power 1.
pub(crate) fn at(x: f32, y: f32, z: f32) -> Point {
    Point {
        x,
        y,
        z,
        v: 0.0,
        power: 1.0,
    }
}

pub(crate) use runtime_sdk::testing::algo::Xorshift;

/// Two clusters: ids 0 for the points before `split`, 1 for the rest.
#[track_caller]
pub(crate) fn assert_two_clusters_split_at(clusters: &crate::euclidean::Clusters, split: usize) {
    assert_eq!(clusters.n_clusters, 2);
    assert!(clusters.labels[..split].iter().all(|&l| l == 0));
    assert!(clusters.labels[split..].iter().all(|&l| l == 1));
}

mod background;
mod candidates;
mod config;
mod euclidean;
mod join;
mod node;
mod normals;
mod range_aware;
mod ransac;
mod region_growing;
mod scene;
mod stage;
