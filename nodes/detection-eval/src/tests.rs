//! Hand-made frames with counts worked out by hand, the config's errors, the report.

mod abi;

use crate::DetectionEval;
use crate::config::{CONFIG_DOCS, DetectionEvalConfig};
use crate::evaluator::{Evaluator, Settings};
use crate::score::score_frame;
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
