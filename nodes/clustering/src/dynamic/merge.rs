//! Step 4: merge clusters whose centroids lie within `merge_distance`.
//!
//! Centroids are the mean (x, y, z) of a cluster's points in real coordinates (not
//! z-scaled: ω is a physical distance). The distance is 3-D unless `merge_in_2d`, then
//! (x, y) only. With `merge_max_gap`, a pair also needs the vertical gap between the two
//! clusters' z ranges (real z) to be at most that: pieces of one body overlap or nearly
//! touch in height, a drone above a head leaves air between them. Merging is transitive (union-find over the original clusters, comparing
//! the *original* centroids, so the result does not depend on merge order). Merged
//! clusters are renumbered 0..k−1 in the order of their lowest point index.

use super::params::DynamicDbscanParams;
use crate::dbscan::{Clustering, NOISE};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Merged {
    pub labels: Vec<i32>,
    pub n_clusters: usize,
    /// Unions that joined two different groups.
    pub merges: usize,
}

/// Each cluster's `(lowest z, highest z)`, real coordinates.
fn z_ranges(points: &[[f32; 3]], clustering: &Clustering) -> Vec<(f32, f32)> {
    let mut ranges = vec![(f32::INFINITY, f32::NEG_INFINITY); clustering.n_clusters];
    for (p, &label) in points.iter().zip(&clustering.labels) {
        if let Some(r) = usize::try_from(label).ok().and_then(|l| ranges.get_mut(l)) {
            *r = (r.0.min(p[2]), r.1.max(p[2]));
        }
    }
    ranges
}

/// The vertical gap between two z ranges: 0 when they overlap or touch.
pub fn vertical_gap(a: (f32, f32), b: (f32, f32)) -> f32 {
    (a.0.max(b.0) - a.1.min(b.1)).max(0.0)
}

fn centroids(points: &[[f32; 3]], clustering: &Clustering) -> Vec<[f64; 3]> {
    let mut sums = vec![([0.0f64; 3], 0usize); clustering.n_clusters];
    for (p, &label) in points.iter().zip(&clustering.labels) {
        if let Some((sum, count)) = usize::try_from(label).ok().and_then(|l| sums.get_mut(l)) {
            sum.iter_mut().zip(p).for_each(|(s, &c)| *s += f64::from(c));
            *count += 1;
        }
    }
    sums.into_iter()
        .map(|(sum, count)| sum.map(|s| s / count.max(1) as f64))
        .collect()
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]]; // path halving keeps the trees flat
        i = parent[i];
    }
    i
}

pub fn merge(points: &[[f32; 3]], clustering: &Clustering, params: &DynamicDbscanParams) -> Merged {
    let centres = centroids(points, clustering);
    let dims = if params.merge_in_2d { 2 } else { 3 };
    let limit = f64::from(params.merge_distance).powi(2);
    let ranges = params.merge_max_gap.map(|_| z_ranges(points, clustering));
    let gap_ok = |a: usize, b: usize| match (&ranges, params.merge_max_gap) {
        (Some(r), Some(max_gap)) => vertical_gap(r[a], r[b]) <= max_gap,
        _ => true,
    };
    let mut parent: Vec<usize> = (0..centres.len()).collect();
    let mut merges = 0;
    for a in 0..centres.len() {
        for b in a + 1..centres.len() {
            let squared: f64 = (0..dims)
                .map(|d| (centres[a][d] - centres[b][d]).powi(2))
                .sum();
            if squared <= limit && gap_ok(a, b) {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                    merges += 1;
                }
            }
        }
    }
    // Renumber groups by first appearance in point order.
    let mut new_label = vec![NOISE; centres.len()];
    let mut n_clusters = 0;
    let labels = clustering
        .labels
        .iter()
        .map(|&label| {
            let Some(old) = usize::try_from(label).ok().filter(|&l| l < parent.len()) else {
                return NOISE;
            };
            let root = find(&mut parent, old);
            if new_label[root] == NOISE {
                new_label[root] = n_clusters as i32; // ≤ the input's cluster count, an i32
                n_clusters += 1;
            }
            new_label[root]
        })
        .collect();
    Merged {
        labels,
        n_clusters,
        merges,
    }
}
