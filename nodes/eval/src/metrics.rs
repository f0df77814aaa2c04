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

/// `(n_clusters, n_objects, correct)`: see the crate README for the definition.
pub fn frame_correct(
    clusters: &[i32],
    truth: &[i32],
    min_recall: f64,
    min_purity: f64,
) -> (usize, usize, bool) {
    let cluster_ids: Vec<i32> = clusters
        .iter()
        .copied()
        .filter(|&c| c >= 0)
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let object_ids: Vec<i32> = truth
        .iter()
        .copied()
        .filter(|&t| t >= 0)
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let (nc, no) = (cluster_ids.len(), object_ids.len());
    if nc != no {
        return (nc, no, false);
    }
    if no == 0 {
        return (0, 0, true);
    }
    let ci: BTreeMap<i32, usize> = cluster_ids
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, i))
        .collect();
    let oi: BTreeMap<i32, usize> = object_ids
        .iter()
        .enumerate()
        .map(|(i, &o)| (o, i))
        .collect();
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
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn perfect_clustering_is_correct_with_ari_and_v_one() {
        // Cluster ids need not equal object ids; clutter (−1) labelled as noise.
        let truth = [5, 5, 5, 7, 7, 7, -1];
        let pred = [0, 0, 0, 1, 1, 1, -1];
        let m = evaluate(&pred, &truth, 0.8, 0.8);
        assert!(m.correct);
        assert_eq!((m.n_clusters, m.n_objects), (2, 2));
        assert!(close(m.ari, 1.0) && close(m.v_measure, 1.0));
    }

    #[test]
    fn split_object_is_incorrect() {
        let m = evaluate(&[0, 0, 1, 1, 2, 2], &[1, 1, 1, 1, 2, 2], 0.8, 0.8);
        assert_eq!((m.n_clusters, m.n_objects, m.correct), (3, 2, false));
    }

    #[test]
    fn merged_objects_are_incorrect() {
        let m = evaluate(&[0, 0, 0, 0], &[1, 1, 2, 2], 0.8, 0.8);
        assert_eq!((m.n_clusters, m.n_objects, m.correct), (1, 2, false));
        assert!(close(m.ari, 0.0));
    }

    #[test]
    fn impure_cluster_with_right_count_is_incorrect() {
        // Objects 1 and 2 have 10 points each; cluster 0 = all of object 1 plus 30 % of
        // object 2 (purity 10/13, object 2's recall 0.7): two clusters, two objects, incorrect.
        let mut truth = vec![1; 10];
        truth.extend(vec![2; 10]);
        let mut pred = vec![0; 10];
        pred.extend([0, 0, 0]);
        pred.extend(vec![1; 7]);
        assert!(!evaluate(&pred, &truth, 0.8, 0.8).correct);
        // Purity alone: cluster 0 = 7 of object 1 + 3 of object 2 (purity 0.7) while recall
        // thresholds are lenient.
        let truth = [1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2];
        let pred = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1];
        assert!(!evaluate(&pred, &truth, 0.5, 0.8).correct);
        assert!(evaluate(&pred, &truth, 0.5, 0.7).correct);
    }

    #[test]
    fn zero_objects_correct_iff_zero_clusters() {
        assert!(evaluate(&[-1, -1], &[-1, -1], 0.8, 0.8).correct);
        assert!(!evaluate(&[0, -1], &[-1, -1], 0.8, 0.8).correct);
        assert!(evaluate(&[], &[], 0.8, 0.8).correct);
        let m = evaluate(&[], &[], 0.8, 0.8);
        assert_eq!((m.ari, m.v_measure), (1.0, 1.0));
    }

    #[test]
    fn noise_points_are_ignored_by_ari_and_v() {
        // Clutter points (truth −1) put in any cluster change neither ARI nor V.
        let base = evaluate(&[0, 0, 1, 1], &[0, 0, 1, 1], 0.8, 0.8);
        let noisy = evaluate(&[0, 0, 1, 1, 1, 0, 2], &[0, 0, 1, 1, -1, -1, -1], 0.8, 0.8);
        assert_eq!((base.ari, base.v_measure), (noisy.ari, noisy.v_measure));
        assert!(close(noisy.ari, 1.0));
        // ...but a stray cluster made of clutter does count for the frame's correctness.
        assert!(!noisy.correct);
    }

    #[test]
    fn predicted_noise_on_object_points_is_its_own_label() {
        // [0,0,1,1] vs [0,0,-1,-1] is a relabelling: perfect agreement.
        let m = evaluate(&[0, 0, -1, -1], &[0, 0, 1, 1], 0.8, 0.8);
        assert!(close(m.ari, 1.0) && close(m.v_measure, 1.0));
        assert!(!m.correct, "object 1 has no cluster");
    }

    #[test]
    fn ari_and_v_measure_match_sklearn_reference_values() {
        // sklearn: adjusted_rand_score([0,0,1,1],[0,0,1,2]) = 0.5714285714 (= 4/7)
        //          v_measure_score([0,0,1,1],[0,0,1,2]) = 0.8 (h = 1, c = 2/3)
        let ari = adjusted_rand_index(&[0, 0, 1, 1], &[0, 0, 1, 2]);
        assert!(close(ari, 4.0 / 7.0), "{ari}");
        let (h, c, v) = v_measure(&[0, 0, 1, 1], &[0, 0, 1, 2]);
        assert!(
            close(h, 1.0) && close(c, 2.0 / 3.0) && close(v, 0.8),
            "{h} {c} {v}"
        );
        // sklearn: adjusted_rand_score([0,0,1,1],[1,1,0,0]) = 1.0; ([0,0,0,0],[0,1,2,3]) = 0.0
        assert!(close(
            adjusted_rand_index(&[0, 0, 1, 1], &[1, 1, 0, 0]),
            1.0
        ));
        assert!(close(
            adjusted_rand_index(&[0, 0, 0, 0], &[0, 1, 2, 3]),
            0.0
        ));
        // sklearn: adjusted_rand_score([0,0,1,2],[0,0,1,1]) = 0.5714285714 (symmetric)
        assert!(close(
            adjusted_rand_index(&[0, 0, 1, 2], &[0, 0, 1, 1]),
            4.0 / 7.0
        ));
        // sklearn: v_measure_score([0,0,0,0],[0,1,2,3]) = 0.0
        assert!(close(v_measure(&[0, 0, 0, 0], &[0, 1, 2, 3]).2, 0.0));
    }

    #[test]
    fn split_and_merged_count_real_pieces_only() {
        // Object 1 in two halves: split. One stray point of 10 elsewhere: not a split.
        assert_eq!(
            split_and_merged(&[0, 0, 1, 1], &[1, 1, 1, 1]),
            (true, false)
        );
        let stray = [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1];
        assert_eq!(
            split_and_merged(&stray, &[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2]),
            (false, false)
        );
        // A drone merged into a head: one cluster holds both objects.
        assert_eq!(
            split_and_merged(&[0, 0, 0, 0, 0], &[1, 1, 1, 2, 2]),
            (false, true)
        );
        // Noise and clutter are neither; both at once are possible.
        assert_eq!(split_and_merged(&[-1, -1, 0], &[1, 1, -1]), (false, false));
        assert_eq!(split_and_merged(&[0, 1, 1, 1], &[1, 1, 2, 2]), (true, true));
        assert_eq!(split_and_merged(&[], &[]), (false, false));
    }

    #[test]
    fn objects_below_the_detectable_size_are_dont_care() {
        // Object 1 (4 points) found; object 2 has 2 points, left as noise.
        let truth = [1, 1, 1, 1, 2, 2, -1];
        let missed = [0, 0, 0, 0, -1, -1, -1];
        assert!(
            !frame_correct(&missed, &truth, 0.8, 0.8).2,
            "strictly, object 2 is missing"
        );
        assert!(detectable_correct(&missed, &truth, 0.8, 0.8, 3));
        assert!(
            !detectable_correct(&missed, &truth, 0.8, 0.8, 2),
            "2 points are detectable at min 2"
        );
        assert!(!detectable_correct(&missed, &truth, 0.8, 0.8, 0));
        // Found anyway: not penalised (its cluster vanishes with its points).
        let found = [0, 0, 0, 0, 1, 1, -1];
        assert!(detectable_correct(&found, &truth, 0.8, 0.8, 3));
        // A too-small object does not excuse a clutter cluster elsewhere.
        let clutter = [0, 0, 0, 0, -1, -1, 1];
        assert!(!detectable_correct(&clutter, &truth, 0.8, 0.8, 3));
        // Mismatched lengths use the common prefix, like `evaluate`.
        assert!(detectable_correct(&missed[..4], &truth, 0.8, 0.8, 3));
    }

    #[test]
    fn degenerate_cases_are_never_nan() {
        for (t, p) in [
            (vec![], vec![]),
            (vec![3], vec![-1]),
            (vec![1, 1, 1], vec![4, 4, 4]),
            (vec![0, 1, 2], vec![5, 6, 7]),
        ] {
            let ari = adjusted_rand_index(&t, &p);
            let (h, c, v) = v_measure(&t, &p);
            assert_eq!((ari, h, c, v), (1.0, 1.0, 1.0, 1.0), "{t:?} {p:?}");
        }
    }

    #[test]
    fn matching_is_optimal_and_greedy_above_the_limit() {
        // Greedy would take (0,0)=5 then (1,1)=0: total 5; optimal is (0,1)+(1,0) = 8.
        let overlap = vec![vec![5, 4], vec![4, 0]];
        assert_eq!(best_matching(&overlap), vec![1, 0]);
        // Ten objects, identity is best: the greedy path finds it.
        let n = 10;
        let overlap: Vec<Vec<usize>> = (0..n)
            .map(|o| (0..n).map(|c| if o == c { 10 } else { 1 }).collect())
            .collect();
        assert_eq!(best_matching(&overlap), (0..n).collect::<Vec<_>>());
    }
}
