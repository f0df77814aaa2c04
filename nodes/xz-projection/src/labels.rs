//! Ground-truth labels of clusters: the majority truth object of each cluster's points,
//! mapped to the LiDAR classes (human 1, non-human 0, noise −1), as `feature-dataset`
//! does for radar.

use runtime_sdk::schemas::{Class, ClusteredCloud, GroundTruth};
use std::collections::BTreeMap;

pub use runtime_sdk::truth::{Majority, NOISE};
pub const NON_HUMAN: i32 = 0;
pub const HUMAN: i32 = 1;

/// The majority truth object of every cluster, over the points with finite
/// coordinates (the points the features / projection use).
pub fn majorities(clusters: &ClusteredCloud, truth_labels: &[i32]) -> BTreeMap<i32, Majority> {
    runtime_sdk::truth::majorities(clusters, truth_labels, |p| {
        p.x.is_finite() && p.y.is_finite() && p.z.is_finite()
    })
}

/// The dataset label of a majority id: [`NOISE`] for noise, [`HUMAN`] / [`NON_HUMAN`] by
/// the object's class in `truth.objects` (`Drone` counts as non-human). `None` for an
/// object of another class or one the truth does not list: the caller writes label
/// [`NOISE`] and counts it.
pub fn class_label(truth: &GroundTruth, object_id: i32) -> Option<i32> {
    runtime_sdk::truth::class_label(truth, object_id, |class| match class {
        Class::Human => Some(HUMAN),
        Class::NonHuman | Class::Drone => Some(NON_HUMAN),
        _ => None,
    })
}
