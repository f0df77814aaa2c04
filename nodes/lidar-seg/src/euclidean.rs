//! Euclidean cluster extraction (PCL's `EuclideanClusterExtraction`): connected
//! components of the graph "closer than `tolerance`"; clusters outside
//! `min_size..=max_size` are noise.
//!
//! That graph's components are exactly DBSCAN's clusters with min_pts 1 (every point is
//! core), numbered the same way (by lowest point index), and with the same f32 test
//! (`dx² + dy² + dz² ≤ tolerance²`): so [`euclidean_clusters`] runs `dbscan-core`'s
//! grid DBSCAN, 1.6–3.5× faster than the flood fill below on the benchmark frame
//! (identical labels, tested), which stays as the fallback and the tests' reference.

use crate::grid::Grid;
use crate::points::squared_distance;
use dbscan_core::{DbscanParams, dbscan};

#[derive(Clone, Debug, PartialEq)]
pub struct ClusterParams {
    /// Largest distance (m) between neighbours of one cluster (inclusive).
    pub tolerance: f32,
    pub min_size: usize,
    pub max_size: usize,
    /// 0: one fixed `tolerance` (PCL's). > 0: the vertical link distance grows with
    /// range, `max(tolerance, range_factor · r)` (module `range_aware`).
    pub range_factor: f32,
}

/// A clustering of finite points.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Clusters {
    /// Per point: cluster id `0..n_clusters`, or −1 for points of too small / too large
    /// clusters. Ids are numbered in order of each cluster's first (lowest) point index.
    pub labels: Vec<i32>,
    pub n_clusters: usize,
}

/// Label the points of every component of size `min_size..=max_size` (`members` lists
/// each component; they come in order of their lowest index). Shared with region growing.
pub fn label_components(
    n: usize,
    components: Vec<Vec<usize>>,
    min_size: usize,
    max_size: usize,
) -> Clusters {
    let mut labels = vec![-1; n];
    let mut n_clusters = 0;
    for members in components
        .into_iter()
        .filter(|m| (min_size..=max_size).contains(&m.len()))
    {
        for i in members {
            labels[i] = n_clusters as i32;
        }
        n_clusters += 1;
    }
    Clusters { labels, n_clusters }
}

/// The components of the neighbour graph (`|p − q| <= tolerance`, in f32, exactly as
/// PCL compares), labelled by [`label_components`]' rules. The labels depend only on that
/// graph, not on the order neighbours are found in.
pub fn euclidean_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> Clusters {
    if params.range_factor > 0.0 {
        return crate::range_aware::range_aware_clusters(xyz, params);
    }
    let as_dbscan = DbscanParams {
        eps: params.tolerance,
        min_pts: 1,
        z_scale: 1.0,
    };
    match dbscan(xyz, &as_dbscan) {
        Ok(components) => sized(&components.labels, components.n_clusters, params),
        // A tolerance DBSCAN refuses (not finite and > 0; the node validates it) or more
        // than i32::MAX points: the flood fill has neither limit.
        Err(_) => flood_fill_clusters(xyz, params),
    }
}

/// DBSCAN's components (numbered by lowest index, every point in one) with those outside
/// `min_size..=max_size` made noise and the rest renumbered in order, as
/// [`label_components`] does.
fn sized(labels: &[i32], n_components: usize, params: &ClusterParams) -> Clusters {
    let mut size = vec![0usize; n_components];
    for &l in labels.iter().filter(|&&l| l >= 0) {
        size[l as usize] += 1;
    }
    let mut n_clusters = 0;
    let renumbered: Vec<i32> = size
        .iter()
        .map(|s| {
            if (params.min_size..=params.max_size).contains(s) {
                n_clusters += 1;
                n_clusters as i32 - 1
            } else {
                -1
            }
        })
        .collect();
    let labels = labels
        .iter()
        .map(|&l| if l >= 0 { renumbered[l as usize] } else { -1 })
        .collect();
    Clusters { labels, n_clusters }
}

/// The same components by flood fill over a grid of tolerance-sized cells.
pub fn flood_fill_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> Clusters {
    let r2 = params.tolerance * params.tolerance;
    let mut grid = Grid::new(xyz, params.tolerance);
    let mut components = Vec::new();
    for seed in 0..xyz.len() {
        if grid.is_taken(seed) {
            continue;
        }
        grid.take(seed);
        let mut members = vec![seed];
        let mut next = 0;
        while next < members.len() {
            let p = xyz[members[next]];
            grid.take_around(members[next], &mut members, |j| {
                squared_distance(&p, &xyz[j]) <= r2
            });
            next += 1;
        }
        components.push(members);
    }
    label_components(xyz.len(), components, params.min_size, params.max_size)
}
