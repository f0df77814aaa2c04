//! The scene itself, as a plain library: `BlobScene::frame(k)` is a pure function of the
//! config and `k`, so the same seed always gives the same frames.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime_sdk::schemas::{Header, Point, PointCloud};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneConfig {
    /// Number of frames before the source ends (0 = never ends).
    pub frames: u64,
    pub blobs: usize,
    pub points_per_blob: usize,
    pub clutter_points: usize,
    pub seed: u64,
    /// Sensor frame period used for timestamps, milliseconds.
    pub period_ms: f64,
    pub frame_id: String,
}

impl Default for SceneConfig {
    fn default() -> Self {
        SceneConfig {
            frames: 100,
            blobs: 2,
            points_per_blob: 40,
            clutter_points: 10,
            seed: 1,
            period_ms: 100.0,
            frame_id: "radar".into(),
        }
    }
}

impl SceneConfig {
    pub fn check(&self) -> Result<(), String> {
        if !(self.period_ms.is_finite() && self.period_ms > 0.0) {
            return Err(format!(
                "config.period_ms: must be a positive number of milliseconds, got {}",
                self.period_ms
            ));
        }
        if self.blobs == 0 && self.clutter_points == 0 {
            return Err(
                "config: blobs and clutter_points are both 0, every frame would be empty".into(),
            );
        }
        Ok(())
    }
}

/// A blob's straight path through the x ∈ [−2.5, 2.5], y ∈ [0.5, 7] area.
struct Blob {
    start: [f32; 3],
    velocity: [f32; 3],
    spread: f32,
}

pub struct BlobScene {
    config: SceneConfig,
    blobs: Vec<Blob>,
}

impl BlobScene {
    pub fn new(config: SceneConfig) -> BlobScene {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let blobs = (0..config.blobs)
            .map(|_| Blob {
                start: [
                    rng.random_range(-2.0..2.0),
                    rng.random_range(1.0..6.0),
                    rng.random_range(0.5..1.8),
                ],
                velocity: [
                    rng.random_range(-1.2..1.2),
                    rng.random_range(-1.2..1.2),
                    0.0,
                ],
                spread: rng.random_range(0.1..0.35),
            })
            .collect();
        BlobScene { config, blobs }
    }

    pub fn config(&self) -> &SceneConfig {
        &self.config
    }

    /// Frame `seq` (0-based).
    pub fn frame(&self, seq: u64) -> PointCloud {
        let c = &self.config;
        let mut rng = ChaCha8Rng::seed_from_u64(c.seed ^ seq.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let t = seq as f32 * (c.period_ms as f32 / 1000.0);
        let mut points = Vec::with_capacity(c.blobs * c.points_per_blob + c.clutter_points);
        for blob in &self.blobs {
            // Bounce inside the area so blobs stay in view for long runs.
            let centre: [f32; 3] = std::array::from_fn(|i| {
                let (lo, hi) = [(-2.5, 2.5), (0.5, 7.0), (0.0, 2.5)][i];
                bounce(blob.start[i] + blob.velocity[i] * t, lo, hi)
            });
            for _ in 0..c.points_per_blob {
                points.push(Point {
                    x: centre[0] + rng.random_range(-blob.spread..blob.spread),
                    y: centre[1] + rng.random_range(-blob.spread..blob.spread),
                    z: centre[2] + rng.random_range(-2.0 * blob.spread..2.0 * blob.spread),
                    v: blob.velocity[1] + rng.random_range(-0.2..0.2),
                    power: rng.random_range(10.0..30.0),
                });
            }
        }
        for _ in 0..c.clutter_points {
            points.push(Point {
                x: rng.random_range(-2.5..2.5),
                y: rng.random_range(0.0..7.0),
                z: rng.random_range(0.0..3.0),
                v: rng.random_range(-0.1..0.1),
                power: rng.random_range(0.0..10.0),
            });
        }
        PointCloud {
            header: Header {
                seq,
                stamp_ns: (seq as f64 * c.period_ms * 1e6) as u64,
                frame_id: c.frame_id.clone(),
            },
            points,
        }
    }
}

fn bounce(x: f32, lo: f32, hi: f32) -> f32 {
    let span = hi - lo;
    let m = (x - lo).rem_euclid(2.0 * span);
    lo + if m > span { 2.0 * span - m } else { m }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_frames_other_seed_other_frames() {
        let a = BlobScene::new(SceneConfig::default());
        let b = BlobScene::new(SceneConfig::default());
        let c = BlobScene::new(SceneConfig {
            seed: 2,
            ..SceneConfig::default()
        });
        assert_eq!(a.frame(5), b.frame(5));
        assert_ne!(a.frame(5), c.frame(5));
    }

    #[test]
    fn points_stay_in_the_area() {
        let scene = BlobScene::new(SceneConfig {
            frames: 0,
            ..SceneConfig::default()
        });
        for seq in [0, 10, 500, 10_000] {
            let f = scene.frame(seq);
            assert_eq!(f.points.len(), 2 * 40 + 10);
            assert_eq!(f.header.seq, seq);
            for p in &f.points {
                assert!(p.x.abs() <= 3.0 && (-0.5..=7.5).contains(&p.y), "{p:?}");
            }
        }
    }

    #[test]
    fn bad_period_is_refused() {
        let err = SceneConfig {
            period_ms: 0.0,
            ..SceneConfig::default()
        }
        .check()
        .unwrap_err();
        assert!(err.contains("period_ms"), "{err}");
    }
}
