//! Measures candidate configs on the simulated dataset (radar-sim; by default the
//! paper's 210 scenarios × 360 frames, seed 1): the share of noise points (truth −1)
//! removed, the share of object points (truth >= 0) kept, and the points left per frame.
//!
//! cargo run --release -p node-denoise --example denoise_stats [-- <scenario> <seed>]

use node_denoise::Pipeline;
use node_denoise::{DenoiseConfig, OutlierMode};
use node_radar_sim::{SimConfig, Simulator};
use runtime_sdk::schemas::Point;

struct Frame {
    /// The scene type: `human`, `drone`, `front`, … (the scenario name's first part).
    scene: String,
    points: Vec<Point>,
    labels: Vec<i32>,
}

fn dataset(scenario: String, seed: u64) -> Result<Vec<Frame>, String> {
    let sim = Simulator::new(SimConfig {
        scenario,
        seed,
        ..SimConfig::default()
    })?;
    let frames = (0..sim.total_frames()).filter_map(|seq| sim.frame(seq));
    let scene = |name: &str| name.split('-').next().unwrap_or(name).to_string();
    Ok(frames
        .map(|f| Frame {
            scene: scene(&f.truth.scenario),
            points: f.cloud.points,
            labels: f.truth.point_labels,
        })
        .collect())
}

/// (share of noise removed, share of object points kept, mean points out per frame).
/// Frames run in dataset order through one pipeline, as the node sees them.
fn measure<'a>(config: &DenoiseConfig, frames: impl Iterator<Item = &'a Frame>) -> (f64, f64, f64) {
    let mut pipeline = Pipeline::new(config);
    let (mut noise, mut noise_removed, mut objects, mut objects_kept, mut out) =
        (0u64, 0u64, 0u64, 0u64, 0u64);
    let mut n_frames = 0u64;
    for frame in frames {
        n_frames += 1;
        let filtered = pipeline.run(&frame.points);
        out += filtered.points.len() as u64;
        for (kept, &label) in filtered.kept_as.iter().zip(&frame.labels) {
            if label >= 0 {
                objects += 1;
                objects_kept += kept.is_some() as u64;
            } else {
                noise += 1;
                noise_removed += kept.is_none() as u64;
            }
        }
    }
    let share = |part: u64, whole: u64| part as f64 / whole.max(1) as f64;
    (
        share(noise_removed, noise),
        share(objects_kept, objects),
        out as f64 / n_frames.max(1) as f64,
    )
}

fn candidates() -> Vec<(&'static str, DenoiseConfig)> {
    let defaults = DenoiseConfig::default();
    let gate = DenoiseConfig {
        clutter: false,
        outlier: OutlierMode::None,
        ..defaults.clone()
    };
    let radius = |radius: f32| DenoiseConfig {
        outlier: OutlierMode::Radius,
        radius,
        min_neighbours: 1,
        ..gate.clone()
    };
    let statistical = |k: usize, std_ratio: f32| DenoiseConfig {
        outlier: OutlierMode::Statistical,
        k,
        std_ratio,
        ..gate.clone()
    };
    vec![
        (
            "everything off (non-finite points only)",
            DenoiseConfig {
                gate: false,
                ..gate.clone()
            },
        ),
        ("gate", gate.clone()),
        (
            "gate + clutter",
            DenoiseConfig {
                clutter: true,
                ..gate.clone()
            },
        ),
        ("gate + radius 0.5 / 1", radius(0.5)),
        ("gate + radius 0.55 / 1", radius(0.55)),
        ("gate + radius 0.6 / 1", radius(0.6)),
        (
            "gate + radius 0.55 / 2",
            DenoiseConfig {
                min_neighbours: 2,
                ..radius(0.55)
            },
        ),
        ("gate + statistical k 4 / std 1.0", statistical(4, 1.0)),
        ("gate + statistical k 3 / std 0.25", statistical(3, 0.25)),
        ("gate + statistical k 3 / std 0", statistical(3, 0.0)),
        (
            "**defaults**: gate + clutter + radius 0.55 / 1",
            defaults.clone(),
        ),
        (
            "defaults + voxel 0.1",
            DenoiseConfig {
                voxel_leaf: 0.1,
                ..defaults.clone()
            },
        ),
        (
            "defaults + voxel 0.2",
            DenoiseConfig {
                voxel_leaf: 0.2,
                ..defaults
            },
        ),
    ]
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let scenario = args.next().unwrap_or_else(|| "paper".into());
    let seed = args
        .next()
        .map_or(Ok(1), |s| s.parse().map_err(|e| format!("seed `{s}`: {e}")))?;
    let frames = dataset(scenario.clone(), seed)?;
    let points: usize = frames.iter().map(|f| f.points.len()).sum();
    println!(
        "scenario {scenario}, seed {seed}: {} frames, {:.1} points per frame",
        frames.len(),
        points as f64 / frames.len().max(1) as f64
    );
    println!("| config | noise removed | object points kept | points out / frame |");
    println!("|---|---:|---:|---:|");
    for (name, config) in candidates() {
        config.validate()?;
        let (removed, kept, out) = measure(&config, frames.iter());
        println!(
            "| {name} | {:.1} % | {:.2} % | {out:.1} |",
            100.0 * removed,
            100.0 * kept
        );
    }
    // The defaults per scene type. Each scene's frames are contiguous, so the clutter
    // stage sees them in order, as in the whole run.
    println!(
        "\n| scene type (defaults) | noise removed | object points kept | points out / frame |"
    );
    println!("|---|---:|---:|---:|");
    let mut scenes: Vec<&str> = frames.iter().map(|f| f.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let (removed, kept, out) = measure(
            &DenoiseConfig::default(),
            frames.iter().filter(|f| f.scene == scene),
        );
        println!(
            "| {scene} | {:.1} % | {:.2} % | {out:.1} |",
            100.0 * removed,
            100.0 * kept
        );
    }
    Ok(())
}
