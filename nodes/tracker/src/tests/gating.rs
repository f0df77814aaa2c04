use super::*;
use crate::config::{Emit, Model};

fn all() -> TrackerConfig {
    TrackerConfig {
        emit: Emit::All,
        ..Default::default()
    }
}

/// A track born at (0, 4) (P = sigma² = 0.01 per position axis, 2² per velocity axis),
/// predicted 50 ms: P_xx = 0.01 + 0.05²·4 + 0.01·0.05³/3 = 0.020000417, so
/// S = P_xx + 0.01 = 0.030000417 and the 9.21 gate reaches √(9.21·S) = 0.5256 m.
/// 0.52 m away: d² = 0.2704/S = 9.013 (inside); 0.53 m: 9.363 (outside).
#[test]
fn gate_inside_and_outside() {
    let mut t = tracker(all());
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    let out = t.step(&frame(1, vec![human(0.52, 4.0)]));
    assert_eq!(ids(&out), [1]);
    assert_eq!(out[0].hits, 2);

    let mut t = tracker(all());
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    let out = t.step(&frame(1, vec![human(0.53, 4.0)]));
    assert_eq!(
        ids(&out),
        [1, 2],
        "outside the gate: a new track, the old one missed"
    );
    assert_eq!((out[0].hits, out[1].hits), (1, 1));

    // A tighter gate cuts at its own radius: gate 4 → 0.3464 m.
    let mut t = tracker(TrackerConfig { gate: 4.0, ..all() });
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    assert_eq!(ids(&t.step(&frame(1, vec![human(0.34, 4.0)]))), [1]);
    let mut t = tracker(TrackerConfig { gate: 4.0, ..all() });
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    assert_eq!(ids(&t.step(&frame(1, vec![human(0.35, 4.0)]))), [1, 2]);
}

#[test]
fn height_gate_in_cv2d_and_3d_distance_in_cv3d() {
    // Same x, y; z 1.0 → 1.7 (0.7 ≤ max_dz 0.8) is the same object, 1.0 → 1.9 is not.
    for (z, n) in [(1.7, 1), (1.9, 2)] {
        let mut t = tracker(all());
        run(&mut t, vec![vec![human(0.0, 4.0)]]);
        let out = t.step(&frame(1, vec![det(0.0, 4.0, z, Class::Human, 0.9)]));
        assert_eq!(out.len(), n, "z {z}");
    }
    // cv3d without max_dz: 1 m of z is 1/√S ≈ 5.8 σ away.
    let c = TrackerConfig {
        model: Model::Cv3d,
        max_dz: None,
        ..all()
    };
    let mut t = tracker(c);
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    assert_eq!(
        t.step(&frame(1, vec![det(0.0, 4.0, 2.0, Class::Human, 0.9)]))
            .len(),
        2
    );
}

#[test]
fn class_gate_needs_both_sides_confident_and_a_confirmed_track() {
    let drone = |score| det(0.0, 4.0, 1.0, Class::Drone, score);
    let confirmed = vec![vec![human(0.0, 4.0)]; 3];
    let cases = [(true, 0.9, 2), (true, 0.5, 1), (false, 0.9, 1)];
    for (class_gate, score, n) in cases {
        let mut t = tracker(TrackerConfig {
            class_gate,
            ..all()
        });
        run(&mut t, confirmed.clone());
        assert_eq!(
            t.step(&frame(3, vec![drone(score)])).len(),
            n,
            "class_gate {class_gate}, score {score}"
        );
    }
    // A track whose own votes are split is not confident: Human 0.9, 0.9 then Drone 0.9
    // (taken while tentative) leave a Human share of 0.9·(0.81 + 0.9) / (0.9·(0.81 + 0.9 + 1))
    // = 0.63, below 0.7: the next Drone detection is still its own.
    let mut t = tracker(TrackerConfig {
        class_confidence: 0.7,
        ..all()
    });
    let mut frames = vec![vec![human(0.0, 4.0)]; 2];
    frames.extend(vec![vec![drone(0.9)]; 2]);
    run(&mut t, frames);
    assert_eq!(t.live_tracks().len(), 1);
    // Tentative tracks are never class-gated.
    let mut t = tracker(all());
    run(&mut t, vec![vec![human(0.0, 4.0)]]);
    assert_eq!(t.step(&frame(1, vec![drone(0.9)])).len(), 1);
    // Unknown detections never are.
    let mut t = tracker(all());
    run(&mut t, confirmed);
    assert_eq!(
        t.step(&frame(3, vec![det(0.0, 4.0, 1.0, Class::Unknown, 1.0)]))
            .len(),
        1
    );
}

#[test]
fn noise_low_scores_non_finite_and_outside_detections_are_dropped() {
    let mut t = tracker(TrackerConfig {
        min_score: 0.5,
        ..all()
    });
    let out = t.step(&frame(
        0,
        vec![
            det(0.0, 4.0, 1.0, Class::Noise, 0.99),
            det(1.0, 4.0, 1.0, Class::Human, 0.4),
            det(f32::NAN, 4.0, 1.0, Class::Human, 0.9),
            det(3.5, 4.0, 1.0, Class::Human, 0.9), // beyond the side wall: a ghost
            det(-1.0, 4.0, 1.0, Class::Human, 0.5), // kept: score ≥ min_score
        ],
    ));
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].position[0], -1.0);
    // drop_noise off: a noise detection makes a (noise-classed) track.
    let mut t = tracker(TrackerConfig {
        drop_noise: false,
        ..all()
    });
    let out = t.step(&frame(0, vec![det(0.0, 4.0, 1.0, Class::Noise, 0.99)]));
    assert_eq!(out[0].class, Class::Noise);
}

#[test]
fn classes_keeps_only_the_listed_classes() {
    // A LiDAR graph tracks people only: a cart (NonHuman) beside a walker makes no track.
    let frame0 = || {
        frame(
            0,
            vec![
                det(0.0, 4.0, 1.0, Class::Human, 0.9),
                det(1.5, 4.0, 0.5, Class::NonHuman, 0.9),
            ],
        )
    };
    let mut t = tracker(TrackerConfig {
        classes: vec![Class::Human],
        ..all()
    });
    let out = t.step(&frame0());
    assert_eq!(out.len(), 1);
    assert_eq!((out[0].class, out[0].position[0]), (Class::Human, 0.0));
    // Empty (the default): every class is tracked.
    let mut t = tracker(all());
    assert_eq!(t.step(&frame0()).len(), 2);
}

#[test]
fn a_split_cluster_starts_no_track() {
    // A confirmed walker; from frame 5 on its cloud comes in two pieces 0.3 m apart.
    let mut frames: Vec<Vec<Detection>> = (0..5).map(|_| vec![human(0.0, 4.0)]).collect();
    frames.extend((0..10).map(|_| vec![human(-0.15, 4.0), human(0.15, 4.0)]));
    let mut t = tracker(all());
    let out = run(&mut t, frames.clone());
    assert!(out.iter().all(|f| ids(f) == [1]), "{:?}", out.last());
    // Without the suppression the second piece becomes a confirmed track.
    let mut t = tracker(TrackerConfig {
        birth_distance: 0.0,
        ..Default::default()
    });
    let out = run(&mut t, frames);
    assert_eq!(out.last().unwrap().len(), 2);
}
