//! Hand-made frames with counts worked out by hand, the config's errors, the report.

mod abi;

use crate::DetectionEval;
use crate::config::{CONFIG_DOCS, DetectionEvalConfig};
use crate::evaluator::{Evaluator, Settings};
use crate::score::{Scoring, score_frame, score_frame_with};
use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::prelude::*;

fn det(class: Class, x: f32, y: f32) -> Detection {
    Detection {
        class,
        position: [x, y, 1.0],
        ..Default::default()
    }
}

fn obj(id: u32, class: Class, x: f32, y: f32) -> TruthObject {
    TruthObject {
        id,
        class,
        position: [x, y, 0.9],
        ..Default::default()
    }
}

fn detections(seq: u64, list: Vec<Detection>) -> Detections {
    Detections {
        header: Header {
            seq,
            ..Default::default()
        },
        detections: list,
    }
}

fn truth(seq: u64, scenario: &str, objects: Vec<TruthObject>) -> GroundTruth {
    GroundTruth {
        header: Header {
            seq,
            ..Default::default()
        },
        scenario: scenario.into(),
        objects,
        point_labels: vec![],
    }
}

use Class::{Human, NonHuman};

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

#[test]
fn evaluator_joins_by_seq_and_sums_per_scenario() {
    let mut e = Evaluator::new(Settings::default());
    // seq 0 (walk): perfect. seq 1 (walk): truth first, then a miss. seq 2 (crowd): one
    // TP at 0.3 m and one FP. seq 9: detections without truth (unmatched at end).
    assert!(
        e.push_truth(truth(0, "walk", vec![obj(1, Human, 1.0, 1.0)]))
            .is_none()
    );
    assert!(
        e.push_detections(detections(0, vec![det(Human, 1.0, 1.0)]))
            .is_some()
    );
    assert!(
        e.push_truth(truth(1, "walk", vec![obj(1, Human, 1.0, 1.0)]))
            .is_none()
    );
    assert!(
        e.push_detections(detections(
            2,
            vec![det(Human, 0.3, 0.0), det(Human, 4.0, 0.0)]
        ))
        .is_none()
    );
    assert!(e.push_detections(detections(1, vec![])).is_some());
    assert!(
        e.push_truth(truth(2, "crowd", vec![obj(1, Human, 0.0, 0.0)]))
            .is_some()
    );
    assert!(
        e.push_detections(detections(9, vec![det(Human, 0.0, 0.0)]))
            .is_none()
    );
    let r = e.report("x");
    let names: Vec<&str> = r.rows.iter().map(|r| r.scenario.as_str()).collect();
    assert_eq!(names, ["crowd", "walk", "all"]);
    let [crowd, walk, all] = [&r.rows[0], &r.rows[1], &r.rows[2]];
    assert_eq!(
        (
            walk.counts.frames,
            walk.counts.tp,
            walk.counts.fp,
            walk.counts.fn_
        ),
        (2, 1, 0, 1)
    );
    assert_eq!((walk.precision, walk.recall), (1.0, 0.5));
    assert_eq!(
        (
            crowd.counts.tp,
            crowd.counts.fp,
            crowd.counts.fn_,
            crowd.precision,
            crowd.recall
        ),
        (1, 1, 0, 0.5, 1.0)
    );
    assert_eq!(
        (
            all.counts.frames,
            all.counts.tp,
            all.counts.fp,
            all.counts.fn_
        ),
        (3, 2, 1, 1)
    );
    // Exact frames: seq 0 only (seq 1 missed its walker, seq 2 had an extra detection).
    assert_eq!(
        (
            walk.counts.exact_frames,
            crowd.counts.exact_frames,
            all.exact_ratio
        ),
        (1, 0, 1.0 / 3.0)
    );
    assert_eq!(r.metrics().get("exact_ratio/walk"), Some(0.5));
    // F1 = 2·2 / (2·2 + 1 + 1) = 2/3; mean error = (0 + 0.3) / 2.
    assert!((all.f1 - 2.0 / 3.0).abs() < 1e-12);
    assert!((all.mean_error_m - 0.15).abs() < 1e-6);
    assert_eq!((r.evicted, r.unmatched_at_end), (0, 1));
    let table = r.table();
    assert!(
        table.contains("crowd") && table.contains("unmatched at end: 1"),
        "{table}"
    );
}

#[test]
fn metrics_overall_first_then_per_scenario() {
    let mut e = Evaluator::new(Settings::default());
    e.push_truth(truth(0, "", vec![obj(1, Human, 0.0, 0.0)]));
    e.push_detections(detections(
        0,
        vec![det(Human, 0.0, 0.0), det(Human, 3.0, 0.0)],
    ));
    let m = e.report("lbl").metrics();
    assert_eq!(m.label, "lbl");
    assert_eq!(
        (m.get("precision"), m.get("recall"), m.get("fp")),
        (Some(0.5), Some(1.0), Some(1.0))
    );
    assert_eq!(m.get("precision/(none)"), Some(0.5));
    let first_breakdown = m.values.iter().position(|v| v.name.contains('/')).unwrap();
    assert!(
        m.values[first_breakdown..]
            .iter()
            .all(|v| v.name.contains('/'))
    );
}

#[test]
fn config_defaults_and_errors_name_the_key() {
    let c: DetectionEvalConfig = serde_json::from_str("{}").unwrap();
    assert_eq!(c, DetectionEvalConfig::default());
    assert_eq!(
        (c.class, c.gate, c.max_pending, c.report.as_str()),
        (Human, 0.5, 1000, "")
    );
    assert!(c.validate().is_ok());
    let c: DetectionEvalConfig =
        serde_json::from_str(r#"{"class": "NonHuman", "gate": 1.0}"#).unwrap();
    assert!(c.validate().is_ok());
    let err = serde_json::from_str::<DetectionEvalConfig>(r#"{"gat": 0.5}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `gat`"), "{err}");
    let err = serde_json::from_str::<DetectionEvalConfig>(r#"{"class": "Person"}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown variant `Person`"), "{err}");
    for (bad, key) in [
        (r#"{"gate": 0}"#, "config.gate"),
        (r#"{"gate": -1}"#, "config.gate"),
        (r#"{"class": "Unknown"}"#, "config.class"),
        (r#"{"class": "Noise"}"#, "config.class"),
        (r#"{"max_pending": 0}"#, "config.max_pending"),
    ] {
        let c: DetectionEvalConfig = serde_json::from_str(bad).unwrap();
        let err = c.validate().unwrap_err().to_string();
        assert!(err.starts_with(key), "{bad}: {err}");
        assert!(DetectionEval::new(c).is_err());
    }
    let nan = DetectionEvalConfig {
        gate: f64::NAN,
        ..Default::default()
    };
    assert!(
        nan.validate()
            .unwrap_err()
            .to_string()
            .starts_with("config.gate")
    );
    let documented: Vec<&str> = CONFIG_DOCS.iter().map(|d| d.0).collect();
    let keys = serde_json::to_value(DetectionEvalConfig::default()).unwrap();
    let keys: Vec<&str> = keys
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    let mut sorted = documented.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, keys, "every key documented, nothing else");
}

#[test]
fn json_report_and_its_error_names_the_key_and_path() {
    let dir = std::env::temp_dir().join(format!("detection-eval-test-{}", std::process::id()));
    let path = dir.join("a/report.json");
    let report = Evaluator::new(Settings::default()).report("x");
    runtime_sdk::write_json_report("report", &path, &report).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        (
            v["rows"][0]["scenario"].as_str(),
            v["class"].as_str(),
            v["rows"][0]["fn"].as_u64()
        ),
        (Some("all"), Some("Human"), Some(0))
    );
    let blocked = path.join("nested.json");
    let err = runtime_sdk::write_json_report("report", &blocked, &report)
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("config.report") && err.contains(&blocked.display().to_string()),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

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
    let settings = Settings {
        range_bands: vec![0.0, 10.0, 20.0, 25.0],
        dont_care: true,
        ..Settings::default()
    };
    assert_eq!(
        [0.0, 9.99, 10.0, 24.0, 25.0, 25.1, -1.0, f64::NAN].map(|r| settings.band_of(r)),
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
    let mut e = Evaluator::new(settings);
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
fn the_default_report_is_as_before_without_the_new_keys() {
    let mut e = Evaluator::new(Settings::default());
    e.push_truth(truth(0, "a", vec![obj(1, Class::Unknown, 0.0, 0.0)]));
    e.push_detections(detections(0, vec![det(Human, 0.0, 0.0)]));
    let r = e.report("x");
    // Unknown is just another class by default: FP and a confusion.
    assert_eq!((r.all().counts.fp, r.all().counts.confusions), (1, 1));
    let v = serde_json::to_value(&r).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "class",
            "evicted",
            "gate_m",
            "label",
            "rows",
            "unmatched_at_end"
        ]
    );
    let row = v["rows"][0].as_object().unwrap();
    for key in ["dont_care", "outside_truth", "outside_detections"] {
        assert!(!row.contains_key(key), "{key}");
    }
    assert!(
        r.metrics()
            .values
            .iter()
            .all(|m| !m.name.contains("range:"))
    );
    let table = r.table();
    assert!(
        !table.contains("range m") && !table.contains("field of view"),
        "{table}"
    );
}

#[test]
fn new_config_keys_default_off_and_errors_name_them() {
    let c: DetectionEvalConfig = serde_json::from_str(
        r#"{"fov_deg": [-40, 40], "max_range": 25, "range_bands": [0, 10, 20, 25], "dont_care": true}"#,
    )
    .unwrap();
    assert!(c.validate().is_ok());
    let s = c.settings();
    assert_eq!(
        (s.fov_deg, s.max_range, s.range_bands.len(), s.dont_care),
        (Some([-40.0, 40.0]), Some(25.0), 4, true)
    );
    let d = DetectionEvalConfig::default();
    assert_eq!(
        (d.fov_deg, d.max_range, d.range_bands.len(), d.dont_care),
        (None, None, 0, false)
    );
    for (bad, message) in [
        (
            r#"{"fov_deg": [40, -40]}"#,
            "config.fov_deg: must be [min, max]",
        ),
        (
            r#"{"fov_deg": [-200, 200]}"#,
            "config.fov_deg: must be [min, max]",
        ),
        (
            r#"{"max_range": 0}"#,
            "config.max_range: must be a distance > 0 m, got 0",
        ),
        (
            r#"{"range_bands": [10]}"#,
            "config.range_bands: needs at least two edges",
        ),
        (
            r#"{"range_bands": [-1, 10]}"#,
            "config.range_bands: edge 0 must be a distance >= 0 m, got -1",
        ),
        (
            r#"{"range_bands": [0, 10, 10]}"#,
            "config.range_bands: edges must increase, but edge 2 (10) is not above edge 1 (10)",
        ),
    ] {
        let c: DetectionEvalConfig = serde_json::from_str(bad).unwrap();
        let err = c.validate().unwrap_err().to_string();
        assert!(err.starts_with(message), "{bad}: {err}");
    }
    // Not a pair: refused by serde.
    assert!(serde_json::from_str::<DetectionEvalConfig>(r#"{"fov_deg": [1, 2, 3]}"#).is_err());
    assert!(serde_json::from_str::<DetectionEvalConfig>(r#"{"fov_deg": 40}"#).is_err());
}
