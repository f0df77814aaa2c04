//! Range-aware Euclidean clustering: the *vertical* link distance grows with the
//! horizontal range, `tol(r) = max(tolerance, range_factor · r)`; horizontally it stays
//! `tolerance`.
//!
//! Why: a spinning LiDAR's rings fan out, so the vertical gap between two rings on one
//! person is `r · Δθ` (VLP-16: 2° → 0.35 m at 10 m, 0.52 m at 15 m), while along a ring
//! the points stay close (0.2° → 5 cm at 15 m). One fixed tolerance either breaks far
//! people into single rings (0.3 m) or merges people walking side by side (a larger one).
//! Growing only the vertical distance keeps a far person whole and still splits two far
//! people 0.3 m apart.
//!
//! How: heights are scaled by `tolerance / tol(r)` per point and the fixed-tolerance
//! clustering (dbscan-core's grid, exact) runs on the scaled points, so two points at
//! range r link when `dx² + dy² + (dz · tolerance / tol(r))² <= tolerance²` (up to the
//! tiny difference of two neighbours' scales). Components are numbered by lowest index.

use crate::euclidean::{ClusterParams, Clusters, euclidean_clusters};

/// The vertical link distance of a point at `p` (m).
pub fn tolerance_at(p: &[f32; 3], params: &ClusterParams) -> f32 {
    let range = (p[0] * p[0] + p[1] * p[1]).sqrt();
    params.tolerance.max(params.range_factor * range)
}

/// Clusters of finite points.
pub fn range_aware_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> Clusters {
    let scaled: Vec<[f32; 3]> = xyz
        .iter()
        .map(|p| {
            [
                p[0],
                p[1],
                p[2] * params.tolerance / tolerance_at(p, params),
            ]
        })
        .collect();
    euclidean_clusters(
        &scaled,
        &ClusterParams {
            range_factor: 0.0,
            ..params.clone()
        },
    )
}
