//! Disjoint sets over `0..n`, public so that other clusterers (lidar-seg's range-aware
//! Euclidean clustering) join components the same way the grid DBSCAN does.

/// Disjoint sets; the root of a set is its smallest element.
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons. Callers keep `n <= u32::MAX`.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
        }
    }

    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let grandparent = self.parent[self.parent[x] as usize];
            self.parent[x] = grandparent; // path halving
            x = grandparent as usize;
        }
        x
    }

    /// Joins the sets of two roots; returns the new root (the smaller).
    pub fn union_roots(&mut self, a: usize, b: usize) -> usize {
        let (low, high) = (a.min(b), a.max(b));
        self.parent[high] = low as u32;
        low
    }

    /// Joins the sets of any two elements; returns the root (the smaller of the two roots).
    pub fn union(&mut self, a: usize, b: usize) -> usize {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            ra
        } else {
            self.union_roots(ra, rb)
        }
    }
}
