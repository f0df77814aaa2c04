//! Properties of the simulated frames the detection pipeline relies on.

use super::sim_with;
use crate::body::StaticKind;
use crate::path::Path;
use crate::scenario::{self, Scenario, Thing};
use crate::{LidarSimConfig, Simulator, bench_config, bench_frame};
use runtime_sdk::schemas::{Class, Point};

fn elevation_deg(p: &Point, height: f32) -> f32 {
    (p.z - height).atan2(p.x.hypot(p.y)).to_degrees()
}

#[test]
fn same_seed_same_frame_and_frames_do_not_depend_on_the_run() {
    let a = sim_with("two-crossing", 1.0, |_| {});
    let b = sim_with("two-crossing", 1.0, |_| {});
    assert_eq!(a.frame(17), b.frame(17));
    let other_seed = sim_with("two-crossing", 1.0, |c| c.seed = 2);
    assert_ne!(
        a.frame(17).unwrap().cloud.points,
        other_seed.frame(17).unwrap().cloud.points
    );
    assert_ne!(
        a.frame(17).unwrap().cloud.points,
        a.frame(18).unwrap().cloud.points
    );
    // The same (seed, scenario, frame index) inside an `all` run: same points and truth.
    let all = sim_with("all", 1.0, |c| c.frames = 30);
    let index = scenario::names()
        .iter()
        .position(|n| *n == "two-crossing")
        .unwrap() as u64;
    let (alone, within) = (
        sim_with("two-crossing", 1.0, |c| c.frames = 30)
            .frame(17)
            .unwrap(),
        all.frame(index * 30 + 17).unwrap(),
    );
    assert_eq!(alone.cloud.points, within.cloud.points);
    assert_eq!(
        (alone.truth.objects, alone.truth.point_labels),
        (within.truth.objects, within.truth.point_labels)
    );
    assert_eq!(within.truth.header.seq, index * 30 + 17);
    assert!(
        all.frame(15 * 30).is_none(),
        "15 scenarios × 30 frames, then the end"
    );
}

#[test]
fn every_point_lies_on_one_of_the_sixteen_vlp16_rings() {
    let sim = sim_with("crowd", 0.5, |_| {});
    let expected: Vec<f32> = (0..16).map(|i| -15.0 + 2.0 * i as f32).collect();
    assert_eq!(sim.lidar().elevations_deg(), expected.as_slice());
    let frame = sim.frame(3).unwrap();
    let mut seen = [0usize; 16];
    for p in &frame.cloud.points {
        let e = elevation_deg(p, 0.8);
        let ring = ((e + 15.0) / 2.0).round() as usize;
        assert!(
            ring < 16 && (e - expected[ring]).abs() < 0.01,
            "point {p:?} at elevation {e}°"
        );
        seen[ring] += 1;
    }
    assert!(
        seen.iter().all(|&n| n > 100),
        "every laser returns points: {seen:?}"
    );
    assert_eq!(frame.cloud.points.len(), frame.truth.point_labels.len());
}

#[test]
fn object_points_carry_its_id_and_lie_in_its_truth_box() {
    // 4 σ of range noise: a point may sit that far in front of or behind its surface.
    let margin = 4.0 * 0.03 + 1e-3;
    let sim = sim_with("all", 1.0, |c| c.frames = 200);
    let mut object_points = 0;
    for (s, (_, scenario)) in sim.scenarios().iter().enumerate() {
        for k in [0u64, 57, 133, 199] {
            let frame = sim.frame(s as u64 * 200 + k).unwrap();
            assert_eq!(frame.truth.scenario, scenario.name);
            assert_eq!(frame.truth.objects.len(), scenario.things.len());
            for (p, &label) in frame.cloud.points.iter().zip(&frame.truth.point_labels) {
                if label < 0 {
                    continue;
                }
                let o = frame
                    .truth
                    .objects
                    .iter()
                    .find(|o| o.id as i32 == label)
                    .expect("labels name truth objects");
                let inside = (0..3).all(|i| {
                    let c = [p.x, p.y, p.z][i];
                    (c - o.position[i]).abs() <= o.extent[i] / 2.0 + margin
                });
                assert!(
                    inside,
                    "{}: point {p:?} labelled {label} outside {o:?}",
                    scenario.name
                );
                object_points += 1;
            }
        }
    }
    assert!(object_points > 2_000, "{object_points}");
}

#[test]
fn people_are_plausible_walkers() {
    let sim = sim_with("crowd", 2.0, |_| {});
    let frames: Vec<_> = (0..40).map(|k| sim.frame(k).unwrap().truth).collect();
    for id in 1..=5 {
        let boxes: Vec<_> = frames.iter().map(|t| t.objects[id - 1].clone()).collect();
        assert!(boxes.iter().all(|o| o.class == Class::Human));
        // Full height when the legs pass each other, a few cm less mid-stride (the bob).
        let tallest = boxes.iter().map(|o| o.extent[2]).fold(0f32, f32::max);
        assert!(
            (1.5..=1.95).contains(&tallest),
            "person {id} is {tallest} m tall"
        );
        assert!(
            boxes
                .iter()
                .all(|o| o.extent[2] > tallest - 0.1
                    && (o.position[2] - o.extent[2] / 2.0).abs() < 1e-4),
            "feet on the floor"
        );
        let speed = boxes[0].velocity[0].hypot(boxes[0].velocity[1]);
        assert!(
            (0.8..=1.6).contains(&speed),
            "person {id} walks at {speed} m/s"
        );
        // The legs swing: the box's length along the walking direction changes with the stride.
        let axis = if boxes[0].velocity[0].abs() > boxes[0].velocity[1].abs() {
            0
        } else {
            1
        };
        let (lo, hi) = boxes.iter().fold((f32::MAX, 0f32), |(lo, hi), o| {
            (lo.min(o.extent[axis]), hi.max(o.extent[axis]))
        });
        assert!(
            hi - lo > 0.15,
            "person {id}: {lo}..{hi} m along the way, no stride"
        );
    }
    assert!(
        frames[0].objects[5..]
            .iter()
            .all(|o| o.class == Class::NonHuman)
    );
}

/// A scene with the given things and extra furniture, rendered at frame 0.
fn render(things: Vec<Thing>, furniture: Vec<crate::body::Part>, sim: &Simulator) -> crate::Frame {
    let scene = Scenario {
        name: "test",
        summary: "",
        things,
        furniture,
        outdoor: false,
        kerbs: vec![],
    };
    sim.render(99, &scene, 0, 0)
}

fn count(frame: &crate::Frame, id: i32) -> usize {
    frame
        .truth
        .point_labels
        .iter()
        .filter(|&&l| l == id)
        .count()
}

#[test]
fn nearer_surfaces_hide_what_is_behind_them() {
    let sim = sim_with("person-crossing", 0.2, |_| {});
    let walker = |x: f32| Thing::Person(Path::ping_pong(&[[x, 0.0], [x, 1.0]], 0.0, 0.0));
    // In the open at 16 m (inside the room) the person is seen…
    assert!(count(&render(vec![walker(16.0)], vec![], &sim), 1) > 5);
    // …at 18 m, behind the room's front wall at 17 m, not at all, though the truth lists them.
    let behind_wall = render(vec![walker(18.0)], vec![], &sim);
    assert_eq!(
        (count(&behind_wall, 1), behind_wall.truth.objects.len()),
        (0, 1)
    );
    // A 2 m high, 3 m wide shelf at 5 m hides a person at 8 m; a pole in front casts a
    // shadow: fewer of the person's points, and the pole's own.
    let shelf = crate::scenario::all()
        .into_iter()
        .find(|s| s.name == "person-behind-shelf")
        .unwrap()
        .furniture[0];
    let open = count(&render(vec![walker(8.0)], vec![], &sim), 1);
    let wall_of_shelf = crate::body::Part {
        shape: crate::geometry::Shape::Box {
            centre: crate::geometry::Vec3::new(5.0, 0.5, 1.0),
            half: crate::geometry::Vec3::new(0.2, 1.5, 1.0),
            yaw: 0.0,
        },
        ..shelf
    };
    assert!(open > 15, "{open}");
    assert_eq!(
        count(&render(vec![walker(8.0)], vec![wall_of_shelf], &sim), 1),
        0
    );
    let shadowed = render(
        vec![
            walker(8.0),
            Thing::Static(StaticKind::Pole, [4.0, 0.05], 0.0),
        ],
        vec![],
        &sim,
    );
    assert!(
        count(&shadowed, 1) < open && count(&shadowed, 2) > 0,
        "{} of {open}",
        count(&shadowed, 1)
    );
}

/// The two lowest lasers hit the floor within 3.5 m (no furniture or object that near
/// the sensor in `person-crossing`), except backwards, where the back wall is at 3 m.
fn floor_points(sim: &Simulator) -> Vec<Point> {
    let frame = sim.frame(0).unwrap();
    let floor = |p: &Point, l: i32| l == -1 && elevation_deg(p, 0.8) < -12.0 && p.x > -2.5;
    frame
        .cloud
        .points
        .iter()
        .zip(&frame.truth.point_labels)
        .filter(|(p, l)| floor(p, **l))
        .map(|(p, _)| *p)
        .collect()
}

#[test]
fn floor_points_are_at_z_zero_within_noise() {
    let clean = |c: &mut LidarSimConfig| (c.dropout, c.spurious) = (0.0, 0.0);
    // Exact geometry without noise: the floor is z = 0.
    let exact = floor_points(&sim_with("person-crossing", 0.5, |c| {
        clean(c);
        (c.range_noise, c.ground_roughness) = (0.0, 0.0);
    }));
    assert!(exact.len() > 1000, "{}", exact.len());
    assert!(
        exact.iter().all(|p| p.z.abs() < 1e-4),
        "{:?}",
        exact.iter().map(|p| p.z.abs()).fold(0f32, f32::max)
    );
    // Defaults: 1 cm bumps, 3 cm range noise (of which sin 15° reaches z).
    let noisy = floor_points(&sim_with("person-crossing", 0.5, clean));
    let sigma = (0.01f32.powi(2) + (0.03 * 15f32.to_radians().sin()).powi(2)).sqrt();
    assert!(
        noisy.iter().all(|p| p.z.abs() < 5.0 * sigma),
        "a floor point beyond 5 σ"
    );
    let rms = (noisy.iter().map(|p| p.z * p.z).sum::<f32>() / noisy.len() as f32).sqrt();
    assert!(
        rms > 0.5 * sigma && rms < 1.5 * sigma,
        "rms {rms} for σ {sigma}"
    );
    // A 3° tilt: the floor rises along x.
    let tilted = floor_points(&sim_with("person-crossing", 0.5, |c| {
        clean(c);
        (c.range_noise, c.ground_roughness, c.ground_tilt_deg) = (0.0, 0.0, 3.0);
    }));
    assert!(
        tilted
            .iter()
            .all(|p| (p.z - 3f32.to_radians().tan() * p.x).abs() < 1e-3)
    );
    assert!(tilted.iter().any(|p| p.z > 0.1));
}

#[test]
fn dropout_spurious_returns_and_intensity() {
    let full = sim_with("hard-negatives", 1.0, |c| {
        (c.dropout, c.spurious) = (0.0, 0.0)
    })
    .frame(0)
    .unwrap();
    let half = sim_with("hard-negatives", 1.0, |c| {
        (c.dropout, c.spurious) = (0.5, 0.0)
    })
    .frame(0)
    .unwrap();
    let share = half.cloud.points.len() as f32 / full.cloud.points.len() as f32;
    assert!((0.45..0.55).contains(&share), "{share}");
    let junk = sim_with("hard-negatives", 1.0, |c| {
        (c.dropout, c.spurious) = (0.0, 1.0)
    })
    .frame(0)
    .unwrap();
    assert!(junk.truth.point_labels.iter().all(|&l| l == -1));
    let nearer = full
        .cloud
        .points
        .iter()
        .zip(&junk.cloud.points)
        .filter(|(f, j)| j.x.hypot(j.y) < f.x.hypot(f.y) - 0.1)
        .count();
    assert!(
        nearer > junk.cloud.points.len() / 2,
        "spurious returns come from nearer than the surface"
    );
    assert!(
        full.cloud
            .points
            .iter()
            .all(|p| (0.0..=255.0).contains(&p.power) && p.power.fract() == 0.0 && p.v == 0.0)
    );
    // Metal poles (ids 1 and 4) reflect more than the floor and walls (−1) on average.
    let mean = |pick: &dyn Fn(i32) -> bool| {
        let v: Vec<f32> = full
            .cloud
            .points
            .iter()
            .zip(&full.truth.point_labels)
            .filter(|(_, l)| pick(**l))
            .map(|(p, _)| p.power)
            .collect();
        v.iter().sum::<f32>() / v.len() as f32
    };
    assert!(mean(&|l| l == 1 || l == 4) > mean(&|l| l == -1) + 20.0);
}

#[test]
fn every_scenario_produces_frames_and_every_object_is_seen() {
    for name in scenario::names() {
        let sim = sim_with(name, 0.5, |c| c.frames = 200);
        let mut seen = vec![0usize; sim.scenarios()[0].1.things.len()];
        for k in (0..200).step_by(20) {
            let frame = sim.frame(k).unwrap();
            assert!(frame.cloud.points.len() > 10_000, "{name}");
            assert_eq!(
                (
                    frame.truth.scenario.as_str(),
                    frame.truth.header.seq,
                    frame.cloud.header.seq
                ),
                (name, k, k)
            );
            for (i, n) in seen.iter_mut().enumerate() {
                *n += count(&frame, i as i32 + 1);
            }
        }
        assert!(
            seen.iter().all(|&n| n > 0),
            "{name}: an object never seen in 10 frames: {seen:?}"
        );
    }
}

#[test]
fn bench_frame_has_about_120k_points() {
    assert!(bench_config(1).validate().is_ok());
    let cloud = bench_frame(1);
    assert!(
        (110_000..=130_000).contains(&cloud.points.len()),
        "{}",
        cloud.points.len()
    );
    assert_eq!(cloud, bench_frame(1));
}
