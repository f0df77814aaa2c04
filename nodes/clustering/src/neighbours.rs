//! Radius queries: "which points lie within eps of point i" — by brute force or k-d tree.
//!
//! Both paths decide membership with the same [`within`] test on the same scaled
//! coordinates; the tree only proposes candidates (queried with a slightly larger
//! radius, so that its internal rounding can never drop a true neighbour). That is what
//! makes the two paths give bit-identical neighbourhoods and hence identical labels.

use crate::dbscan::Search;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;

/// Below this many points a pairwise scan beats building a tree.
pub(crate) const BRUTE_FORCE_BELOW: usize = 32;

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

enum Index {
    BruteForce,
    /// Tree over the finite points only; `ids[item]` is the item's index in `points`.
    KdTree { tree: ImmutableKdTree<f32, 3>, ids: Vec<usize> },
}

impl<'a> Neighbours<'a> {
    pub(crate) fn new(points: &'a [[f32; 3]], eps: f32, search: Search) -> Self {
        let index = match search {
            Search::BruteForce => Index::BruteForce,
            Search::KdTree => {
                let ids: Vec<usize> = (0..points.len()).filter(|&i| is_finite(&points[i])).collect();
                let finite: Vec<[f32; 3]> = ids.iter().map(|&i| points[i]).collect();
                Index::KdTree { tree: ImmutableKdTree::new_from_slice(&finite), ids }
            }
        };
        Neighbours { points, eps_squared: eps * eps, index }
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
        let Some(wanted) = NonZero::new(min_pts) else { return true };
        if !is_finite(p) {
            return false;
        }
        let radius = self.eps_squared * TREE_RADIUS_SLACK;
        let nearest = tree.nearest_n_within::<SquaredEuclidean>(p, radius, wanted, false);
        let exact = nearest.iter().filter(|n| within(p, &self.points[ids[n.item as usize]], self.eps_squared)).count();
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
            Index::BruteForce => {
                for (j, q) in self.points.iter().enumerate() {
                    // is_finite: with eps² = inf, `inf ≤ inf` would admit a non-finite q.
                    if is_finite(q) && within(p, q, self.eps_squared) {
                        f(j);
                    }
                }
            }
            Index::KdTree { tree, ids } => {
                let radius = self.eps_squared * TREE_RADIUS_SLACK;
                for candidate in tree.within_unsorted::<SquaredEuclidean>(p, radius) {
                    let j = ids[candidate.item as usize];
                    if within(p, &self.points[j], self.eps_squared) {
                        f(j);
                    }
                }
            }
        }
    }
}
