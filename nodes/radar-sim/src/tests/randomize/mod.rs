//! The sensor pose (`radar.pitch_deg`) and domain randomisation (`randomize:`): the
//! shared ranges, configs and per-scenario counts; the tests in the submodules.

mod checks;
mod effects;
mod pose;
mod sampling;

use crate::randomize::RandomizeConfig;
use crate::sim::{SimConfig, Simulator};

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
