//! `cargo run --release -p node-lidar-seg --example bench_frame -- FRAME.bin [RUNS]`
//!
//! Times voxel (denoise's, 0.1 m) → ground-ransac → euclidean-cluster on a KITTI `.bin`
//! frame, without criterion, and prints one line in the format bench/lidar-open3d/bench.py
//! prints for open3d: per-stage medians over RUNS (default 20) runs, and the median of
//! the whole pipeline's time.

use runtime_sdk::schemas::Point;
use std::time::Instant;

#[path = "../benches/common/mod.rs"]
mod common;

/// KITTI layout: 16 bytes per point. A length that is not a multiple is an error naming
/// the offset of the incomplete record.
fn load(path: &str) -> Result<Vec<Point>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    if bytes.len() % 16 != 0 {
        return Err(format!(
            "{path}: {} bytes, not a multiple of 16; incomplete point at byte offset {}",
            bytes.len(),
            bytes.len() / 16 * 16
        ));
    }
    let f = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    Ok(bytes
        .chunks_exact(16)
        .map(|r| Point {
            x: f(&r[0..]),
            y: f(&r[4..]),
            z: f(&r[8..]),
            v: 0.0,
            power: f(&r[12..]),
        })
        .collect())
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        return Err("usage: bench_frame FRAME.bin [RUNS (default 20)]".into());
    };
    let runs = match args.get(1) {
        Some(s) => s
            .parse::<usize>()
            .ok()
            .filter(|&r| r > 0)
            .ok_or_else(|| format!("RUNS `{s}`: want a count >= 1"))?,
        None => 20,
    };
    let points = load(path)?;
    let (mut voxel, mut ground, mut cluster, mut total) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut sizes = (0, 0, 0);
    // One untimed run first (page faults, allocator warm-up), as bench.py does for open3d.
    for run in 0..=runs {
        let t0 = Instant::now();
        let centroids = common::voxel(&points);
        let t1 = Instant::now();
        let non_ground = common::ground(&centroids);
        let t2 = Instant::now();
        let clusters = common::cluster(&non_ground);
        let (v, g, c, all) = (
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            ms_since(t2),
            ms_since(t0),
        );
        if run > 0 {
            voxel.push(v);
            ground.push(g);
            cluster.push(c);
            total.push(all);
        }
        sizes = (centroids.len(), non_ground.len(), clusters.n_clusters);
    }
    println!(
        "rust-node-lidar-seg points={} voxels={} non_ground={} clusters={} runs={runs} voxel_ms={:.2} ground_ms={:.2} cluster_ms={:.2} total_ms={:.2}",
        points.len(),
        sizes.0,
        sizes.1,
        sizes.2,
        median(voxel),
        median(ground),
        median(cluster),
        median(total)
    );
    Ok(())
}
