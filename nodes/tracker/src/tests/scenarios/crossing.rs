//! Two walkers crossing (also through merged detections) keep their ids; Hungarian
//! assignment keeps both of two close tracks where greedy loses one.

use super::*;

/// Two walkers on straight lines crossing at (0, 4) at 53°, 1.1 m/s, position noise
/// 5 cm: `merged` frames around the crossing give one detection at their midpoint (the
/// clusterer cannot separate them).
fn crossing(
    association: Association,
    merged: usize,
    seed: u64,
) -> (Vec<Vec<Track>>, Vec<[[f32; 2]; 2]>) {
    let mut rng = Rng::new(seed);
    let mut truth = Vec::new();
    let mut frames = Vec::new();
    for i in 0..80 {
        let s = i as f32 * 0.05;
        let a = [-2.0 + s, 3.0 + 0.5 * s];
        let b = [-2.0 + s, 5.0 - 0.5 * s];
        truth.push([a, b]);
        let mut noisy = |p: [f32; 2]| human(p[0] + rng.gauss(0.05), p[1] + rng.gauss(0.05));
        if (40 - merged / 2..40 - merged / 2 + merged).contains(&i) {
            frames.push(vec![human((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0)]);
        } else {
            frames.push(vec![noisy(a), noisy(b)]);
        }
    }
    let mut t = tracker(TrackerConfig {
        association,
        ..Default::default()
    });
    (run(&mut t, frames), truth)
}

fn assert_ids_kept(out: &[Vec<Track>], truth: &[[[f32; 2]; 2]], what: &str) {
    let before = [
        nearest(&out[20], truth[20][0]).id,
        nearest(&out[20], truth[20][1]).id,
    ];
    assert_ne!(before[0], before[1]);
    for (i, f) in out.iter().enumerate().skip(10) {
        assert_eq!(f.len(), 2, "{what}: frame {i}: {f:?}");
    }
    for i in 50..80 {
        let now = [
            nearest(&out[i], truth[i][0]).id,
            nearest(&out[i], truth[i][1]).id,
        ];
        assert_eq!(now, before, "{what}: frame {i}");
    }
}

#[test]
fn crossing_objects_keep_their_ids() {
    for seed in 1..=5 {
        let (out, truth) = crossing(Association::Hungarian, 0, seed);
        assert_ids_kept(&out, &truth, &format!("seed {seed}"));
    }
}

#[test]
fn crossing_objects_keep_their_ids_through_merged_detections() {
    for seed in 1..=5 {
        let (out, truth) = crossing(Association::Hungarian, 4, seed);
        assert_ids_kept(&out, &truth, &format!("merged, seed {seed}"));
    }
}

/// Two confirmed walkers side by side (x = 0 and 0.4), then a frame where both appear
/// 0.25 m further in +x. Greedy pairs the nearest first (track at 0.4 ↔ detection at
/// 0.25, 0.15 m) and leaves the other track without a detection; Hungarian pairs both.
#[test]
fn hungarian_keeps_both_tracks_where_greedy_loses_one() {
    let mut frames = vec![vec![human(0.0, 4.0), human(0.4, 4.0)]; 10];
    frames.push(vec![human(0.25, 4.0), human(0.65, 4.0)]);
    let run_with = |association| {
        let mut t = tracker(TrackerConfig {
            association,
            ..Default::default()
        });
        run(&mut t, frames.clone()).pop().unwrap()
    };
    let h = run_with(Association::Hungarian);
    assert_eq!(ids(&h), [1, 2]);
    assert!(
        h.iter()
            .all(|t| t.state == TrackState::Confirmed && t.hits == 11),
        "{h:?}"
    );
    assert!(
        h[0].position[0] > 0.05 && h[1].position[0] > 0.45,
        "each moved towards its own: {h:?}"
    );
    let g = run_with(Association::Greedy);
    assert_eq!(ids(&g), [1, 2]);
    assert_eq!(g[0].state, TrackState::Coasting, "{g:?}");
    assert!(
        g[1].position[0] < 0.4,
        "track 2 was pulled back to the other's detection: {g:?}"
    );
}
