//! A drone directly above a walker, and one arriving above a confirmed walker: two
//! separate tracks of the right classes.

use super::*;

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
