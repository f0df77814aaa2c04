use super::*;
use crate::config::Emit;
use runtime_sdk::schemas::TrackState::{self, Coasting, Confirmed, Tentative};

fn all() -> TrackerConfig {
    TrackerConfig {
        emit: Emit::All,
        ..Default::default()
    }
}

/// `pattern`: per frame, whether the object at (0, 4) is detected.
fn states(config: TrackerConfig, pattern: &[bool]) -> Vec<Option<TrackState>> {
    let mut t = tracker(config);
    let frames = pattern
        .iter()
        .map(|&hit| if hit { vec![human(0.0, 4.0)] } else { vec![] })
        .collect();
    run(&mut t, frames)
        .iter()
        .map(|f| f.first().map(|t| t.state))
        .collect()
}

#[test]
fn tentative_is_confirmed_after_m_hits_in_n_frames() {
    // 3 of 5: hits in frames 0, 1, 3 → confirmed in frame 3.
    let s = states(all(), &[true, true, false, true]);
    assert_eq!(
        s,
        [
            Some(Tentative),
            Some(Tentative),
            Some(Tentative),
            Some(Confirmed)
        ]
    );
    // Consecutive hits: confirmed on the third.
    let s = states(all(), &[true, true, true]);
    assert_eq!(s[2], Some(Confirmed));
    // 2 of 2 and 1 of 1.
    assert_eq!(
        states(
            TrackerConfig {
                confirm_hits: 2,
                confirm_window: 2,
                ..all()
            },
            &[true, true]
        )[1],
        Some(Confirmed)
    );
    assert_eq!(
        states(
            TrackerConfig {
                confirm_hits: 1,
                confirm_window: 1,
                ..all()
            },
            &[true]
        )[0],
        Some(Confirmed)
    );
}

#[test]
fn tentative_dies_once_m_of_n_is_out_of_reach() {
    // Born at frame 0; with one hit it needs 2 of the 4 frames left: after misses in
    // frames 1, 2 it still can (frames 3, 4); the miss in frame 3 ends it.
    let s = states(all(), &[true, false, false, false]);
    assert_eq!(s, [Some(Tentative), Some(Tentative), Some(Tentative), None]);
    // 2 hits then 2 misses: 2 + 1 frame left ≥ 3, alive; a third miss: 2 + 0 < 3, dead.
    let s = states(all(), &[true, true, false, false, false]);
    assert_eq!(
        s,
        [
            Some(Tentative),
            Some(Tentative),
            Some(Tentative),
            Some(Tentative),
            None
        ]
    );
    // 2 of 2: dead on its first miss.
    let s = states(
        TrackerConfig {
            confirm_hits: 2,
            confirm_window: 2,
            ..all()
        },
        &[true, false],
    );
    assert_eq!(s, [Some(Tentative), None]);
}

#[test]
fn confirmed_coasts_on_a_miss_and_is_deleted_after_k_misses() {
    let mut pattern = vec![true; 4];
    pattern.extend([false; 5]);
    let s = states(all(), &pattern);
    assert_eq!(
        &s[..4],
        [
            Some(Tentative),
            Some(Tentative),
            Some(Confirmed),
            Some(Confirmed)
        ]
    );
    assert_eq!(&s[4..8], [Some(Coasting); 4], "misses 1–4 of K = 5");
    assert_eq!(s[8], None, "the 5th consecutive miss deletes it");
    // A hit while coasting confirms it again and resets the count.
    let mut pattern = vec![true; 3];
    pattern.extend([false, false, false, false, true, false, false, false, false]);
    let s = states(all(), &pattern);
    assert_eq!(s[7], Some(Confirmed));
    assert_eq!(s[11], Some(Coasting));
    // max_misses 1: gone on the first miss.
    assert_eq!(
        states(
            TrackerConfig {
                max_misses: 1,
                ..all()
            },
            &[true, true, true, false]
        )[3],
        None
    );
}

/// Frames of one object at (0, 4), `period_ns` apart: hits in the first 3, then misses.
/// Returns how many misses the confirmed track was emitted through.
fn misses_survived(config: TrackerConfig, period_ns: u64) -> usize {
    misses_survived_after(config, period_ns, 3)
}

/// As `misses_survived`, with hits in the first `hits` frames.
fn misses_survived_after(config: TrackerConfig, period_ns: u64, hits: u64) -> usize {
    let mut t = tracker(config);
    let mut emitted_misses = 0;
    for seq in 0..(hits + 40) {
        let detections = if seq < hits {
            vec![human(0.0, 4.0)]
        } else {
            vec![]
        };
        let header = runtime_sdk::schemas::Header {
            seq,
            stamp_ns: 1_000_000_000 + seq * period_ns,
            frame_id: "radar".into(),
        };
        let out = t.step(&Detections { header, detections });
        if seq >= hits && !out.is_empty() {
            emitted_misses += 1;
        }
    }
    emitted_misses
}

#[test]
fn max_coast_s_deletes_after_a_time_whatever_the_frame_rate() {
    let coast = TrackerConfig {
        max_coast_s: Some(0.5),
        max_misses: 2,
        ..all()
    };
    // 0.5 s is 10 frames at 20 fps and 5 at 10 fps: deleted at that miss, emitted before;
    // max_misses (2) no longer decides.
    assert_eq!(misses_survived(coast.clone(), 50_000_000), 9);
    assert_eq!(misses_survived(coast.clone(), 100_000_000), 4);
    // Without stamps dt (0.05 s) is the frame interval.
    assert_eq!(misses_survived(coast, 0), 9);
    // Unset: max_misses counts frames at any rate.
    assert_eq!(misses_survived(all(), 100_000_000), 4);
    assert_eq!(misses_survived(all(), 50_000_000), 4);
}

#[test]
fn coast_ratio_lets_a_briefly_seen_track_coast_only_as_long_as_it_was_seen() {
    let c = TrackerConfig {
        coast_ratio: Some(1.0),
        max_coast_s: Some(0.5),
        ..all()
    };
    // 20 fps (the first frame's dt is `dt`, 0.05 s): 3 hits are 0.15 s of evidence, so
    // the track is deleted at its 3rd miss (0.15 s without a detection).
    assert_eq!(misses_survived_after(c.clone(), 50_000_000, 3), 2);
    // 6 hits: 0.3 s, deleted at the 6th miss.
    assert_eq!(misses_survived_after(c.clone(), 50_000_000, 6), 5);
    // 20 hits (1 s) would allow 1 s; max_coast_s still caps it at 0.5 s (10 frames).
    assert_eq!(misses_survived_after(c.clone(), 50_000_000, 20), 9);
    // Ratio 2: twice as long as seen.
    let twice = TrackerConfig {
        coast_ratio: Some(2.0),
        ..c.clone()
    };
    assert_eq!(misses_survived_after(twice, 50_000_000, 3), 5);
    // In seconds, not frames: at 10 fps 3 hits are 0.05 + 0.2 s (deleted at the 3rd miss,
    // 0.3 s); the 0.5 s cap is 5 frames.
    assert_eq!(misses_survived_after(c.clone(), 100_000_000, 3), 2);
    assert_eq!(misses_survived_after(c, 100_000_000, 20), 4);
    // With max_misses instead of max_coast_s, the smaller limit wins too.
    let frames = TrackerConfig {
        coast_ratio: Some(1.0),
        max_misses: 2,
        ..all()
    };
    assert_eq!(misses_survived_after(frames, 50_000_000, 20), 1);
}

#[test]
fn emit_confirmed_hides_tentative_but_keeps_coasting() {
    let mut t = tracker(TrackerConfig::default());
    let out = run(&mut t, vec![vec![human(0.0, 4.0)]; 3]);
    assert!(out[0].is_empty() && out[1].is_empty());
    assert_eq!(out[2][0].state, Confirmed);
    assert_eq!(t.live_tracks().len(), 1);
    let out = t.step(&frame(3, vec![]));
    assert_eq!(out[0].state, Coasting);
}

#[test]
fn age_and_hits_count_frames() {
    let s = {
        let mut t = tracker(all());
        run(
            &mut t,
            vec![
                vec![human(0.0, 4.0)],
                vec![human(0.0, 4.0)],
                vec![],
                vec![human(0.0, 4.0)],
            ],
        )
    };
    let last = &s[3][0];
    assert_eq!((last.age, last.hits), (3, 3));
    assert_eq!((s[0][0].age, s[0][0].hits), (0, 1));
}

#[test]
fn a_track_leaving_the_area_is_deleted_before_k_misses() {
    // Walking +x at 1 m/s from x = 1.5: it crosses xmax = 3 after 1.5 s (frame 30); the
    // detections beyond are dropped, the track coasts out and is deleted as soon as its
    // prediction is outside, long before 5 misses.
    let walk = |config: TrackerConfig| {
        let mut t = tracker(config);
        let frames = (0..40).map(|i| vec![human(1.5 + 0.05 * i as f32, 4.0)]);
        let out = run(&mut t, frames.collect());
        (t, out)
    };
    let (t, out) = walk(TrackerConfig::default());
    assert_eq!(ids(&out[29]), [1]);
    let last_seen = out.iter().rposition(|f| !f.is_empty()).unwrap();
    assert!(
        (30..=32).contains(&last_seen),
        "deleted right after leaving: last output in frame {last_seen}"
    );
    assert!(out[last_seen + 1..].iter().all(|f| f.is_empty()));
    assert!(t.live_tracks().is_empty());
    // The area is configurable: with xmax = 10 the track is still there (coasting).
    let (_, out) = walk(TrackerConfig {
        area: [-3.0, 10.0, 0.0, 7.5],
        ..Default::default()
    });
    assert_eq!(ids(&out[39]), [1]);
    assert_eq!(out[39][0].state, Confirmed);
}

#[test]
fn ids_start_at_1_and_are_never_reused() {
    // Recovery off: a track deleted and one born in the same place are two objects.
    let mut t = tracker(TrackerConfig {
        recover_time: 0.0,
        ..all()
    });
    let mut frames = vec![vec![human(0.0, 4.0)]; 3];
    frames.extend(vec![vec![]; 5]); // deleted
    frames.extend(vec![vec![human(0.0, 4.0)]; 3]); // same place, new object
    let out = run(&mut t, frames.clone());
    assert_eq!(ids(&out[0]), [1]);
    assert!(out[7].is_empty());
    assert_eq!(ids(&out[10]), [2]);
    assert_eq!(t.next_id(), 3);
    // With recovery (the default), the tentative track has a fresh id until it is
    // confirmed where the lost one was, then takes the lost id; fresh ids still count up.
    let mut t = tracker(all());
    let out = run(&mut t, frames);
    assert_eq!((ids(&out[8]), ids(&out[10])), (vec![2], vec![1]));
    assert_eq!(t.next_id(), 3);
}
