//! Seeded random point clouds for benchmarks and cross-checks (cargo feature `scenes`).
//!
//! One generator for the criterion benches (`benches/`), the scikit-learn label test
//! (`tests/sklearn_labels.rs`) and the side-by-side comparison with other DBSCAN
//! implementations (`bench/clustering-peers/`), so that all of them measure and check
//! the same inputs. Everything is deterministic in `(size, seed)`: ChaCha8 streams,
//! stable across platforms.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// The indoor tracking volume the scenes fill: x, y, z extents in metres.
pub const BOX: [f32; 3] = [7.0, 5.0, 3.0];

/// Person-sized Gaussian blobs in a [`scene`].
pub const SCENE_BLOBS: usize = 5;

/// Fraction of a [`scene`]'s points that are uniform clutter.
pub const SCENE_CLUTTER: f64 = 0.2;

/// `n` points: [`SCENE_BLOBS`] Gaussian blobs (σ 0.25 m across, 0.5 m tall, roughly a
/// person; centres uniform in [`BOX`] shrunk by 0.5 m), points assigned to blobs round
/// robin, and each point replaced with probability [`SCENE_CLUTTER`] by a uniform point
/// of [`BOX`]. Blobs get denser with `n` (at 100 000 points, about a thousand neighbours
/// within 0.2 m at their centres).
pub fn scene(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let centres: Vec<[f32; 3]> = (0..SCENE_BLOBS)
        .map(|_| BOX.map(|side| rng.random_range(0.5..side - 0.5)))
        .collect();
    let (across, tall) = (
        Normal::new(0.0f32, 0.25).expect("σ > 0"),
        Normal::new(0.0f32, 0.5).expect("σ > 0"),
    );
    (0..n)
        .map(|i| {
            if rng.random_bool(SCENE_CLUTTER) {
                BOX.map(|side| rng.random_range(0.0..side))
            } else {
                let c = centres[i % SCENE_BLOBS];
                [
                    c[0] + across.sample(&mut rng),
                    c[1] + across.sample(&mut rng),
                    c[2] + tall.sample(&mut rng),
                ]
            }
        })
        .collect()
}

/// Side of the cube a [`blobs`] scene fills (m).
pub const BLOBS_BOX: f32 = 20.0;

/// Points per blob of a [`blobs`] scene, on average.
pub const BLOB_POINTS: usize = 100;

/// `n` points that keep their density as `n` grows (unlike [`scene`], whose blobs get
/// denser): `n / BLOB_POINTS` (at least 1) Gaussian blobs of σ 8 cm, centres uniform in
/// a [`BLOBS_BOX`] cube, each point of a blob chosen at random, and 10 % of the points
/// uniform noise in the cube. At eps 0.2 a blob is one cluster and most noise is noise,
/// at every size, so the cost per point stays comparable from 1 000 to 1 000 000 points.
pub fn blobs(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let centres: Vec<[f32; 3]> = (0..(n / BLOB_POINTS).max(1))
        .map(|_| [0; 3].map(|_| rng.random_range(0.0..BLOBS_BOX)))
        .collect();
    let spread = Normal::new(0.0f32, 0.08).expect("σ > 0");
    (0..n)
        .map(|_| {
            if rng.random_bool(0.1) {
                [0; 3].map(|_| rng.random_range(0.0..BLOBS_BOX))
            } else {
                centres[rng.random_range(0..centres.len())].map(|c| c + spread.sample(&mut rng))
            }
        })
        .collect()
}

/// Centres of the two people of the 100-point [`radar_frame`] the dynamic-dbscan bench uses.
pub const TWO_PEOPLE: [[f32; 3]; 2] = [[2.0, 2.0, 1.0], [4.5, 3.0, 1.0]];

/// A radar-like frame: `per_person` points around each centre (σ 0.15 m across, 0.4 m
/// tall), in order, then `clutter` uniform points of [`BOX`].
/// `radar_frame(&TWO_PEOPLE, 40, 20, seed)` is the dynamic-dbscan bench's 100-point frame.
pub fn radar_frame(
    centres: &[[f32; 3]],
    per_person: usize,
    clutter: usize,
    seed: u64,
) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (across, tall) = (
        Normal::new(0.0f32, 0.15).expect("σ > 0"),
        Normal::new(0.0f32, 0.4).expect("σ > 0"),
    );
    let mut points = Vec::with_capacity(centres.len() * per_person + clutter);
    for centre in centres {
        for _ in 0..per_person {
            let jitter = [
                across.sample(&mut rng),
                across.sample(&mut rng),
                tall.sample(&mut rng),
            ];
            points.push([
                centre[0] + jitter[0],
                centre[1] + jitter[1],
                centre[2] + jitter[2],
            ]);
        }
    }
    points.extend((0..clutter).map(|_| BOX.map(|side| rng.random_range(0.0..side))));
    points
}

/// `count` people spread over [`BOX`]: centres on a grid of columns 1.4 m apart, rows
/// 1.6 m apart, at 1 m height (for busier [`radar_frame`]s).
pub fn people(count: usize) -> Vec<[f32; 3]> {
    (0..count)
        .map(|k| {
            [
                1.0 + 1.4 * (k % 4) as f32,
                1.0 + 1.6 * (k / 4 % 3) as f32,
                1.0,
            ]
        })
        .collect()
}

/// Grid step of [`snap_to_grid`]: 2⁻⁸ m ≈ 3.9 mm, a tenth of a typical radar range cell.
pub const GRID: f32 = 1.0 / 256.0;

/// Rounds every coordinate to a multiple of [`GRID`].
///
/// For cross-checks against implementations that compute distances differently (in
/// `f64`, through `√`, with `<` instead of `≤`): on the grid, coordinate differences and
/// squared distances of points less than 16 m apart are exact in `f32` and `f64` alike
/// (multiples of 2⁻¹⁶ below 2⁸), so every implementation sees the same neighbourhoods.
/// With an eps whose square is not a multiple of 2⁻¹⁶ (0.2: 0.04 · 2¹⁶ = 2621.44), no
/// pair is closer than 6.7 · 10⁻⁶ m² in squared distance (1.7 · 10⁻⁵ m in distance) to
/// the boundary, far beyond any rounding in tree bounds, so `<` and `≤` agree too. With
/// eps a multiple of [`GRID`] (0.25), pairs at exactly eps exist and are exact.
pub fn snap_to_grid(points: &mut [[f32; 3]]) {
    for p in points {
        *p = p.map(|c| (c / GRID).round() * GRID);
    }
}
