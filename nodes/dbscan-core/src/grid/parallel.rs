//! The per-cell phases of `grid` on the current rayon pool (`grid::dbscan_parallel`).
//!
//! Each runs the same per-cell test as its sequential twin in `grid` (`is_core_point`,
//! `cells_connected`, `border_label`), only on many cells at once, and none of their
//! outcomes depends on the order cells are visited in:
//! - core flags are a property of each point; the sequential partition then moves them
//!   exactly as the sequential path does;
//! - cell connections go into a lock-free union-find whose final sets are the connected
//!   components whatever the order of the unions (the root of a set is still its
//!   smallest cell, so `grid`'s numbering sees the same thing);
//! - a border point's label is the minimum over its neighbour cells, fixed once the
//!   cells are numbered (sequentially, in input order, by `grid`).

use super::{Cells, UnionFind, border_label, cells_connected, is_core_point};
use crate::dbscan::NOISE;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// Pieces of work per thread: enough for work stealing to even out dense and sparse
/// regions, few enough that the per-piece vectors cost nothing.
const PIECES_PER_THREAD: usize = 16;

/// Consecutive cells of one task in the connection phase (rayon splits no finer).
const MIN_CELLS: usize = 256;

/// Ranges of consecutive cells holding about the same number of points each.
fn pieces(cells: &Cells) -> Vec<Range<usize>> {
    let points = cells.start[cells.len()] as usize;
    let target = points / (rayon::current_num_threads() * PIECES_PER_THREAD) + 1;
    let mut pieces = Vec::new();
    let mut first = 0;
    for c in 0..cells.len() {
        if cells.points(c).end - cells.points(first).start >= target {
            pieces.push(first..c + 1);
            first = c + 1;
        }
    }
    if first < cells.len() {
        pieces.push(first..cells.len());
    }
    pieces
}

/// `grid::sort_core_points_first`: the core tests in parallel (read only), then the
/// same partition, sequentially (a pass over the points of sparse cells).
pub(super) fn sort_core_points_first(
    cells: &mut Cells,
    eps_squared: f32,
    min_pts: usize,
) -> Vec<u32> {
    let pieces = pieces(cells);
    let shared: &Cells = cells;
    // Per piece, one flag per point of its sparse cells, in sorted order.
    let flags: Vec<Vec<bool>> = pieces
        .par_iter()
        .map(|piece| {
            let mut flags = Vec::new();
            for c in piece.clone() {
                let own = shared.points(c);
                if own.len() < min_pts {
                    flags.extend(own.map(|k| is_core_point(shared, c, k, eps_squared, min_pts)));
                }
            }
            flags
        })
        .collect();
    let mut core_count = vec![0u32; cells.len()];
    for (piece, flags) in pieces.into_iter().zip(flags) {
        let mut at = 0;
        for c in piece {
            let own = cells.points(c).len();
            core_count[c] = if own >= min_pts {
                own as u32 // all within eps of each other
            } else {
                at += own;
                cells.partition(c, &flags[at - own..at])
            };
        }
    }
    core_count
}

/// `grid::connect_core_cells` on a lock-free union-find.
pub(super) fn connect_core_cells(cells: &Cells, core_count: &[u32], eps_squared: f32) -> UnionFind {
    let components = AtomicUnionFind::new(cells.len());
    (0..cells.len())
        .into_par_iter()
        .with_min_len(MIN_CELLS)
        .filter(|&c| core_count[c] > 0)
        .for_each(|c| {
            for &[first, end] in cells.block(c) {
                // Each pair once: the block relation is symmetric.
                for other in (first as usize).max(c + 1)..end as usize {
                    if core_count[other] > 0
                        && components.find(c) != components.find(other)
                        && cells_connected(cells, core_count, c, other, eps_squared)
                    {
                        components.union(c, other);
                    }
                }
            }
        });
    UnionFind {
        parent: components
            .parent
            .into_iter()
            .map(AtomicU32::into_inner)
            .collect(),
    }
}

/// `grid::label_borders`: labels found in parallel, written sequentially (input order
/// is scattered over the cells).
pub(super) fn label_borders(
    cells: &Cells,
    core_count: &[u32],
    cell_label: &[i32],
    eps_squared: f32,
    labels: &mut [i32],
) {
    let found: Vec<Vec<(u32, i32)>> = pieces(cells)
        .into_par_iter()
        .map(|piece| {
            let mut found = Vec::new();
            for c in piece {
                let own = cells.points(c);
                for k in own.start + core_count[c] as usize..own.end {
                    let label = border_label(cells, core_count, cell_label, c, k, eps_squared);
                    if label != NOISE {
                        found.push((cells.ids[k], label));
                    }
                }
            }
            found
        })
        .collect();
    for (i, label) in found.into_iter().flatten() {
        labels[i as usize] = label;
    }
}

/// Disjoint sets of cells shared by the threads; as in [`UnionFind`], every parent is
/// smaller than its child, so the root of a set is its smallest cell.
///
/// Relaxed atomics suffice: a parent pointer only ever moves to another cell of the same
/// set closer to the root (path halving) or, for a root, to a smaller root (the one
/// compare-and-swap of [`Self::union`], which fails if the root was joined meanwhile),
/// so every value any thread reads is a valid ancestor. The final sets are read after
/// rayon has joined the threads.
struct AtomicUnionFind {
    parent: Vec<AtomicU32>,
}

impl AtomicUnionFind {
    fn new(n: usize) -> Self {
        AtomicUnionFind {
            parent: (0..n as u32).map(AtomicU32::new).collect(),
        }
    }

    fn find(&self, mut x: usize) -> usize {
        loop {
            let parent = self.parent[x].load(Relaxed) as usize;
            if parent == x {
                return x;
            }
            let grandparent = self.parent[parent].load(Relaxed);
            self.parent[x].store(grandparent, Relaxed); // path halving; x is no root
            x = grandparent as usize;
        }
    }

    fn union(&self, a: usize, b: usize) {
        loop {
            let (a, b) = (self.find(a), self.find(b));
            if a == b {
                return;
            }
            let (low, high) = (a.min(b), a.max(b));
            let joined =
                self.parent[high].compare_exchange(high as u32, low as u32, Relaxed, Relaxed);
            if joined.is_ok() {
                return;
            }
        }
    }
}
