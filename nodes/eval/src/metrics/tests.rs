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
