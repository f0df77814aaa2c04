//! Per-frame overlap of clusters and truth objects, and the clusters' geometry.

use std::collections::BTreeMap;

/// Per-frame overlap bookkeeping: which cluster holds most of each object, who owns each
/// cluster (majority truth label, −1 = clutter).
pub struct Overlap {
    /// object id → (points, cluster → points).
    pub objects: BTreeMap<i32, (usize, BTreeMap<i32, usize>)>,
    /// cluster → (points, owner).
    pub clusters: BTreeMap<i32, (usize, i32)>,
}

pub fn overlap(labels: &[i32], truth: &[i32]) -> Overlap {
    let mut objects: BTreeMap<i32, (usize, BTreeMap<i32, usize>)> = BTreeMap::new();
    let mut per_cluster: BTreeMap<i32, BTreeMap<i32, usize>> = BTreeMap::new();
    for (&c, &t) in labels.iter().zip(truth) {
        if t >= 0 {
            let e = objects.entry(t).or_default();
            e.0 += 1;
            if c >= 0 {
                *e.1.entry(c).or_default() += 1;
            }
        }
        if c >= 0 {
            *per_cluster.entry(c).or_default().entry(t).or_default() += 1;
        }
    }
    let clusters = per_cluster
        .into_iter()
        .map(|(c, m)| {
            let n = m.values().sum();
            // Majority; ties to the lower label (clutter first: a tie is not an object's).
            let owner = m
                .iter()
                .fold((-2, 0), |b, (&t, &k)| if k > b.1 { (t, k) } else { b })
                .0;
            (c, (n, owner))
        })
        .collect();
    Overlap { objects, clusters }
}

pub fn main_cluster(ov: &Overlap, object: i32) -> Option<i32> {
    ov.objects[&object]
        .1
        .iter()
        .fold(None, |b: Option<(i32, usize)>, (&c, &k)| match b {
            Some((_, bk)) if bk >= k => b,
            _ => Some((c, k)),
        })
        .map(|(c, _)| c)
}

/// Cluster geometry for the merge guard: centroid (x, y, z) and z range.
pub fn cluster_geometry(
    points: &[[f32; 3]],
    labels: &[i32],
) -> BTreeMap<i32, ([f32; 3], f32, f32, usize)> {
    let mut g: BTreeMap<i32, ([f64; 3], f32, f32, usize)> = BTreeMap::new();
    for (p, &l) in points.iter().zip(labels) {
        if l >= 0 {
            let e = g
                .entry(l)
                .or_insert(([0.0; 3], f32::INFINITY, f32::NEG_INFINITY, 0));
            (0..3).for_each(|d| e.0[d] += f64::from(p[d]));
            e.1 = e.1.min(p[2]);
            e.2 = e.2.max(p[2]);
            e.3 += 1;
        }
    }
    g.into_iter()
        .map(|(l, (s, lo, hi, n))| (l, (s.map(|x| (x / n as f64) as f32), lo, hi, n)))
        .collect()
}
