//! The evaluator over a run: joined by seq, summed per scenario, metrics overall first;
//! the JSON report and its errors.

use super::*;

#[test]
fn evaluator_joins_by_seq_and_sums_per_scenario() {
    let mut e = Evaluator::new(DetectionEvalConfig::default());
    // seq 0 (walk): perfect. seq 1 (walk): truth first, then a miss. seq 2 (crowd): one
    // TP at 0.3 m and one FP. seq 9: detections without truth (unmatched at end).
    enum Push {
        Truth(GroundTruth),
        Detections(Detections),
    }
    // Each message in arrival order, and whether it completes (and scores) a frame.
    let pushes = [
        (
            Push::Truth(truth(0, "walk", vec![obj(1, Human, 1.0, 1.0)])),
            false,
        ),
        (
            Push::Detections(detections(0, vec![det(Human, 1.0, 1.0)])),
            true,
        ),
        (
            Push::Truth(truth(1, "walk", vec![obj(1, Human, 1.0, 1.0)])),
            false,
        ),
        (
            Push::Detections(detections(
                2,
                vec![det(Human, 0.3, 0.0), det(Human, 4.0, 0.0)],
            )),
            false,
        ),
        (Push::Detections(detections(1, vec![])), true),
        (
            Push::Truth(truth(2, "crowd", vec![obj(1, Human, 0.0, 0.0)])),
            true,
        ),
        (
            Push::Detections(detections(9, vec![det(Human, 0.0, 0.0)])),
            false,
        ),
    ];
    for (i, (push, completes)) in pushes.into_iter().enumerate() {
        let scored = match push {
            Push::Truth(t) => e.push_truth(t).is_some(),
            Push::Detections(d) => e.push_detections(d).is_some(),
        };
        assert_eq!(scored, completes, "push {i}");
    }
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
    let mut e = Evaluator::new(DetectionEvalConfig::default());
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
fn json_report_and_its_error_names_the_key_and_path() {
    let report = Evaluator::new(DetectionEvalConfig::default()).report("x");
    let v = runtime_sdk::testing::written_json_report("detection-eval", &report);
    assert_eq!(
        (
            v["rows"][0]["scenario"].as_str(),
            v["class"].as_str(),
            v["rows"][0]["fn"].as_u64()
        ),
        (Some("all"), Some("Human"), Some(0))
    );
}
