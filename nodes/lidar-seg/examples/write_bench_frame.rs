//! `cargo run --release -p node-lidar-seg --example write_bench_frame -- out.bin [seed]`
//!
//! Writes the seeded 120k-point benchmark frame as a KITTI velodyne `.bin` (little-endian
//! f32 x, y, z, intensity per point), for bench/lidar-open3d.

use node_lidar_seg::scene::{bench_frame, to_kitti_bin};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        return Err("usage: write_bench_frame OUT.bin [SEED (default 1)]".into());
    };
    let seed = match args.get(1) {
        Some(s) => s.parse::<u64>().map_err(|e| format!("seed `{s}`: {e}"))?,
        None => 1,
    };
    let frame = bench_frame(seed);
    std::fs::write(path, to_kitti_bin(&frame.points)).map_err(|e| format!("{path}: {e}"))?;
    eprintln!("{path}: {} points, seed {seed}", frame.points.len());
    Ok(())
}
