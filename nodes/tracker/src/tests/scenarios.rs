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

/// How the drone-above-walker scene is seen.
#[derive(Clone, Copy)]
struct Sensing {
    /// Share of frames in which the drone is detected (the walker always is).
    drone_pd: f64,
    /// Share of detections given the other class (drone called Human, walker Drone).
    misclass: f64,
}

/// A walker (cluster centre at z ≈ 0.9 m) walking along x at y = 4 with a drone
/// hovering 1.1 m above its centre and following it, position noise 5 cm (10 cm in the
/// walker's z). Same x, y: only height and class tell them apart.
fn drone_above_human(config: TrackerConfig, sensing: Sensing, seed: u64) -> Vec<Vec<Track>> {
    let mut rng = Rng::new(seed);
    let mut frames = Vec::new();
    for i in 0..100 {
        let x = -2.0 + 0.04 * i as f32;
        let mut dets = Vec::new();
        let walker_class = if rng.uniform() < sensing.misclass {
            Class::Drone
        } else {
            Class::Human
        };
        dets.push(det(
            x + rng.gauss(0.05),
            4.0 + rng.gauss(0.05),
            0.9 + rng.gauss(0.1),
            walker_class,
            0.85,
        ));
        let seen = rng.uniform() < sensing.drone_pd;
        let class = if rng.uniform() < sensing.misclass {
            Class::Human
        } else {
            Class::Drone
        };
        let (dx, dy, dz) = (rng.gauss(0.05), rng.gauss(0.05), rng.gauss(0.05));
        if seen {
            dets.push(det(x + dx, 4.0 + dy, 2.0 + dz, class, 0.8));
        }
        frames.push(dets);
    }
    let mut t = tracker(config);
    run(&mut t, frames)
}

/// No merge: no track ever takes a detection of the other level (its smoothed z would
/// jump by 0.3 · 1.1 m), and from frame 10 on both levels have a confirmed track, of
/// the right class, in at least 90 % of the frames.
fn two_separate_tracks(out: &[Vec<Track>]) -> Result<(), String> {
    let mut last_z = std::collections::HashMap::new();
    for (i, f) in out.iter().enumerate() {
        for t in f {
            if let Some(z) = last_z.insert(t.id, t.position[2])
                && (t.position[2] - z).abs() > 0.25
            {
                return Err(format!(
                    "frame {i}: track {} jumped from z {z} to {}",
                    t.id, t.position[2]
                ));
            }
        }
    }
    let level = |f: &[Track], low: bool, class: Class| {
        f.iter()
            .any(|t| (t.position[2] < 1.45) == low && t.class == class)
    };
    let walker = out[10..]
        .iter()
        .filter(|f| level(f, true, Class::Human))
        .count();
    let drone = out[10..]
        .iter()
        .filter(|f| level(f, false, Class::Drone))
        .count();
    if walker < 81 || drone < 81 {
        return Err(format!(
            "frames 10..100 with a walker track: {walker}, with a drone track: {drone}"
        ));
    }
    Ok(())
}

#[test]
fn a_drone_directly_above_a_human_stays_a_separate_track() {
    let d = TrackerConfig::default();
    let clean = Sensing {
        drone_pd: 0.9,
        misclass: 0.0,
    };
    let noisy = Sensing {
        drone_pd: 0.9,
        misclass: 0.05,
    };
    let variants = [
        ("defaults (max_dz and class_gate)", d.clone(), noisy),
        (
            "max_dz only",
            TrackerConfig {
                class_gate: false,
                ..d.clone()
            },
            noisy,
        ),
        // The class alone separates them only as long as the classifier is right.
        (
            "class_gate only",
            TrackerConfig {
                max_dz: None,
                ..d.clone()
            },
            clean,
        ),
        (
            "cv3d only",
            TrackerConfig {
                model: Model::Cv3d,
                max_dz: None,
                class_gate: false,
                ..d.clone()
            },
            noisy,
        ),
    ];
    for (what, config, sensing) in variants {
        for seed in 1..=5 {
            let out = drone_above_human(config.clone(), sensing, seed);
            if let Err(e) = two_separate_tracks(&out) {
                panic!("{what}, seed {seed}: {e}");
            }
        }
    }
    // The control: cv2d with neither gate cannot tell them apart in x-y.
    let blind = TrackerConfig {
        max_dz: None,
        class_gate: false,
        ..d
    };
    for seed in 1..=5 {
        assert!(
            two_separate_tracks(&drone_above_human(blind.clone(), clean, seed)).is_err(),
            "seed {seed}"
        );
    }
}

#[test]
fn a_drone_arriving_above_a_confirmed_walker_gets_its_own_track() {
    let mut frames: Vec<Vec<Detection>> = (0..10)
        .map(|_| vec![det(0.0, 4.0, 0.9, Class::Human, 0.9)])
        .collect();
    frames.extend((0..5).map(|_| {
        vec![
            det(0.0, 4.0, 0.9, Class::Human, 0.9),
            det(0.0, 4.0, 2.0, Class::Drone, 0.9),
        ]
    }));
    let mut t = tracker(TrackerConfig::default());
    let out = run(&mut t, frames);
    let last = out.last().unwrap();
    assert_eq!(ids(last), [1, 2]);
    assert_eq!((last[0].class, last[1].class), (Class::Human, Class::Drone));
    assert!((last[1].position[2] - 2.0).abs() < 0.2 && (last[0].position[2] - 0.9).abs() < 0.05);
}

#[test]
fn tracks_report_position_velocity_and_std() {
    let mut t = tracker(TrackerConfig {
        emit: Emit::All,
        ..Default::default()
    });
    let out = run(
        &mut t,
        (0..60)
            .map(|i| vec![det(-1.0 + 0.05 * i as f32, 4.0, 1.2, Class::Human, 0.9)])
            .collect(),
    );
    let tr = &out[59][0];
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
    let mut t = tracker(TrackerConfig {
        model: Model::Cv3d,
        ..Default::default()
    });
    let out = run(
        &mut t,
        (0..60)
            .map(|i| vec![det(0.0, 4.0, 0.5 + 0.02 * i as f32, Class::Drone, 0.9)])
            .collect(),
    );
    let tr = &out[59][0];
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

/// A real radar's person: the body and an arm as two clusters, sometimes three pieces,
/// jittering by ±0.15 m; the person stands still (MARS subjects barely move).
fn split_person(i: u64, rng: &mut Rng) -> Vec<Detection> {
    let j = |rng: &mut Rng| (rng.uniform() as f32 - 0.5) * 0.3;
    let mut dets = vec![
        human(0.2 + j(rng), 2.0 + j(rng)),
        human(0.5 + j(rng), 1.9 + j(rng)),
    ];
    if i.is_multiple_of(7) {
        dets.push(human(0.0 + j(rng), 2.1 + j(rng)));
    }
    dets
}

/// graphs/indoor-real.yaml's tracker: a real radar's cluster centres jump by tens of cm.
fn real_radar() -> TrackerConfig {
    TrackerConfig {
        q: 3.0,
        sigma: 0.25,
        birth_distance: 0.8,
        merge_speed: 1.0,
        ..TrackerConfig::default()
    }
}

#[test]
fn a_person_split_into_pieces_keeps_one_track() {
    let mut rng = Rng::new(5);
    let frames: Vec<Vec<Detection>> = (0..200).map(|i| split_person(i, &mut rng)).collect();
    let out = run(&mut tracker(real_radar()), frames);
    let all_ids: std::collections::BTreeSet<u32> = out.iter().flatten().map(|t| t.id).collect();
    let single = out[20..].iter().filter(|f| f.len() == 1).count();
    assert!(
        single >= 175,
        "one track in {single} of 180 frames; ids {all_ids:?}"
    );
    let last: Vec<u32> = ids(&out[199]);
    assert_eq!(last.len(), 1, "{:?}", out[199]);
    // Without merging, the pieces keep two tracks alive.
    let mut rng = Rng::new(5);
    let frames: Vec<Vec<Detection>> = (0..200).map(|i| split_person(i, &mut rng)).collect();
    let apart = run(
        &mut tracker(TrackerConfig {
            merge_distance: 0.0,
            ..real_radar()
        }),
        frames,
    );
    assert!(
        apart[20..].iter().filter(|f| f.len() == 1).count() < single,
        "merging must be what helps"
    );
}

#[test]
fn a_person_standing_still_with_dropouts_keeps_its_id() {
    // Standing at (1, 3) with ±5 cm jitter; every 10th frame empty, once 4 empty frames
    // in a row (max_misses is 5).
    let mut rng = Rng::new(9);
    let frames: Vec<Vec<Detection>> = (0..300)
        .map(|i| {
            let gap = i % 10 == 9 || (152..156).contains(&i);
            let j = |rng: &mut Rng| (rng.uniform() as f32 - 0.5) * 0.1;
            if gap {
                vec![]
            } else {
                vec![human(1.0 + j(&mut rng), 3.0 + j(&mut rng))]
            }
        })
        .collect();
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

#[test]
fn a_person_lost_for_longer_than_max_misses_gets_its_id_back() {
    let recover = TrackerConfig {
        recover_time: 2.0,
        recover_distance: 1.0,
        ..TrackerConfig::default()
    };
    // 20 empty frames = 1 s at 20 Hz, four times max_misses; back 0.4 m away.
    let frames = lost_and_back([1.0, 3.0], 20, [1.3, 3.25]);
    let out = run(&mut tracker(recover.clone()), frames.clone());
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
        &mut tracker(recover.clone()),
        lost_and_back([1.0, 3.0], 20, [2.5, 3.0]),
    );
    assert_eq!(distinct_ids(&out), [1, 2], "1.5 m away");
    let out = run(
        &mut tracker(recover.clone()),
        lost_and_back([1.0, 3.0], 50, [1.1, 3.0]),
    );
    assert_eq!(distinct_ids(&out), [1, 2], "2.5 s later");
    let mut frames = lost_and_back([1.0, 3.0], 20, [1.1, 3.0]);
    for f in frames[40..].iter_mut() {
        f[0] = det(1.1, 3.0, 1.0, Class::Drone, 0.9);
    }
    let out = run(&mut tracker(recover), frames);
    assert_eq!(
        distinct_ids(&out),
        [1, 2],
        "a confident drone where a confident human was lost"
    );
}

#[test]
fn a_lost_id_goes_back_once_and_to_the_nearest_new_track() {
    let recover = TrackerConfig {
        recover_time: 2.0,
        recover_distance: 1.0,
        ..TrackerConfig::default()
    };
    // One person lost; two new tracks come up at 0.6 m and 0.3 m from where it was.
    let mut frames: Vec<Vec<Detection>> = vec![vec![human(1.0, 3.0)]; 20];
    frames.extend(vec![vec![]; 20]);
    frames.extend(vec![vec![human(1.6, 3.0), human(0.7, 3.0)]; 20]);
    let out = run(&mut tracker(recover), frames);
    let last = out.last().unwrap();
    assert_eq!(last.len(), 2);
    assert_eq!(nearest(last, [0.7, 3.0]).id, 1, "{last:?}");
    assert_ne!(nearest(last, [1.6, 3.0]).id, 1);
}
