//! Stage 3: voxel-grid downsampling. One point per occupied voxel: the mean of x, y, z,
//! v and power of its points. Voxels are `floor(c / leaf)` per axis; outputs are ordered
//! by the index of each voxel's first point, so the result depends only on the input order.

use runtime_sdk::schemas::Point;
use std::collections::HashMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Voxels {
    pub centroids: Vec<Point>,
    /// Per input point: the index of its centroid.
    pub voxel_of: Vec<usize>,
}

/// Downsample finite points. `leaf <= 0` (or NaN) leaves every point its own voxel.
pub fn downsample(points: &[Point], leaf: f32) -> Voxels {
    if leaf.is_nan() || leaf <= 0.0 {
        return Voxels { centroids: points.to_vec(), voxel_of: (0..points.len()).collect() };
    }
    let leaf = leaf as f64;
    let mut index: HashMap<[i64; 3], usize> = HashMap::new();
    // Sums in f64: a voxel of many f32 points would otherwise lose digits.
    let mut sums: Vec<([f64; 5], usize)> = Vec::new();
    let mut voxel_of = Vec::with_capacity(points.len());
    for p in points {
        // `as` saturates, so huge coordinates share an edge voxel instead of panicking.
        let key = [p.x, p.y, p.z].map(|c| (c as f64 / leaf).floor() as i64);
        let next = sums.len();
        let i = *index.entry(key).or_insert(next);
        if i == next {
            sums.push(([0.0; 5], 0));
        }
        let (sum, n) = &mut sums[i];
        for (s, c) in sum.iter_mut().zip([p.x, p.y, p.z, p.v, p.power]) {
            *s += c as f64;
        }
        *n += 1;
        voxel_of.push(i);
    }
    let centroids = sums
        .iter()
        .map(|(s, n)| {
            let mean = |k: usize| (s[k] / *n as f64) as f32;
            Point { x: mean(0), y: mean(1), z: mean(2), v: mean(3), power: mean(4) }
        })
        .collect();
    Voxels { centroids, voxel_of }
}
