//! Ground-truth labels of clusters: the majority truth object of each cluster's points,
//! mapped to the LiDAR classes (human 1, non-human 0, noise −1), as `feature-dataset`
//! does for radar.

use runtime_sdk::schemas::{Class, ClusteredCloud, GroundTruth};
use std::collections::BTreeMap;

/// Truth id and dataset label of floor, walls, furniture and spurious returns.
pub const NOISE: i32 = -1;
pub const NON_HUMAN: i32 = 0;
pub const HUMAN: i32 = 1;

/// The truth object that contributed most points to a cluster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Majority {
    /// Object id, or [`NOISE`] when non-object points are the majority.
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

/// The majority of every cluster label >= 0 over its points with finite x, y, z (the
/// points the projection uses). `truth_labels` is paired with the points by index; the
/// caller checks the lengths. Ties go to the smaller id, so noise (−1) wins every tie
/// against an object: a cluster that is half background is not a confident example.
pub fn majorities(clusters: &ClusteredCloud, truth_labels: &[i32]) -> BTreeMap<i32, Majority> {
    let mut counts: BTreeMap<i32, BTreeMap<i32, usize>> = BTreeMap::new();
    for ((p, &cluster), &id) in clusters.points.iter().zip(&clusters.labels).zip(truth_labels) {
        if cluster >= 0 && p.x.is_finite() && p.y.is_finite() && p.z.is_finite() {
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

/// The dataset label of a majority id: [`NOISE`] for noise, [`HUMAN`] / [`NON_HUMAN`] by
/// the object's class in `truth.objects` (`Drone` counts as non-human). `None` for an
/// object of another class or one the truth does not list: the caller writes label
/// [`NOISE`] and counts it.
pub fn class_label(truth: &GroundTruth, object_id: i32) -> Option<i32> {
    if object_id < 0 {
        return Some(NOISE);
    }
    let object = truth.objects.iter().find(|o| i64::from(o.id) == i64::from(object_id))?;
    match object.class {
        Class::Human => Some(HUMAN),
        Class::NonHuman | Class::Drone => Some(NON_HUMAN),
        _ => None,
    }
}
