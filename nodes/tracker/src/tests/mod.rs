//! Tracker behaviour tests on synthetic frames (the checks). Algorithm pieces
//! (Kalman numbers, assignment, class vote) are tested in their own modules.

mod config;
mod csv;
mod gating;
mod lifecycle;
mod scenarios;
mod take_noise;

use crate::{Tracker, TrackerConfig};
use runtime_sdk::schemas::{Class, Detection, Detections, Header, Track};

/// Frame interval of the synthetic streams: 20 Hz, as radar-sim.
pub const DT_NS: u64 = 50_000_000;

pub fn det(x: f32, y: f32, z: f32, class: Class, score: f32) -> Detection {
    Detection {
        cluster_id: 0,
        class,
        score,
        position: [x, y, z],
        extent: [0.3, 0.3, 0.3],
    }
}

pub fn human(x: f32, y: f32) -> Detection {
    det(x, y, 1.0, Class::Human, 0.9)
}

/// Frame `seq` with stamp 1 s + seq · 50 ms.
pub fn frame(seq: u64, detections: Vec<Detection>) -> Detections {
    Detections {
        header: Header {
            seq,
            stamp_ns: 1_000_000_000 + seq * DT_NS,
            frame_id: "radar".into(),
        },
        detections,
    }
}

pub fn tracker(config: TrackerConfig) -> Tracker {
    Tracker::new(config).expect("valid config")
}

/// Feeds `frames` (a list of detections per frame, seq from 0) and returns each output.
pub fn run(t: &mut Tracker, frames: Vec<Vec<Detection>>) -> Vec<Vec<Track>> {
    frames
        .into_iter()
        .enumerate()
        .map(|(i, d)| t.step(&frame(i as u64, d)))
        .collect()
}

pub fn ids(tracks: &[Track]) -> Vec<u32> {
    tracks.iter().map(|t| t.id).collect()
}

/// Deterministic noise without a dependency: SplitMix64 and Box–Muller.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in ±`width`/2: a detection's jitter.
    pub fn jitter(&mut self, width: f32) -> f32 {
        (self.uniform() as f32 - 0.5) * width
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f32 {
        (lo + (hi - lo) * self.uniform()) as f32
    }
    pub fn gauss(&mut self, std: f64) -> f32 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (std * (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()) as f32
    }
}
