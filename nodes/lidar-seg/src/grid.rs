//! A uniform grid for fixed-radius flood fills: with cells a little larger than the radius,
//! every point within the radius of a point lies in its cell or one of the 26 around it.
//! Each cell keeps its not-yet-taken points at the end of its slice, so a flood fill that
//! takes points as it reaches them scans only what is left — a cell once emptied costs
//! nothing more. For Euclidean clustering this replaces one k-d-tree radius query per point.

use rustc_hash::FxHashMap;

/// Cell edge = radius × this: the slack keeps "within the radius" ⇒ "in a neighbouring
/// cell" true despite rounding in the cell index (computed in f64; see [`cell_coords`]).
const CELL_SLACK: f64 = 1.0001;

/// Cell indices are clamped to 21 bits per axis (±1e6 cells: ±300 km at 0.3 m) and packed
/// in one u64: 16-byte map entries, and a cheap hash. Clamping merges far-off cells into
/// the edge ones, which stays correct: it never moves two cells further apart, so a
/// neighbour is still in a neighbouring cell (there are only more candidates to check).
const BITS: u32 = 21;
const HALF: i64 = 1 << (BITS - 1);

/// The (clamped) cell of `p` for cell edge `edge` (m).
fn cell_coords(p: &[f32; 3], edge: f64) -> [i64; 3] {
    p.map(|c| {
        let q = c as f64 / edge;
        // floor without the libm call: truncate, step down for negative fractions. NaN
        // (a zero or NaN edge) gives 0, out of range saturates, and both are then clamped.
        let t = q as i64;
        let floor = if (t as f64) > q {
            t.saturating_sub(1)
        } else {
            t
        };
        floor.clamp(-HALF, HALF - 1)
    })
}

fn pack(cell: [i64; 3]) -> u64 {
    cell.iter().fold(0, |packed, &k| {
        (packed << BITS) | (k.clamp(-HALF, HALF - 1) + HALF) as u64
    })
}

pub struct Grid {
    /// Point indices grouped by cell: cell `c` owns `order[start[c]..start[c + 1]]`, of
    /// which `order[live[c]..start[c + 1]]` are not taken yet.
    order: Vec<u32>,
    start: Vec<u32>,
    live: Vec<u32>,
    /// Where each point is in `order` (updated as points are taken).
    slot: Vec<u32>,
    cell_of: Vec<u32>,
    /// Cell `c`'s occupied neighbour cells (itself included):
    /// `adjacent[adjacent_start[c]..adjacent_start[c + 1]]`.
    adjacent: Vec<u32>,
    adjacent_start: Vec<u32>,
}

impl Grid {
    /// Callers guarantee finite points, fewer than `u32::MAX`, and `radius > 0`.
    pub fn new(xyz: &[[f32; 3]], radius: f32) -> Grid {
        let edge = radius as f64 * CELL_SLACK;
        // Cells numbered in order of their first point: the layout depends only on the input.
        let mut cell_index: FxHashMap<u64, u32> = FxHashMap::default();
        let mut cell_of = Vec::with_capacity(xyz.len());
        let mut keys = Vec::new();
        for p in xyz {
            let key = cell_coords(p, edge);
            let next = keys.len() as u32;
            let c = *cell_index.entry(pack(key)).or_insert(next);
            if c == next {
                keys.push(key);
            }
            cell_of.push(c);
        }
        // Counting sort of the points by cell.
        let mut start = vec![0u32; keys.len() + 1];
        for &c in &cell_of {
            start[c as usize + 1] += 1;
        }
        for c in 0..keys.len() {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; xyz.len()];
        let mut slot = vec![0u32; xyz.len()];
        for (i, &c) in cell_of.iter().enumerate() {
            let at = &mut fill[c as usize];
            order[*at as usize] = i as u32;
            slot[i] = *at;
            *at += 1;
        }
        let mut adjacent = Vec::with_capacity(keys.len() * 9);
        let mut adjacent_start = Vec::with_capacity(keys.len() + 1);
        adjacent_start.push(0);
        let mut around = Vec::with_capacity(27);
        for key in &keys {
            around.clear();
            for dx in -1..=1i64 {
                for dy in -1..=1i64 {
                    for dz in -1..=1i64 {
                        let k = pack([key[0] + dx, key[1] + dy, key[2] + dz]);
                        around.extend(cell_index.get(&k).copied());
                    }
                }
            }
            // An edge cell's clamped neighbours include itself again; scan each cell once.
            around.sort_unstable();
            around.dedup();
            adjacent.extend_from_slice(&around);
            adjacent_start.push(adjacent.len() as u32);
        }
        let live = start[..keys.len()].to_vec();
        Grid {
            order,
            start,
            live,
            slot,
            cell_of,
            adjacent,
            adjacent_start,
        }
    }

    pub fn is_taken(&self, i: usize) -> bool {
        self.slot[i] < self.live[self.cell_of[i] as usize]
    }

    /// Marks point `i` taken (it must not be already).
    pub fn take(&mut self, i: usize) {
        let c = self.cell_of[i] as usize;
        // Swap `i` with the cell's first live point, then shrink the live range past it.
        let (from, to) = (self.slot[i], self.live[c]);
        let other = self.order[to as usize];
        self.order.swap(from as usize, to as usize);
        self.slot[other as usize] = from;
        self.slot[i] = to;
        self.live[c] += 1;
    }

    /// Takes and appends to `found` every live point of the cells around point `i` for
    /// which `accept(j)` holds.
    pub fn take_around(
        &mut self,
        i: usize,
        found: &mut Vec<usize>,
        mut accept: impl FnMut(usize) -> bool,
    ) {
        let c = self.cell_of[i] as usize;
        for a in self.adjacent_start[c]..self.adjacent_start[c + 1] {
            let cell = self.adjacent[a as usize] as usize;
            let mut k = self.live[cell];
            while k < self.start[cell + 1] {
                let j = self.order[k as usize] as usize;
                if accept(j) {
                    // `take` swaps j to live[cell] (≤ k) and moves the live start past
                    // it; what comes to k was scanned (and refused) already: move on.
                    self.take(j);
                    found.push(j);
                }
                k += 1;
            }
        }
    }
}
