//! A synthetic scene for looking at the page without a graph: a walker on a circle, a
//! drone going back and forth, a short-lived tentative track, clouds and detections.
//!
//! `cargo run --release -p node-viewer --example demo -- [port] [seconds]` (default 8090, 60)

use node_viewer::{Viewer, ViewerConfig};
use runtime_sdk::prelude::*;
use std::time::Duration;

/// Frame `i` of the scene at 20 Hz.
pub fn scene(i: u64) -> (Tracks, PointCloud, Detections) {
    let t = i as f32 / 20.0;
    let header = Header {
        seq: i,
        stamp_ns: i * 50_000_000,
        frame_id: "radar".into(),
    };
    let walker = [1.6 * (0.35 * t).cos(), 4.0 + 1.6 * (0.35 * t).sin(), 1.0];
    let walker_v = [-0.56 * (0.35 * t).sin(), 0.56 * (0.35 * t).cos(), 0.0];
    let phase = (t * 0.25).rem_euclid(2.0);
    let dx = if phase < 1.0 { phase } else { 2.0 - phase };
    let drone = [-2.0 + 4.0 * dx, 2.2, 1.8];
    let drone_v = [if phase < 1.0 { 1.0 } else { -1.0 }, 0.0, 0.0];
    let mut tracks = vec![
        Track {
            id: 1,
            class: Class::Human,
            state: TrackState::Confirmed,
            position: walker,
            velocity: walker_v,
            position_std: [0.12, 0.1, 0.1],
            age: i as u32,
            hits: i as u32,
        },
        Track {
            id: 2,
            class: Class::Drone,
            // Coasting for a while every 8 s: as if the drone were missed.
            state: if (t % 8.0) > 6.5 {
                TrackState::Coasting
            } else {
                TrackState::Confirmed
            },
            position: drone,
            velocity: drone_v,
            position_std: [0.08, 0.08, 0.1],
            age: i as u32,
            hits: i as u32,
        },
    ];
    if (t % 10.0) < 3.0 {
        tracks.push(Track {
            id: 3 + (t / 10.0) as u32 * 10,
            class: Class::Unknown,
            state: TrackState::Tentative,
            position: [-1.8, 6.2, 0.5],
            position_std: [0.3, 0.3, 0.3],
            ..Default::default()
        });
    }
    let mut points = Vec::new();
    let mut rng = i
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((rng >> 33) as f32 / (1u64 << 31) as f32) - 0.5
    };
    for (c, n, r) in [(walker, 40, 0.9), (drone, 12, 0.5)] {
        for _ in 0..n {
            points.push(Point {
                x: c[0] + r * next(),
                y: c[1] + r * next(),
                z: c[2],
                ..Default::default()
            });
        }
    }
    for _ in 0..8 {
        points.push(Point {
            x: 5.0 * next(),
            y: 3.5 + 7.0 * next(),
            ..Default::default()
        });
    }
    let detections = vec![
        Detection {
            class: Class::Human,
            score: 0.93,
            position: walker,
            ..Default::default()
        },
        Detection {
            class: Class::Drone,
            score: 0.88,
            position: drone,
            ..Default::default()
        },
    ];
    (
        Tracks {
            header: header.clone(),
            tracks,
        },
        PointCloud {
            header: header.clone(),
            points,
        },
        Detections { header, detections },
    )
}

fn main() -> Result<(), NodeError> {
    let mut args = std::env::args().skip(1);
    let port = args
        .next()
        .map(|p| p.parse().expect("port"))
        .unwrap_or(8090);
    let seconds: u64 = args
        .next()
        .map(|s| s.parse().expect("seconds"))
        .unwrap_or(60);
    let mut viewer = Viewer::new(ViewerConfig {
        port,
        linger_s: 30.0,
        ..Default::default()
    })?;
    for i in 0..seconds * 20 {
        let (tracks, cloud, detections) = scene(i);
        viewer.push_cloud(&cloud);
        viewer.push_detections(&detections);
        viewer.push_tracks(&tracks);
        std::thread::sleep(Duration::from_millis(50));
    }
    viewer.end();
    Ok(())
}
