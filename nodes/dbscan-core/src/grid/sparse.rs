//! Exact DBSCAN on a grid of eps cells, pair by pair, for sparse clouds: small frames and
//! clouds whose cells mostly hold one or two points (radar frames, a LiDAR frame's
//! ground), where the eps/√3 grid's cell-level shortcuts rarely apply and its 25 runs
//! of cells per point are overhead.
//!
//! Cells have an edge a hair *over* eps ([`EDGE_MARGIN`]), so a point within eps of `p`
//! lies in the 3 × 3 × 3 cells around `p`'s. With keys `ix << (by + bz) | iy << bz | iz`
//! (one empty cell of padding on every side) and the points sorted by key, the
//! neighbour cells whose keys are *above* `p`'s cell's are 5 contiguous runs of sorted
//! points: the cells `iz ..= iz + 1` of `p`'s own column (from the point after `p`) and
//! the cells `iz − 1 ..= iz + 1` of the columns `(dx, dy)` = (0, 1), (1, −1), (1, 0),
//! (1, 1). So every pair within eps is found exactly once, from its lower sorted
//! position. Each run's bounds are `key + offset ± 1`, which only grow as the points are
//! visited in order: 9 forward-only cursors find all runs, no table, no search,
//! whatever the extent.
//!
//! Every candidate gets the one f32 test (`dx² + dy² + dz² ≤ eps²`; symmetric, since
//! `a − b = −(b − a)` exactly). Then, as in module `grid`: a point is core when its
//! neighbour count (itself included) reaches `min_pts`; clusters are the components of
//! core–core pairs (a union-find over points), numbered by their lowest-index core
//! point; a border point takes the lowest number among its core neighbours' clusters.
//!
//! The pairs are kept (4 bytes each) up to a budget ([`PAIR_BUDGET_PER_POINT`]); the
//! caller only comes here when the cell occupancy says the cloud is sparse
//! ([`layout`]'s estimate), and a cloud that still overflows the budget goes to the
//! eps/√3 grid. Buffers are kept per thread between calls (up to [`KEEP_BYTES`]), so a
//! stream of frames allocates only its results.

use super::cells::{MAX_CELLS_PER_AXIS, radix_sort_with};
use crate::dbscan::{Clustering, NOISE};
use std::cell::RefCell;

/// Cell edge = eps × (1 + this), computed in f64. A pair that passes the f32 test is at
/// most a few ulps (~3·10⁻⁷ relative) over eps apart on each axis, far below this margin,
/// which also dwarfs the rounding of the cell index (below 10⁻⁶ of a cell for indices
/// under 2³¹): two such points are never more than one cell apart on any axis.
const EDGE_MARGIN: f64 = 1e-5;

/// Empty cells on each side of every axis: the runs reach ±1 cell.
const PAD: u64 = 1;

/// At most this many pairs per point are kept, plus [`PAIR_BUDGET_BASE`]; a cloud with
/// more is dense, and goes to the eps/√3 grid.
const PAIR_BUDGET_PER_POINT: usize = 32;
const PAIR_BUDGET_BASE: usize = 1 << 14;

/// A thread keeps its buffers for the next call while they take at most this much.
const KEEP_BYTES: usize = 64 << 20;

/// Candidates tested at a time in runs of at least [`CHUNK_FROM`] (shorter ones, most
/// of a LiDAR frame's, one at a time: measured faster there).
const LANES: usize = 8;
const CHUNK_FROM: usize = 16;

/// The columns after a point's own in key order, as `(dx, dy)`.
const LATER_COLUMNS: [(i64, i64); 4] = [(0, 1), (1, -1), (1, 0), (1, 1)];

/// Why the sparse path gave up (the caller then runs the eps/√3 grid, or the tree).
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum GiveUp {
    /// The extent does not fit 64-bit keys (or an axis has more than 2³¹ cells).
    DoesNotFit,
    /// The points crowd their cells: the eps/√3 grid's shortcuts will pay.
    Dense,
}

/// Buffers reused between calls on one thread; their contents never carry over.
#[derive(Default)]
struct Scratch {
    keys: Vec<u64>,
    ids: Vec<u32>,
    keys_out: Vec<u64>,
    ids_out: Vec<u32>,
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    /// Neighbours other than itself, per sorted position.
    degree: Vec<u32>,
    /// Forward lists: the neighbours `j > k` of sorted position `k` are
    /// `later[later_start[k]..later_start[k + 1]]`.
    later: Vec<u32>,
    later_start: Vec<u32>,
    core: Vec<bool>,
    parent: Vec<u32>,
    /// Per input index: the root of its set if it is core.
    root_of: Vec<u32>,
    number: Vec<i32>,
    label: Vec<i32>,
}

impl Scratch {
    /// Sorts `ids` by the cell keys of their points (left in `keys`): the fields' bit
    /// offsets, or `None` if the extent does not fit a key.
    fn sort_ids(&mut self, scaled: &[[f32; 3]], eps: f32) -> Option<[u32; 3]> {
        let (shift, bits) = layout(scaled, &self.ids, eps, &mut self.keys)?;
        radix_sort_with(
            &mut self.keys,
            &mut self.ids,
            bits,
            &mut self.keys_out,
            &mut self.ids_out,
        );
        Some(shift)
    }

    fn bytes(&self) -> usize {
        8 * (self.keys.capacity() + self.keys_out.capacity())
            + 4 * (self.ids.capacity()
                + self.ids_out.capacity()
                + self.xs.capacity()
                + self.ys.capacity()
                + self.zs.capacity()
                + self.degree.capacity()
                + self.later.capacity()
                + self.later_start.capacity()
                + self.parent.capacity()
                + self.root_of.capacity()
                + self.number.capacity()
                + self.label.capacity())
            + self.core.capacity()
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// DBSCAN of `scaled` (z already scaled), the finite points listed in `finite`
/// (ascending, not empty). Callers guarantee eps in `grid::EPS_RANGE` and
/// `scaled.len() ≤ i32::MAX`.
pub(crate) fn dbscan(
    scaled: &[[f32; 3]],
    finite: &[u32],
    eps: f32,
    min_pts: usize,
    check_occupancy: bool,
) -> Result<Clustering, GiveUp> {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut scratch) => {
            let result = run(scaled, finite, eps, min_pts, check_occupancy, &mut scratch);
            if scratch.bytes() > KEEP_BYTES {
                *scratch = Scratch::default();
            }
            result
        }
        Err(_) => run(
            scaled,
            finite,
            eps,
            min_pts,
            check_occupancy,
            &mut Scratch::default(),
        ),
    })
}

fn run(
    scaled: &[[f32; 3]],
    finite: &[u32],
    eps: f32,
    min_pts: usize,
    check_occupancy: bool,
    s: &mut Scratch,
) -> Result<Clustering, GiveUp> {
    if check_occupancy && finite.len() >= SAMPLE_FROM {
        // Large clouds: the occupancy from a sample first, so that a crowded cloud
        // wastes only the sample's sort. A point's cellmates thin with the sample:
        // occupancy ≈ 1 + (sample occupancy − 1) / fraction.
        s.ids.clear();
        s.ids.extend(finite.iter().filter(|&&i| in_sample(i)));
        s.sort_ids(scaled, eps).ok_or(GiveUp::DoesNotFit)?;
        let fraction = s.ids.len() as f64 / finite.len() as f64;
        if s.ids.is_empty() || 1.0 + (occupancy(&s.keys) - 1.0) / fraction >= DENSE_FROM {
            return Err(GiveUp::Dense);
        }
    }
    s.ids.clear();
    s.ids.extend_from_slice(finite);
    let shift = s.sort_ids(scaled, eps).ok_or(GiveUp::DoesNotFit)?;
    let (keys, ids) = (&s.keys[..], &s.ids[..]);
    let m = ids.len();
    if check_occupancy && m < SAMPLE_FROM && occupancy(keys) >= DENSE_FROM {
        return Err(GiveUp::Dense);
    }
    for (d, column) in [&mut s.xs, &mut s.ys, &mut s.zs].into_iter().enumerate() {
        column.clear();
        column.extend(ids.iter().map(|&i| scaled[i as usize][d]));
    }
    let (xs, ys, zs) = (&s.xs[..], &s.ys[..], &s.zs[..]);
    let eps_squared = eps * eps;

    // Pass 1: every pair within eps, once, from its lower sorted position. Padding keeps
    // every key + offset ± 1 in range, with no borrow or carry between the fields.
    let offsets = LATER_COLUMNS.map(|(dx, dy)| ((dx << shift[0]) + (dy << shift[1])) as u64);
    let budget = PAIR_BUDGET_PER_POINT
        .saturating_mul(m)
        .saturating_add(PAIR_BUDGET_BASE)
        .min(u32::MAX as usize);
    s.degree.clear();
    s.degree.resize(m, 0);
    let degree = &mut s.degree[..];
    // Not cleared: every entry read is written first (the length only grows).
    let later = &mut s.later;
    let later_start = &mut s.later_start;
    later_start.clear();
    later_start.push(0);
    let (mut low, mut high, mut own_end) = ([0usize; 4], [0usize; 4], 0usize);
    // `later[..count]` holds the pairs; each candidate is written at `count` and kept
    // by advancing it (no branch on the outcome), so `later` runs ahead by a run.
    let mut count = 0usize;
    for k in 0..m {
        let key = keys[k];
        if k == 0 || key != keys[k - 1] {
            while own_end < m && keys[own_end] <= key + 1 {
                own_end += 1;
            }
            for c in 0..4 {
                let centre = key.wrapping_add(offsets[c]);
                while low[c] < m && keys[low[c]] < centre - 1 {
                    low[c] += 1;
                }
                high[c] = high[c].max(low[c]);
                while high[c] < m && keys[high[c]] <= centre + 1 {
                    high[c] += 1;
                }
            }
        }
        let p = [xs[k], ys[k], zs[k]];
        let first = count;
        let runs = [
            (k + 1, own_end),
            (low[0], high[0]),
            (low[1], high[1]),
            (low[2], high[2]),
            (low[3], high[3]),
        ];
        let candidates: usize = runs.iter().map(|&(a, b)| b - a).sum();
        if later.len() < count + candidates {
            later.resize((count + candidates).max(2 * later.len()).max(1024), 0);
        }
        // Slices, not the Vecs: stores through them cannot move the Vecs' buffers, so
        // their pointers stay in registers.
        let out = &mut later[..];
        for (a, b) in runs {
            // Whole chunks of LANES: the squared distances first (vectorised; the same
            // operations in the same order as one at a time), then the hits kept.
            let chunked = if b - a >= CHUNK_FROM {
                a + (b - a) / LANES * LANES
            } else {
                a
            };
            for j in (a..chunked).step_by(LANES) {
                let (x, y, z) = (&xs[j..j + LANES], &ys[j..j + LANES], &zs[j..j + LANES]);
                let d2: [f32; LANES] = std::array::from_fn(|l| {
                    let (dx, dy, dz) = (p[0] - x[l], p[1] - y[l], p[2] - z[l]);
                    dx * dx + dy * dy + dz * dz
                });
                if !d2.iter().fold(false, |any, &d| any | (d <= eps_squared)) {
                    continue;
                }
                for (l, (&d, deg)) in d2.iter().zip(&mut degree[j..j + LANES]).enumerate() {
                    let hit = d <= eps_squared;
                    out[count] = (j + l) as u32;
                    count += usize::from(hit);
                    *deg += u32::from(hit);
                }
            }
            let points = xs[chunked..b]
                .iter()
                .zip(&ys[chunked..b])
                .zip(&zs[chunked..b]);
            let rest = (chunked as u32..).zip(points.zip(&mut degree[chunked..b]));
            for (j, (((&x, &y), &z), d)) in rest {
                let (dx, dy, dz) = (p[0] - x, p[1] - y, p[2] - z);
                let hit = dx * dx + dy * dy + dz * dz <= eps_squared;
                out[count] = j;
                count += usize::from(hit);
                *d += u32::from(hit);
            }
        }
        degree[k] += (count - first) as u32;
        if count > budget {
            return Err(GiveUp::Dense);
        }
        later_start.push(count as u32);
    }

    // Core points (itself counted) and their components over core–core pairs.
    let later = &later[..];
    let later_start = &later_start[..];
    s.core.clear();
    s.core
        .extend(degree.iter().map(|&d| d as usize + 1 >= min_pts));
    let core = &s.core[..];
    s.parent.clear();
    s.parent.extend(0..m as u32);
    let parent = &mut s.parent[..];
    for k in (0..m).filter(|&k| core[k]) {
        let mut root = find(parent, k);
        for &j in &later[later_start[k] as usize..later_start[k + 1] as usize] {
            if core[j as usize] {
                let other = find(parent, j as usize);
                if other != root {
                    // The smaller index becomes the root (any rule would do).
                    let (low, high) = (root.min(other), root.max(other));
                    parent[high] = low as u32;
                    root = low;
                }
            }
        }
    }
    // Every parent is at most its child (roots are the smallest index of their set), so
    // one pass upwards points everything at its root.
    for k in 0..m {
        parent[k] = parent[parent[k] as usize];
    }
    // Clusters numbered by their lowest-index core point: core points in input order.
    const NONE: u32 = u32::MAX;
    s.root_of.clear();
    s.root_of.resize(scaled.len(), NONE);
    let root_of = &mut s.root_of[..];
    for (k, &i) in ids.iter().enumerate() {
        if core[k] {
            root_of[i as usize] = parent[k];
        }
    }
    s.number.clear();
    s.number.resize(m, NOISE);
    let number = &mut s.number[..];
    let mut n_clusters = 0;
    for &root in root_of.iter().filter(|&&r| r != NONE) {
        if number[root as usize] == NOISE {
            number[root as usize] = n_clusters as i32; // < n ≤ i32::MAX
            n_clusters += 1;
        }
    }
    s.label.clear();
    s.label.extend((0..m).map(|k| {
        if core[k] {
            number[parent[k] as usize]
        } else {
            i32::MAX
        }
    }));
    let label = &mut s.label[..];
    // A border point takes the lowest number among its core neighbours' clusters.
    for k in 0..m {
        for &j in &later[later_start[k] as usize..later_start[k + 1] as usize] {
            let j = j as usize;
            match (core[k], core[j]) {
                (true, false) => label[j] = label[j].min(label[k]),
                (false, true) => label[k] = label[k].min(label[j]),
                _ => {}
            }
        }
    }
    let n = scaled.len();
    let mut labels = vec![NOISE; n];
    let mut is_core = vec![false; n];
    for (k, &i) in ids.iter().enumerate() {
        if label[k] != i32::MAX {
            labels[i as usize] = label[k];
        }
        is_core[i as usize] = core[k];
    }
    Ok(Clustering {
        labels,
        n_clusters,
        core: is_core,
    })
}

/// The root of `x`'s set, halving the path on the way.
fn find(parent: &mut [u32], mut x: usize) -> usize {
    while parent[x] as usize != x {
        let grandparent = parent[parent[x] as usize];
        parent[x] = grandparent;
        x = grandparent as usize;
    }
    x
}

/// Mean over points of the number of points in their cell (Σ count² / n) from which the
/// cloud counts as dense. Each point's candidates are about 13.5 times its local
/// occupancy; where cells are crowded, the eps/√3 grid settles whole cells at once.
/// Measured (CPU time, `examples/time_file`): the sparse grid is 2× faster on the LiDAR
/// frames (occupancy 3.7 and 5.4) and 18 % faster on the 10 000-point indoor scene (9.3),
/// 1.3–1.7× slower on the blobs (15–17).
pub(crate) const DENSE_FROM: f64 = 12.0;

/// From this many points on, the occupancy is first estimated on a sample of about one
/// point in [`SAMPLE_ONE_IN`].
const SAMPLE_FROM: usize = 8192;
const SAMPLE_ONE_IN: u32 = 8;

/// Whether input point `i` is in the sample: a multiplicative hash of the index, so
/// that a regular input order (a lattice, a scan pattern) does not alias with it.
fn in_sample(i: u32) -> bool {
    i.wrapping_mul(0x9E37_79B1) >> (32 - SAMPLE_ONE_IN.trailing_zeros()) == 0
}

/// The mean over points of the number of points in their cell (Σ count² / n), from the
/// sorted `keys` (not empty).
fn occupancy(keys: &[u64]) -> f64 {
    let mut squares = 0u64;
    let mut run = 0u64;
    for (k, &key) in keys.iter().enumerate() {
        if k > 0 && key != keys[k - 1] {
            squares += run * run;
            run = 0;
        }
        run += 1;
    }
    squares += run * run;
    squares as f64 / keys.len() as f64
}

/// Fills `keys` with the unsorted cell keys of the `finite` points; returns the bit
/// offsets of the fields and the bits used in all, or `None` if the extent does not fit.
fn layout(
    points: &[[f32; 3]],
    finite: &[u32],
    eps: f32,
    keys: &mut Vec<u64>,
) -> Option<([u32; 3], u32)> {
    let edge = f64::from(eps) * (1.0 + EDGE_MARGIN);
    let inverse = 1.0 / edge;
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for &i in finite {
        let p = &points[i as usize];
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let lo = lo.map(f64::from);
    let mut bits = [0u32; 3];
    for d in 0..3 {
        let cells = ((f64::from(hi[d]) - lo[d]) * inverse).floor() + 1.0 + 2.0 * PAD as f64;
        if cells.is_nan() || cells > MAX_CELLS_PER_AXIS {
            return None;
        }
        bits[d] = (cells as u64).next_power_of_two().trailing_zeros();
    }
    let total_bits = bits.iter().sum::<u32>();
    if total_bits > 64 {
        return None;
    }
    let shift = [bits[1] + bits[2], bits[2], 0];
    keys.clear();
    keys.extend(finite.iter().map(|&i| {
        let p = &points[i as usize];
        (0..3).fold(0u64, |key, d| {
            // ≥ 0 (lo is the minimum) and < 2³¹ (checked above): the cast is exact.
            let index = ((f64::from(p[d]) - lo[d]) * inverse) as u64 + PAD;
            key | (index << shift[d])
        })
    }));
    Some((shift, total_bits))
}
