//! Stage 4: outlier removal, PCL-style. Both functions return one `keep` flag per point.
//!
//! Positions are f64 so that squared distances of huge (but finite) f32 coordinates
//! stay finite. Below [`PAIRWISE_BELOW`] points a pairwise scan is used, above it a
//! `kiddo` k-d tree; either way every distance that decides anything is computed here
//! by `squared_distance`, so both paths give the same answer (the tests check this).

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;

/// Below this many points a pairwise scan beats building a tree (radar frames: ~22).
pub const PAIRWISE_BELOW: usize = 32;

/// Relative slack on the squared radius handed to the tree; candidates are re-checked
/// exactly, so this can only add candidates, never lose a true neighbour.
const TREE_RADIUS_SLACK: f64 = 1.001;

fn squared_distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx * dx + dy * dy + dz * dz
}

fn tree_of(points: &[[f64; 3]]) -> ImmutableKdTree<f64, 3> {
    ImmutableKdTree::new_from_slice(points)
}

/// How neighbours are found; both give the same answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Search {
    Pairwise,
    KdTree,
}

impl Search {
    /// The cheaper one for a cloud of `n` points.
    pub fn for_len(n: usize) -> Search {
        if n < PAIRWISE_BELOW {
            Search::Pairwise
        } else {
            Search::KdTree
        }
    }
}

/// Mean distance from each point to its `k` nearest other points (`points.len() > k`).
fn mean_k_distances(points: &[[f64; 3]], k: usize, search: Search) -> Vec<f64> {
    let mean = |mut squared: Vec<f64>| -> f64 {
        squared.truncate(k);
        squared.iter().map(|d| d.sqrt()).sum::<f64>() / k as f64
    };
    if search == Search::Pairwise {
        return (0..points.len())
            .map(|i| {
                let mut d: Vec<f64> = points
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, q)| squared_distance(&points[i], q))
                    .collect();
                d.sort_unstable_by(f64::total_cmp);
                mean(d)
            })
            .collect();
    }
    let tree = tree_of(points);
    let wanted = NonZero::new(k + 1).unwrap_or(NonZero::<usize>::MIN);
    (0..points.len())
        .map(|i| {
            let found = tree.nearest_n::<SquaredEuclidean>(&points[i], wanted);
            let mut others: Vec<usize> = found
                .iter()
                .map(|n| n.item as usize)
                .filter(|&j| j != i)
                .collect();
            // Self is absent only when k + 1 duplicates sit on it; all are at 0 then anyway.
            others.truncate(k);
            let mut d: Vec<f64> = others
                .iter()
                .map(|&j| squared_distance(&points[i], &points[j]))
                .collect();
            d.sort_unstable_by(f64::total_cmp);
            mean(d)
        })
        .collect()
}

/// Statistical outlier removal: a point is removed when the mean distance to its `k`
/// nearest neighbours exceeds the cloud's mean of those distances plus `std_ratio`
/// standard deviations (sample std, as PCL). A cloud of at most `k` points has no
/// statistics to speak of: every point is kept.
pub fn statistical(points: &[[f64; 3]], k: usize, std_ratio: f32, search: Search) -> Vec<bool> {
    let n = points.len();
    if k == 0 || n <= k {
        return vec![true; n];
    }
    let distances = mean_k_distances(points, k, search);
    let mean = distances.iter().sum::<f64>() / n as f64;
    let variance = distances
        .iter()
        .map(|d| (d - mean) * (d - mean))
        .sum::<f64>()
        / (n - 1) as f64;
    let threshold = mean + std_ratio as f64 * variance.sqrt();
    distances.iter().map(|&d| d <= threshold).collect()
}

/// Radius outlier removal: a point is kept when at least `min_neighbours` other points
/// lie within `radius` (distance `<= radius`; duplicates count as neighbours).
pub fn radius(
    points: &[[f64; 3]],
    radius: f32,
    min_neighbours: usize,
    search: Search,
) -> Vec<bool> {
    if min_neighbours == 0 {
        return vec![true; points.len()];
    }
    let r2 = radius as f64 * radius as f64;
    if search == Search::Pairwise {
        return (0..points.len())
            .map(|i| {
                let near = points
                    .iter()
                    .enumerate()
                    .filter(|&(j, q)| j != i && squared_distance(&points[i], q) <= r2);
                near.count() >= min_neighbours
            })
            .collect();
    }
    let tree = tree_of(points);
    (0..points.len())
        .map(|i| {
            let candidates =
                tree.within_unsorted::<SquaredEuclidean>(&points[i], r2 * TREE_RADIUS_SLACK);
            let near = candidates
                .iter()
                .map(|n| n.item as usize)
                .filter(|&j| j != i && squared_distance(&points[i], &points[j]) <= r2);
            near.count() >= min_neighbours
        })
        .collect()
}
