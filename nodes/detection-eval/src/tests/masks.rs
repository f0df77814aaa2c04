//! What is scored: the field of view and max range, unknown objects as don't-care, and
//! range bands.

use super::*;

fn masked(fov_deg: Option<[f64; 2]>, max_range: Option<f64>) -> Scoring {
    Scoring {
        fov_deg,
        max_range,
        ..Scoring::new(Human, 0.5)
    }
}

#[test]
fn field_of_view_drops_objects_and_detections_outside_it() {
    // FOV ±45°: a person ahead at (5, 0) found; one at 60° (5 cos 60°, 5 sin 60°) not
    // scored (no FN); a detection at −90° (0, −4) not scored (no FP).
    let objects = vec![obj(1, Human, 5.0, 0.0), obj(2, Human, 2.5, 4.330127)];
    let dets = vec![det(Human, 5.1, 0.0), det(Human, 0.0, -4.0)];
    let s = score_frame_with(&dets, &objects, &masked(Some([-45.0, 45.0]), None));
    let c = &s.counts;
    assert_eq!((c.truth, c.detections, c.tp, c.fp, c.fn_), (1, 1, 1, 0, 0));
    assert_eq!(
        (c.outside_truth, c.outside_detections, c.exact_frames),
        (1, 1, 1)
    );
    // Without the mask: FN 1 and FP 1.
    let c = score_frame(&dets, &objects, Human, 0.5).counts;
    assert_eq!((c.tp, c.fp, c.fn_, c.outside_truth), (1, 1, 1, 0));
    // Edges are inclusive; an interval through ±180° (behind the sensor): [150, 210].
    let behind = masked(Some([150.0, 210.0]), None);
    assert!(behind.inside(&[-5.0, 0.0, 0.0]));
    assert!(behind.inside(&[-5.0, -1.0, 0.0])); // −169°
    assert!(!behind.inside(&[5.0, 0.0, 0.0]));
    let front = masked(Some([-45.0, 45.0]), None);
    assert!(front.inside(&[1.0, 1.0, 0.0]) && !front.inside(&[1.0, 1.01, 0.0]));
    // A detection that cannot be placed stays in (and a counted FP).
    let c = score_frame_with(&[det(Human, f32::NAN, 0.0)], &[], &front).counts;
    assert_eq!((c.fp, c.non_finite, c.outside_detections), (1, 1, 0));
}

#[test]
fn max_range_drops_what_is_beyond_it_inclusive() {
    let objects = vec![obj(1, Human, 20.0, 0.0), obj(2, Human, 24.0, 7.0)]; // 25 m
    let dets = vec![det(Human, 0.0, 20.1), det(Human, 30.0, 0.0)];
    let s = masked(None, Some(25.0));
    let c = score_frame_with(&dets, &objects, &s).counts;
    // The object at exactly 25 m counts (missed); the detection at 30 m does not.
    assert_eq!((c.truth, c.detections, c.tp, c.fp, c.fn_), (2, 1, 0, 1, 2));
    assert_eq!((c.outside_truth, c.outside_detections), (0, 1));
    let c = score_frame_with(&dets, &objects, &masked(None, Some(24.9))).counts;
    assert_eq!((c.truth, c.outside_truth), (1, 1));
}

#[test]
fn unknown_objects_are_dont_care_when_asked() {
    let dc = Scoring {
        dont_care: true,
        ..Scoring::new(Human, 0.5)
    };
    // A cyclist (Unknown) at (3, 0) and a person at (6, 0). Detections: two on the
    // cyclist (both excused), one on the person (TP), one in empty space (FP).
    let objects = vec![obj(1, Class::Unknown, 3.0, 0.0), obj(2, Human, 6.0, 0.0)];
    let dets = vec![
        det(Human, 3.2, 0.0),
        det(Human, 2.9, 0.1),
        det(Human, 6.0, 0.1),
        det(Human, 9.0, 0.0),
    ];
    let s = score_frame_with(&dets, &objects, &dc);
    let c = &s.counts;
    assert_eq!(
        (
            c.truth,
            c.detections,
            c.tp,
            c.fp,
            c.fn_,
            c.dont_care,
            c.confusions
        ),
        (1, 4, 1, 1, 0, 2, 0)
    );
    assert_eq!(
        (s.dont_care.as_slice(), s.false_positives.as_slice()),
        (&[0, 1][..], &[3][..])
    );
    // A detection between a person and a cyclist is the person's TP; a lone cyclist with
    // no detection is no FN.
    let objects = vec![obj(1, Class::Unknown, 0.0, 0.0), obj(2, Human, 0.4, 0.0)];
    let c = score_frame_with(&[det(Human, 0.2, 0.0)], &objects, &dc).counts;
    assert_eq!((c.tp, c.fp, c.fn_, c.dont_care), (1, 0, 0, 0));
    let c = score_frame_with(&[], &objects[..1], &dc).counts;
    assert_eq!((c.truth, c.fn_, c.exact_frames), (0, 0, 1));
    // Off (the default): the detection on the cyclist is a FP and a confusion.
    let c = score_frame(&[det(Human, 0.1, 0.0)], &objects[..1], Human, 0.5).counts;
    assert_eq!((c.fp, c.confusions, c.dont_care), (1, 1, 0));
    // Beyond the gate of the cyclist: a FP even with dont_care.
    let c = score_frame_with(&[det(Human, 0.6, 0.0)], &objects[..1], &dc).counts;
    assert_eq!((c.fp, c.dont_care), (1, 0));
}

#[test]
fn range_bands_count_tp_fn_by_the_object_and_fp_by_the_detection() {
    let config = DetectionEvalConfig {
        range_bands: vec![0.0, 10.0, 20.0, 25.0],
        dont_care: true,
        ..Default::default()
    };
    assert_eq!(
        [0.0, 9.99, 10.0, 24.0, 25.0, 25.1, -1.0, f64::NAN].map(|r| config.band_of(r)),
        [
            Some(0),
            Some(0),
            Some(1),
            Some(2),
            Some(2),
            None,
            None,
            None
        ]
    );
    let mut e = Evaluator::new(config);
    // Person at 5 m found (0.2 m off): TP in 0–10. Person at 9.9 m found by a detection
    // at 10.1 m: TP in 0–10 (the object's range). Person at 15 m missed: FN in 10–20.
    // Detection at 22 m: FP in 20–25. Person at 30 m missed: FN in `all` but no band.
    // Detection on a cyclist at 12 m: excused, in 10–20's detections.
    let objects = vec![
        obj(1, Human, 5.0, 0.0),
        obj(2, Human, 9.9, 0.0),
        obj(3, Human, 0.0, 15.0),
        obj(4, Human, 30.0, 0.0),
        obj(5, Class::Unknown, -12.0, 0.0),
    ];
    let dets = vec![
        det(Human, 5.2, 0.0),
        det(Human, 10.1, 0.0),
        det(Human, 0.0, -22.0),
        det(Human, -12.1, 0.0),
    ];
    e.push_truth(truth(0, "kitti", objects));
    e.push_detections(detections(0, dets));
    let r = e.report("bands");
    let all = &r.all().counts;
    assert_eq!((all.tp, all.fp, all.fn_, all.dont_care), (2, 1, 2, 1));
    let figures: Vec<(&str, u64, u64, u64, u64)> = r
        .bands
        .iter()
        .map(|b| {
            (
                b.band.as_str(),
                b.counts.tp,
                b.counts.fp,
                b.counts.fn_,
                b.counts.detections,
            )
        })
        .collect();
    assert_eq!(
        figures,
        [
            ("0-10", 2, 0, 0, 2),
            ("10-20", 0, 0, 1, 1),
            ("20-25", 0, 1, 0, 1)
        ]
    );
    let [near, mid, far] = [&r.bands[0], &r.bands[1], &r.bands[2]];
    assert_eq!((near.precision, near.recall, near.f1), (1.0, 1.0, 1.0));
    assert!((near.mean_error_m - 0.2).abs() < 1e-6);
    assert_eq!(
        (mid.recall, mid.precision, far.precision, far.recall),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!((near.min_m, near.max_m, near.counts.frames), (0.0, 10.0, 1));
    let m = r.metrics();
    assert_eq!(m.get("recall/range:0-10"), Some(1.0));
    assert_eq!(m.get("fn/range:10-20"), Some(1.0));
    assert_eq!(m.get("fp/range:20-25"), Some(1.0));
    assert_eq!(m.get("recall"), Some(0.5));
    let table = r.table();
    assert!(
        table.contains("range m") && table.contains("20-25"),
        "{table}"
    );
    assert!(
        table.contains("excused by a don't-care object: 1"),
        "{table}"
    );
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["bands"][1]["band"], "10-20");
    assert_eq!(v["bands"][1]["fn"], 1);
    assert_eq!(v["dont_care"], true);
    assert_eq!(v["rows"][1]["dont_care"], 1);
}

#[test]
fn objects_seen_by_fewer_than_min_points_points_are_not_scored() {
    let s = Scoring {
        min_points: 6,
        ..Scoring::new(Human, 0.5)
    };
    // Person 1 at (3, 0): 10 points; person 2 at (6, 0), behind a car: 3 points; the car
    // (NonHuman, id 3) at (9, 0): 5 points. Labels: -1 = no object.
    let objects = vec![
        obj(1, Human, 3.0, 0.0),
        obj(2, Human, 6.0, 0.0),
        obj(3, Class::NonHuman, 9.0, 0.0),
    ];
    let mut labels = vec![-1; 4];
    labels.extend([1; 10]);
    labels.extend([2; 3]);
    labels.extend([3; 5]);
    // Nothing detected: only person 1 is missed.
    let c = score_frame_seen(&[], &objects, &labels, &s).counts;
    assert_eq!((c.truth, c.fn_, c.sparse_truth), (1, 1, 1));
    // A detection on the barely seen person is excused, not a FP; one on the car (another
    // class, not sparse-exempt) stays a FP and a confusion.
    let dets = vec![
        det(Human, 3.1, 0.0),
        det(Human, 6.1, 0.0),
        det(Human, 9.0, 0.1),
    ];
    let f = score_frame_seen(&dets, &objects, &labels, &s);
    let c = &f.counts;
    assert_eq!(
        (c.tp, c.fp, c.fn_, c.dont_care, c.confusions, c.sparse_truth),
        (1, 1, 0, 1, 1, 1)
    );
    assert_eq!(f.dont_care, vec![1]);
    // Off: both people are scored.
    let c = score_frame_seen(&[], &objects, &labels, &Scoring::new(Human, 0.5)).counts;
    assert_eq!((c.truth, c.fn_, c.sparse_truth), (2, 2, 0));
    // No point labels: everyone is scored and the frame is counted as unlabelled.
    let c = score_frame_seen(&[], &objects, &[], &s).counts;
    assert_eq!((c.truth, c.fn_, c.unlabelled_frames), (2, 2, 1));
}
