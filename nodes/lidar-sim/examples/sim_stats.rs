//! Points and time per frame, per scenario, for the README's measured tables.
//!
//! `cargo run --release -p node-lidar-sim --example sim_stats [-- <frames> <seed> [outdoor]]`
//!
//! Without `outdoor`: the 15 room scenarios on the VLP-16 defaults and the dense bench
//! frame. With it: the outdoor scenarios on a VLP-16 (0.2°) and an HDL-64 (0.17°).

use node_lidar_sim::{LidarSimConfig, Simulator, bench_config};
use runtime_sdk::schemas::Class;
use std::time::Instant;

/// One row per scenario of `sim`, then the mean over all of them.
fn table(sim: &Simulator, frames: u64) -> Result<(), String> {
    println!(
        "| scenario | people / negatives | points / frame | person points / frame / person (min–max) | ms / frame |"
    );
    println!("|---|---:|---:|---:|---:|");
    let (mut all_points, mut all_secs, mut n) = (0usize, 0f64, 0u64);
    for (s, (_, scenario)) in sim.scenarios().iter().enumerate() {
        let (mut points, mut secs) = (0usize, 0f64);
        let mut per_person: Vec<usize> = Vec::new();
        let (mut humans, mut negatives) = (0, 0);
        for k in 0..frames {
            let start = Instant::now();
            let frame = sim
                .frame(s as u64 * frames + k)
                .ok_or("frame past the end")?;
            secs += start.elapsed().as_secs_f64();
            points += frame.cloud.points.len();
            humans = 0;
            negatives = 0;
            for object in &frame.truth.objects {
                if object.class != Class::Human {
                    negatives += 1;
                    continue;
                }
                humans += 1;
                per_person.push(
                    frame
                        .truth
                        .point_labels
                        .iter()
                        .filter(|&&l| l == object.id as i32)
                        .count(),
                );
            }
        }
        let mean = per_person.iter().sum::<usize>() as f64 / per_person.len().max(1) as f64;
        let (lo, hi) = (
            per_person.iter().min().copied().unwrap_or(0),
            per_person.iter().max().copied().unwrap_or(0),
        );
        println!(
            "| `{}` | {humans} / {negatives} | {:.0} | {mean:.0} ({lo}–{hi}) | {:.2} |",
            scenario.name,
            points as f64 / frames as f64,
            secs * 1e3 / frames as f64
        );
        all_points += points;
        all_secs += secs;
        n += frames;
    }
    println!(
        "| all | | {:.0} | | {:.2} |",
        all_points as f64 / n as f64,
        all_secs * 1e3 / n as f64
    );
    Ok(())
}

/// Simulates `config` and prints the heading made from its rays a frame, then its table.
fn headed_table(
    config: LidarSimConfig,
    heading: impl FnOnce(usize) -> String,
) -> Result<(), String> {
    let frames = config.frames;
    let sim = Simulator::new(config)?;
    println!("{}", heading(sim.lidar().rays()));
    table(&sim, frames)
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let frames: u64 = args.next().map_or(Ok(50), |a| {
        a.parse().map_err(|e| format!("frames `{a}`: {e}"))
    })?;
    let seed: u64 = args
        .next()
        .map_or(Ok(1), |a| a.parse().map_err(|e| format!("seed `{a}`: {e}")))?;
    if args.next().as_deref() == Some("outdoor") {
        for (preset, resolution) in [("vlp16", 0.2), ("hdl64", 0.17)] {
            let config = LidarSimConfig {
                scenario: "outdoor".into(),
                frames,
                seed,
                preset: Some(preset.into()),
                azimuth_resolution_deg: resolution,
                sensor_height: 1.73,
                ..LidarSimConfig::default()
            };
            headed_table(config, |rays| {
                format!(
                    "\n{preset} at {resolution}°, sensor at 1.73 m, {frames} frames per scenario, seed {seed}, {rays} rays a frame\n"
                )
            })?;
        }
        return Ok(());
    }
    let config = LidarSimConfig {
        scenario: "all".into(),
        frames,
        seed,
        ..LidarSimConfig::default()
    };
    headed_table(config, |rays| {
        format!("VLP-16 defaults, {frames} frames per scenario, seed {seed}, {rays} rays a frame")
    })?;

    let dense = Simulator::new(LidarSimConfig {
        frames: 10,
        ..bench_config(seed)
    })?;
    let start = Instant::now();
    let mut points = 0;
    for k in 0..10 {
        points += dense
            .frame(k)
            .ok_or("frame past the end")?
            .cloud
            .points
            .len();
    }
    println!(
        "bench_config: {} rays, {:.0} points / frame, {:.2} ms / frame",
        dense.lidar().rays(),
        points as f64 / 10.0,
        start.elapsed().as_secs_f64() * 1e3 / 10.0
    );
    Ok(())
}
