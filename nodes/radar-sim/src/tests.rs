//! Properties of the simulated data that every accuracy figure downstream relies on.

use crate::scenario::{self, SceneType};
use crate::sim::{SimConfig, Simulator};
use runtime_sdk::schemas::{Class, Point};

fn sim(scenario: &str, seed: u64) -> Simulator {
    Simulator::new(SimConfig { scenario: scenario.into(), seed, ..SimConfig::default() }).unwrap()
}

/// Plain O(n²) DBSCAN on (x, y, z), for checking that the hard cases exist. The product's
/// clustering lives in its own node crate; this is only a yardstick.
fn dbscan(points: &[Point], eps: f32, min_pts: usize) -> Vec<i32> {
    let n = points.len();
    let d2 = |a: &Point, b: &Point| (a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2);
    let neighbours: Vec<Vec<usize>> =
        (0..n).map(|i| (0..n).filter(|&j| d2(&points[i], &points[j]) <= eps * eps).collect()).collect();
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
    let (a, b, c) = (sim("above-p1-circle-fast", 5), sim("above-p1-circle-fast", 5), sim("above-p1-circle-fast", 6));
    for seq in [0, 7, 359] {
        let (fa, fb, fc) = (a.frame(seq).unwrap(), b.frame(seq).unwrap(), c.frame(seq).unwrap());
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
        assert_eq!(f.truth.point_labels.len(), f.cloud.points.len(), "{}", f.truth.scenario);
        let ids: Vec<i32> = f.truth.objects.iter().map(|o| o.id as i32).collect();
        for &l in &f.truth.point_labels {
            assert!(l == -1 || ids.contains(&l), "{}: label {l}", f.truth.scenario);
            labelled += (l >= 0) as usize;
        }
        // Everything reported cleared the CFAR threshold (ln 1000 → 8.4 dB at the defaults).
        for p in &f.cloud.points {
            assert!(p.x.is_finite() && p.y.is_finite() && p.z.is_finite() && p.v.is_finite() && p.power.is_finite());
            assert!(p.power >= 8.39, "{}: a point below the detection threshold: {p:?}", f.truth.scenario);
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
            let human = f.truth.objects.iter().find(|o| o.class == Class::Human).unwrap();
            let drone = f.truth.objects.iter().find(|o| o.class == Class::Drone).unwrap();
            let head_top = human.extent[2];
            let drone_bottom = drone.position[2] - drone.extent[2] / 2.0;
            let horizontal = ((human.position[0] - drone.position[0]).powi(2) + (human.position[1] - drone.position[1]).powi(2)).sqrt();
            let gap = ((drone_bottom - head_top).powi(2) + horizontal.powi(2)).sqrt();
            assert!((0.3..=1.2).contains(&gap), "variant {variant} frame {seq}: gap {gap}");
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
        let body: Vec<Point> =
            f.cloud.points.iter().zip(&f.truth.point_labels).filter(|(_, l)| **l == 1).map(|(p, _)| *p).collect();
        if body.len() < 6 {
            continue;
        }
        seen += 1;
        points += body.len();
        let labels = dbscan(&body, 0.2, 3);
        let clusters = labels.iter().filter(|l| **l >= 0).map(|l| *l).collect::<std::collections::BTreeSet<_>>().len();
        split += (clusters >= 2) as usize;
    }
    (split as f64 / seen.max(1) as f64, points as f64 / seen.max(1) as f64)
}

#[test]
fn a_walker_often_falls_apart_into_several_dbscan_clusters() {
    let mut total = 0.0;
    let names = ["human-w1-straight-y-slow", "human-w2-circle-fast", "human-w3-diagonal-up-slow"];
    for name in names {
        let (fraction, mean_points) = split_fraction(name);
        eprintln!("{name}: {:.0} % of frames split, {mean_points:.1} points per walker", fraction * 100.0);
        total += fraction;
    }
    let mean = total / names.len() as f64;
    assert!(mean > 0.10, "the hard case must exist: only {:.1} % of frames split", mean * 100.0);
}

#[test]
fn drones_give_few_compact_points_with_wide_doppler() {
    let s = sim("drone-d3-straight-x-slow", 4);
    let (mut frames, mut points, mut spread) = (0, 0, 0.0f32);
    for seq in 0..360 {
        let f = s.frame(seq).unwrap();
        let pts: Vec<&Point> = f.cloud.points.iter().zip(&f.truth.point_labels).filter(|(_, l)| **l == 1).map(|(p, _)| p).collect();
        if pts.is_empty() {
            continue;
        }
        frames += 1;
        points += pts.len();
        let (lo, hi) = pts.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| (lo.min(p.v), hi.max(p.v)));
        spread = spread.max(hi - lo);
    }
    let mean = points as f64 / frames.max(1) as f64;
    eprintln!("large drone: seen in {frames}/360 frames, {mean:.1} points, doppler spread up to {spread:.1} m/s");
    assert!(frames > 100 && mean < 10.0, "{frames} frames, {mean} points");
    assert!(spread > 4.0, "rotor micro-doppler: {spread}");
}

#[test]
fn the_catalogue_has_the_papers_scale() {
    let s = Simulator::new(SimConfig { scenario: "paper".into(), ..SimConfig::default() }).unwrap();
    assert_eq!(s.scenarios().len(), 210);
    assert!(s.total_frames() >= 74_548, "{} frames", s.total_frames());
    let types: std::collections::BTreeSet<&str> = s.scenarios().iter().map(|s| s.scene.name()).collect();
    assert_eq!(types.len(), 7);
    assert_eq!(scenario::all().filter(|s| s.scene == SceneType::Multi).count(), 10);
}

#[test]
fn bad_configs_are_refused_with_the_key() {
    let bad = |c: SimConfig| Simulator::new(c).err().unwrap();
    assert!(bad(SimConfig { scenario: "nope".into(), ..SimConfig::default() }).starts_with("config.scenario: unknown scenario `nope`"));
    assert!(bad(SimConfig { frames: 0, ..SimConfig::default() }).starts_with("config.frames"));
    let mut c = SimConfig::default();
    c.radar.angle_resolution_deg = -1.0;
    assert!(bad(c).starts_with("config.radar.angle_resolution_deg"));
}
