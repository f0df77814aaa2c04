//! Tracker scenarios on synthetic frames: gaps, stamps, false bursts, the reported state,
//! the q trade-off and the radial offset; harder scenes in the submodules.

mod crossing;
mod drone_above;
mod real_radar;

use super::*;
use crate::config::{Association, Emit, Model};
use runtime_sdk::schemas::TrackState;

fn nearest(tracks: &[Track], p: [f32; 2]) -> &Track {
    let d = |t: &Track| (t.position[0] - p[0]).powi(2) + (t.position[1] - p[1]).powi(2);
    tracks
        .iter()
        .min_by(|a, b| d(a).total_cmp(&d(b)))
        .expect("a track")
}

#[test]
fn empty_frames_give_empty_tracks_and_a_track_survives_a_gap() {
    let mut t = tracker(TrackerConfig::default());
    let out = run(&mut t, vec![vec![]; 10]);
    assert!(out.iter().all(|f| f.is_empty()));
    let tracks = t.frame(&Detections::default());
    assert!(tracks.tracks.is_empty() && tracks.header == Header::default());

    // A confirmed walker, then 4 empty frames (< max_misses), then seen again.
    let mut frames: Vec<Vec<Detection>> = (0..10)
        .map(|i| vec![human(-1.0 + 0.05 * i as f32, 4.0)])
        .collect();
    frames.extend(vec![vec![]; 4]);
    frames.extend((14..20).map(|i| vec![human(-1.0 + 0.05 * i as f32, 4.0)]));
    let mut t = tracker(TrackerConfig::default());
    let out = run(&mut t, frames);
    assert!(
        out[10..14]
            .iter()
            .all(|f| f.len() == 1 && f[0].state == TrackState::Coasting)
    );
    assert!(
        out[14..]
            .iter()
            .all(|f| ids(f) == [1] && f[0].state == TrackState::Confirmed)
    );
    // It kept moving while coasting: predicted, not frozen.
    assert!(
        (out[13][0].position[0] - (-1.0 + 0.05 * 13.0)).abs() < 0.1,
        "{:?}",
        out[13][0].position
    );
}

#[test]
fn dt_comes_from_stamps_with_config_dt_as_fallback() {
    let walk = |i: u64| vec![human(-1.0 + 0.05 * i as f32, 4.0)];
    // Converge on 1 m/s, then one empty frame whose stamp is `stamp`.
    let coast = |stamp: u64| {
        let mut t = tracker(TrackerConfig::default());
        for i in 0..40 {
            t.step(&frame(i, walk(i)));
        }
        let x39 = t.live_tracks()[0].position[0];
        let mut empty = frame(40, vec![]);
        empty.header.stamp_ns = stamp;
        t.step(&empty)[0].position[0] - x39
    };
    let last = 1_000_000_000 + 39 * DT_NS;
    let moved = coast(last + 200_000_000);
    assert!((moved - 0.2).abs() < 0.02, "200 ms at ~1 m/s: {moved}");
    for stamp in [0, last, last - 1] {
        let moved = coast(stamp);
        assert!(
            (moved - 0.05).abs() < 0.01,
            "stamp {stamp}: config.dt: {moved}"
        );
    }
}

#[test]
fn a_burst_of_false_detections_confirms_nothing() {
    let mut rng = Rng::new(11);
    let classes = [Class::Human, Class::Drone, Class::Unknown];
    let mut frames = Vec::new();
    for i in 0..40 {
        let mut dets = vec![human(-1.0 + 0.04 * i as f32, 4.0)];
        if i == 20 || i == 21 {
            for k in 0..30 {
                let (x, y, z) = (
                    rng.range(-3.0, 3.0),
                    rng.range(0.0, 7.5),
                    rng.range(0.0, 3.0),
                );
                dets.push(det(x, y, z, classes[k % 3], rng.range(0.3, 1.0)));
            }
        }
        frames.push(dets);
    }
    let mut t = tracker(TrackerConfig::default());
    let mut live = Vec::new();
    for (i, dets) in frames.into_iter().enumerate() {
        let out = t.step(&frame(i as u64, dets));
        if i >= 2 {
            assert_eq!(ids(&out), [1], "frame {i}");
        }
        live.push(t.live_tracks().len());
    }
    assert!(
        live[21] > 10,
        "the burst did start tentative tracks: {}",
        live[21]
    );
    assert!(
        live[27..].iter().all(|&n| n == 1),
        "and they died: {live:?}"
    );
}

#[test]
fn tracks_report_position_velocity_and_std() {
    // 60 frames of one detection, `at(frame index)`: the track of the last frame.
    let last_track = |config: TrackerConfig, at: fn(f32) -> Detection| {
        let frames = (0..60).map(|i| vec![at(i as f32)]).collect();
        run(&mut tracker(config), frames).pop().unwrap().remove(0)
    };
    let tr = last_track(
        TrackerConfig {
            emit: Emit::All,
            ..Default::default()
        },
        |i| det(-1.0 + 0.05 * i, 4.0, 1.2, Class::Human, 0.9),
    );
    assert!((tr.position[0] - 1.95).abs() < 0.02, "{tr:?}");
    assert!(
        (tr.velocity[0] - 1.0).abs() < 0.1 && tr.velocity[1].abs() < 0.05 && tr.velocity[2] == 0.0,
        "{tr:?}"
    );
    assert!((tr.position[2] - 1.2).abs() < 1e-4);
    assert!(
        tr.position_std[0] > 0.0 && tr.position_std[0] < 0.1,
        "{tr:?}"
    );
    // z std of the smoothing: 0.1·√(0.3/1.7).
    assert!((tr.position_std[2] - 0.1 * (0.3f32 / 1.7).sqrt()).abs() < 1e-6);
    assert_eq!((tr.age, tr.hits, tr.class), (59, 60, Class::Human));
    // cv3d estimates vz.
    let tr = last_track(
        TrackerConfig {
            model: Model::Cv3d,
            ..Default::default()
        },
        |i| det(0.0, 4.0, 0.5 + 0.02 * i, Class::Drone, 0.9),
    );
    assert!(
        (tr.velocity[2] - 0.4).abs() < 0.05 && (tr.position[2] - 1.68).abs() < 0.02,
        "{tr:?}"
    );
}

/// radar-sim's walkers go back and forth and turn around instantly: at 6 km/h that is a
/// 3.3 m/s change of velocity within one frame. Ids used over 20 s (7 turnarounds).
fn turnaround_ids(q: f64) -> usize {
    let mut rng = Rng::new(3);
    let mut t = tracker(TrackerConfig {
        q,
        ..Default::default()
    });
    let mut ids = std::collections::BTreeSet::new();
    for i in 0..400 {
        let s = (1.67 * 0.05 * i as f32).rem_euclid(8.8);
        let x = -2.2 + if s <= 4.4 { s } else { 8.8 - s };
        ids.extend(
            t.step(&frame(
                i,
                vec![human(x + rng.gauss(0.1), 4.0 + rng.gauss(0.1))],
            ))
            .iter()
            .map(|t| t.id),
        );
    }
    ids.len()
}

/// The documented trade-off of `q` (README, "Tuning q").
#[test]
fn a_small_q_loses_sharp_turns_a_large_q_follows_them() {
    assert!(
        turnaround_ids(0.01) >= 7,
        "the default loses the track at (nearly) every turnaround"
    );
    assert_eq!(turnaround_ids(3.0), 1);
}

#[test]
fn radial_offset_moves_detections_away_from_the_sensor_by_class() {
    let mut config = TrackerConfig {
        confirm_hits: 1,
        confirm_window: 1,
        ..TrackerConfig::default()
    };
    config.radial_offset.human = 0.1;
    let mut t = tracker(config);
    // A walker at (1.8, 2.4) — 3 m away — and a drone at (0, 2): only the walker moves, by
    // 0.1 m along the ray: (1.8, 2.4) + 0.1 · (0.6, 0.8).
    let out = t.step(&frame(
        0,
        vec![human(1.8, 2.4), det(0.0, 2.0, 2.0, Class::Drone, 0.9)],
    ));
    let walker = out.iter().find(|tr| tr.class == Class::Human).unwrap();
    assert!(
        (walker.position[0] - 1.86).abs() < 1e-5 && (walker.position[1] - 2.48).abs() < 1e-5,
        "{:?}",
        walker.position
    );
    let drone = out.iter().find(|tr| tr.class == Class::Drone).unwrap();
    assert_eq!(&drone.position[..2], &[0.0, 2.0]);
    let bad: Result<TrackerConfig, _> = serde_json::from_str(r#"{"radial_offset": {"human": 5}}"#);
    assert!(
        bad.unwrap()
            .check()
            .unwrap_err()
            .to_string()
            .contains("config.radial_offset.human")
    );
    assert!(
        serde_json::from_str::<TrackerConfig>(r#"{"radial_offset": {"humans": 0.1}}"#).is_err()
    );
}
