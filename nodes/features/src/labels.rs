//! Ground-truth labels of clusters: the majority truth object of each cluster's points,
//! mapped to the paper's classes (drone 0, human 1, noise −1).

use crate::features::is_finite;
use runtime_sdk::schemas::{Class, ClusteredCloud, GroundTruth};
use std::collections::BTreeMap;

pub use runtime_sdk::truth::{Majority, NOISE};
pub const DRONE: i32 = 0;
pub const HUMAN: i32 = 1;

/// The majority truth object of every cluster, over the points with finite
/// coordinates (the points the features / projection use).
pub fn majorities(clusters: &ClusteredCloud, truth_labels: &[i32]) -> BTreeMap<i32, Majority> {
    runtime_sdk::truth::majorities(clusters, truth_labels, is_finite)
}

/// The dataset label of a majority id: [`NOISE`] for noise, [`DRONE`] / [`HUMAN`] by the
/// object's class in `truth.objects`. `None` for an object of another class, or one the
/// truth does not list: the row is still written, with label [`NOISE`], and counted.
pub fn class_label(truth: &GroundTruth, object_id: i32) -> Option<i32> {
    runtime_sdk::truth::class_label(truth, object_id, |class| match class {
        Class::Drone => Some(DRONE),
        Class::Human => Some(HUMAN),
        _ => None,
    })
}
