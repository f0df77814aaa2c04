//! The sensor pose (`radar.pitch_deg`) and domain randomisation (`randomize:`).

use super::{frame_hash, sim};
use crate::body::Scatterer;
use crate::randomize::{Randomization, RandomizeConfig, sampled};
use crate::sensor::{Labelled, Radar, RadarConfig};
use crate::sim::{SimConfig, Simulator};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use runtime_sdk::schemas::Point;

/// The ranges of the issue (and of graphs/dataset-features-randomized.yaml).
fn ranges() -> RandomizeConfig {
    RandomizeConfig {
        height: Some([0.5, 2.5]),
        pitch_deg: Some([-15.0, 15.0]),
        power_scale: Some([0.7, 1.3]),
        power_offset: Some([-8.0, 8.0]),
        density: Some([0.3, 3.0]),
        angle_noise: Some([0.5, 3.0]),
        clutter: Some([0.2, 4.0]),
        multipath: Some([0.2, 4.0]),
        height_error: Some([-0.3, 0.3]),
    }
}

fn fixed(v: f32) -> Option<[f32; 2]> {
    Some([v, v])
}

fn config(scenario: &str, seed: u64, randomize: Option<RandomizeConfig>) -> SimConfig {
    SimConfig {
        scenario: scenario.into(),
        seed,
        randomize,
        ..SimConfig::default()
    }
}

fn simulate(scenario: &str, seed: u64, randomize: RandomizeConfig) -> Simulator {
    Simulator::new(config(scenario, seed, Some(randomize))).unwrap()
}

/// Per-scenario sums over all frames.
#[derive(Debug, Default)]
struct Counts {
    frames: usize,
    points: usize,
    object: usize,
    noise: usize,
    /// −1 points below the floor or beyond a side wall: multipath ghosts.
    ghosts: usize,
}

impl Counts {
    fn of(s: &Simulator) -> Counts {
        let mut c = Counts::default();
        let wall = s.config().radar.wall_x;
        for seq in 0..s.total_frames() {
            let f = s.frame(seq).unwrap();
            c.frames += 1;
            c.points += f.cloud.points.len();
            for (p, &l) in f.cloud.points.iter().zip(&f.truth.point_labels) {
                if l >= 0 {
                    c.object += 1;
                } else {
                    c.noise += 1;
                    c.ghosts += (p.z < 0.0 || p.x.abs() > wall) as usize;
                }
            }
        }
        c
    }
    fn per_frame(&self, n: usize) -> f64 {
        n as f64 / self.frames.max(1) as f64
    }
}

#[test]
fn randomize_off_null_empty_or_neutral_gives_todays_frames() {
    let neutral = RandomizeConfig {
        height: fixed(1.2),
        pitch_deg: fixed(0.0),
        power_scale: fixed(1.0),
        power_offset: fixed(0.0),
        density: fixed(1.0),
        angle_noise: fixed(1.0),
        clutter: fixed(1.0),
        multipath: fixed(1.0),
        height_error: fixed(0.0),
    };
    // `randomize: null` in a graph is `None`, the same as leaving the key out.
    let parsed: SimConfig = runtime_sdk::export::parse_config(
        r#"{"scenario": "multi-05", "seed": 2, "randomize": null}"#,
    )
    .unwrap();
    assert_eq!(parsed, config("multi-05", 2, None));
    let today = sim("multi-05", 2);
    for other in [
        Simulator::new(parsed).unwrap(),
        simulate("multi-05", 2, RandomizeConfig::default()),
        simulate("multi-05", 2, neutral),
    ] {
        for seq in [0, 11, 180, 359] {
            assert_eq!(
                frame_hash(&other.frame(seq).unwrap()),
                frame_hash(&today.frame(seq).unwrap()),
                "frame {seq}"
            );
        }
    }
    assert_eq!(
        today.randomization(0),
        Some(&Randomization::neutral(&RadarConfig::default()))
    );
}

#[test]
fn sampled_values_lie_in_their_ranges_differ_between_scenarios_and_repeat_for_the_same_seed() {
    let c = config("all", 3, Some(ranges()));
    let bounds = ranges();
    let bounds = [
        bounds.height,
        bounds.pitch_deg,
        bounds.power_scale,
        bounds.power_offset,
        bounds.density,
        bounds.angle_noise,
        bounds.clutter,
        bounds.multipath,
        bounds.height_error,
    ]
    .map(Option::unwrap);
    let all: Vec<Randomization> = (0..220).map(|i| sampled(&c, i)).collect();
    for r in &all {
        for ((key, v), [lo, hi]) in r.by_key().into_iter().zip(bounds) {
            assert!((lo..=hi).contains(&v), "{key} = {v} outside [{lo}, {hi}]");
        }
    }
    for (k, (key, _)) in all[0].by_key().into_iter().enumerate() {
        let mut values: Vec<u32> = all.iter().map(|r| r.by_key()[k].1.to_bits()).collect();
        values.sort();
        values.dedup();
        assert!(
            values.len() > 210,
            "{key}: only {} distinct values over 220 scenarios",
            values.len()
        );
    }
    // Uniform ones centre on the middle of the range, log-uniform ones on the geometric mean.
    let median = |k: usize| {
        let mut v: Vec<f32> = all.iter().map(|r| r.by_key()[k].1).collect();
        v.sort_by(f32::total_cmp);
        v[v.len() / 2]
    };
    assert!(median(1).abs() < 3.0, "pitch median {}", median(1));
    assert!(
        (0.7..1.3).contains(&median(4)),
        "density median {} (log-uniform on [0.3, 3]: 0.95)",
        median(4)
    );
    // The same seed, the same values; the simulator renders with exactly these.
    let again = config("all", 3, Some(ranges()));
    let s = Simulator::new(again.clone()).unwrap();
    for (i, r) in all.iter().enumerate() {
        assert_eq!(&sampled(&again, i), r);
        assert_eq!(s.randomization(i), Some(r));
    }
    let other = config("all", 4, Some(ranges()));
    assert!(
        (0..220).all(|i| sampled(&other, i) != all[i]),
        "another seed, another radar"
    );
    // Every key has its own stream: dropping `height` leaves the pitch as it was.
    let without_height = config(
        "all",
        3,
        Some(RandomizeConfig {
            height: None,
            ..ranges()
        }),
    );
    for (i, r) in all.iter().enumerate().step_by(17) {
        let w = sampled(&without_height, i);
        assert_eq!(
            (w.height, w.pitch_deg, w.density),
            (1.2, r.pitch_deg, r.density)
        );
    }
}

#[test]
fn a_randomized_frame_depends_on_the_scenario_not_on_its_place_in_the_run() {
    // Scenario 47 alone and as the 48th scenario of `paper`: same radar, same points.
    let alone = simulate("47", 5, ranges());
    let paper = simulate("paper", 5, ranges());
    assert_eq!(alone.randomization(0), paper.randomization(47));
    for k in [0u64, 200, 359] {
        let (a, b) = (alone.frame(k).unwrap(), paper.frame(47 * 360 + k).unwrap());
        assert_eq!(a.cloud.points, b.cloud.points);
        assert_eq!(a.truth.point_labels, b.truth.point_labels);
        assert_eq!(a.truth.scenario, b.truth.scenario);
    }
    // And it is not the default radar's frame.
    assert_ne!(
        alone.frame(0).unwrap().cloud.points,
        sim("47", 5).frame(0).unwrap().cloud.points
    );
}

#[test]
fn randomized_frames_stay_well_formed_and_truth_is_untouched() {
    let s = simulate("all", 3, ranges());
    let plain = sim("all", 3);
    let mut object = 0;
    for position in (0..220).step_by(3) {
        for k in [5u64, 190] {
            let seq = position as u64 * 360 + k;
            let f = s.frame(seq).unwrap();
            assert_eq!(f.truth.point_labels.len(), f.cloud.points.len());
            for p in &f.cloud.points {
                assert!(
                    [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite()),
                    "{}: {p:?}",
                    f.truth.scenario
                );
            }
            object += f.truth.point_labels.iter().filter(|&&l| l >= 0).count();
            // The radar changes, the world does not: truth objects are those of the default run.
            assert_eq!(f.truth.objects, plain.frame(seq).unwrap().truth.objects);
        }
    }
    assert!(object > 500, "objects are still seen: {object} points");
}

/// A radar that sees only the scatterers it is given (no clutter, ghosts, dropped frames).
fn clean(height: f32, pitch_deg: f32) -> Radar {
    Radar::new(RadarConfig {
        height,
        pitch_deg,
        clutter_per_frame: 0.0,
        static_reflectors: 0,
        floor_ghost_probability: 0.0,
        wall_ghost_probability: 0.0,
        empty_frame_probability: 0.0,
        ..RadarConfig::default()
    })
}

/// Mean measured position and doppler of a bright scatterer, and how often it was seen.
fn measure(radar: &Radar, pos: [f32; 3], vel: [f32; 3]) -> (usize, [f32; 4]) {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let (mut n, mut sum) = (0, [0.0f32; 4]);
    for _ in 0..200 {
        let (points, _) = radar.observe(
            &[Labelled {
                s: Scatterer { pos, vel, rcs: 0.5 },
                label: 1,
            }],
            &[],
            &mut rng,
        );
        for p in points {
            n += 1;
            for (s, v) in sum.iter_mut().zip([p.x, p.y, p.z, p.v]) {
                *s += v;
            }
        }
    }
    (n, sum.map(|s| s / n.max(1) as f32))
}

#[test]
fn the_field_of_view_tilts_with_the_sensor_and_points_come_back_in_the_pipeline_frame() {
    // 3 m ahead, 1.8 m below a radar at 2.5 m: 31° below the horizon, just outside the
    // ±30° elevation field of view of a level sensor, well inside it tilted 15° down.
    let low: [f32; 3] = [0.3, 3.0, 0.7];
    let away: [f32; 3] = [0.0, 1.0, -0.6]; // 1.17 m/s, of which radial: v·(p − radar)/|p − radar|
    let d = [low[0], low[1], low[2] - 2.5];
    let radial = (away[0] * d[0] + away[1] * d[1] + away[2] * d[2])
        / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let (seen_level, _) = measure(&clean(2.5, 0.0), low, away);
    let (seen_down, m) = measure(&clean(2.5, -15.0), low, away);
    assert_eq!(seen_level, 0, "outside a level sensor's view");
    assert!(
        seen_down > 190,
        "seen by the tilted sensor: {seen_down}/200"
    );
    // Measured in the tilted frame, reported in the pipeline frame (z above the floor).
    for (i, (got, want)) in m.iter().zip([low[0], low[1], low[2], radial]).enumerate() {
        assert!((got - want).abs() < 0.03, "axis {i}: {got} vs {want}");
    }
    // Tilted up, the same sensor loses a point it sees level: 25° below the horizon.
    let (seen, _) = measure(
        &clean(2.5, 15.0),
        [0.0, 3.0, 2.5 - 3.0 * 25f32.to_radians().tan()],
        away,
    );
    assert_eq!(seen, 0, "40° below a boresight tilted 15° up");
    // The antenna pattern follows the boresight: on a tilted sensor's axis the SNR is highest.
    // 25° up at 4 m, RCS 0.002: SNR 3.9 on the boresight (P_d 0.24), 3.2 at 25° off it (0.19).
    let up = [
        0.0,
        4.0 * 25f32.to_radians().cos(),
        1.2 + 4.0 * 25f32.to_radians().sin(),
    ];
    let detections = |radar: &Radar| {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let l = [Labelled {
            s: Scatterer {
                pos: up,
                vel: [0.0; 3],
                rcs: 0.002,
            },
            label: 1,
        }];
        (0..2000)
            .map(|_| radar.observe(&l, &[], &mut rng).0.len())
            .sum::<usize>()
    };
    let (on_axis, off_axis) = (detections(&clean(1.2, 25.0)), detections(&clean(1.2, 0.0)));
    assert!(
        on_axis as f64 > 1.15 * off_axis as f64,
        "a weak target on the tilted boresight: {on_axis} vs {off_axis} of 2000"
    );
}

/// Object points of a walker: the share within [lo, hi] m above the floor, their mean z,
/// the frames with any, and points per frame.
fn walker_heights(s: &Simulator, lo: f32, hi: f32) -> (f64, f64, usize, f64) {
    let (mut inside, mut n, mut zsum, mut frames) = (0, 0, 0.0, 0);
    for seq in 0..s.total_frames() {
        let f = s.frame(seq).unwrap();
        let z: Vec<f32> = f
            .cloud
            .points
            .iter()
            .zip(&f.truth.point_labels)
            .filter(|(_, l)| **l == 1)
            .map(|(p, _)| p.z)
            .collect();
        frames += !z.is_empty() as usize;
        n += z.len();
        inside += z.iter().filter(|z| (lo..=hi).contains(*z)).count();
        zsum += z.iter().map(|&z| z as f64).sum::<f64>();
    }
    (
        inside as f64 / n.max(1) as f64,
        zsum / n.max(1) as f64,
        frames,
        n as f64 / s.total_frames() as f64,
    )
}

#[test]
fn a_pitched_down_sensor_at_25_m_still_sees_a_walker_at_body_height() {
    for name in [
        "human-w3-straight-x-slow",
        "human-w1-straight-y-slow",
        "human-w2-circle-fast",
    ] {
        let mut c = config(name, 1, None);
        c.radar.height = 2.5;
        c.radar.pitch_deg = -15.0;
        let tilted = Simulator::new(c.clone()).unwrap();
        let (share, mean_z, frames, per_frame) = walker_heights(&tilted, -0.1, 2.0);
        c.radar.pitch_deg = 0.0;
        let (_, _, frames_level, per_frame_level) =
            walker_heights(&Simulator::new(c).unwrap(), -0.1, 2.0);
        eprintln!(
            "{name} from 2.5 m: pitched −15°: {frames}/360 frames, {per_frame:.1} points, {:.1} % within 0–1.9 m (±0.1), mean z {mean_z:.2} m; level: {frames_level}/360 frames, {per_frame_level:.1} points",
            share * 100.0
        );
        assert!(
            frames > 330,
            "{name}: the walker is seen in {frames}/360 frames"
        );
        assert!(
            share > 0.97,
            "{name}: {:.1} % of the walker's points at body height",
            share * 100.0
        );
        assert!((0.5..1.3).contains(&mean_z), "{name}: mean z {mean_z}");
        assert!(
            per_frame > per_frame_level,
            "{name}: tilting down towards the walker sees more of it"
        );
    }
}

#[test]
fn density_x3_gives_clearly_more_object_points_per_frame_than_x03() {
    for name in [
        "human-w2-straight-x-slow",
        "front-p2-diagonal-up-slow",
        "drone-d3-circle-slow",
    ] {
        let dense = Counts::of(&simulate(
            name,
            1,
            RandomizeConfig {
                density: fixed(3.0),
                ..RandomizeConfig::default()
            },
        ));
        let normal = Counts::of(&sim(name, 1));
        let sparse = Counts::of(&simulate(
            name,
            1,
            RandomizeConfig {
                density: fixed(0.3),
                ..RandomizeConfig::default()
            },
        ));
        let (d, n, s) = (
            dense.per_frame(dense.object),
            normal.per_frame(normal.object),
            sparse.per_frame(sparse.object),
        );
        eprintln!(
            "{name}: object points per frame ×0.3 {s:.1}, ×1 {n:.1}, ×3 {d:.1} (×3 / ×0.3 = {:.1})",
            d / s
        );
        assert!(d > 1.6 * n && n > 2.0 * s, "{name}: {s} < {n} < {d}");
        assert!(
            d > 4.0 * s,
            "{name}: ×3 gives {d:.1}, ×0.3 {s:.1} points per frame"
        );
    }
}

#[test]
fn power_scale_and_offset_move_the_power_and_height_error_shifts_z_and_nothing_else() {
    let today = sim("above-p2-circle-slow", 6);
    let units = simulate(
        "above-p2-circle-slow",
        6,
        RandomizeConfig {
            power_scale: fixed(1.3),
            power_offset: fixed(-5.0),
            ..RandomizeConfig::default()
        },
    );
    let shifted = simulate(
        "above-p2-circle-slow",
        6,
        RandomizeConfig {
            height_error: fixed(0.25),
            ..RandomizeConfig::default()
        },
    );
    let mut n = 0;
    for seq in (0..360).step_by(9) {
        let (a, b, c) = (
            today.frame(seq).unwrap(),
            units.frame(seq).unwrap(),
            shifted.frame(seq).unwrap(),
        );
        assert_eq!(
            (a.truth.point_labels.len(), a.truth.point_labels.len()),
            (b.truth.point_labels.len(), c.truth.point_labels.len())
        );
        assert_eq!(a.truth, b.truth);
        assert_eq!(
            a.truth, c.truth,
            "the true positions stay: only the cloud is off"
        );
        for ((p, q), r) in a
            .cloud
            .points
            .iter()
            .zip(&b.cloud.points)
            .zip(&c.cloud.points)
        {
            assert_eq!(
                Point {
                    power: p.power,
                    ..*q
                },
                *p,
                "only the power moves"
            );
            assert!(
                (q.power - (p.power * 1.3 - 5.0)).abs() < 1e-4,
                "{} → {}",
                p.power,
                q.power
            );
            assert_eq!(Point { z: p.z, ..*r }, *p, "only z moves");
            assert!((r.z - (p.z + 0.25)).abs() < 1e-5, "{} → {}", p.z, r.z);
            n += 1;
        }
    }
    assert!(n > 500, "{n} points compared");
}

#[test]
fn clutter_and_multipath_multipliers_change_the_noise_points() {
    let name = "front-p3-straight-x-fast";
    let with = |r: RandomizeConfig| Counts::of(&simulate(name, 2, r));
    let (few, many) = (
        with(RandomizeConfig {
            clutter: fixed(0.2),
            ..Default::default()
        }),
        with(RandomizeConfig {
            clutter: fixed(4.0),
            ..Default::default()
        }),
    );
    let today = Counts::of(&sim(name, 2));
    eprintln!(
        "{name}: −1 points per frame: clutter ×0.2 {:.1}, ×1 {:.1}, ×4 {:.1}",
        few.per_frame(few.noise),
        today.per_frame(today.noise),
        many.per_frame(many.noise)
    );
    assert!(
        many.noise > 8 * few.noise && today.noise > 2 * few.noise && many.noise > 2 * today.noise,
        "{few:?} {today:?} {many:?}"
    );
    let (weak, strong) = (
        with(RandomizeConfig {
            multipath: fixed(0.2),
            ..Default::default()
        }),
        with(RandomizeConfig {
            multipath: fixed(4.0),
            ..Default::default()
        }),
    );
    eprintln!(
        "{name}: ghosts per frame: multipath ×0.2 {:.2}, ×1 {:.2}, ×4 {:.2}",
        weak.per_frame(weak.ghosts),
        today.per_frame(today.ghosts),
        strong.per_frame(strong.ghosts)
    );
    assert!(
        strong.ghosts > 8 * weak.ghosts.max(1) && strong.ghosts > 2 * today.ghosts,
        "{weak:?} {today:?} {strong:?}"
    );
    assert!(strong.noise > today.noise && today.noise > weak.noise);
}

#[test]
fn bad_randomize_ranges_are_refused_naming_the_key() {
    let bad = |r: RandomizeConfig| Simulator::new(config("0", 1, Some(r))).err().unwrap();
    let none = RandomizeConfig::default;
    let cases = [
        (
            RandomizeConfig {
                pitch_deg: Some([20.0, 10.0]),
                ..none()
            },
            "config.randomize.pitch_deg: [20, 10] — min must be ≤ max",
        ),
        (
            RandomizeConfig {
                height: Some([0.0, 2.0]),
                ..none()
            },
            "config.randomize.height: [0, 2] — a mounting height must lie in (0, 5] m",
        ),
        (
            RandomizeConfig {
                height: Some([1.0, 6.0]),
                ..none()
            },
            "config.randomize.height: [1, 6] — a mounting height must lie in (0, 5] m",
        ),
        (
            RandomizeConfig {
                pitch_deg: Some([-50.0, 0.0]),
                ..none()
            },
            "config.randomize.pitch_deg: [-50, 0] — the pitch must lie within ±45°",
        ),
        (
            RandomizeConfig {
                density: Some([0.0, 2.0]),
                ..none()
            },
            "config.randomize.density: [0, 2] — a multiplier must lie in (0, 10]",
        ),
        (
            RandomizeConfig {
                clutter: Some([-1.0, 2.0]),
                ..none()
            },
            "config.randomize.clutter: [-1, 2] — a multiplier must lie in (0, 10]",
        ),
        (
            RandomizeConfig {
                multipath: Some([1.0, 40.0]),
                ..none()
            },
            "config.randomize.multipath: [1, 40] — a multiplier must lie in (0, 10]",
        ),
        (
            RandomizeConfig {
                power_scale: Some([0.0, 1.0]),
                ..none()
            },
            "config.randomize.power_scale: [0, 1] — a multiplier must lie in (0, 10]",
        ),
        (
            RandomizeConfig {
                angle_noise: Some([f32::NAN, 1.0]),
                ..none()
            },
            "config.randomize.angle_noise: [NaN, 1] — must be two finite numbers",
        ),
        (
            RandomizeConfig {
                power_offset: Some([-8.0, f32::INFINITY]),
                ..none()
            },
            "config.randomize.power_offset: [-8, inf] — must be two finite numbers",
        ),
        (
            RandomizeConfig {
                power_offset: Some([-50.0, 8.0]),
                ..none()
            },
            "config.randomize.power_offset: [-50, 8] — a power offset must lie within ±40 dB",
        ),
        (
            RandomizeConfig {
                height_error: Some([0.3, -0.3]),
                ..none()
            },
            "config.randomize.height_error: [0.3, -0.3] — min must be ≤ max",
        ),
        (
            RandomizeConfig {
                height_error: Some([-3.0, 0.3]),
                ..none()
            },
            "config.randomize.height_error: [-3, 0.3] — a height error must lie within ±2 m",
        ),
    ];
    for (r, message) in cases {
        assert_eq!(bad(r), message);
    }
    let mut c = config("0", 1, None);
    c.radar.pitch_deg = 60.0;
    assert_eq!(
        Simulator::new(c).err().unwrap(),
        "config.radar.pitch_deg: must lie within ±45°, got 60"
    );
    // Unknown keys and malformed ranges, as the runtime parses a graph's config.
    let parse = |json: &str| {
        runtime_sdk::export::parse_config::<SimConfig>(json)
            .err()
            .unwrap()
            .to_string()
    };
    let typo = parse(r#"{"randomize": {"hieght": [1, 2]}}"#);
    assert!(
        typo.starts_with(
            "config.randomize.hieght: unknown field `hieght`, expected one of `height`, `pitch_deg`"
        ),
        "{typo}"
    );
    let three = parse(r#"{"randomize": {"height": [1, 2, 3]}}"#);
    assert!(three.starts_with("config.randomize.height: "), "{three}");
    let scalar = parse(r#"{"randomize": {"density": 2}}"#);
    assert!(scalar.starts_with("config.randomize.density: "), "{scalar}");
    // min == max is allowed: a fixed value.
    assert!(
        Simulator::new(config(
            "0",
            1,
            Some(RandomizeConfig {
                pitch_deg: fixed(-10.0),
                ..none()
            })
        ))
        .is_ok()
    );
}

#[test]
fn the_randomized_dataset_graph_is_dataset_features_with_a_randomized_source() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../graphs");
    let read = |name: &str| -> serde_yaml::Value {
        serde_yaml::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
    };
    let (plain, rand) = (
        read("dataset-features.yaml"),
        read("dataset-features-randomized.yaml"),
    );
    let nodes = |g: &serde_yaml::Value| g["nodes"].as_mapping().unwrap().clone();
    let (a, b) = (nodes(&plain), nodes(&rand));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same nodes in the same order"
    );
    for (id, node) in &a {
        assert_eq!(node["plugin"], b[id]["plugin"], "{id:?}");
        assert_eq!(node["inputs"], b[id]["inputs"], "{id:?}");
    }
    assert_eq!(b["dataset"]["config"]["path"], "out/features-rand.csv");
    assert_eq!(
        b["dataset-raw"]["config"]["path"],
        "out/features-rand-raw.csv"
    );
    let source: SimConfig = serde_yaml::from_value(b["source"]["config"].clone()).unwrap();
    assert_eq!(
        (source.scenario.as_str(), source.seed, source.frames),
        ("paper", 3, 360)
    );
    assert_eq!(source.randomize, Some(ranges()));
    source.check().unwrap();
    // The commented block in dataset-features.yaml is the same source config.
    let text = std::fs::read_to_string(dir.join("dataset-features.yaml")).unwrap();
    let block: String = text
        .lines()
        .map(str::trim_start)
        .skip_while(|l| *l != "#   config:")
        .take_while(|l| l.starts_with("#   "))
        .map(|l| format!("{}\n", &l[4..]))
        .collect();
    let commented: serde_yaml::Value = serde_yaml::from_str(&block).unwrap();
    let commented: SimConfig = serde_yaml::from_value(commented["config"].clone()).unwrap();
    assert_eq!(commented, source);
}
