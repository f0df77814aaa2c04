//! `cargo run --release -p node-hdbscan --example measure -- [frames per scenario, default 360] [--grid]`
//!
//! Share of simulated frames (all 220 scenarios) whose number of clusters equals the
//! number of true objects (distinct truth labels >= 0), for the defaults or a small grid.

use node_hdbscan::{HdbscanParams, hdbscan};
use node_radar_sim::{SimConfig, Simulator};
use std::collections::BTreeSet;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let frames = args.iter().find_map(|a| a.parse().ok()).unwrap_or(360);
    let sim = Simulator::new(SimConfig {
        scenario: "all".into(),
        frames,
        ..SimConfig::default()
    })?;
    let data: Vec<(Vec<[f32; 3]>, usize)> = (0..sim.total_frames())
        .filter_map(|seq| sim.frame(seq))
        .map(|f| {
            let objects = f
                .truth
                .point_labels
                .iter()
                .filter(|&&l| l >= 0)
                .collect::<BTreeSet<_>>()
                .len();
            (
                f.cloud.points.iter().map(|p| [p.x, p.y, p.z]).collect(),
                objects,
            )
        })
        .collect();
    let points: usize = data.iter().map(|(p, _)| p.len()).sum();
    println!(
        "{} frames, {:.1} points per frame",
        data.len(),
        points as f64 / data.len() as f64
    );
    let mut configs = vec![HdbscanParams::default()];
    if args.iter().any(|a| a == "--grid") {
        for min_cluster_size in [3, 4, 5, 6, 8] {
            for min_samples in [Some(2), Some(3), None] {
                for z_scale in [1.0, 0.5] {
                    for allow_single_cluster in [true, false] {
                        for cluster_selection_epsilon in [0.0, 0.3] {
                            configs.push(HdbscanParams {
                                min_cluster_size,
                                min_samples,
                                z_scale,
                                allow_single_cluster,
                                cluster_selection_epsilon,
                            });
                        }
                    }
                }
            }
        }
    }
    for params in &configs {
        // Frames and right frames by number of true objects (0, 1, 2, 3+).
        let (mut frames_by, mut right_by) = ([0usize; 4], [0usize; 4]);
        for (cloud, objects) in &data {
            let k = (*objects).min(3);
            frames_by[k] += 1;
            right_by[k] += usize::from(hdbscan(cloud, params)?.n_clusters == *objects);
        }
        let share = |a: usize, b: usize| 100.0 * a as f64 / b.max(1) as f64;
        let by: Vec<String> = (0..4)
            .map(|k| {
                format!(
                    "{k}: {:.1} % of {}",
                    share(right_by[k], frames_by[k]),
                    frames_by[k]
                )
            })
            .collect();
        println!(
            "{:5.1} % right (by objects {})  {params:?}",
            share(right_by.iter().sum(), data.len()),
            by.join(", ")
        );
    }
    Ok(())
}
