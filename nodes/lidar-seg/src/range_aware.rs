//! Range-aware Euclidean clustering: the link distance grows with the horizontal range,
//! `tol(r) = max(tolerance, range_factor · r)`.
//!
//! Why: a spinning LiDAR's rings fan out, so the vertical gap between two rings on one
//! person is `r · Δθ` (VLP-16: 2° → 0.35 m at 10 m, 0.52 m at 15 m). One fixed tolerance
//! either breaks far people into single rings (0.3 m) or merges near people walking side
//! by side (a larger one). A pair is linked when `|p − q| <= tol(min(r_p, r_q))`: the
//! nearer point's tolerance, so it is symmetric and never looser than either point's.
//! Components are numbered like [`crate::euclidean::label_components`] (by lowest index).

use crate::euclidean::{ClusterParams, Clusters, label_components};
use crate::neighbours::Neighbours;
use crate::points::squared_distance;
use dbscan_core::union_find::UnionFind;

/// The link distance of a point at `p` (m).
pub fn tolerance_at(p: &[f32; 3], params: &ClusterParams) -> f32 {
    let range = (p[0] * p[0] + p[1] * p[1]).sqrt();
    params.tolerance.max(params.range_factor * range)
}

/// Clusters of finite points (callers keep `xyz.len() <= u32::MAX`).
pub fn range_aware_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> Clusters {
    let tolerances: Vec<f32> = xyz.iter().map(|p| tolerance_at(p, params)).collect();
    let neighbours = Neighbours::new(xyz);
    let mut sets = UnionFind::new(xyz.len());
    let mut found = Vec::new();
    for (i, p) in xyz.iter().enumerate() {
        // Every partner within the pair's tolerance is within i's own: query that radius.
        neighbours.within(i, tolerances[i], &mut found);
        for &j in found.iter().filter(|&&j| j > i) {
            let t = tolerances[i].min(tolerances[j]);
            if squared_distance(p, &xyz[j]) <= t * t {
                sets.union(i, j);
            }
        }
    }
    // Roots are the smallest member, so grouping by root in index order numbers
    // components by their lowest index, as label_components expects.
    let mut index_of_root = vec![usize::MAX; xyz.len()];
    let mut components: Vec<Vec<usize>> = Vec::new();
    for i in 0..xyz.len() {
        let root = sets.find(i);
        if index_of_root[root] == usize::MAX {
            index_of_root[root] = components.len();
            components.push(Vec::new());
        }
        components[index_of_root[root]].push(i);
    }
    label_components(xyz.len(), components, params.min_size, params.max_size)
}
