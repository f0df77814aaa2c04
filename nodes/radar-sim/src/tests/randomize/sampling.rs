//! Randomisation off, neutral or on: the sampled values, their ranges and seeds, and
//! well-formed frames with the truth untouched.

use super::{config, fixed, ranges, simulate};
use crate::randomize::{Randomization, RandomizeConfig, sampled};
use crate::sensor::RadarConfig;
use crate::sim::{SimConfig, Simulator};
use crate::tests::{frame_hash, sim};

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
