//! Properties of the simulated data that every accuracy figure downstream relies on.

use crate::scenario::{self, SceneType};
use crate::sim::{Frame, SimConfig, Simulator};
use runtime_sdk::schemas::{Class, Point, TruthObject};

mod randomize;

pub(crate) fn sim(scenario: &str, seed: u64) -> Simulator {
    Simulator::new(SimConfig {
        scenario: scenario.into(),
        seed,
        ..SimConfig::default()
    })
    .unwrap()
}

/// The frame's truth object of `class` (the scenario has one).
fn object_of(f: &Frame, class: Class) -> &TruthObject {
    f.truth.objects.iter().find(|o| o.class == class).unwrap()
}

/// The frame's points labelled with object 1 (the scenario's first object).
pub(crate) fn object_1_points(f: &Frame) -> impl Iterator<Item = &Point> {
    f.cloud
        .points
        .iter()
        .zip(&f.truth.point_labels)
        .filter(|(_, l)| **l == 1)
        .map(|(p, _)| p)
}

/// Plain O(n²) DBSCAN on (x, y, z), for checking that the hard cases exist. The product's
/// clustering lives in its own node crate; this is only a yardstick.
fn dbscan(points: &[Point], eps: f32, min_pts: usize) -> Vec<i32> {
    let n = points.len();
    let d2 = |a: &Point, b: &Point| (a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2);
    let neighbours: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            (0..n)
                .filter(|&j| d2(&points[i], &points[j]) <= eps * eps)
                .collect()
        })
        .collect();
    let mut labels = vec![-2i32; n];
    let mut cluster = 0;
    for i in 0..n {
        if labels[i] != -2 {
            continue;
        }
        if neighbours[i].len() < min_pts {
            labels[i] = -1;
            continue;
        }
        labels[i] = cluster;
        let mut stack = neighbours[i].clone();
        while let Some(j) = stack.pop() {
            if labels[j] == -1 {
                labels[j] = cluster;
            }
            if labels[j] != -2 {
                continue;
            }
            labels[j] = cluster;
            if neighbours[j].len() >= min_pts {
                stack.extend(&neighbours[j]);
            }
        }
        cluster += 1;
    }
    labels
}

#[test]
fn the_same_seed_gives_identical_frames_and_another_seed_does_not() {
    let (a, b, c) = (
        sim("above-p1-circle-fast", 5),
        sim("above-p1-circle-fast", 5),
        sim("above-p1-circle-fast", 6),
    );
    for seq in [0, 7, 359] {
        let (fa, fb, fc) = (
            a.frame(seq).unwrap(),
            b.frame(seq).unwrap(),
            c.frame(seq).unwrap(),
        );
        assert_eq!(fa.cloud, fb.cloud);
        assert_eq!(fa.truth, fb.truth);
        assert_ne!(fa.cloud, fc.cloud);
    }
    assert!(a.frame(360).is_none(), "one scenario has `frames` frames");
}

#[test]
fn every_point_has_a_truth_label_naming_an_object_or_noise() {
    let s = sim("all", 2);
    let mut labelled = 0;
    for index in (0..s.scenarios().len()).step_by(7) {
        let f = s.frame(index as u64 * 360 + 11).unwrap();
        assert_eq!(f.cloud.header, f.truth.header);
        assert_eq!(
            f.truth.point_labels.len(),
            f.cloud.points.len(),
            "{}",
            f.truth.scenario
        );
        let ids: Vec<i32> = f.truth.objects.iter().map(|o| o.id as i32).collect();
        for &l in &f.truth.point_labels {
            assert!(
                l == -1 || ids.contains(&l),
                "{}: label {l}",
                f.truth.scenario
            );
            labelled += (l >= 0) as usize;
        }
        // Everything reported cleared the CFAR threshold (ln 1000 → 8.4 dB at the defaults).
        for p in &f.cloud.points {
            assert!(
                p.x.is_finite()
                    && p.y.is_finite()
                    && p.z.is_finite()
                    && p.v.is_finite()
                    && p.power.is_finite()
            );
            assert!(
                p.power >= 8.39,
                "{}: a point below the detection threshold: {p:?}",
                f.truth.scenario
            );
        }
    }
    assert!(labelled > 100, "objects are seen: {labelled}");
}

#[test]
fn a_drone_above_a_human_flies_03_to_12_m_over_the_head() {
    for variant in 1..=3 {
        let s = sim(&format!("above-p{variant}-straight-x-slow"), 1);
        for seq in (0..360).step_by(30) {
            let f = s.frame(seq).unwrap();
            let human = object_of(&f, Class::Human);
            let drone = object_of(&f, Class::Drone);
            let head_top = human.extent[2];
            let drone_bottom = drone.position[2] - drone.extent[2] / 2.0;
            let horizontal = ((human.position[0] - drone.position[0]).powi(2)
                + (human.position[1] - drone.position[1]).powi(2))
            .sqrt();
            let gap = ((drone_bottom - head_top).powi(2) + horizontal.powi(2)).sqrt();
            assert!(
                (0.3..=1.2).contains(&gap),
                "variant {variant} frame {seq}: gap {gap}"
            );
        }
    }
}

/// Fraction of frames in which one walker's points form ≥ 2 DBSCAN clusters (eps 0.2 m,
/// min 3 points) — the paper's failure case of plain DBSCAN.
fn split_fraction(scenario: &str) -> (f64, f64) {
    let s = sim(scenario, 3);
    let (mut split, mut seen, mut points) = (0, 0, 0);
    for seq in 0..360 {
        let f = s.frame(seq).unwrap();
        let body: Vec<Point> = object_1_points(&f).copied().collect();
        if body.len() < 6 {
            continue;
        }
        seen += 1;
        points += body.len();
        let labels = dbscan(&body, 0.2, 3);
        let clusters = labels
            .iter()
            .filter(|l| **l >= 0)
            .copied()
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        split += (clusters >= 2) as usize;
    }
    (
        split as f64 / seen.max(1) as f64,
        points as f64 / seen.max(1) as f64,
    )
}

#[test]
fn a_walker_often_falls_apart_into_several_dbscan_clusters() {
    let mut total = 0.0;
    let names = [
        "human-w1-straight-y-slow",
        "human-w2-circle-fast",
        "human-w3-diagonal-up-slow",
    ];
    for name in names {
        let (fraction, mean_points) = split_fraction(name);
        eprintln!(
            "{name}: {:.0} % of frames split, {mean_points:.1} points per walker",
            fraction * 100.0
        );
        total += fraction;
    }
    let mean = total / names.len() as f64;
    assert!(
        mean > 0.10,
        "the hard case must exist: only {:.1} % of frames split",
        mean * 100.0
    );
}

#[test]
fn drones_give_few_compact_points_with_wide_doppler() {
    let s = sim("drone-d3-straight-x-slow", 4);
    let (mut frames, mut points, mut spread) = (0, 0, 0.0f32);
    for seq in 0..360 {
        let f = s.frame(seq).unwrap();
        let pts: Vec<&Point> = object_1_points(&f).collect();
        if pts.is_empty() {
            continue;
        }
        frames += 1;
        points += pts.len();
        let (lo, hi) = pts.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
            (lo.min(p.v), hi.max(p.v))
        });
        spread = spread.max(hi - lo);
    }
    let mean = points as f64 / frames.max(1) as f64;
    eprintln!(
        "large drone: seen in {frames}/360 frames, {mean:.1} points, doppler spread up to {spread:.1} m/s"
    );
    assert!(
        frames > 100 && mean < 10.0,
        "{frames} frames, {mean} points"
    );
    assert!(spread > 4.0, "rotor micro-doppler: {spread}");
}

#[test]
fn the_catalogue_has_the_papers_scale() {
    let s = Simulator::new(SimConfig {
        scenario: "paper".into(),
        ..SimConfig::default()
    })
    .unwrap();
    assert_eq!(s.scenarios().len(), 210);
    assert!(s.total_frames() >= 74_548, "{} frames", s.total_frames());
    let types: std::collections::BTreeSet<&str> =
        s.scenarios().iter().map(|s| s.scene.name()).collect();
    assert_eq!(types.len(), 7);
    assert_eq!(
        scenario::all()
            .filter(|s| s.scene == SceneType::Multi)
            .count(),
        10
    );
}

#[test]
fn bad_configs_are_refused_with_the_key() {
    let bad = |c: SimConfig| Simulator::new(c).err().unwrap();
    assert!(
        bad(SimConfig {
            scenario: "nope".into(),
            ..SimConfig::default()
        })
        .starts_with("config.scenario: unknown scenario `nope`")
    );
    assert!(
        bad(SimConfig {
            frames: 0,
            ..SimConfig::default()
        })
        .starts_with("config.frames")
    );
    let mut c = SimConfig::default();
    c.radar.angle_resolution_deg = -1.0;
    assert!(bad(c).starts_with("config.radar.angle_resolution_deg"));
}

/// FNV-1a over every bit of a frame: its points, labels and truth objects.
pub(crate) fn frame_hash(f: &crate::sim::Frame) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bits: u32| {
        for b in bits.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for p in &f.cloud.points {
        for v in [p.x, p.y, p.z, p.v, p.power] {
            eat(v.to_bits());
        }
    }
    for &l in &f.truth.point_labels {
        eat(l as u32);
    }
    for o in &f.truth.objects {
        eat(o.id);
        for v in o.position.iter().chain(&o.velocity).chain(&o.extent) {
            eat(v.to_bits());
        }
    }
    eat(f.cloud.header.seq as u32);
    eat(f.cloud.header.stamp_ns as u32);
    h
}

/// Frames at the default config, hashed before the sensor pose (`pitch_deg`) and the
/// `randomize` block existed (commit "radar-sim tests: golden hashes of default frames"):
/// (scenario, seed, seq, points, hash). Any change of the default output breaks this.
const GOLDEN_FRAMES: [(&str, u64, u64, usize, u64); 20] = [
    ("0", 1, 0, 13, 0x3a596ecff980855a),
    ("0", 1, 11, 17, 0x719e01a33099bed2),
    ("0", 1, 180, 20, 0x3b290e8ef69bf7e6),
    ("0", 1, 359, 13, 0x9b861940a1149427),
    ("front-p2-diagonal-up-slow", 1, 0, 25, 0xc64a65523607464d),
    ("front-p2-diagonal-up-slow", 1, 11, 29, 0xa5f33e70d0749b41),
    ("front-p2-diagonal-up-slow", 1, 180, 22, 0x02d21e7000adfb81),
    ("front-p2-diagonal-up-slow", 1, 359, 13, 0xa4169f51b10924c6),
    ("above-p3-circle-fast", 7, 0, 31, 0x37f581331f4a7bf1),
    ("above-p3-circle-fast", 7, 11, 32, 0x8648794d62cc4b4c),
    ("above-p3-circle-fast", 7, 180, 21, 0x86f1f28728d560e3),
    ("above-p3-circle-fast", 7, 359, 29, 0x6a64db0b4a843c13),
    ("multi-05", 2, 0, 44, 0xeb9a8c52fb42d8b3),
    ("multi-05", 2, 11, 49, 0xae98a8a9822842d8),
    ("multi-05", 2, 180, 42, 0xa111f630f989680a),
    ("multi-05", 2, 359, 30, 0xecf39c7dc0f07a0e),
    ("drone-d1-straight-y-fast", 3, 0, 5, 0xca9c7850af07c865),
    ("drone-d1-straight-y-fast", 3, 11, 9, 0xcaf36793f1d1d10f),
    ("drone-d1-straight-y-fast", 3, 180, 9, 0xaaabf45d78e52397),
    ("drone-d1-straight-y-fast", 3, 359, 10, 0x465c12d8dc51bb3a),
];

/// Whole scenarios (360 frames each) at the default config, hashed before the change:
/// (scenario, seed, total points, combined hash).
const GOLDEN_SCENARIOS: [(&str, u64, usize, u64); 2] = [
    ("human-w2-circle-fast", 1, 8462, 0xf9e2d1321f6d15da),
    ("multi-03", 4, 14841, 0x426fb5a7e410f74a),
];

fn scenario_hash(s: &Simulator) -> (usize, u64) {
    let (mut n, mut h) = (0, 0u64);
    for seq in 0..s.total_frames() {
        let f = s.frame(seq).unwrap();
        n += f.cloud.points.len();
        h = h.rotate_left(5) ^ frame_hash(&f);
    }
    (n, h)
}

#[test]
fn default_frames_are_bit_identical_to_the_frames_before_the_pose_and_randomization() {
    for (scenario, seed, seq, n, hash) in GOLDEN_FRAMES {
        let f = sim(scenario, seed).frame(seq).unwrap();
        assert_eq!(
            (f.cloud.points.len(), frame_hash(&f)),
            (n, hash),
            "{scenario} seed {seed} frame {seq}"
        );
    }
    for (scenario, seed, n, hash) in GOLDEN_SCENARIOS {
        assert_eq!(
            scenario_hash(&sim(scenario, seed)),
            (n, hash),
            "{scenario} seed {seed}"
        );
    }
    // One point spelled out, so a failure shows what moved.
    let f = sim("multi-03", 4).frame(100).unwrap();
    let p = f.cloud.points[0];
    assert_eq!(
        [p.x, p.y, p.z, p.v, p.power],
        [-0.7292433, 3.415869, 1.7987771, 1.1709837, 13.276224]
    );
    assert_eq!(f.truth.point_labels[0], 3);
}
