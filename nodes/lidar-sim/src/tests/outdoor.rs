//! Outdoor scenes: the negatives' shapes, layouts per seed, people seen, truth boxes,
//! raised sidewalks, an open sky, sensor presets.

use super::sim_with;
use crate::LidarSimConfig;
use crate::body::Part;
use crate::geometry::{Aabb, Vec3};
use crate::outdoor::{self, NAMES};
use crate::scenario::{self, Scenario, Thing};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use runtime_sdk::schemas::Class;
use std::f32::consts::{FRAC_PI_2, PI};

/// The nearest hit of a ray from (0, 0, z) along +x on any of the parts.
fn nearest_along_x(parts: &[Part], z: f32) -> Option<f32> {
    let (o, d) = (Vec3::new(0.0, 0.0, z), Vec3::x());
    parts
        .iter()
        .filter_map(|p| p.shape.intersect(&o, &d))
        .map(|h| h.t)
        .min_by(f32::total_cmp)
}

fn bounds(parts: &[Part]) -> Aabb {
    parts
        .iter()
        .fold(Aabb::empty(), |acc, p| acc.union(&p.shape.aabb()))
}

#[test]
fn negatives_are_hit_at_their_known_distances() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let close = |t: Option<f32>, want: f32, what: &str| {
        let t = t.unwrap_or_else(|| panic!("{what}: missed"));
        assert!(
            (t - want).abs() < 1e-3,
            "{what}: hit at {t}, expected {want}"
        );
    };
    close(
        nearest_along_x(&outdoor::pole(8.0, 0.0, 0.0, 4.0, 0.08), 1.0),
        7.92,
        "pole",
    );
    // A pole on a 0.13 m sidewalk: missed below the sidewalk's top, hit above.
    let on_kerb = outdoor::pole(8.0, 0.0, 0.13, 4.0, 0.08);
    assert!(nearest_along_x(&on_kerb, 0.1).is_none());
    close(nearest_along_x(&on_kerb, 0.2), 7.92, "pole on a kerb");
    for _ in 0..20 {
        let tree = outdoor::tree(8.0, 0.0, 0.0, &mut rng);
        let Some(Thing::Prop(_, _)) = Some(Thing::Prop("tree", tree.clone())) else {
            unreachable!()
        };
        // The trunk below the crown (at 1 m: crowns start at 2 m).
        let trunk = tree[0].shape.aabb();
        close(nearest_along_x(&tree, 1.0), trunk.min.x, "tree trunk");
        assert!((0.075..=0.25).contains(&(8.0 - trunk.min.x)));
        let b = bounds(&tree);
        assert!(b.max.z > 4.0 && b.size().x > 2.0, "a crown: {b:?}");

        // A car side-on to the ray at 0.5 m (the body's lower half): its front bumper.
        let (car, length) = outdoor::car(8.0, 0.0, 0.0, &mut rng);
        close(nearest_along_x(&car, 0.5), 8.0 - length / 2.0, "car body");
        let b = bounds(&car);
        assert!(
            (3.8..=4.8).contains(&b.size().x)
                && (1.7..=1.9).contains(&b.size().y)
                && (1.4..=1.65).contains(&b.size().z)
                && b.min.z == 0.0,
            "car bounds {b:?}"
        );
        // The wheels reach the ground below the body (0.25 m up): hit at 0.1 m, off-centre.
        let wheel = car[2].shape.aabb();
        assert!(wheel.min.z.abs() < 1e-4 && wheel.max.z > 0.6, "{wheel:?}");

        // A sign facing the sensor: square or round, its face 6 cm in front of the pole.
        let sign = outdoor::sign_post(8.0, 0.0, 0.0, PI, &mut rng);
        let plate_z = sign[1].shape.aabb().centre().z;
        close(nearest_along_x(&sign, plate_z), 7.94, "sign plate");
        close(nearest_along_x(&sign, 1.0), 7.97, "sign post");

        // A bench facing the sensor: the seat's front edge at 0.45 m.
        let bench = outdoor::bench(8.0, 0.0, 0.0, PI, &mut rng);
        close(nearest_along_x(&bench, 0.45), 7.8, "bench seat");

        // A fence across the ray: the lower rail at 0.3 m.
        let fence = outdoor::fence([8.0, -5.0], [8.0, 5.0], 0.0, &mut rng);
        close(nearest_along_x(&fence, 0.3), 7.975, "fence rail");

        // A bush: 0.5–1.5 m tall, its lowest point at the ground (5 cm sunk).
        let bush = outdoor::bush(8.0, 0.0, 0.0, &mut rng);
        let b = bounds(&bush);
        assert!(
            (0.5..=1.5).contains(&b.max.z) && (b.min.z + 0.1).abs() < 0.06,
            "{b:?}"
        );
        assert!(nearest_along_x(&bush, b.max.z * 0.3).is_some_and(|t| t < 8.0));

        // A lamp post: 4–6 m with the head out on its arm.
        let lamp = outdoor::lamp_post(8.0, 0.0, 0.0, FRAC_PI_2, &mut rng);
        let b = bounds(&lamp);
        assert!((4.0..=6.3).contains(&b.max.z) && b.max.y > 0.5, "{b:?}");
        close(
            nearest_along_x(&lamp, 2.0),
            8.0 - lamp[0].shape.aabb().size().x / 2.0,
            "lamp pole",
        );
    }
    // A bicycle seen side-on (facing +y): 1.76 m long, about 1 m tall; a ray at hub
    // height hits the rear tyre's ring: the front edge of the ring at x = 8 − 0.53 − 0.35.
    let bike = outdoor::bicycle(8.0, 0.0, 0.0, 0.0, 0.0);
    let b = bounds(&bike);
    assert!(
        (1.7..=1.8).contains(&b.size().x) && (0.95..=1.1).contains(&b.max.z),
        "{b:?}"
    );
    let t = nearest_along_x(&bike, 0.35).unwrap();
    assert!(
        (t - (8.0 - 0.53 - 0.35)).abs() < 0.01,
        "bicycle tyre at {t}"
    );
    // Side-on, the ray at hub height through the gap between the spokes' ring and the
    // frame: the ring's near edge, then nothing until the next tube.
    let side = outdoor::bicycle(8.0, 0.0, 0.0, FRAC_PI_2, 0.0);
    assert!(nearest_along_x(&side, 0.35).is_some());
}

/// Every outdoor scenario for one seed and its catalogue positions.
fn outdoor_scenarios(seed: u64) -> Vec<(usize, Scenario)> {
    LidarSimConfig {
        scenario: "outdoor".into(),
        seed,
        ..LidarSimConfig::default()
    }
    .scenarios()
    .unwrap()
}

#[test]
fn outdoor_catalogue_follows_the_rooms() {
    let scenarios = outdoor_scenarios(1);
    assert_eq!(
        scenarios
            .iter()
            .map(|(i, s)| (*i, s.name))
            .collect::<Vec<_>>(),
        (15..).zip(NAMES.iter().copied()).collect::<Vec<_>>()
    );
    assert_eq!(scenario::names().len(), 15, "`all` stays the 15 rooms");
    for (i, s) in &scenarios {
        assert!(s.outdoor);
        let (found, by_index) = scenario::find(&i.to_string(), 1).unwrap();
        assert_eq!((found, &by_index), (*i, s));
        assert_eq!(scenario::find(s.name, 1).unwrap().1, *s);
        let negatives = s
            .things
            .iter()
            .filter(|t| matches!(t, Thing::Prop(..)))
            .count();
        let people = s
            .things
            .iter()
            .filter(|t| matches!(t, Thing::Person(_)))
            .count();
        assert!(
            negatives >= 5 && people >= 3,
            "{}: {people} people, {negatives} props",
            s.name
        );
    }
    // The kinds asked for appear somewhere.
    let kinds: Vec<&str> = scenarios
        .iter()
        .flat_map(|(_, s)| &s.things)
        .filter_map(|t| match t {
            Thing::Prop(kind, _) => Some(*kind),
            _ => None,
        })
        .collect();
    for kind in [
        "pole",
        "lamp-post",
        "sign-post",
        "tree",
        "bush",
        "car",
        "bicycle",
        "fence",
        "bench",
    ] {
        assert!(kinds.contains(&kind), "no {kind}");
    }
}

#[test]
fn another_seed_is_another_layout() {
    let (a, b) = (outdoor_scenarios(1), outdoor_scenarios(2));
    assert_eq!(outdoor_scenarios(1), a, "same seed, same layout");
    for ((_, sa), (_, sb)) in a.iter().zip(&b) {
        let spots = |s: &Scenario| -> Vec<[i32; 2]> {
            s.things
                .iter()
                .filter_map(|t| match t {
                    Thing::Prop(_, parts) => {
                        let c = bounds(parts).centre();
                        Some([(c.x * 10.0) as i32, (c.y * 10.0) as i32])
                    }
                    _ => None,
                })
                .collect()
        };
        let (pa, pb) = (spots(sa), spots(sb));
        let shared = pa.iter().filter(|p| pb.contains(p)).count();
        assert!(
            shared * 4 < pa.len().min(pb.len()),
            "{}: {shared} of {} props in the same place",
            sa.name,
            pa.len()
        );
        if !sa.furniture.is_empty() {
            assert_ne!(sa.furniture, sb.furniture, "{}: same buildings", sa.name);
        }
    }
}

#[test]
fn every_outdoor_person_is_seen_and_object_points_lie_in_their_boxes() {
    // 6 σ of range noise: this test sees a few hundred thousand object points, enough
    // for some beyond 4 σ.
    let margin = 6.0 * 0.03 + 1e-3;
    for seed in [1, 2, 3, 4, 5] {
        for height in [0.8, 1.73] {
            for name in NAMES {
                let sim = sim_with(name, 0.4, |c| {
                    c.seed = seed;
                    c.sensor_height = height;
                });
                let things = &sim.scenarios()[0].1.things;
                let mut seen = vec![0usize; things.len()];
                for k in (0..200).step_by(20) {
                    let frame = sim.frame(k).unwrap();
                    assert_eq!(frame.truth.objects.len(), things.len());
                    for (p, &label) in frame.cloud.points.iter().zip(&frame.truth.point_labels) {
                        if label < 0 {
                            continue;
                        }
                        seen[label as usize - 1] += 1;
                        let o = &frame.truth.objects[label as usize - 1];
                        let inside = (0..3).all(|i| {
                            let c = [p.x, p.y, p.z][i];
                            (c - o.position[i]).abs() <= o.extent[i] / 2.0 + margin
                        });
                        assert!(inside, "{name}: point {p:?} labelled {label} outside {o:?}");
                    }
                    for o in &frame.truth.objects {
                        if o.class == Class::NonHuman {
                            assert_eq!(o.velocity, [0.0; 3]);
                        }
                    }
                }
                let frame = sim.frame(0).unwrap();
                for (o, n) in frame.truth.objects.iter().zip(&seen) {
                    if o.class == Class::Human {
                        assert!(
                            *n > 0,
                            "{name} seed {seed} height {height}: person {} never seen in 10 frames",
                            o.id
                        );
                    }
                }
                let negatives_seen = frame
                    .truth
                    .objects
                    .iter()
                    .zip(&seen)
                    .filter(|(o, n)| o.class == Class::NonHuman && **n > 0)
                    .count();
                let negatives = frame
                    .truth
                    .objects
                    .iter()
                    .filter(|o| o.class == Class::NonHuman)
                    .count();
                assert!(
                    negatives_seen * 2 >= negatives,
                    "{name}: only {negatives_seen} of {negatives} negatives seen"
                );
            }
        }
    }
}

#[test]
fn far_people_stand_and_walk_13_to_40_m_away() {
    for seed in 1..=5 {
        let sim = sim_with("far-people", 1.0, |c| c.seed = seed);
        for k in [0, 77, 150] {
            for o in sim.frame(k).unwrap().truth.objects {
                if o.class == Class::Human {
                    let d = o.position[0].hypot(o.position[1]);
                    assert!((12.5..=40.5).contains(&d), "seed {seed}: a person at {d} m");
                }
            }
        }
    }
}

#[test]
fn people_on_a_sidewalk_stand_on_the_kerb() {
    let sim = sim_with("street-walkers", 0.4, |_| {});
    let scenario = &sim.scenarios()[0].1;
    assert_eq!(scenario.kerbs.len(), 2);
    let h = scenario.kerbs[0].height;
    assert!((0.12..=0.15).contains(&h));
    let frame = sim.frame(0).unwrap();
    for o in frame
        .truth
        .objects
        .iter()
        .filter(|o| o.class == Class::Human)
    {
        let bottom = o.position[2] - o.extent[2] / 2.0;
        assert!(
            bottom > h - 0.06 && bottom <= h + 1e-4,
            "feet at {bottom}, kerb {h}"
        );
    }
    // The sidewalk's top returns points at the kerb's height.
    let on_top = frame
        .cloud
        .points
        .iter()
        .zip(&frame.truth.point_labels)
        .filter(|(p, l)| **l == -1 && (p.z - h).abs() < 0.05 && p.y.abs() > 3.2 && p.x.abs() < 20.0)
        .count();
    assert!(on_top > 50, "{on_top} points on the sidewalks");
}

#[test]
fn outdoors_a_ray_that_hits_nothing_returns_nothing() {
    let sim = sim_with("far-people", 1.0, |c| {
        c.range_noise = 0.0;
        c.dropout = 0.0;
        c.spurious = 0.0;
        c.ground_roughness = 0.0;
    });
    let empty = Scenario {
        name: "open field",
        summary: "",
        things: vec![],
        furniture: vec![],
        outdoor: true,
        kerbs: vec![],
    };
    let frame = sim.render(99, &empty, 0, 0);
    // Only the 8 lasers below the horizon reach the ground (within 100 m), nothing else.
    assert_eq!(frame.cloud.points.len(), 8 * 360);
    assert!(frame.cloud.points.iter().all(|p| p.z.abs() < 1e-3));
}

#[test]
fn presets_set_the_lasers() {
    let elevations = |preset: &str| {
        sim_with("street-walkers", 2.0, |c| c.preset = Some(preset.into()))
            .lidar()
            .elevations_deg()
            .to_vec()
    };
    let check = |e: Vec<f32>, n: usize, lo: f32, hi: f32| {
        assert_eq!(e.len(), n);
        assert!(
            (e[0] - lo).abs() < 1e-4 && (e[n - 1] - hi).abs() < 1e-4,
            "{e:?}"
        );
        let step = (hi - lo) / (n - 1) as f32;
        assert!(e.windows(2).all(|w| (w[1] - w[0] - step).abs() < 1e-4));
    };
    check(elevations("vlp16"), 16, -15.0, 15.0);
    check(elevations("hdl32"), 32, -30.67, 10.67);
    check(elevations("hdl64"), 64, -24.9, 2.0);
    check(elevations("os1-64"), 64, -22.5, 22.5);
    // `vlp16` is the defaults: the same frames.
    let (a, b) = (
        sim_with("crowd", 1.0, |c| c.preset = Some("vlp16".into())),
        sim_with("crowd", 1.0, |_| {}),
    );
    assert_eq!(a.frame(5), b.frame(5));
    // A preset sets the rays a frame.
    let hdl64 = sim_with("campus", 0.2, |c| c.preset = Some("hdl64".into()));
    assert_eq!(hdl64.lidar().rays(), 64 * 1800);
    // The keys may repeat the preset's values, not contradict them.
    let config = |preset: &str, rings: usize| LidarSimConfig {
        preset: Some(preset.into()),
        rings,
        ..LidarSimConfig::default()
    };
    assert!(config("hdl64", 16).validate().is_ok());
    let same = LidarSimConfig {
        elevation_min_deg: -24.9,
        elevation_max_deg: 2.0,
        ..config("hdl64", 64)
    };
    assert!(same.validate().is_ok());
    let err = config("hdl64", 32).validate().unwrap_err();
    assert!(
        err.starts_with("config.preset: `hdl64` sets rings 64"),
        "{err}"
    );
    let err = config("vlp-16", 16).validate().unwrap_err();
    assert_eq!(
        err,
        "config.preset: unknown preset `vlp-16`; expected one of: vlp16, hdl32, hdl64, os1-64"
    );
}

#[test]
fn outdoor_configs_skip_the_room_checks() {
    // No walls outdoors: a sensor above the (room's) wall height and a tiny room are fine.
    let config = LidarSimConfig {
        scenario: "outdoor".into(),
        sensor_height: 3.5,
        room_length: 5.0,
        ..LidarSimConfig::default()
    };
    assert!(config.validate().is_ok());
    let err = LidarSimConfig {
        scenario: "all".into(),
        ..config
    }
    .validate()
    .unwrap_err();
    assert!(err.starts_with("config.sensor_height"), "{err}");
}
