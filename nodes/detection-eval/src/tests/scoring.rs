//! One frame scored by hand: counts, the xy gate, one-to-one optimal assignment, empty
//! frames and non-finite detections.

use super::*;

#[test]
fn counts_of_a_mixed_frame() {
    // Truth: humans at (0,0) and (3,0), a pole (NonHuman) at (6,0).
    // Detections: human 0.1 m off the first (TP), human on the pole (FP, confusion),
    // human in empty space (FP), non-human 0.2 m off the second human (ignored: not the
    // target class) → TP 1, FP 2, FN 1, confusions 1, error 0.1 m.
    let objects = vec![
        obj(1, Human, 0.0, 0.0),
        obj(2, Human, 3.0, 0.0),
        obj(3, NonHuman, 6.0, 0.0),
    ];
    let dets = vec![
        det(Human, 0.1, 0.0),
        det(Human, 6.0, 0.1),
        det(Human, 9.0, 9.0),
        det(NonHuman, 3.2, 0.0),
    ];
    let s = score_frame(&dets, &objects, Human, 0.5);
    let c = &s.counts;
    assert_eq!(
        (c.truth, c.detections, c.tp, c.fp, c.fn_, c.confusions),
        (2, 3, 1, 2, 1, 1)
    );
    assert_eq!(
        s.matches.iter().map(|m| (m.0, m.1)).collect::<Vec<_>>(),
        [(0, 0)]
    );
    assert_eq!(s.confusions, [(1, 2)]);
    assert!((c.sum_error_m - 0.1).abs() < 1e-6);
    // The same frame scored for NonHuman: the only non-human detection (3.2, 0) is 2.8 m
    // from the pole → FP 1, on the second human (a confusion), and FN 1 (the pole).
    let s = score_frame(&dets, &objects, NonHuman, 0.5);
    let c = &s.counts;
    assert_eq!(
        (c.truth, c.detections, c.tp, c.fp, c.fn_, c.confusions),
        (1, 1, 0, 1, 1, 1)
    );
    assert_eq!(s.confusions, [(3, 1)]);
}

#[test]
fn gate_decides_and_is_measured_in_xy_only() {
    let objects = vec![obj(1, Human, 0.0, 0.0)];
    // 0.4 m off in x and 5 m off in z: within a 0.5 m gate (z plays no part).
    let mut d = det(Human, 0.4, 0.0);
    d.position[2] = 5.0;
    assert_eq!(score_frame(&[d.clone()], &objects, Human, 0.5).counts.tp, 1);
    // The same at a 0.3 m gate: FP 1 and FN 1.
    let c = score_frame(&[d], &objects, Human, 0.3).counts;
    assert_eq!((c.tp, c.fp, c.fn_), (0, 1, 1));
}

#[test]
fn one_detection_cannot_match_two_objects() {
    // Two people 0.4 m apart, one detection between them: TP 1, FN 1, FP 0.
    let objects = vec![obj(1, Human, 0.0, 0.0), obj(2, Human, 0.4, 0.0)];
    let c = score_frame(&[det(Human, 0.2, 0.0)], &objects, Human, 0.5).counts;
    assert_eq!((c.tp, c.fp, c.fn_), (1, 0, 1));
    // Nor one object two detections: TP 1, FP 1, and the FP is no confusion (the only
    // object is of the target class).
    let c = score_frame(
        &[det(Human, 0.1, 0.0), det(Human, -0.1, 0.0)],
        &objects[..1],
        Human,
        0.5,
    )
    .counts;
    assert_eq!((c.tp, c.fp, c.fn_, c.confusions), (1, 1, 0, 0));
}

#[test]
fn optimal_assignment_not_greedy() {
    // Greedy (nearest pair first) would take det 0 ↔ obj 1 (0.05 m) and leave det 1
    // (0.45 m from obj 1, 0.6 m from obj 0) unmatched. The optimum has two TPs:
    // det 0 ↔ obj 0 (0.35) and det 1 ↔ obj 1 (0.45).
    let objects = vec![obj(1, Human, 0.0, 0.0), obj(2, Human, 0.4, 0.0)];
    let dets = vec![det(Human, 0.35, 0.0), det(Human, 0.85, 0.0)];
    let s = score_frame(&dets, &objects, Human, 0.5);
    assert_eq!((s.counts.tp, s.counts.fp, s.counts.fn_), (2, 0, 0));
    assert!((s.counts.sum_error_m - 0.8).abs() < 1e-6);
}

#[test]
fn empty_frames_and_truth_without_detections() {
    let c = score_frame(&[], &[], Human, 0.5).counts;
    assert_eq!((c.frames, c.tp, c.fp, c.fn_), (1, 0, 0, 0));
    assert_eq!(
        (c.precision(), c.recall(), c.f1(), c.mean_error_m()),
        (0.0, 0.0, 0.0, 0.0)
    );
    let c = score_frame(
        &[],
        &[obj(1, Human, 0.0, 0.0), obj(2, Human, 5.0, 0.0)],
        Human,
        0.5,
    )
    .counts;
    assert_eq!((c.tp, c.fp, c.fn_, c.recall()), (0, 0, 2, 0.0));
    let c = score_frame(&[det(Human, 0.0, 0.0)], &[], Human, 0.5).counts;
    assert_eq!(
        (c.tp, c.fp, c.fn_, c.confusions, c.precision()),
        (0, 1, 0, 0, 0.0)
    );
}

#[test]
fn non_finite_detection_is_a_counted_false_positive() {
    let objects = vec![obj(1, Human, 0.0, 0.0)];
    let c = score_frame(&[det(Human, f32::NAN, 0.0)], &objects, Human, 0.5).counts;
    assert_eq!((c.tp, c.fp, c.fn_, c.non_finite), (0, 1, 1, 1));
}
