//! Exact DBSCAN on a uniform grid (Gunawan 2013; Gan & Tao 2015), for large clouds.
//!
//! Space is cut into cubes of edge eps/√3 (a hair less, see `cells`), so that any two
//! points of one cell are within eps of each other. Hence:
//! - a cell holding ≥ `min_pts` points is all core, with no distance computed;
//! - all core points of a cell belong to one cluster, so connectivity is a union-find
//!   over *cells*: two neighbouring cells are joined when some core point of one is
//!   within eps of some core point of the other (a scan that stops at the first hit);
//! - a point within eps of `p` lies in one of the 5 × 5 × 5 cells around `p`'s, which
//!   the sorted key layout of `cells` presents as 25 contiguous runs of points.
//!
//! Labels are the same as the other paths' (module `dbscan`'s rules): every membership
//! test is the same f32 `dx² + dy² + dz² ≤ eps²` on the same scaled coordinates, and
//! the shortcuts above only skip tests whose outcome is certain. Clusters are numbered by
//! their lowest-index core point, a border point takes the lowest number among the
//! clusters with a core point within eps of it. Nothing is allocated per point.
//!
//! Where the cells would mostly hold one or two points, none of these shortcuts applies
//! and the 25 runs per point are pure overhead: [`Layout::Auto`] then takes module
//! `sparse` (cells of eps, each pair tested once) instead, on the occupancy of its
//! cells (`sparse::DENSE_FROM`), except for min_pts 1, where every cell is all core.

mod block;
mod cells;
mod parallel;
mod sparse;

#[cfg(test)]
pub(crate) use cells::tests::uses_table;
#[cfg(test)]
pub(crate) use sparse::{GiveUp, dbscan as sparse_dbscan};

use crate::dbscan::{Clustering, NOISE};
use cells::Cells;
use rayon::prelude::*;

/// eps outside this range goes to the k-d tree: below it eps² is no longer a normal f32
/// (the rounding argument of `cells` needs one), above it distances between cells could
/// overflow.
const EPS_RANGE: std::ops::RangeInclusive<f32> = 1e-15..=1e15;

/// DBSCAN of `scaled` (z already multiplied by `z_scale`); `None` when the grid cannot
/// hold these points (eps out of [`EPS_RANGE`], or an extent too large for 64-bit cell
/// keys), and the caller should use another path. `scaled.len() ≤ i32::MAX`.
pub(crate) fn dbscan(
    scaled: &[[f32; 3]],
    eps: f32,
    min_pts: usize,
    layout: Layout,
) -> Option<Clustering> {
    run(scaled, eps, min_pts, Some(layout))
}

/// Which cells [`dbscan`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Layout {
    /// Cells of eps (module `sparse`) where they hold few points each, else eps/√3.
    Auto,
    /// Cells of eps whatever the occupancy (eps/√3 only if the pairs overflow their
    /// budget).
    Sparse,
    /// Cells of eps/√3.
    Dense,
}

/// [`dbscan`] with the per-cell phases on the current rayon pool (call it inside
/// `ThreadPool::install`). The same tests on the same cells, so the same labels: only
/// the order in which cells are visited changes, and no result depends on it (core
/// flags and cell connections are per cell, union-find ends in the same partition,
/// numbering and the border rule stay in input order).
pub(crate) fn dbscan_parallel(scaled: &[[f32; 3]], eps: f32, min_pts: usize) -> Option<Clustering> {
    run(scaled, eps, min_pts, None)
}

/// `layout`: `None` for the parallel path (eps/√3 cells only).
fn run(
    scaled: &[[f32; 3]],
    eps: f32,
    min_pts: usize,
    layout: Option<Layout>,
) -> Option<Clustering> {
    let parallel = layout.is_none();
    if !EPS_RANGE.contains(&eps) {
        return None;
    }
    let is_finite = |i: &u32| scaled[*i as usize].iter().all(|c| c.is_finite());
    let finite: Vec<u32> = if parallel {
        (0..scaled.len() as u32)
            .into_par_iter()
            .filter(is_finite)
            .collect()
    } else {
        (0..scaled.len() as u32).filter(is_finite).collect()
    };
    if finite.is_empty() {
        let n = scaled.len();
        return Some(Clustering {
            labels: vec![NOISE; n],
            n_clusters: 0,
            core: vec![false; n],
        });
    }
    let sparse = match layout {
        // min_pts 1 (connected components, `euclidean-cluster`): every point is core, so
        // the eps/√3 grid links whole cells on their first close pair, where the sparse
        // grid would test and keep every pair (the lidar-seg bench frame's 22,272
        // non-ground points at 0.3 m: 4.0 ms against 6.9 ms).
        Some(Layout::Auto) if min_pts <= 1 => None,
        Some(Layout::Auto) => Some(true),
        Some(Layout::Sparse) => Some(false),
        Some(Layout::Dense) | None => None,
    };
    if let Some(check_occupancy) = sparse {
        // On giving up (crowded cells, or an extent too large for its keys, which the
        // eps/√3 grid then finds too) the eps/√3 grid takes over.
        if let Ok(clustering) = sparse::dbscan(scaled, &finite, eps, min_pts, check_occupancy) {
            return Some(clustering);
        }
    }
    let mut cells = Cells::new(scaled, &finite, eps, parallel)?;
    let eps_squared = eps * eps;
    let (core_count, mut components) = if parallel {
        let core_count = parallel::sort_core_points_first(&mut cells, eps_squared, min_pts);
        let components = parallel::connect_core_cells(&cells, &core_count, eps_squared);
        (core_count, components)
    } else {
        let core_count = sort_core_points_first(&mut cells, eps_squared, min_pts);
        let mut components = UnionFind::new(cells.len());
        connect_core_cells(&cells, &core_count, eps_squared, &mut components);
        (core_count, components)
    };

    // Number the clusters by their lowest-index core point: visit core points in input
    // order. Sequential on every path: it is what fixes scikit-learn's numbering.
    let n = scaled.len();
    let mut core = vec![false; n];
    let mut cell_of = vec![0u32; n];
    for (c, &cores) in core_count.iter().enumerate() {
        let points = cells.points(c);
        for &i in &cells.ids[points.start..points.start + cores as usize] {
            core[i as usize] = true;
            cell_of[i as usize] = c as u32;
        }
    }
    let mut number = vec![NOISE; cells.len()];
    let mut labels = vec![NOISE; n];
    let mut n_clusters = 0;
    for i in (0..n).filter(|&i| core[i]) {
        let root = components.find(cell_of[i] as usize);
        if number[root] == NOISE {
            number[root] = n_clusters as i32; // < n ≤ i32::MAX
            n_clusters += 1;
        }
        labels[i] = number[root];
    }
    let cell_label: Vec<i32> = (0..cells.len())
        .map(|c| {
            if core_count[c] > 0 {
                number[components.find(c)]
            } else {
                NOISE
            }
        })
        .collect();
    if parallel {
        parallel::label_borders(&cells, &core_count, &cell_label, eps_squared, &mut labels);
    } else {
        label_borders(&cells, &core_count, &cell_label, eps_squared, &mut labels);
    }
    Some(Clustering {
        labels,
        n_clusters,
        core,
    })
}

/// Decides which points are core and moves them to the front of their cell; returns
/// each cell's number of core points.
fn sort_core_points_first(cells: &mut Cells, eps_squared: f32, min_pts: usize) -> Vec<u32> {
    let mut core_count = vec![0u32; cells.len()];
    let mut is_core = Vec::with_capacity(min_pts); // a sparse cell has < min_pts points
    for (c, cores) in core_count.iter_mut().enumerate() {
        let own = cells.points(c);
        if own.len() >= min_pts {
            *cores = own.len() as u32; // all within eps of each other
            continue;
        }
        is_core.clear();
        is_core.extend(own.map(|k| is_core_point(cells, c, k, eps_squared, min_pts)));
        *cores = cells.partition(c, &is_core);
    }
    core_count
}

/// Whether the point at sorted position `k` of sparse cell `c` has `min_pts` points
/// within eps (nearest columns first, stopping at `min_pts`).
#[inline]
fn is_core_point(cells: &Cells, c: usize, k: usize, eps_squared: f32, min_pts: usize) -> bool {
    let p = [cells.xs[k], cells.ys[k], cells.zs[k]];
    let mut count = 0;
    for &run in cells.block(c) {
        count += count_within(cells, &p, cells.run_points(run), eps_squared);
        if count >= min_pts {
            return true;
        }
    }
    false
}

/// Points at sorted positions `range` within eps of `p` (the same test as everywhere:
/// `dx² + dy² + dz² ≤ eps²`, summed in that order). Branch-free, so it vectorises.
fn count_within(
    cells: &Cells,
    p: &[f32; 3],
    range: std::ops::Range<usize>,
    eps_squared: f32,
) -> usize {
    let (xs, ys, zs) = (
        &cells.xs[range.clone()],
        &cells.ys[range.clone()],
        &cells.zs[range],
    );
    let mut count = 0u32;
    for ((&x, &y), &z) in xs.iter().zip(ys).zip(zs) {
        let (dx, dy, dz) = (p[0] - x, p[1] - y, p[2] - z);
        count += u32::from(dx * dx + dy * dy + dz * dz <= eps_squared);
    }
    count as usize
}

/// Whether some point at sorted positions `range` is within eps of `p`.
fn any_within(
    cells: &Cells,
    p: &[f32; 3],
    range: std::ops::Range<usize>,
    eps_squared: f32,
) -> bool {
    let within = |k: usize| {
        let (dx, dy, dz) = (p[0] - cells.xs[k], p[1] - cells.ys[k], p[2] - cells.zs[k]);
        dx * dx + dy * dy + dz * dz <= eps_squared
    };
    // Most cells hold a few points: a plain loop. Longer runs in chunks of 16, one vector
    // compare per chunk and an early exit between chunks.
    const CHUNK: usize = 16;
    if range.len() < CHUNK {
        return range.into_iter().any(within);
    }
    let (xs, ys, zs) = (
        &cells.xs[range.clone()],
        &cells.ys[range.clone()],
        &cells.zs[range],
    );
    xs.chunks(CHUNK)
        .zip(ys.chunks(CHUNK))
        .zip(zs.chunks(CHUNK))
        .any(|((xs, ys), zs)| {
            xs.iter()
                .zip(ys)
                .zip(zs)
                .fold(false, |any, ((&x, &y), &z)| {
                    let (dx, dy, dz) = (p[0] - x, p[1] - y, p[2] - z);
                    any | (dx * dx + dy * dy + dz * dz <= eps_squared)
                })
        })
}

/// Sorted positions of cell `c`'s core points.
fn core_points(cells: &Cells, core_count: &[u32], c: usize) -> std::ops::Range<usize> {
    let start = cells.points(c).start;
    start..start + core_count[c] as usize
}

/// Joins every two neighbouring cells with core points within eps of each other.
fn connect_core_cells(
    cells: &Cells,
    core_count: &[u32],
    eps_squared: f32,
    components: &mut UnionFind,
) {
    for c in (0..cells.len()).filter(|&c| core_count[c] > 0) {
        let mut root = components.find(c);
        for &[first, end] in cells.block(c) {
            // Each pair once: the block relation is symmetric.
            for other in (first as usize).max(c + 1)..end as usize {
                if core_count[other] == 0 {
                    continue;
                }
                let other_root = components.find(other);
                if other_root == root {
                    continue;
                }
                if cells_connected(cells, core_count, c, other, eps_squared) {
                    root = components.union_roots(root, other_root);
                }
            }
        }
    }
}

/// Whether some core point of cell `c` is within eps of some core point of `other`.
#[inline]
fn cells_connected(
    cells: &Cells,
    core_count: &[u32],
    c: usize,
    other: usize,
    eps_squared: f32,
) -> bool {
    let targets = core_points(cells, core_count, other);
    let sources = core_points(cells, core_count, c);
    if sources.len() * targets.len() < PRUNE_FROM {
        return sources.into_iter().any(|k| {
            any_within(
                cells,
                &[cells.xs[k], cells.ys[k], cells.zs[k]],
                targets.clone(),
                eps_squared,
            )
        });
    }
    // Many pairs: first the distance from each source to the targets' bounding box,
    // which no target can beat. Rounding is monotone, so every target's f32 test
    // `dx² + dy² + dz² ≤ eps²` gives at least the box's sum: above eps², none passes.
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for k in targets.clone() {
        for (d, c) in [cells.xs[k], cells.ys[k], cells.zs[k]]
            .into_iter()
            .enumerate()
        {
            lo[d] = lo[d].min(c);
            hi[d] = hi[d].max(c);
        }
    }
    sources.into_iter().any(|k| {
        let p = [cells.xs[k], cells.ys[k], cells.zs[k]];
        let gap: [f32; 3] = std::array::from_fn(|d| (lo[d] - p[d]).max(p[d] - hi[d]).max(0.0));
        gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2] <= eps_squared
            && any_within(cells, &p, targets.clone(), eps_squared)
    })
}

/// From this many source × target core points on, [`cells_connected`] prunes sources by
/// the targets' bounding box.
const PRUNE_FROM: usize = 16;

/// Labels each non-core point with the lowest cluster number among the cells having a
/// core point within eps of it (its own cell's cores always are); the others stay noise.
fn label_borders(
    cells: &Cells,
    core_count: &[u32],
    cell_label: &[i32],
    eps_squared: f32,
    labels: &mut [i32],
) {
    for c in 0..cells.len() {
        let own = cells.points(c);
        for k in own.start + core_count[c] as usize..own.end {
            labels[cells.ids[k] as usize] =
                border_label(cells, core_count, cell_label, c, k, eps_squared);
        }
    }
}

/// The label of the non-core point at sorted position `k` of cell `c`: the lowest
/// cluster number among the cells with a core point within eps of it, else noise.
#[inline]
fn border_label(
    cells: &Cells,
    core_count: &[u32],
    cell_label: &[i32],
    c: usize,
    k: usize,
    eps_squared: f32,
) -> i32 {
    let p = [cells.xs[k], cells.ys[k], cells.zs[k]];
    let mut best = if core_count[c] > 0 {
        cell_label[c]
    } else {
        i32::MAX
    };
    for &[first, end] in cells.block(c) {
        for other in first as usize..end as usize {
            // A cell's cores share one label: test it only if it would win.
            if core_count[other] > 0
                && cell_label[other] < best
                && any_within(
                    cells,
                    &p,
                    core_points(cells, core_count, other),
                    eps_squared,
                )
            {
                best = cell_label[other];
            }
        }
    }
    if best == i32::MAX { NOISE } else { best }
}

/// Disjoint sets of cells; the root of a set is its smallest cell.
pub(super) struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    pub(super) fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let grandparent = self.parent[self.parent[x] as usize];
            self.parent[x] = grandparent; // path halving
            x = grandparent as usize;
        }
        x
    }

    /// Joins the sets of two roots; returns the new root (the smaller).
    fn union_roots(&mut self, a: usize, b: usize) -> usize {
        let (low, high) = (a.min(b), a.max(b));
        self.parent[high] = low as u32;
        low
    }
}
