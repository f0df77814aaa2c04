//! Exact DBSCAN (Ester et al. 1996) with scikit-learn's labelling.
//!
//! Semantics, all distances Euclidean in the *scaled* space `(x, y, z · z_scale)`:
//!
//! - **core**: at least `min_pts` points, itself included, lie within distance `≤ eps`;
//! - **clusters** are the connected components of core points (two cores are connected
//!   when within `eps`), numbered `0, 1, …` in the order of their lowest-index core point;
//! - **border**: a non-core point within `eps` of some core point. It joins the cluster
//!   with the *lowest number* among those having a core point within `eps` of it — which
//!   is what scikit-learn does (it expands clusters one after another, seeding each at
//!   the lowest-index unlabelled core point, and never relabels a point);
//! - **noise** (`-1`): everything else, and every point with a non-finite coordinate
//!   (after scaling): such a point is never core, never a neighbour, never an error.
//!
//! Labels therefore depend only on the input order, not on how a cluster is traversed.

use crate::neighbours::{BRUTE_FORCE_BELOW, Neighbours};
use serde::{Deserialize, Serialize};

/// Label of a point that belongs to no cluster.
pub const NOISE: i32 = -1;

/// Parameters; also the `dbscan` node's config (hence the serde attributes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DbscanParams {
    /// Neighbourhood radius in metres of the scaled space.
    pub eps: f32,
    /// Points (the point itself included) within `eps` that make a point core.
    pub min_pts: usize,
    /// Multiplies z before distances: < 1 merges vertically spread points (a standing
    /// person), > 1 separates objects stacked above each other (a drone over a head).
    pub z_scale: f32,
}

impl Default for DbscanParams {
    fn default() -> Self {
        DbscanParams { eps: 0.2, min_pts: 4, z_scale: 1.0 }
    }
}

impl DbscanParams {
    /// Errors name the node's config keys, so the runtime can show them unchanged.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.eps.is_finite() && self.eps > 0.0) {
            return Err(format!("config.eps: must be finite and > 0 (got {})", self.eps));
        }
        if self.min_pts < 1 {
            return Err("config.min_pts: must be at least 1 (got 0)".to_string());
        }
        if !(self.z_scale.is_finite() && self.z_scale > 0.0) {
            return Err(format!("config.z_scale: must be finite and > 0 (got {})", self.z_scale));
        }
        Ok(())
    }
}

/// The result: one label and one core flag per input point, in input order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Clustering {
    /// Cluster number per point, [`NOISE`] for noise.
    pub labels: Vec<i32>,
    pub n_clusters: usize,
    pub core: Vec<bool>,
}

/// Clusters `points` (`[x, y, z]` in metres). Errors only on invalid parameters or more
/// than `i32::MAX` points (labels are `i32`).
pub fn dbscan(points: &[[f32; 3]], params: &DbscanParams) -> Result<Clustering, String> {
    let search = if points.len() < BRUTE_FORCE_BELOW { Search::BruteForce } else { Search::KdTree };
    dbscan_with(points, params, search)
}

/// How neighbourhoods are found; both give identical results (tested).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Search {
    BruteForce,
    KdTree,
}

pub(crate) fn dbscan_with(points: &[[f32; 3]], params: &DbscanParams, search: Search) -> Result<Clustering, String> {
    params.validate()?;
    if i32::try_from(points.len()).is_err() {
        return Err(format!("{} points: at most {} can be labelled", points.len(), i32::MAX));
    }
    let scaled: Vec<[f32; 3]> = points.iter().map(|&[x, y, z]| [x, y, z * params.z_scale]).collect();
    let neighbours = Neighbours::new(&scaled, params.eps, search);

    // Pass 1: core flags. Neighbour lists are not kept: in dense blobs they would cost
    // O(n · neighbours) memory; querying each core point once more in pass 2 is cheaper.
    let core: Vec<bool> = (0..scaled.len()).map(|i| neighbours.has_at_least(i, params.min_pts)).collect();

    // Pass 2: expand clusters in seed order with an explicit stack (no recursion). A point
    // is labelled when first reached and only core points are pushed, so each point is
    // pushed at most once and the stack never exceeds n.
    let mut labels = vec![NOISE; scaled.len()];
    let mut n_clusters = 0;
    let mut stack = Vec::new();
    for seed in 0..scaled.len() {
        if !core[seed] || labels[seed] != NOISE {
            continue;
        }
        let cluster = n_clusters as i32; // < n ≤ i32::MAX, checked above
        n_clusters += 1;
        labels[seed] = cluster;
        stack.push(seed);
        while let Some(p) = stack.pop() {
            neighbours.for_each(p, |q| {
                if labels[q] == NOISE {
                    labels[q] = cluster;
                    if core[q] {
                        stack.push(q);
                    }
                }
            });
        }
    }
    Ok(Clustering { labels, n_clusters, core })
}
