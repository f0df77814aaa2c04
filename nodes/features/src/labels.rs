//! Ground-truth labels of clusters: the majority truth object of each cluster's points,
//! mapped to the paper's classes (drone 0, human 1, noise −1).

use crate::features::is_finite;
use runtime_sdk::schemas::{Class, ClusteredCloud, GroundTruth};
use std::collections::BTreeMap;

/// Truth id and dataset label of clutter, ghosts and anything else not an object.
pub const NOISE: i32 = -1;
pub const DRONE: i32 = 0;
pub const HUMAN: i32 = 1;

/// The truth object that contributed most points to a cluster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Majority {
    /// Object id, or [`NOISE`] when clutter is the majority.
    pub object_id: i32,
    /// Points of the cluster from `object_id`.
    pub count: usize,
    /// Points of the cluster.
    pub total: usize,
}

impl Majority {
    /// Share of the cluster's points from the majority (in (0, 1]).
    pub fn purity(&self) -> f32 {
        if self.total == 0 { 0.0 } else { (self.count as f64 / self.total as f64) as f32 }
    }
}

/// The majority of every cluster label ≥ 0, over the same points the features use (the
/// finite ones), so `total` equals the `n_points` feature. `truth_labels` is paired with
/// the points by index; the caller checks the lengths. Truth ids below 0 all count as
/// [`NOISE`]. Ties go to the smaller id; since [`NOISE`] is −1, noise wins every tie
/// against an object: a cluster that is half clutter is not a confident example.
pub fn majorities(clusters: &ClusteredCloud, truth_labels: &[i32]) -> BTreeMap<i32, Majority> {
    let mut counts: BTreeMap<i32, BTreeMap<i32, usize>> = BTreeMap::new();
    let points = clusters.points.iter().zip(&clusters.labels).zip(truth_labels);
    for ((p, &cluster), &id) in points {
        if cluster >= 0 && is_finite(p) {
            *counts.entry(cluster).or_default().entry(id.max(NOISE)).or_default() += 1;
        }
    }
    counts
        .into_iter()
        .map(|(cluster, ids)| {
            let total = ids.values().sum();
            // Ascending ids and a strict `>`: the first (smallest) id of a tie stays.
            let mut best = Majority { object_id: NOISE, count: 0, total };
            for (id, count) in ids {
                if count > best.count {
                    best = Majority { object_id: id, count, total };
                }
            }
            (cluster, best)
        })
        .collect()
}

/// The dataset label of a majority id: [`NOISE`] for noise, [`DRONE`] / [`HUMAN`] by the
/// object's class in `truth.objects`. `None` for an object of another class, or one the
/// truth does not list: the row is still written, with label [`NOISE`], and counted.
pub fn class_label(truth: &GroundTruth, object_id: i32) -> Option<i32> {
    if object_id < 0 {
        return Some(NOISE);
    }
    let object = truth.objects.iter().find(|o| i64::from(o.id) == i64::from(object_id))?;
    match object.class {
        Class::Drone => Some(DRONE),
        Class::Human => Some(HUMAN),
        _ => None,
    }
}
