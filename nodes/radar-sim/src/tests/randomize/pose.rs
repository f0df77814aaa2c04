//! The sensor pose: the field of view tilts with `pitch_deg`, points come back in the
//! pipeline frame, and a pitched-down sensor high up still sees walkers.

use super::config;
use crate::body::Scatterer;
use crate::sensor::{Labelled, Radar, RadarConfig};
use crate::sim::Simulator;
use crate::tests::object_1_points;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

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
        let z: Vec<f32> = object_1_points(&f).map(|p| p.z).collect();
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
