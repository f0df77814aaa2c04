//! Per-frame clustering metrics: frame correctness, adjusted Rand index and V-measure.
//!
//! Plain functions over label slices (cluster label per point, −1 = noise; truth object id
//! per point, −1 = clutter), so they are tested without the runtime.

use std::collections::{BTreeMap, BTreeSet};

/// Largest number of objects for which the cluster↔object matching is found by brute force
/// over all permutations (8! = 40 320); above it a greedy matching by overlap is used.
pub const BRUTE_FORCE_MAX: usize = 8;

/// The metrics of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameMetrics {
    /// Distinct cluster labels ≥ 0 over all points of the frame.
    pub n_clusters: usize,
    /// Distinct truth object ids ≥ 0 over all points (objects with points in the frame).
    pub n_objects: usize,
    pub correct: bool,
    pub ari: f64,
    pub v_measure: f64,
    pub homogeneity: f64,
    pub completeness: f64,
    /// Some object has at least [`PIECE_SHARE`] of its points in each of ≥ 2 clusters.
    pub split: bool,
    /// Some cluster holds at least [`PIECE_SHARE`] of the points of each of ≥ 2 objects.
    pub merged: bool,
}

/// What counts as a real piece of an object for [`FrameMetrics::split`] / `merged`: a
/// stray point of a walker in a neighbour's cluster is not a split.
pub const PIECE_SHARE: f64 = 0.2;

/// `(split, merged)` of one frame; see [`FrameMetrics`].
pub fn split_and_merged(clusters: &[i32], truth: &[i32]) -> (bool, bool) {
    let mut overlap: BTreeMap<(i32, i32), usize> = BTreeMap::new();
    let mut object_size: BTreeMap<i32, usize> = BTreeMap::new();
    for (&c, &t) in clusters.iter().zip(truth).filter(|(_, t)| **t >= 0) {
        *object_size.entry(t).or_default() += 1;
        if c >= 0 {
            *overlap.entry((t, c)).or_default() += 1;
        }
    }
    let big = |t: i32, n: usize| n as f64 >= PIECE_SHARE * object_size[&t] as f64;
    let mut pieces_of_object: BTreeMap<i32, usize> = BTreeMap::new();
    let mut objects_in_cluster: BTreeMap<i32, usize> = BTreeMap::new();
    for &(t, c) in overlap
        .iter()
        .filter(|&(&(t, _), &n)| big(t, n))
        .map(|(k, _)| k)
    {
        *pieces_of_object.entry(t).or_default() += 1;
        *objects_in_cluster.entry(c).or_default() += 1;
    }
    (
        pieces_of_object.values().any(|&k| k >= 2),
        objects_in_cluster.values().any(|&k| k >= 2),
    )
}

/// Evaluate one frame. `clusters` and `truth` should have the same length (the node skips
/// frames where they differ); if not, only the common prefix is used — this never panics.
pub fn evaluate(clusters: &[i32], truth: &[i32], min_recall: f64, min_purity: f64) -> FrameMetrics {
    let len = clusters.len().min(truth.len());
    let (clusters, truth) = (&clusters[..len], &truth[..len]);
    let (n_clusters, n_objects, correct) = frame_correct(clusters, truth, min_recall, min_purity);
    // ARI / V-measure over the points that belong to an object; predicted noise is a label.
    let (pred, real): (Vec<i32>, Vec<i32>) = clusters
        .iter()
        .zip(truth)
        .filter(|(_, t)| **t >= 0)
        .map(|(c, t)| (*c, *t))
        .unzip();
    let (homogeneity, completeness, v_measure) = v_measure(&real, &pred);
    let (split, merged) = split_and_merged(clusters, truth);
    let ari = adjusted_rand_index(&real, &pred);
    FrameMetrics {
        n_clusters,
        n_objects,
        correct,
        ari,
        v_measure,
        homogeneity,
        completeness,
        split,
        merged,
    }
}

/// Frame correctness with objects of fewer than `min_points` points as "don't care":
/// their points are dropped from the frame (from both labelings) before the usual check,
/// so such an object is neither required nor penalised when found. With `min_points` ≤ 1
/// this is [`frame_correct`]'s verdict.
pub fn detectable_correct(
    clusters: &[i32],
    truth: &[i32],
    min_recall: f64,
    min_purity: f64,
    min_points: usize,
) -> bool {
    let len = clusters.len().min(truth.len());
    let mut sizes: BTreeMap<i32, usize> = BTreeMap::new();
    for &t in truth[..len].iter().filter(|t| **t >= 0) {
        *sizes.entry(t).or_default() += 1;
    }
    let keep = |t: &i32| *t < 0 || sizes.get(t).is_some_and(|&n| n >= min_points);
    let (c, t): (Vec<i32>, Vec<i32>) = clusters[..len]
        .iter()
        .zip(&truth[..len])
        .filter(|(_, t)| keep(t))
        .map(|(c, t)| (*c, *t))
        .unzip();
    frame_correct(&c, &t, min_recall, min_purity).2
}

/// Each id of `labels` (noise, `< 0`, left out) → its index among them in ascending order.
fn dense_ids(labels: &[i32]) -> BTreeMap<i32, usize> {
    let ids: BTreeSet<i32> = labels.iter().copied().filter(|&l| l >= 0).collect();
    ids.into_iter().enumerate().map(|(i, id)| (id, i)).collect()
}

/// `(n_clusters, n_objects, correct)`: see the crate README for the definition.
pub fn frame_correct(
    clusters: &[i32],
    truth: &[i32],
    min_recall: f64,
    min_purity: f64,
) -> (usize, usize, bool) {
    let (ci, oi) = (dense_ids(clusters), dense_ids(truth));
    let (nc, no) = (ci.len(), oi.len());
    if nc != no {
        return (nc, no, false);
    }
    if no == 0 {
        return (0, 0, true);
    }
    let mut overlap = vec![vec![0usize; nc]; no];
    let mut cluster_size = vec![0usize; nc];
    let mut object_size = vec![0usize; no];
    for (&c, &t) in clusters.iter().zip(truth) {
        let c = (c >= 0).then(|| ci[&c]);
        let o = (t >= 0).then(|| oi[&t]);
        if let Some(c) = c {
            cluster_size[c] += 1;
        }
        if let Some(o) = o {
            object_size[o] += 1;
        }
        if let (Some(c), Some(o)) = (c, o) {
            overlap[o][c] += 1;
        }
    }
    let assignment = best_matching(&overlap);
    let ok = assignment.iter().enumerate().all(|(o, &c)| {
        let inter = overlap[o][c] as f64;
        inter / object_size[o] as f64 >= min_recall && inter / cluster_size[c] as f64 >= min_purity
    });
    (nc, no, ok)
}

/// One-to-one matching of a square overlap matrix (`overlap[object][cluster]`): for each
/// object the index of its cluster. Maximises the total overlap exactly for up to
/// [`BRUTE_FORCE_MAX`] objects; above that, greedy: repeatedly take the largest remaining
/// overlap (ties: lowest object, then lowest cluster index).
pub fn best_matching(overlap: &[Vec<usize>]) -> Vec<usize> {
    let n = overlap.len();
    if n <= BRUTE_FORCE_MAX {
        let mut perm: Vec<usize> = (0..n).collect();
        let mut best = (0usize, perm.clone());
        let mut first = true;
        permute(&mut perm, 0, &mut |p| {
            let total: usize = p.iter().enumerate().map(|(o, &c)| overlap[o][c]).sum();
            if first || total > best.0 {
                best = (total, p.to_vec());
                first = false;
            }
        });
        best.1
    } else {
        let mut pairs: Vec<(usize, usize, usize)> = (0..n)
            .flat_map(|o| (0..n).map(move |c| (o, c)))
            .map(|(o, c)| (overlap[o][c], o, c))
            .collect();
        pairs.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut assignment = vec![usize::MAX; n];
        let mut taken = vec![false; n];
        for (_, o, c) in pairs {
            if assignment[o] == usize::MAX && !taken[c] {
                assignment[o] = c;
                taken[c] = true;
            }
        }
        assignment
    }
}

fn permute(p: &mut [usize], k: usize, f: &mut impl FnMut(&[usize])) {
    if k == p.len() {
        f(p);
        return;
    }
    for i in k..p.len() {
        p.swap(k, i);
        permute(p, k + 1, f);
        p.swap(k, i);
    }
}

/// Contingency counts: (cells, row sums (truth), column sums (prediction), n).
fn contingency(truth: &[i32], pred: &[i32]) -> (Vec<usize>, Vec<usize>, Vec<usize>, usize) {
    let mut cells: BTreeMap<(i32, i32), usize> = BTreeMap::new();
    let mut rows: BTreeMap<i32, usize> = BTreeMap::new();
    let mut cols: BTreeMap<i32, usize> = BTreeMap::new();
    for (&t, &p) in truth.iter().zip(pred) {
        *cells.entry((t, p)).or_default() += 1;
        *rows.entry(t).or_default() += 1;
        *cols.entry(p).or_default() += 1;
    }
    (
        cells.into_values().collect(),
        rows.into_values().collect(),
        cols.into_values().collect(),
        truth.len(),
    )
}

fn pairs(n: usize) -> f64 {
    let n = n as f64;
    n * (n - 1.0) / 2.0
}

/// Adjusted Rand index (Hubert & Arabie), as sklearn's `adjusted_rand_score`.
/// Conventions: ≤ 1 point → 1; when the expected index equals its maximum (both partitions
/// one class, or both all singletons — the partitions are then identical) → 1. Never NaN.
pub fn adjusted_rand_index(truth: &[i32], pred: &[i32]) -> f64 {
    let (cells, rows, cols, n) = contingency(truth, pred);
    if n <= 1 {
        return 1.0;
    }
    let index: f64 = cells.iter().map(|&c| pairs(c)).sum();
    let a: f64 = rows.iter().map(|&c| pairs(c)).sum();
    let b: f64 = cols.iter().map(|&c| pairs(c)).sum();
    let expected = a * b / pairs(n);
    let max = (a + b) / 2.0;
    let denom = max - expected;
    if denom.abs() < 1e-12 {
        1.0
    } else {
        (index - expected) / denom
    }
}

fn entropy(counts: &[usize], n: usize) -> f64 {
    let n = n as f64;
    counts
        .iter()
        .filter(|&&c| c > 0)
        .map(|&c| c as f64 / n)
        .map(|p| -p * p.ln())
        .sum()
}

/// `(homogeneity, completeness, v_measure)` with beta = 1, as sklearn's
/// `homogeneity_completeness_v_measure`. Conventions: no points → (1, 1, 1); truth of one
/// class → homogeneity 1; one predicted label → completeness 1; h + c = 0 → V = 0.
pub fn v_measure(truth: &[i32], pred: &[i32]) -> (f64, f64, f64) {
    let n = truth.len();
    if n == 0 {
        return (1.0, 1.0, 1.0);
    }
    let mut cells: BTreeMap<(i32, i32), usize> = BTreeMap::new();
    for (&t, &p) in truth.iter().zip(pred) {
        *cells.entry((t, p)).or_default() += 1;
    }
    let mut col_of: BTreeMap<i32, usize> = BTreeMap::new();
    let mut row_of: BTreeMap<i32, usize> = BTreeMap::new();
    for (&t, &p) in truth.iter().zip(pred) {
        *row_of.entry(t).or_default() += 1;
        *col_of.entry(p).or_default() += 1;
    }
    let nf = n as f64;
    // H(C|K) = −Σ n_ck/n · ln(n_ck / n_k); H(K|C) = −Σ n_ck/n · ln(n_ck / n_c).
    let (mut h_c_given_k, mut h_k_given_c) = (0.0, 0.0);
    for (&(t, p), &nck) in &cells {
        let x = nck as f64;
        h_c_given_k -= x / nf * (x / col_of[&p] as f64).ln();
        h_k_given_c -= x / nf * (x / row_of[&t] as f64).ln();
    }
    let rows: Vec<usize> = row_of.into_values().collect();
    let cols: Vec<usize> = col_of.into_values().collect();
    let (h_c, h_k) = (entropy(&rows, n), entropy(&cols, n));
    let h = if h_c <= 1e-15 {
        1.0
    } else {
        1.0 - h_c_given_k / h_c
    };
    let c = if h_k <= 1e-15 {
        1.0
    } else {
        1.0 - h_k_given_c / h_k
    };
    let v = if h + c <= 0.0 {
        0.0
    } else {
        2.0 * h * c / (h + c)
    };
    (h, c, v)
}

#[cfg(test)]
mod tests;
