//! How each peer's labels are held against ours (see the crate docs for what is asserted).

use node_clustering::{Clustering, NOISE};
use std::collections::HashMap;

fn squared_distance(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    (0..3).map(|k| (a[k] - b[k]) * (a[k] - b[k])).sum()
}

/// Labels with clusters of fewer than `min_pts` points turned into noise (what petal does).
pub fn without_small_clusters(labels: &[i32], min_pts: usize) -> (Vec<i32>, usize) {
    let mut size: HashMap<i32, usize> = HashMap::new();
    for &l in labels.iter().filter(|&&l| l != NOISE) {
        *size.entry(l).or_default() += 1;
    }
    let mut dropped = 0;
    let out = labels
        .iter()
        .map(|&l| {
            if l != NOISE && size[&l] < min_pts {
                dropped += 1;
                NOISE
            } else {
                l
            }
        })
        .collect();
    (out, dropped)
}

fn describe(points: &[[f32; 3]], i: usize, ours: &[i32], theirs: &[i32], core: &[bool]) -> String {
    let kind = if core[i] {
        "core"
    } else if ours[i] == NOISE {
        "noise"
    } else {
        "border"
    };
    format!("point {i} {:?} ({kind} for us): ours {} theirs {}", points[i], ours[i], theirs[i])
}

/// scikit-learn: identical labels (numbering included) and identical core points.
pub fn exact(points: &[[f32; 3]], ours: &Clustering, labels: &[i32], core: &[bool]) -> Result<(), String> {
    if labels.len() != points.len() || core.len() != points.len() {
        return Err(format!("{} labels and {} core flags for {} points", labels.len(), core.len(), points.len()));
    }
    let label_diffs: Vec<usize> = (0..points.len()).filter(|&i| ours.labels[i] != labels[i]).collect();
    let core_diffs: Vec<usize> = (0..points.len()).filter(|&i| ours.core[i] != core[i]).collect();
    if label_diffs.is_empty() && core_diffs.is_empty() {
        return Ok(());
    }
    let mut msg = format!("{} labels and {} core flags differ", label_diffs.len(), core_diffs.len());
    for &i in label_diffs.iter().chain(&core_diffs).take(5) {
        msg += &format!("\n    {} (their core flag {})", describe(points, i, &ours.labels, labels, &ours.core), core[i]);
    }
    Err(msg)
}

/// Open3D (no core flags to compare): identical labels, or else the same noise and
/// core partition with every other difference a legitimate border assignment.
pub fn open3d(points: &[[f32; 3]], ours: &Clustering, labels: &[i32], eps: f32) -> Result<String, String> {
    if labels == ours.labels.as_slice() {
        return Ok("identical labels".into());
    }
    match up_to_borders(points, &ours.labels, &ours.core, labels, eps)? {
        0 => Ok("the same partition, numbered differently".into()),
        borders => Ok(format!("same noise and core-point partition; {borders} border points in another adjacent cluster")),
    }
}

/// petal / linfa / Open3D: same noise, same partition of `expected`'s core points, any
/// other differing point a legitimate border of the cluster it got. Returns how many
/// clustered non-core points are in another cluster than in `expected`.
pub fn up_to_borders(points: &[[f32; 3]], expected: &[i32], core: &[bool], theirs: &[i32], eps: f32) -> Result<usize, String> {
    if theirs.len() != points.len() {
        return Err(format!("{} labels for {} points", theirs.len(), points.len()));
    }
    let noise_diffs: Vec<usize> = (0..points.len()).filter(|&i| (expected[i] == NOISE) != (theirs[i] == NOISE)).collect();
    if let Some(&i) = noise_diffs.first() {
        return Err(format!("{} points are noise on one side only, e.g. {}", noise_diffs.len(), describe(points, i, expected, theirs, core)));
    }
    // Bijection between the two numberings, from core points only.
    let (mut to_theirs, mut to_ours) = (HashMap::new(), HashMap::new());
    for i in (0..points.len()).filter(|&i| core[i] && expected[i] != NOISE) {
        let a = *to_theirs.entry(expected[i]).or_insert(theirs[i]);
        let b = *to_ours.entry(theirs[i]).or_insert(expected[i]);
        if a != theirs[i] || b != expected[i] {
            return Err(format!("core points are partitioned differently, e.g. {}", describe(points, i, expected, theirs, core)));
        }
    }
    // The core points of each of our clusters, for the adjacency test below.
    let mut cores_of: HashMap<i32, Vec<usize>> = HashMap::new();
    for i in (0..points.len()).filter(|&i| core[i] && expected[i] != NOISE) {
        cores_of.entry(expected[i]).or_default().push(i);
    }
    let eps_squared = eps * eps;
    let mut borders = 0;
    for i in (0..points.len()).filter(|&i| !core[i] && expected[i] != NOISE) {
        if to_theirs.get(&expected[i]) == Some(&theirs[i]) {
            continue;
        }
        let Some(&cluster) = to_ours.get(&theirs[i]) else {
            return Err(format!("a cluster without any of our core points: {}", describe(points, i, expected, theirs, core)));
        };
        let adjacent = cores_of.get(&cluster).is_some_and(|cores| cores.iter().any(|&c| squared_distance(&points[c], &points[i]) <= eps_squared));
        if !adjacent {
            return Err(format!("a point in a cluster with no core point within eps: {}", describe(points, i, expected, theirs, core)));
        }
        borders += 1;
    }
    Ok(borders)
}
