//! The inputs, all snapped to the 2⁻⁸ m grid (`scenes::snap_to_grid`) so that every
//! implementation's distance arithmetic is exact near eps: f32 or f64, `<` or `≤`.

use node_clustering::scenes::{self, TWO_PEOPLE};
use runtime_sdk::schemas::Point;

/// Voxel edge of the LiDAR frame's downsampled row (denoise's voxel stage), metres.
pub const LIDAR_VOXEL: f32 = 0.08;

pub struct Input {
    pub name: String,
    /// Inputs of one family differ only in size; a peer too slow on one is expected to be
    /// slower on the next (see `--skip-over`).
    pub family: &'static str,
    pub points: Vec<[f32; 3]>,
}

fn xyz(points: &[Point]) -> Vec<[f32; 3]> {
    points.iter().map(|p| [p.x, p.y, p.z]).collect()
}

/// Builds an input's points.
type MakePoints = Box<dyn Fn() -> Vec<[f32; 3]>>;

/// Every input with `min_points` to `max_points` points, smallest first within a family.
pub fn inputs(min_points: usize, max_points: usize) -> Vec<Input> {
    let sizes = [1_000, 10_000, 100_000, 1_000_000];
    let mut all: Vec<(String, &'static str, MakePoints)> = vec![
        ("radar frame, 2 people".into(), "radar-2", Box::new(|| scenes::radar_frame(&TWO_PEOPLE, 40, 20, 11))),
        ("radar frame, 8 people".into(), "radar-8", Box::new(|| scenes::radar_frame(&scenes::people(8), 60, 120, 12))),
    ];
    for n in &sizes[..3] {
        let n = *n;
        all.push((format!("scene {}k", n / 1000), "scene", Box::new(move || scenes::scene(n, 7))));
    }
    for n in sizes {
        let label = if n >= 1_000_000 { format!("blobs {}M", n / 1_000_000) } else { format!("blobs {}k", n / 1000) };
        all.push((label, "blobs", Box::new(move || scenes::blobs(n, 7))));
    }
    all.push(("LiDAR frame, raw".into(), "lidar-raw", Box::new(|| xyz(&node_lidar_seg::scene::bench_frame(1).points))));
    all.push((
        format!("LiDAR frame, {LIDAR_VOXEL} m voxels"),
        "lidar-voxel",
        Box::new(|| xyz(&node_denoise::voxel::downsample(&node_lidar_seg::scene::bench_frame(1).points, LIDAR_VOXEL).centroids)),
    ));
    all.into_iter()
        .filter_map(|(name, family, make)| {
            let mut points = make();
            (min_points..=max_points).contains(&points.len()).then(|| {
                scenes::snap_to_grid(&mut points);
                Input { name, family, points }
            })
        })
        .collect()
}
