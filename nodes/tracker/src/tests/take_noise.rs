//! `take_noise`: a Noise detection where an established track stands, in a frame without a
//! detection of its own, goes out on `detections` with the track's class; the track itself
//! is not moved or kept alive by it.

use super::*;
use runtime_sdk::schemas::TrackState;

fn noise(x: f32, y: f32) -> Detection {
    det(x, y, 1.0, Class::Noise, 0.8)
}

/// A walker at (0, 4) seen for `frames` frames: its track is confirmed.
fn walker_seen(t: &mut Tracker, frames: u64) {
    for seq in 0..frames {
        t.step(&frame(seq, vec![human(0.0, 4.0)]));
    }
}

/// The classes `labelled` gives frame `seq` with `dets`, after stepping it.
fn labels(t: &mut Tracker, seq: u64, dets: Vec<Detection>) -> Vec<(Class, f32)> {
    let f = frame(seq, dets);
    t.step(&f);
    t.labelled(&f)
        .detections
        .iter()
        .map(|d| (d.class, d.score))
        .collect()
}

#[test]
fn noise_on_a_confirmed_human_track_is_labelled_human() {
    let mut t = tracker(TrackerConfig::default());
    walker_seen(&mut t, 6);
    let before = t.emitted()[0].clone();
    assert_eq!(before.class, Class::Human);
    // The person's own cluster called Noise, 0.1 m from the track; a clutter spot 2 m off.
    let out = labels(&mut t, 6, vec![noise(0.1, 4.0), noise(2.0, 4.0)]);
    assert_eq!(out[0].0, Class::Human, "{out:?}");
    assert!(out[0].1 > 0.6, "score = the track's class share: {out:?}");
    assert_eq!(
        out[1],
        (Class::Noise, 0.8),
        "outside birth_distance: as it came"
    );
    // The track was not updated by it: it coasts, and its hits did not grow.
    let after = &t.emitted()[0];
    assert_eq!(after.state, TrackState::Coasting);
    assert_eq!(after.hits, before.hits);
}

#[test]
fn a_track_with_its_own_detection_takes_no_noise() {
    let mut t = tracker(TrackerConfig::default());
    walker_seen(&mut t, 6);
    let out = labels(&mut t, 6, vec![human(0.0, 4.0), noise(0.2, 4.0)]);
    assert_eq!(out, [(Class::Human, 0.9), (Class::Noise, 0.8)]);
}

#[test]
fn tentative_tracks_and_the_switch_off_take_no_noise() {
    // Two frames: the track is still tentative (3 of 5 confirm).
    let mut t = tracker(TrackerConfig::default());
    walker_seen(&mut t, 2);
    assert_eq!(labels(&mut t, 2, vec![noise(0.0, 4.0)])[0].0, Class::Noise);
    let mut t = tracker(TrackerConfig {
        take_noise: false,
        ..Default::default()
    });
    walker_seen(&mut t, 6);
    assert_eq!(labels(&mut t, 6, vec![noise(0.0, 4.0)])[0].0, Class::Noise);
}

#[test]
fn one_noise_detection_goes_to_the_nearer_of_two_tracks_and_each_track_takes_one() {
    let mut t = tracker(TrackerConfig::default());
    for seq in 0..6 {
        t.step(&frame(seq, vec![human(0.0, 4.0), human(1.5, 4.0)]));
    }
    assert_eq!(t.emitted().len(), 2);
    // One Noise detection between them, nearer the second track; two on the first.
    let out = labels(&mut t, 6, vec![noise(1.1, 4.0)]);
    assert_eq!(out[0].0, Class::Human);
    let out = labels(&mut t, 7, vec![noise(0.1, 4.0), noise(-0.1, 4.0)]);
    let humans = out.iter().filter(|(c, _)| *c == Class::Human).count();
    assert_eq!(
        humans, 1,
        "the first track takes one, the second none near it: {out:?}"
    );
}

#[test]
fn noise_does_not_keep_a_lost_track_alive() {
    let mut t = tracker(TrackerConfig {
        max_coast_s: Some(0.5),
        ..Default::default()
    });
    walker_seen(&mut t, 20);
    // The person left; a Noise spot stays where they were. 0.5 s = 10 frames at 20 Hz.
    let mut labelled = 0;
    for seq in 20..40 {
        if labels(&mut t, seq, vec![noise(0.0, 4.0)])[0].0 == Class::Human {
            labelled += 1;
        }
    }
    assert!(t.emitted().is_empty(), "deleted after max_coast_s");
    // Frames 20..=29: the last is the one whose miss reaches 0.5 s and deletes it.
    assert_eq!(labelled, 10, "labelled while the track coasted, not after");
}

#[test]
fn unknown_detections_stay_unknown() {
    let mut t = tracker(TrackerConfig::default());
    walker_seen(&mut t, 6);
    // An Unknown (features outside the training ranges) stays Unknown: that is its warning.
    let out = labels(&mut t, 6, vec![det(0.0, 4.0, 1.0, Class::Unknown, 0.5)]);
    assert_eq!(out[0].0, Class::Unknown);
}

#[test]
fn with_drop_noise_off_a_noise_detection_a_track_took_is_not_taken_twice() {
    let mut t = tracker(TrackerConfig {
        drop_noise: false,
        sigma: 0.3,
        birth_distance: 1.0,
        ..Default::default()
    });
    for seq in 0..6 {
        t.step(&frame(seq, vec![human(0.0, 4.0), human(1.2, 4.0)]));
    }
    assert_eq!(t.emitted().len(), 2);
    // One Noise detection inside both gates: the nearer track pairs with it as a
    // detection; the other (0.65 m away, inside birth_distance) must not take it too.
    let out = labels(&mut t, 6, vec![noise(0.55, 4.0)]);
    assert_eq!(
        out,
        [(Class::Noise, 0.8)],
        "paired as it came, not relabelled"
    );
    assert_eq!(
        t.emitted()
            .iter()
            .filter(|t| t.state == TrackState::Confirmed)
            .count(),
        1
    );
}
