//! What each randomised knob does to the points: density, power scale and offset,
//! height error, clutter and multipath.

use super::{Counts, fixed, simulate};
use crate::randomize::RandomizeConfig;
use crate::tests::sim;
use runtime_sdk::schemas::Point;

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
    // The counts at a multiplier of ×0.2 and of ×4.
    let low_and_high =
        |multiplier: fn(f32) -> RandomizeConfig| (with(multiplier(0.2)), with(multiplier(4.0)));
    let (few, many) = low_and_high(|m| RandomizeConfig {
        clutter: fixed(m),
        ..Default::default()
    });
    let today = Counts::of(&sim(name, 2));
    // The per-frame `count` at ×0.2, ×1 (today) and ×4, with `digits` decimals.
    let print = |what: &str, count: fn(&Counts) -> usize, digits: usize, runs: [&Counts; 3]| {
        let [low, one, high] = runs.map(|c| c.per_frame(count(c)));
        eprintln!("{name}: {what} ×0.2 {low:.digits$}, ×1 {one:.digits$}, ×4 {high:.digits$}");
    };
    print(
        "−1 points per frame: clutter",
        |c| c.noise,
        1,
        [&few, &today, &many],
    );
    assert!(
        many.noise > 8 * few.noise && today.noise > 2 * few.noise && many.noise > 2 * today.noise,
        "{few:?} {today:?} {many:?}"
    );
    let (weak, strong) = low_and_high(|m| RandomizeConfig {
        multipath: fixed(m),
        ..Default::default()
    });
    print(
        "ghosts per frame: multipath",
        |c| c.ghosts,
        2,
        [&weak, &today, &strong],
    );
    assert!(
        strong.ghosts > 8 * weak.ghosts.max(1) && strong.ghosts > 2 * today.ghosts,
        "{weak:?} {today:?} {strong:?}"
    );
    assert!(strong.noise > today.noise && today.noise > weak.noise);
}
