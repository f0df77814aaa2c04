//! Euclidean cluster extraction (PCL's `EuclideanClusterExtraction`): flood fill over
//! points closer than `tolerance`; clusters outside `min_size..=max_size` are noise.

use crate::grid::Grid;
use crate::points::squared_distance;

#[derive(Clone, Debug, PartialEq)]
pub struct ClusterParams {
    /// Largest distance (m) between neighbours of one cluster (inclusive).
    pub tolerance: f32,
    pub min_size: usize,
    pub max_size: usize,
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

/// Flood fill over the neighbour graph (`|p − q| <= tolerance`, in f32, exactly as PCL
/// compares). The components, and so the labels, depend only on that graph, not on the
/// order neighbours are found in.
pub fn euclidean_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> Clusters {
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
