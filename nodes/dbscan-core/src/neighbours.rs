//! Radius queries: "which points lie within eps of point i" — by brute force or k-d tree —
//! and [`CoreLists`], pass 1 of DBSCAN, which keeps the answers for pass 2.
//!
//! Both paths decide membership with the same [`within`] test on the same scaled
//! coordinates; the tree only proposes candidates (queried with a slightly larger
//! radius, so that its internal rounding can never drop a true neighbour). That is what
//! makes the two paths give bit-identical neighbourhoods and hence identical labels.
//! The pairwise scan keeps the finite points in columns and tests [`LANES`] at a time
//! (vectorised; same arithmetic, in the same order, as [`within`]).
//!
//! kiddo 5's `ImmutableKdTree` has no non-allocating radius query (its
//! `within_unsorted_iter` is not compiled in), so each tree query allocates one result
//! `Vec`; with the cache each point is queried once.

use crate::dbscan::Search;
use kiddo::SquaredEuclidean;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use std::num::NonZero;

/// Relative slack on the squared radius handed to the tree; candidates are re-checked
/// exactly, so this only costs a few extra distance evaluations.
const TREE_RADIUS_SLACK: f32 = 1.001;

fn squared_distance(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx * dx + dy * dy + dz * dz
}

/// The one membership test: `|a − b| ≤ eps`, compared squared.
pub(crate) fn within(a: &[f32; 3], b: &[f32; 3], eps_squared: f32) -> bool {
    squared_distance(a, b) <= eps_squared
}

fn is_finite(p: &[f32; 3]) -> bool {
    p.iter().all(|c| c.is_finite())
}

pub(crate) struct Neighbours<'a> {
    points: &'a [[f32; 3]],
    eps_squared: f32,
    index: Index,
}

/// Items are `u32` (n ≤ i32::MAX is checked before), leaves hold up to [`LEAF`] points.
type Tree = ImmutableKdTree<f32, u32, 3, LEAF>;

/// Points per k-d-tree leaf: kiddo's default; 16, 64 and 128 measured no faster.
const LEAF: usize = 32;

/// Lanes of the pairwise scan: it tests this many points at a time.
const LANES: usize = 16;

enum Index {
    /// The finite points in columns (`xyz[d][k]`, padded with NaN, which is within
    /// nothing, to a multiple of [`LANES`]); `ids[k]` is point k's index in `points`.
    BruteForce { xyz: [Vec<f32>; 3], ids: Vec<u32> },
    /// Tree over the finite points only; `ids[item]` is the item's index in `points`.
    KdTree { tree: Tree, ids: Vec<u32> },
}

impl<'a> Neighbours<'a> {
    pub(crate) fn new(points: &'a [[f32; 3]], eps: f32, search: Search) -> Self {
        let ids: Vec<u32> = (0..points.len() as u32)
            .filter(|&i| is_finite(&points[i as usize]))
            .collect();
        let index = match search {
            Search::BruteForce => {
                let padded = ids.len().next_multiple_of(LANES);
                let xyz = [0, 1, 2].map(|d| {
                    let mut column: Vec<f32> = ids.iter().map(|&i| points[i as usize][d]).collect();
                    column.resize(padded, f32::NAN);
                    column
                });
                Index::BruteForce { xyz, ids }
            }
            // The grid path never gets here (it falls back to the tree).
            Search::KdTree | Search::Grid | Search::SparseGrid | Search::DenseGrid => {
                let finite: Vec<[f32; 3]> = ids.iter().map(|&i| points[i as usize]).collect();
                Index::KdTree {
                    tree: Tree::new_from_slice(&finite),
                    ids,
                }
            }
        };
        Neighbours {
            points,
            eps_squared: eps * eps,
            index,
        }
    }

    /// Whether at least `min_pts` points (itself included) lie within eps of point `i`:
    /// the same answer as counting [`Self::for_each`], usually much cheaper in dense
    /// regions because the tree only has to find the `min_pts` nearest.
    pub(crate) fn has_at_least(&self, i: usize, min_pts: usize) -> bool {
        let p = &self.points[i];
        let Index::KdTree { tree, ids } = &self.index else {
            let mut count = 0;
            self.for_each(i, |_| count += 1);
            return count >= min_pts;
        };
        let Some(wanted) = NonZero::new(min_pts) else {
            return true;
        };
        if !is_finite(p) {
            return false;
        }
        let radius = self.eps_squared * TREE_RADIUS_SLACK;
        let nearest = tree.nearest_n_within::<SquaredEuclidean>(p, radius, wanted, false);
        let exact = nearest
            .iter()
            .filter(|n| {
                within(
                    p,
                    &self.points[ids[n.item as usize] as usize],
                    self.eps_squared,
                )
            })
            .count();
        if exact >= min_pts {
            return true; // that many distinct points really are within eps
        }
        if nearest.len() < min_pts {
            return false; // the tree found every candidate there is: too few
        }
        // Some of the nearest lie in the slack shell just beyond eps, so points further
        // out (by the tree's rounding) might still qualify: count them all. Rare.
        let mut count = 0;
        self.for_each(i, |_| count += 1);
        count >= min_pts
    }

    /// Calls `f(j)` for every point `j` (including `i` itself) within eps of point `i`,
    /// in no particular order. A non-finite point has no neighbours and is no one's.
    pub(crate) fn for_each(&self, i: usize, mut f: impl FnMut(usize)) {
        let p = &self.points[i];
        if !is_finite(p) {
            return;
        }
        match &self.index {
            Index::BruteForce {
                xyz: [xs, ys, zs],
                ids,
            } => {
                // Only finite points are listed: with eps² = inf, `inf ≤ inf` would admit
                // a non-finite q. The padding is NaN, and NaN ≤ anything is false.
                let chunks = xs
                    .chunks_exact(LANES)
                    .zip(ys.chunks_exact(LANES))
                    .zip(zs.chunks_exact(LANES));
                for (c, ((x, y), z)) in chunks.enumerate() {
                    // `within`, split in two so that the lanes vectorise: most chunks
                    // hold no neighbour at all and cost one vector compare.
                    let d: [f32; LANES] =
                        std::array::from_fn(|l| squared_distance(p, &[x[l], y[l], z[l]]));
                    if d.iter()
                        .fold(false, |any, &d| any | (d <= self.eps_squared))
                    {
                        for (l, &d) in d.iter().enumerate() {
                            if d <= self.eps_squared {
                                f(ids[c * LANES + l] as usize);
                            }
                        }
                    }
                }
            }
            Index::KdTree { tree, ids } => {
                let radius = self.eps_squared * TREE_RADIUS_SLACK;
                for candidate in tree.within_unsorted::<SquaredEuclidean>(p, radius) {
                    let j = ids[candidate.item as usize] as usize;
                    if within(p, &self.points[j], self.eps_squared) {
                        f(j);
                    }
                }
            }
        }
    }
}

/// Pass 1 of DBSCAN: the core flag of every point, each point queried once, and the
/// neighbour lists of the core points (the only lists pass 2 walks) kept in CSR layout
/// while they fit the [`Budget`]. From the first core point whose list would overflow it
/// on, nothing is kept: `core` then stops after that point and `lists` before it, and the
/// caller decides the rest with [`Neighbours::has_at_least`] and [`Neighbours::for_each`].
/// Entries are `u32`; while building, the flat array holds at most the budget plus one
/// list (≤ n) of them (Vec growth may reserve up to twice that).
pub(crate) struct CoreLists {
    /// Core flags of points `0..core.len()` (exact, from the full neighbourhood).
    pub(crate) core: Vec<bool>,
    /// Neighbour lists of points `0..lists.len()` (empty for non-core points).
    pub(crate) lists: Csr,
}

/// Lists in compressed sparse row layout: list `i` is `flat[offsets[i]..offsets[i + 1]]`.
pub(crate) struct Csr {
    offsets: Vec<u32>,
    flat: Vec<u32>,
}

impl Csr {
    /// How many lists are stored (for points `0..len()`).
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// List `i`, if stored.
    pub(crate) fn get(&self, i: usize) -> Option<&[u32]> {
        let end = *self.offsets.get(i + 1)? as usize;
        Some(&self.flat[self.offsets[i] as usize..end])
    }
}

/// How many neighbour-list entries pass 1 may keep: after `k` points have been
/// processed, at most `per_point · k + base` (and never more than `u32::MAX`).
///
/// Growing with the points processed (rather than a total known up front) makes dense
/// clouds stop caching early: there the core test is cheap anyway (the tree need only
/// find the `min_pts` nearest), so caching saves little, while writing and re-reading
/// hundreds of entries per point costs more than it saves (measured at 100 000 points,
/// about 340 neighbours per point on average).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Budget {
    pub(crate) per_point: usize,
    pub(crate) base: usize,
}

impl Budget {
    /// 64 entries per point plus 2²⁰ (4 MiB): in total at most 64 · n + 2²⁰ entries.
    pub(crate) const DEFAULT: Budget = Budget {
        per_point: 64,
        base: 1 << 20,
    };

    fn allows(self, entries: usize, points: usize) -> bool {
        let limit = self
            .per_point
            .saturating_mul(points)
            .saturating_add(self.base);
        entries <= limit.min(u32::MAX as usize) // offsets are u32
    }
}

impl CoreLists {
    pub(crate) fn build(neighbours: &Neighbours, min_pts: usize, budget: Budget) -> Self {
        let n = neighbours.points.len();
        let mut core = Vec::with_capacity(n);
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0u32);
        let mut flat: Vec<u32> = Vec::new();
        while core.len() < n {
            let i = core.len();
            let start = flat.len();
            neighbours.for_each(i, |j| flat.push(j as u32)); // j < n ≤ i32::MAX
            let is_core = flat.len() - start >= min_pts;
            core.push(is_core);
            if !is_core {
                flat.truncate(start); // never walked
            } else if !budget.allows(flat.len(), i + 1) {
                flat.truncate(start);
                break;
            }
            offsets.push(flat.len() as u32);
        }
        CoreLists {
            core,
            lists: Csr { offsets, flat },
        }
    }
}
