//! Step 1: eps from the peaks of the 2-D and 3-D distance distributions.
//!
//! 2-D distances use (x, y); 3-D distances use (x, y, z · z_scale), the space DBSCAN
//! measures in, so eps3D is on the same scale as the eps it seeds. Non-finite points are
//! left out. A peak is the centre of the fullest histogram bin, ties going to the
//! smaller distance; a histogram with no sample yields no peak, and `eps_default` stands
//! in for it.

use super::params::{DistanceMode, DynamicDbscanParams};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;

/// Below this many points the pairwise nearest-neighbour scan is used instead of two
/// k-d trees. Measured at 100 points only (scan ≈ 19 µs, trees ≈ 40 µs); 256 is where
/// the O(n²) scan is expected to stop winning, not a measured crossover.
const BRUTE_FORCE_BELOW: usize = 256;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub peak_2d: Option<f32>,
    pub peak_3d: Option<f32>,
    /// The weighted combination (not yet clamped into `[eps_low, eps_high]`).
    pub eps: f32,
}

/// Step 1 on one frame; non-finite points are ignored.
pub fn estimate(points: &[[f32; 3]], params: &DynamicDbscanParams) -> Estimate {
    // (x, y) of `space` are the 2-D points: z_scale only touches z.
    let space: Vec<[f32; 3]> = finite(points)
        .map(|[x, y, z]| [x, y, z * params.z_scale])
        .collect();
    let mut flat_histogram = Histogram::new(params.bin_width, params.max_distance);
    let mut space_histogram = Histogram::new(params.bin_width, params.max_distance);
    match params.distances {
        DistanceMode::Nearest => {
            let (flat, spatial) = nearest_distances(&space);
            flat.into_iter().for_each(|d| flat_histogram.add(d));
            spatial.into_iter().for_each(|d| space_histogram.add(d));
        }
        // Streamed into the histograms: n(n−1)/2 distances need not be stored.
        DistanceMode::AllPairs => each_pair(&space, |_, _, flat, spatial| {
            flat_histogram.add(flat.sqrt());
            space_histogram.add(spatial.sqrt());
        }),
    }
    let (peak_2d, peak_3d) = (flat_histogram.peak(), space_histogram.peak());
    let eps = combine(
        peak_2d.unwrap_or(params.eps_default),
        peak_3d.unwrap_or(params.eps_default),
        params.alpha,
        params.beta,
    );
    Estimate {
        peak_2d,
        peak_3d,
        eps,
    }
}

/// Calls `f(i, j, squared 2-D, squared 3-D distance)` once per pair `i < j`; the 3-D
/// one reuses the 2-D sum, which halves the work of two separate passes.
fn each_pair(points: &[[f32; 3]], mut f: impl FnMut(usize, usize, f32, f32)) {
    for (i, p) in points.iter().enumerate() {
        for (j, q) in points.iter().enumerate().skip(i + 1) {
            let (dx, dy, dz) = (p[0] - q[0], p[1] - q[1], p[2] - q[2]);
            let flat = dx * dx + dy * dy;
            f(i, j, flat, flat + dz * dz);
        }
    }
}

/// `(α·eps2D + β·eps3D)/(α+β)`; the caller guarantees α, β ≥ 0 and α + β > 0.
pub fn combine(eps_2d: f32, eps_3d: f32, alpha: f32, beta: f32) -> f32 {
    (alpha * eps_2d + beta * eps_3d) / (alpha + beta)
}

fn finite(points: &[[f32; 3]]) -> impl Iterator<Item = [f32; 3]> + '_ {
    points
        .iter()
        .copied()
        .filter(|p| p.iter().all(|c| c.is_finite()))
}

fn squared_distance<const K: usize>(a: &[f32; K], b: &[f32; K]) -> f32 {
    a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum()
}

fn distance<const K: usize>(a: &[f32; K], b: &[f32; K]) -> f32 {
    squared_distance(a, b).sqrt()
}

/// Counts of `[0, max_distance]` split into `bin_width` bins (the last one may be
/// narrower); samples outside the range (and NaN) are ignored.
pub struct Histogram {
    bin_width: f32,
    max_distance: f32,
    counts: Vec<usize>,
}

impl Histogram {
    /// `max_distance / bin_width` is bounded by the parameters' validation.
    pub fn new(bin_width: f32, max_distance: f32) -> Self {
        let bins = ((max_distance / bin_width).ceil() as usize).max(1);
        Histogram {
            bin_width,
            max_distance,
            counts: vec![0; bins],
        }
    }

    pub fn add(&mut self, distance: f32) {
        if (0.0..=self.max_distance).contains(&distance) {
            let last = self.counts.len() - 1;
            self.counts[((distance / self.bin_width) as usize).min(last)] += 1;
        }
    }

    /// Centre of the fullest bin, `None` when empty.
    pub fn peak(&self) -> Option<f32> {
        // Strictly greater: on a tie the first (smaller-distance) bin stays.
        let (fullest, count) =
            self.counts.iter().enumerate().fold(
                (0, 0),
                |best, (i, &c)| if c > best.1 { (i, c) } else { best },
            );
        (count > 0).then(|| ((fullest as f32 + 0.5) * self.bin_width).min(self.max_distance))
    }
}

/// [`Histogram`] of `distances`, then its peak.
pub fn histogram_peak(distances: &[f32], bin_width: f32, max_distance: f32) -> Option<f32> {
    let mut histogram = Histogram::new(bin_width, max_distance);
    distances.iter().for_each(|&d| histogram.add(d));
    histogram.peak()
}

/// Each point's distance to its nearest other point (a duplicate counts, at 0), in 2-D
/// and in 3-D; empty for fewer than 2 points.
fn nearest_distances(space: &[[f32; 3]]) -> (Vec<f32>, Vec<f32>) {
    nearest_distances_with(space, space.len() >= BRUTE_FORCE_BELOW)
}

/// [`nearest_distances`] by pairwise scan or k-d trees (tested to agree).
pub(crate) fn nearest_distances_with(space: &[[f32; 3]], use_tree: bool) -> (Vec<f32>, Vec<f32>) {
    if space.len() < 2 {
        return (Vec::new(), Vec::new());
    }
    if !use_tree {
        // Compared squared; one square root per point.
        let (mut flat, mut spatial) = (
            vec![f32::INFINITY; space.len()],
            vec![f32::INFINITY; space.len()],
        );
        each_pair(space, |i, j, d2, d3| {
            flat[i] = flat[i].min(d2);
            flat[j] = flat[j].min(d2);
            spatial[i] = spatial[i].min(d3);
            spatial[j] = spatial[j].min(d3);
        });
        return (
            flat.into_iter().map(f32::sqrt).collect(),
            spatial.into_iter().map(f32::sqrt).collect(),
        );
    }
    let flat: Vec<[f32; 2]> = space.iter().map(|&[x, y, _]| [x, y]).collect();
    (tree_nearest(&flat), tree_nearest(space))
}

fn tree_nearest<const K: usize>(points: &[[f32; K]]) -> Vec<f32> {
    let tree: ImmutableKdTree<f32, K> = ImmutableKdTree::new_from_slice(points);
    let two = NonZero::<usize>::MIN.saturating_add(1);
    (0..points.len())
        .map(|i| {
            // The two nearest include the point itself (or an identical twin: same distance).
            let hits = tree.nearest_n::<SquaredEuclidean>(&points[i], two);
            let other = hits.iter().find(|h| h.item as usize != i).or(hits.last());
            other.map_or(f32::INFINITY, |h| {
                distance(&points[i], &points[h.item as usize])
            })
        })
        .collect()
}
