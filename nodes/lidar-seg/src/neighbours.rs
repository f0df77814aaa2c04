//! Neighbour queries over finite points: a `kiddo` k-d tree proposes candidates and every
//! deciding distance is recomputed here, so tree rounding never changes an answer.

use crate::points::squared_distance;
use kiddo::SquaredEuclidean;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use std::num::NonZero;

/// Points per leaf: kiddo's default.
const LEAF: usize = 32;
type Tree = ImmutableKdTree<f32, u32, 3, LEAF>;

/// Relative slack on the squared radius handed to the tree; candidates are re-checked
/// exactly, so this only adds candidates, never loses a true neighbour.
const TREE_RADIUS_SLACK: f32 = 1.001;

pub struct Neighbours<'a> {
    xyz: &'a [[f32; 3]],
    /// `None` for an empty cloud (kiddo wants at least one point).
    tree: Option<Tree>,
}

impl<'a> Neighbours<'a> {
    /// Callers guarantee `xyz.len() <= u32::MAX` (the nodes check it) and finite points.
    pub fn new(xyz: &'a [[f32; 3]]) -> Self {
        Neighbours {
            xyz,
            tree: (!xyz.is_empty()).then(|| Tree::new_from_slice(xyz)),
        }
    }

    /// Every point `j` (including `i`) with `|xyz[i] − xyz[j]| <= radius`, in no order.
    pub fn within(&self, i: usize, radius: f32, found: &mut Vec<usize>) {
        found.clear();
        let Some(tree) = &self.tree else { return };
        let r2 = radius * radius;
        let p = &self.xyz[i];
        for candidate in tree.within_unsorted::<SquaredEuclidean>(p, r2 * TREE_RADIUS_SLACK) {
            let j = candidate.item as usize;
            if squared_distance(p, &self.xyz[j]) <= r2 {
                found.push(j);
            }
        }
    }

    /// The `k` nearest points of point `i` (itself included), nearest first, ties by index.
    pub fn nearest(&self, i: usize, k: usize) -> Vec<usize> {
        let Some(tree) = &self.tree else {
            return Vec::new();
        };
        let wanted = NonZero::new(k).unwrap_or(NonZero::<usize>::MIN);
        let p = &self.xyz[i];
        let mut found: Vec<(f32, usize)> = tree
            .nearest_n::<SquaredEuclidean>(p, wanted)
            .iter()
            .map(|n| {
                (
                    squared_distance(p, &self.xyz[n.item as usize]),
                    n.item as usize,
                )
            })
            .collect();
        found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found.into_iter().map(|(_, j)| j).collect()
    }
}
