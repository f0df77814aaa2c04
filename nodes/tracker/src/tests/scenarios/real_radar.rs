//! A real radar's person: split into pieces, standing still with dropouts, two people
//! crossing; lost ids given back once, to the nearest new track.

use super::*;

/// A real radar's person: the body and an arm as two clusters, sometimes three pieces,
/// jittering by ±0.15 m; the person stands still (MARS subjects barely move).
fn split_person(i: u64, rng: &mut Rng) -> Vec<Detection> {
    let mut dets = vec![
        human(0.2 + rng.jitter(0.3), 2.0 + rng.jitter(0.3)),
        human(0.5 + rng.jitter(0.3), 1.9 + rng.jitter(0.3)),
    ];
    if i.is_multiple_of(7) {
        dets.push(human(0.0 + rng.jitter(0.3), 2.1 + rng.jitter(0.3)));
    }
    dets
}

/// `n` frames, frame `i` holding `at(i, rng)`: the noise drawn from `Rng::new(seed)`.
fn noisy_frames(
    seed: u64,
    n: u64,
    mut at: impl FnMut(u64, &mut Rng) -> Vec<Detection>,
) -> Vec<Vec<Detection>> {
    let mut rng = Rng::new(seed);
    (0..n).map(|i| at(i, &mut rng)).collect()
}

/// 200 frames of [`split_person`], the jitter drawn from seed 5.
fn split_person_frames() -> Vec<Vec<Detection>> {
    noisy_frames(5, 200, split_person)
}

/// graphs/indoor-real.yaml's tracker: a real radar's cluster centres jump by tens of cm.
fn real_radar() -> TrackerConfig {
    TrackerConfig {
        q: 3.0,
        sigma: 0.25,
        birth_distance: 0.8,
        merge_speed: 1.0,
        max_coast_s: Some(1.5),
        coast_ratio: Some(2.0),
        static_confirm_s: Some(1.0),
        confirm_hits: 4,
        confirm_window: 6,
        ..TrackerConfig::default()
    }
}

#[test]
fn a_briefly_seen_reflector_does_not_coast_like_a_person() {
    // A person standing at (0.2, 2); a reflector at (0.4, 4.8) classed Human in frames
    // 10–16 (7 frames: confirmed), then never again. 20 fps without stamps (dt 0.05 s).
    let frames: Vec<Vec<Detection>> = (0..120)
        .map(|i| {
            let mut dets = vec![human(0.2, 2.0)];
            if (10..17).contains(&i) {
                dets.push(human(0.4, 4.8));
            }
            dets
        })
        .collect();
    let two = |config: TrackerConfig| {
        let out = run(&mut tracker(config), frames.clone());
        out.iter().filter(|f| f.len() == 2).count()
    };
    // Seen 0.35 s, it coasts 0.7 s (14 frames); without coast_ratio the full 1.5 s (30).
    // (static_confirm_s off: with it the reflector is never confirmed, see below.)
    let coasting = TrackerConfig {
        static_confirm_s: None,
        ..real_radar()
    };
    let with = two(coasting.clone());
    let without = two(TrackerConfig {
        coast_ratio: None,
        ..coasting
    });
    assert!((14..=18).contains(&with), "two tracks in {with} frames");
    assert!(
        without >= 30,
        "two tracks in {without} frames without coast_ratio"
    );
}

#[test]
fn standing_evidence_must_last_static_confirm_s_before_a_track_is_confirmed() {
    // 20 fps without stamps (dt 0.05 s). A reflector at (0.4, 4.8) classed Human in frames
    // 10–16 (0.35 s, jitter 0.1 m); a person standing at (0.2, 2) from frame 0 (jitter
    // ±0.1 m); a walker crossing at 1.5 m/s from frame 40.
    let frames = noisy_frames(3, 120, |i, rng| {
        let mut dets = vec![human(0.2 + rng.jitter(0.2), 2.0 + rng.jitter(0.2))];
        if (10..17).contains(&i) {
            dets.push(human(0.4 + rng.jitter(0.2), 4.8));
        }
        if i >= 40 {
            dets.push(human(-2.0 + 0.075 * (i - 40) as f32, 3.5));
        }
        dets
    });
    let first_frame = |out: &[Vec<Track>], near: [f32; 2]| {
        out.iter().position(|f| {
            f.iter()
                .any(|t| (t.position[0] - near[0]).hypot(t.position[1] - near[1]) < 0.5)
        })
    };
    let out = run(&mut tracker(real_radar()), frames.clone());
    assert_eq!(
        first_frame(&out[..30], [0.4, 4.8]),
        None,
        "the reflector was confirmed"
    );
    // The person: 1 s of detections = 20 frames (frame 19), not 4 (frame 3).
    assert_eq!(first_frame(&out, [0.2, 2.0]), Some(19));
    // The walker moves 0.3 m in 4 frames: confirmed at its 4th detection, frame 43.
    let walker = out
        .iter()
        .position(|f| f.iter().any(|t| t.position[1] > 3.0));
    assert_eq!(walker, Some(43));
    // Off: the reflector is confirmed and the person at frame 3.
    let off = run(
        &mut tracker(TrackerConfig {
            static_confirm_s: None,
            ..real_radar()
        }),
        frames,
    );
    assert!(first_frame(&off[..30], [0.4, 4.8]).is_some());
    assert_eq!(first_frame(&off, [0.2, 2.0]), Some(3));
}

#[test]
fn a_person_split_into_pieces_keeps_one_track() {
    let out = run(&mut tracker(real_radar()), split_person_frames());
    let all_ids: std::collections::BTreeSet<u32> = out.iter().flatten().map(|t| t.id).collect();
    // Both pieces start a track in frame 0 (no updated track yet to call them fragments
    // of); with 4 of 6 to confirm, the merge is done by frame 30 on this seed.
    let single = out[30..].iter().filter(|f| f.len() == 1).count();
    assert!(
        single >= 166,
        "one track in {single} of 170 frames; ids {all_ids:?}"
    );
    let last: Vec<u32> = ids(&out[199]);
    assert_eq!(last.len(), 1, "{:?}", out[199]);
    // Without merging, the pieces keep two tracks alive.
    let apart = run(
        &mut tracker(TrackerConfig {
            merge_distance: 0.0,
            ..real_radar()
        }),
        split_person_frames(),
    );
    assert!(
        apart[30..].iter().filter(|f| f.len() == 1).count() < single,
        "merging must be what helps"
    );
}

#[test]
fn a_person_standing_still_with_dropouts_keeps_its_id() {
    // Standing at (1, 3) with ±5 cm jitter; every 10th frame empty, once 4 empty frames
    // in a row (max_misses is 5).
    let frames = noisy_frames(9, 300, |i, rng| {
        let gap = i % 10 == 9 || (152..156).contains(&i);
        if gap {
            vec![]
        } else {
            vec![human(1.0 + rng.jitter(0.1), 3.0 + rng.jitter(0.1))]
        }
    });
    let out = run(&mut tracker(TrackerConfig::default()), frames);
    let all_ids: std::collections::BTreeSet<u32> = out.iter().flatten().map(|t| t.id).collect();
    assert_eq!(all_ids.len(), 1, "{all_ids:?}");
    assert!(
        out[5..].iter().all(|f| f.len() == 1),
        "emitted (coasting through gaps) in every frame"
    );
}

#[test]
fn two_people_crossing_are_not_merged() {
    // Walking towards each other along x at 1.2 m/s each, 0.3 m apart in y.
    let frames: Vec<Vec<Detection>> = (0..80)
        .map(|i| {
            let x = -2.0 + 0.06 * i as f32;
            vec![human(x, 3.0), human(-x, 3.3)]
        })
        .collect();
    let out = run(&mut tracker(TrackerConfig::default()), frames);
    let all_ids: std::collections::BTreeSet<u32> = out.iter().flatten().map(|t| t.id).collect();
    assert_eq!(all_ids.len(), 2, "{all_ids:?}");
    assert!(out[5..].iter().all(|f| f.len() == 2));
}

/// Frames of a person at `at` for 20 frames, `gap` empty frames, then 20 frames at `back`.
fn lost_and_back(at: [f32; 2], gap: usize, back: [f32; 2]) -> Vec<Vec<Detection>> {
    let mut frames: Vec<Vec<Detection>> = vec![vec![human(at[0], at[1])]; 20];
    frames.extend(vec![vec![]; gap]);
    frames.extend(vec![vec![human(back[0], back[1])]; 20]);
    frames
}

fn distinct_ids(out: &[Vec<Track>]) -> Vec<u32> {
    let ids: std::collections::BTreeSet<u32> = out.iter().flatten().map(|t| t.id).collect();
    ids.into_iter().collect()
}

/// Recovery within 2 s and 1 m.
fn recover() -> TrackerConfig {
    TrackerConfig {
        recover_time: 2.0,
        recover_distance: 1.0,
        ..TrackerConfig::default()
    }
}

#[test]
fn a_person_lost_for_longer_than_max_misses_gets_its_id_back() {
    // 20 empty frames = 1 s at 20 Hz, four times max_misses; back 0.4 m away.
    let frames = lost_and_back([1.0, 3.0], 20, [1.3, 3.25]);
    let out = run(&mut tracker(recover()), frames.clone());
    assert_eq!(distinct_ids(&out), [1], "recovered");
    assert!(
        out[25..40].iter().all(|f| f.is_empty()),
        "it was deleted in between"
    );
    assert!(out[45..].iter().all(|f| ids(f) == [1]));
    // On by default (3 s, 1 m); off with recover_time 0: a new id.
    assert_eq!(
        distinct_ids(&run(&mut tracker(TrackerConfig::default()), frames.clone())),
        [1]
    );
    let off = TrackerConfig {
        recover_time: 0.0,
        ..TrackerConfig::default()
    };
    assert_eq!(distinct_ids(&run(&mut tracker(off), frames)), [1, 2]);
    // Too far, or back too late (50 frames = 2.5 s > 2 s), or of the opposite class: a new object.
    let out = run(
        &mut tracker(recover()),
        lost_and_back([1.0, 3.0], 20, [2.5, 3.0]),
    );
    assert_eq!(distinct_ids(&out), [1, 2], "1.5 m away");
    let out = run(
        &mut tracker(recover()),
        lost_and_back([1.0, 3.0], 50, [1.1, 3.0]),
    );
    assert_eq!(distinct_ids(&out), [1, 2], "2.5 s later");
    let mut frames = lost_and_back([1.0, 3.0], 20, [1.1, 3.0]);
    for f in frames[40..].iter_mut() {
        f[0] = det(1.1, 3.0, 1.0, Class::Drone, 0.9);
    }
    let out = run(&mut tracker(recover()), frames);
    assert_eq!(
        distinct_ids(&out),
        [1, 2],
        "a confident drone where a confident human was lost"
    );
}

#[test]
fn a_lost_id_goes_back_once_and_to_the_nearest_new_track() {
    // One person lost; two new tracks come up at 0.6 m and 0.3 m from where it was.
    let mut frames: Vec<Vec<Detection>> = vec![vec![human(1.0, 3.0)]; 20];
    frames.extend(vec![vec![]; 20]);
    frames.extend(vec![vec![human(1.6, 3.0), human(0.7, 3.0)]; 20]);
    let out = run(&mut tracker(recover()), frames);
    let last = out.last().unwrap();
    assert_eq!(last.len(), 2);
    assert_eq!(nearest(last, [0.7, 3.0]).id, 1, "{last:?}");
    assert_ne!(nearest(last, [1.6, 3.0]).id, 1);
}
