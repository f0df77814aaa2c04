use super::*;
use crate::report::Row;
use runtime_sdk::schemas::{Class, Header, Track, TruthObject};

fn header(seq: u64) -> Header {
    Header {
        seq,
        ..Default::default()
    }
}

/// `make(id, [x, y, z])` for each `(id, x, y)` of `list`.
fn placed<T>(list: &[(u32, f32, f32)], z: f32, make: fn(u32, [f32; 3]) -> T) -> Vec<T> {
    list.iter().map(|&(id, x, y)| make(id, [x, y, z])).collect()
}

/// Truth objects at z = 1.
fn truth(seq: u64, scenario: &str, objects: &[(u32, f32, f32)]) -> GroundTruth {
    GroundTruth {
        header: header(seq),
        scenario: scenario.into(),
        objects: placed(objects, 1.0, |id, position| TruthObject {
            id,
            position,
            ..Default::default()
        }),
        point_labels: vec![],
    }
}

/// Tracks at z = 0.
fn tracks(seq: u64, list: &[(u32, f32, f32)]) -> Tracks {
    Tracks {
        header: header(seq),
        tracks: placed(list, 0.0, |id, position| Track {
            id,
            position,
            ..Default::default()
        }),
    }
}

fn row<'a>(r: &'a Report, scenario: &str) -> &'a Row {
    r.rows.iter().find(|r| r.scenario == scenario).unwrap()
}

/// An evaluator with the default config changed by `set`, after one frame: truth
/// object 1 at (0, 0, z = 1) and `track` (at z = 0); with that frame's result.
fn one_frame(
    set: impl FnOnce(&mut TrackEvalConfig),
    track: (u32, f32, f32),
) -> (Evaluator, FrameResult) {
    let mut config = TrackEvalConfig::default();
    set(&mut config);
    let mut e = Evaluator::new(config);
    e.push_truth(truth(0, "human-a", &[(1, 0.0, 0.0)]));
    let frame = e.push_tracks(tracks(0, &[track])).unwrap();
    (e, frame)
}

#[test]
fn class_and_rows_by_scenario_settings() {
    // A cart (NonHuman, id 2) never tracked: with `class: Human` it is not a miss.
    let mut t = truth(0, "person-and-cart", &[(1, 0.0, 0.0), (2, 3.0, 0.0)]);
    t.objects[0].class = Class::Human;
    t.objects[1].class = Class::NonHuman;
    let hyps = tracks(0, &[(7, 0.0, 0.05)]);
    let run = |config: TrackEvalConfig| {
        let mut e = Evaluator::new(config);
        e.push_truth(t.clone());
        e.push_tracks(hyps.clone());
        e.totals()
    };
    let all = run(TrackEvalConfig::default());
    assert_eq!(all["person"].clear.misses, 1);
    let humans = run(TrackEvalConfig {
        class: Some(Class::Human),
        rows: "scenario".into(),
        ..Default::default()
    });
    assert_eq!(humans.keys().collect::<Vec<_>>(), ["person-and-cart"]);
    assert_eq!(
        (
            humans["person-and-cart"].clear.misses,
            humans["person-and-cart"].clear.truth_objects
        ),
        (0, 1)
    );
}

#[test]
fn scenario_types() {
    assert_eq!(scenario_type("human-w1-circle-slow"), "human");
    assert_eq!(scenario_type("multi-03"), "multi");
    assert_eq!(scenario_type("multi"), "multi");
    assert_eq!(scenario_type(""), "(none)");
}

/// 6 frames of one walker (id 1) with track 5 on it, except frame 3 (missed).
fn walker(seq: u64) -> (Tracks, GroundTruth) {
    let x = seq as f32 * 0.1;
    let hyps: &[(u32, f32, f32)] = if seq == 3 { &[] } else { &[(5, x, 0.05)] };
    (tracks(seq, hyps), truth(seq, "human-a", &[(1, x, 0.0)]))
}

#[test]
fn joins_by_seq_whatever_the_arrival_order() {
    // In pairs: the reference.
    let mut reference = Evaluator::new(TrackEvalConfig::default());
    for seq in 0..6 {
        let (t, g) = walker(seq);
        assert!(reference.push_tracks(t).is_none());
        assert_eq!(reference.push_truth(g).map(|r| r.seq), Some(seq));
    }
    let expected = reference.report("t");
    let all = row(&expected, "all");
    // 6 truth objects, 5 matched at 0.05 m; 1 miss → MOTA 5/6; resumed once → 1 frag.
    assert_eq!(
        (
            all.frames,
            all.matches,
            all.misses,
            all.fragmentations,
            all.id_switches
        ),
        (6, 5, 1, 1, 0)
    );
    assert!((all.mota - 5.0 / 6.0).abs() < 1e-12 && (all.motp_m - 0.05).abs() < 1e-6);

    // Truth ahead by three frames, then all tracks, then the rest of the truth.
    let mut e = Evaluator::new(TrackEvalConfig::default());
    for seq in 0..3 {
        assert!(e.push_truth(walker(seq).1).is_none());
    }
    for seq in 0..6 {
        assert_eq!(e.push_tracks(walker(seq).0).is_some(), seq < 3);
    }
    assert_eq!(e.pending(), 3);
    for seq in 3..6 {
        assert_eq!(
            e.push_truth(walker(seq).1).map(|r| (r.seq, r.new_sequence)),
            Some((seq, false))
        );
    }
    assert_eq!(e.report("t"), expected);

    // Tracks all first; a truth without partner stays pending and is counted.
    let mut e = Evaluator::new(TrackEvalConfig::default());
    (0..6).for_each(|seq| assert!(e.push_tracks(walker(seq).0).is_none()));
    (0..6).for_each(|seq| assert!(e.push_truth(walker(seq).1).is_some()));
    assert!(
        e.push_truth(truth(99, "human-a", &[(1, 0.0, 0.0)]))
            .is_none()
    );
    let r = e.report("t");
    assert_eq!(
        (r.rows.clone(), r.unmatched_at_end),
        (expected.rows.clone(), 1)
    );
}

#[test]
fn buffer_is_bounded_and_evictions_counted() {
    let mut e = Evaluator::new(TrackEvalConfig {
        max_pending: 2,
        ..Default::default()
    });
    for seq in 0..5 {
        e.push_tracks(tracks(seq, &[]));
    }
    assert_eq!((e.pending(), e.evicted()), (2, 3));
    assert!(e.push_truth(truth(0, "", &[])).is_none());
    assert!(e.push_truth(truth(4, "", &[])).is_some());
}

#[test]
fn frames_of_two_scenarios_are_kept_apart() {
    // human-a, seq 0–4: object 1 with track 7. drone-b, seq 5–9: object 1 (another
    // object, same id) elsewhere with track 8. As one sequence this would be an ID
    // switch and IDF1 = 2·5 / (2·5 + 5 + 5) = 0.5; kept apart: no switch, IDF1 1.
    let mut e = Evaluator::new(TrackEvalConfig::default());
    for seq in 0..10 {
        let (scenario, track, x) = if seq < 5 {
            ("human-a", 7, 0.0)
        } else {
            ("drone-b", 8, 4.0)
        };
        e.push_tracks(tracks(seq, &[(track, x, 0.0)]));
        let r = e.push_truth(truth(seq, scenario, &[(1, x, 0.0)])).unwrap();
        assert_eq!(r.new_sequence, seq == 0 || seq == 5);
    }
    // The same scenario played again (seq goes back to 0), now with track 9: a new
    // sequence too.
    for seq in 0..5 {
        e.push_tracks(tracks(seq, &[(9, 0.0, 0.0)]));
        assert_eq!(
            e.push_truth(truth(seq, "human-a", &[(1, 0.0, 0.0)]))
                .unwrap()
                .new_sequence,
            seq == 0
        );
    }
    let r = e.report("t");
    let names: Vec<&str> = r.rows.iter().map(|r| r.scenario.as_str()).collect();
    assert_eq!(names, ["drone", "human", "all"]);
    let (human, all) = (row(&r, "human"), row(&r, "all"));
    assert_eq!(
        (human.sequences, human.frames, human.trajectories),
        (2, 10, 2)
    );
    assert_eq!(
        (
            all.sequences,
            all.frames,
            all.id_switches,
            all.idf1,
            all.mota
        ),
        (3, 15, 0, 1.0, 1.0)
    );
    assert_eq!((all.idtp, all.idfp, all.idfn), (15, 0, 0));
}

#[test]
fn pools_counts_per_scenario_type() {
    // human: 4 perfect frames. drone: 4 frames whose object is never tracked and one
    // false track 3 m away. GT = 4 + 4; drone FN 4, FP 4 → MOTA(drone) = 1 − 8/4 = −1,
    // MOTA(all) = 1 − 8/8 = 0 (pooled counts, not a mean of MOTAs).
    // GOSPA: human frames 0; drone frames √(0.5 + 0.5) = 1 → mean 0.5 overall, parts
    // (in m²) per drone frame missed 0.5 + false 0.5 → overall means 0.25 each.
    let mut e = Evaluator::new(TrackEvalConfig::default());
    for seq in 0..8 {
        let (scenario, hyps) = if seq < 4 {
            ("human-x", [(1, 2.0, 2.0)])
        } else {
            ("drone-y", [(1, 5.0, 2.0)])
        };
        e.push_truth(truth(seq, scenario, &[(1, 2.0, 2.0)]));
        e.push_tracks(tracks(seq, &hyps)).unwrap();
    }
    let r = e.report("t");
    let (drone, all) = (row(&r, "drone"), row(&r, "all"));
    assert_eq!((drone.mota, all.mota), (-1.0, 0.0));
    assert_eq!(
        (drone.mostly_lost, all.mostly_tracked, all.mostly_lost),
        (1, 1, 1)
    );
    assert!((all.gospa - 0.5).abs() < 1e-12);
    assert!((all.gospa_missed - 0.25).abs() < 1e-12 && (all.gospa_false - 0.25).abs() < 1e-12);
    assert_eq!((all.gospa_localisation, row(&r, "human").gospa), (0.0, 0.0));
}

#[test]
fn a_track_beyond_the_gate_is_fp_and_fn_but_gospa_localisation() {
    // 0.6 m with the 0.5 m gate: FN 1 + FP 1 → MOTA −1, IDF1 0; GOSPA (c = 1 m) still
    // pairs them: localisation 0.6² = 0.36, GOSPA 0.6. With gate 0.7 it is a match.
    for (gate, matches) in [(0.5, 0), (0.7, 1)] {
        let r = one_frame(|s| s.gate = gate, (3, 0.6, 0.0)).0.report("t");
        let all = row(&r, "all");
        assert_eq!(
            (all.matches, all.mota, all.idf1),
            (
                matches,
                if matches == 0 { -1.0 } else { 1.0 },
                matches as f64
            )
        );
        assert!((all.gospa - 0.6).abs() < 1e-6 && (all.gospa_localisation - 0.36).abs() < 1e-6);
    }
}

#[test]
fn dims_selects_2d_or_3d_distance() {
    // Truth at z = 1 (see `truth`), track at z = 0, same x, y: 2-D distance 0 (match),
    // 3-D distance 1 m (beyond the gate).
    for (dims, matches) in [(2, 1), (3, 0)] {
        let (_, frame) = one_frame(|s| s.dims = dims, (3, 0.0, 0.0));
        assert_eq!(frame.matches.len(), matches, "dims {dims}");
    }
}

#[test]
fn frames_with_duplicate_ids_are_skipped_and_counted() {
    let mut e = Evaluator::new(TrackEvalConfig::default());
    e.push_truth(truth(0, "human-a", &[(1, 0.0, 0.0)]));
    assert!(
        e.push_tracks(tracks(0, &[(3, 0.0, 0.0), (3, 1.0, 0.0)]))
            .is_none()
    );
    e.push_truth(truth(1, "human-a", &[(1, 0.0, 0.0), (1, 2.0, 0.0)]));
    assert!(e.push_tracks(tracks(1, &[])).is_none());
    let r = e.report("t");
    assert_eq!(
        (
            r.skipped_duplicate_ids,
            row(&r, "all").frames,
            r.unmatched_at_end
        ),
        (2, 0, 0)
    );
}
