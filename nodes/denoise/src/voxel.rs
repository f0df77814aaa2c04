//! Stage 3: voxel-grid downsampling. One point per occupied voxel: the mean of x, y, z,
//! v and power of its points. Voxels are `floor(c / leaf)` per axis; outputs are ordered
//! by the index of each voxel's first point, so the result depends only on the input order.

use runtime_sdk::schemas::Point;
use rustc_hash::FxHashMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Voxels {
    pub centroids: Vec<Point>,
    /// Per input point: the index of its centroid.
    pub voxel_of: Vec<usize>,
}

/// `q.floor() as i64`, bit for bit (NaN → 0, saturating), without the libm call that
/// `floor` is on x86-64 without SSE4.1: truncate, then step down for negative fractions.
/// Exact: below 2⁵³ in magnitude `t as f64` is exact; above, `q` is already an integer.
pub fn floor_to_i64(q: f64) -> i64 {
    let t = q as i64;
    // Saturating: below i64::MIN, `t` is already i64::MIN.
    if (t as f64) > q {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// Bits per axis of a packed voxel key.
const PACKED_BITS: u32 = 21;

/// `key` in one u64 (21 bits per axis, offset to unsigned), if every axis fits.
fn pack(key: [i64; 3]) -> Option<u64> {
    let half = 1i64 << (PACKED_BITS - 1);
    let mut packed = 0u64;
    for k in key {
        if !(-half..half).contains(&k) {
            return None;
        }
        packed = (packed << PACKED_BITS) | (k + half) as u64;
    }
    Some(packed)
}

/// Downsample finite points. `leaf <= 0` (or NaN) leaves every point its own voxel.
pub fn downsample(points: &[Point], leaf: f32) -> Voxels {
    downsample_within(points, leaf, 0.0)
}

/// [`downsample`] only within `max_range` metres of the sensor horizontally (0 = all):
/// beyond, a spinning LiDAR's points are already sparser than the grid (a VLP-16 at 13 m:
/// 4.7 cm apart in a ring), so merging neighbours would only halve what a far person shows.
pub fn downsample_within(points: &[Point], leaf: f32, max_range: f32) -> Voxels {
    if leaf.is_nan() || leaf <= 0.0 {
        return Voxels {
            centroids: points.to_vec(),
            voxel_of: (0..points.len()).collect(),
        };
    }
    let leaf = leaf as f64;
    // Voxel key → centroid index. Keys that fit 21 bits per axis (±1e6 voxels: ±100 km at
    // 0.1 m) go in `narrow`, packed in one u64: 16-byte entries keep the table of a 100k-voxel
    // frame within L2, and the lookups are the stage's cost. Others go in `wide`.
    let mut narrow: FxHashMap<u64, usize> =
        FxHashMap::with_capacity_and_hasher(points.len() / 2, Default::default());
    let mut wide: FxHashMap<[i64; 3], usize> = FxHashMap::default();
    // Sums in f64: a voxel of many f32 points would otherwise lose digits.
    let mut sums: Vec<([f64; 5], usize)> = Vec::with_capacity(points.len());
    let mut voxel_of = Vec::with_capacity(points.len());
    let far = |p: &Point| max_range > 0.0 && p.x.hypot(p.y) > max_range;
    for p in points {
        if far(p) {
            voxel_of.push(sums.len());
            sums.push(([p.x, p.y, p.z, p.v, p.power].map(f64::from), 1));
            continue;
        }
        // `as` saturates, so huge coordinates share an edge voxel instead of panicking.
        let key = [p.x, p.y, p.z].map(|c| floor_to_i64(c as f64 / leaf));
        let next = sums.len();
        let i = match pack(key) {
            Some(packed) => *narrow.entry(packed).or_insert(next),
            None => *wide.entry(key).or_insert(next),
        };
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
            Point {
                x: mean(0),
                y: mean(1),
                z: mean(2),
                v: mean(3),
                power: mean(4),
            }
        })
        .collect();
    Voxels {
        centroids,
        voxel_of,
    }
}
