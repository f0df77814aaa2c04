//! The cell layout of the grid path: finite points sorted by a packed integer cell key,
//! and for every occupied cell the runs of occupied cells in the 5 × 5 × 5 block around
//! it (the only cells that can hold a point within eps).
//!
//! Keys are `ix << (by + bz) | iy << bz | iz`, with 2 empty cells of padding on every
//! side, so that adding a constant to a key moves to the same neighbour of every cell
//! without carries. Sorting by key puts the cells of one (ix, iy) column next to each
//! other in z order: the 5 cells `iz − 2 ..= iz + 2` of a neighbouring column are one
//! contiguous run of sorted cells, and so one contiguous run of sorted points. The block
//! around a cell is therefore at most 25 runs (module `block` finds them) — no hash map,
//! no search.

use super::block::Blocks;
use rayon::prelude::*;

/// Cell edge = eps / √3 × (1 − this), computed in f64. With an edge of exactly eps / √3 the
/// diagonal would be eps; the margin keeps every pair of points of one cell within eps
/// by the f32 test too, whose rounding (a few ulps, ~3·10⁻⁷ relative) it dwarfs, and
/// dwarfs the rounding of the cell index as well (see [`MAX_CELLS_PER_AXIS`]).
const EDGE_MARGIN: f64 = 1e-5;

/// Empty cells added on each side of every axis: the block around a cell reaches ±2.
pub(super) const PAD: u64 = 2;

/// An axis may have at most 2³¹ cells: cell indices are then computed in f64 with at
/// least 21 fractional bits to spare, far below [`EDGE_MARGIN`] of a cell.
pub(super) const MAX_CELLS_PER_AXIS: f64 = (1u64 << 31) as f64;

/// Radix sort digit width: 11 bits, a 2048-entry histogram that stays in L1.
const DIGIT_BITS: u32 = 11;

pub(crate) struct Cells {
    /// Sorted position `k` holds input point `ids[k]`, at scaled coordinates
    /// `(xs[k], ys[k], zs[k])`.
    pub(crate) ids: Vec<u32>,
    pub(crate) xs: Vec<f32>,
    pub(crate) ys: Vec<f32>,
    pub(crate) zs: Vec<f32>,
    /// Cell `c` owns sorted positions `start[c]..start[c + 1]`.
    pub(crate) start: Vec<u32>,
    blocks: Blocks,
}

impl Cells {
    /// `None` when the grid does not fit: an axis with more than 2³¹ cells, or more than
    /// 64 key bits in all (points spread over a huge extent compared with eps). The
    /// caller then uses the k-d tree. `points` are scaled; only the finite ones, listed in
    /// `finite` (not empty), are placed. Callers guarantee 10⁻¹⁵ ≤ eps ≤ 10¹⁵.
    /// `parallel`: the per-point maps (extent, keys, coordinates) and the runs on the
    /// current rayon pool; the radix sort stays sequential. Same cells either way.
    pub(crate) fn new(
        points: &[[f32; 3]],
        finite: &[u32],
        eps: f32,
        parallel: bool,
    ) -> Option<Cells> {
        let edge = f64::from(eps) / 3f64.sqrt() * (1.0 - EDGE_MARGIN);
        let inverse = 1.0 / edge;
        let empty = || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let widen = |(mut lo, mut hi): ([f64; 3], [f64; 3]), &i: &u32| {
            for d in 0..3 {
                let c = f64::from(points[i as usize][d]);
                lo[d] = lo[d].min(c);
                hi[d] = hi[d].max(c);
            }
            (lo, hi)
        };
        // min and max are exact: any split of the points gives the same box.
        let (lo, hi) = if parallel {
            finite
                .par_iter()
                .fold(empty, widen)
                .reduce(empty, |(lo, hi), (l, h)| {
                    (
                        std::array::from_fn(|d| lo[d].min(l[d])),
                        std::array::from_fn(|d| hi[d].max(h[d])),
                    )
                })
        } else {
            finite.iter().fold(empty(), widen)
        };
        let (mut bits, mut dims) = ([0u32; 3], [0u64; 3]);
        for d in 0..3 {
            let cells = ((hi[d] - lo[d]) * inverse).floor() + 1.0 + 2.0 * PAD as f64;
            if cells.is_nan() || cells > MAX_CELLS_PER_AXIS {
                return None;
            }
            dims[d] = cells as u64;
            bits[d] = dims[d].next_power_of_two().trailing_zeros();
        }
        let total_bits = bits.iter().sum::<u32>();
        if total_bits > 64 {
            return None;
        }
        let shift = [bits[1] + bits[2], bits[2], 0];
        let key_of = |p: &[f32; 3]| -> u64 {
            (0..3).fold(0u64, |key, d| {
                // ≥ 0 (lo is the minimum) and < 2³¹ (checked above): the cast is exact.
                let index = ((f64::from(p[d]) - lo[d]) * inverse) as u64 + PAD;
                key | (index << shift[d])
            })
        };
        let key_at = |&i: &u32| key_of(&points[i as usize]);
        let mut keys: Vec<u64> = if parallel {
            finite.par_iter().map(key_at).collect()
        } else {
            finite.iter().map(key_at).collect()
        };
        let mut ids = finite.to_vec();
        radix_sort(&mut keys, &mut ids, total_bits);

        let mut start = Vec::new();
        let mut cell_keys = Vec::new();
        for (k, &key) in keys.iter().enumerate() {
            if cell_keys.last() != Some(&key) {
                cell_keys.push(key);
                start.push(k as u32);
            }
        }
        start.push(keys.len() as u32);
        let blocks = Blocks::new(&cell_keys, shift, dims, finite.len(), parallel);
        let coordinate = |d: usize| -> Vec<f32> {
            if parallel {
                ids.par_iter().map(|&i| points[i as usize][d]).collect()
            } else {
                ids.iter().map(|&i| points[i as usize][d]).collect()
            }
        };
        let (xs, ys, zs) = (coordinate(0), coordinate(1), coordinate(2));
        Some(Cells {
            ids,
            xs,
            ys,
            zs,
            start,
            blocks,
        })
    }

    pub(crate) fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// Sorted positions of cell `c`'s points.
    pub(crate) fn points(&self, c: usize) -> std::ops::Range<usize> {
        self.start[c] as usize..self.start[c + 1] as usize
    }

    /// The block around cell `c`: runs `[first, end)` of cell indices, together covering
    /// every occupied cell of the 5 × 5 × 5 block (cell `c` included, in exactly one run).
    pub(crate) fn block(&self, c: usize) -> &[[u32; 2]] {
        self.blocks.around(c)
    }

    /// Sorted positions of the points of cells `first..end`.
    pub(crate) fn run_points(&self, [first, end]: [u32; 2]) -> std::ops::Range<usize> {
        self.start[first as usize] as usize..self.start[end as usize] as usize
    }

    /// Moves the points of cell `c` flagged in `is_core` (one flag per point, in
    /// sorted order) to the front of the cell; returns how many there are.
    pub(crate) fn partition(&mut self, c: usize, is_core: &[bool]) -> u32 {
        let own = self.points(c);
        // Position k is untouched until visited (swaps only reach back).
        let mut front = own.start;
        for (k, &core) in own.clone().zip(is_core) {
            if core {
                self.swap(front, k);
                front += 1;
            }
        }
        (front - own.start) as u32
    }

    /// Swaps two sorted positions (coordinates and ids together).
    fn swap(&mut self, a: usize, b: usize) {
        self.ids.swap(a, b);
        self.xs.swap(a, b);
        self.ys.swap(a, b);
        self.zs.swap(a, b);
    }
}

/// Sorts `keys` ascending, permuting `ids` along; stable (LSD radix sort), so points of
/// one cell stay in input order. Only the low `bits` bits of the keys are set; digits
/// that are the same in every key are skipped.
pub(super) fn radix_sort(keys: &mut Vec<u64>, ids: &mut Vec<u32>, bits: u32) {
    radix_sort_with(keys, ids, bits, &mut Vec::new(), &mut Vec::new());
}

/// [`radix_sort`] with its buffers passed in (their contents are overwritten; the
/// sorted data may end up in either `keys` or `keys_out`'s allocation).
pub(super) fn radix_sort_with(
    keys: &mut Vec<u64>,
    ids: &mut Vec<u32>,
    bits: u32,
    keys_out: &mut Vec<u64>,
    ids_out: &mut Vec<u32>,
) {
    let radix = 1usize << DIGIT_BITS;
    keys_out.resize(keys.len(), 0);
    ids_out.resize(ids.len(), 0);
    let mut count = [0u32; 1 << DIGIT_BITS];
    let mut shift = 0;
    while shift < bits {
        count.fill(0);
        for &key in keys.iter() {
            count[(key >> shift) as usize & (radix - 1)] += 1;
        }
        if count.contains(&(keys.len() as u32)) {
            shift += DIGIT_BITS;
            continue; // one digit value for all: the pass would not move anything
        }
        let mut at = 0;
        for c in count.iter_mut() {
            (*c, at) = (at, at + *c);
        }
        for (&key, &id) in keys.iter().zip(ids.iter()) {
            let slot = &mut count[(key >> shift) as usize & (radix - 1)];
            keys_out[*slot as usize] = key;
            ids_out[*slot as usize] = id;
            *slot += 1;
        }
        std::mem::swap(keys, keys_out);
        std::mem::swap(ids, ids_out);
        shift += DIGIT_BITS;
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn radix_sort_is_a_stable_sort() {
        let mut keys: Vec<u64> = (0..5000u64)
            .map(|i| (((i * 2_654_435_761) % 1_000_003) << 20) | (i % 7))
            .collect();
        let mut ids: Vec<u32> = (0..5000).collect();
        let mut expected: Vec<(u64, u32)> = keys.iter().copied().zip(ids.iter().copied()).collect();
        expected.sort_by_key(|&(k, _)| k); // stable
        radix_sort(&mut keys, &mut ids, 40);
        let got: Vec<(u64, u32)> = keys.into_iter().zip(ids).collect();
        assert_eq!(got, expected);
    }

    #[test]
    fn a_huge_extent_does_not_fit() {
        let points = [[0.0, 0.0, 0.0], [1e30, 0.0, 0.0]];
        assert!(Cells::new(&points, &[0, 1], 0.2, false).is_none());
        // 2 · 10⁹ cells of 0.115 m on each of three axes: each fits, the key does not.
        let points = [[0.0, 0.0, 0.0], [2.3e8, 2.3e8, 2.3e8]];
        assert!(Cells::new(&points, &[0, 1], 0.2, false).is_none());
        let points = [[0.0, 0.0, 0.0], [1e5, 1e5, 1e5]];
        assert!(Cells::new(&points, &[0, 1], 0.2, false).is_some());
    }

    #[test]
    fn the_block_covers_every_cell_within_two_steps() {
        // Points on a 0.12 m lattice, eps 0.2 (edge ≈ 0.1155): one point per cell, the
        // block of an interior cell holds all 125 cells around it, a corner's 27. Both
        // ways of finding the runs: a table for the compact lattice, cursors once a far
        // point makes the box huge.
        let mut points: Vec<[f32; 3]> = (0..1000)
            .map(|i| {
                [
                    (i % 10) as f32 * 0.12,
                    (i / 10 % 10) as f32 * 0.12,
                    (i / 100) as f32 * 0.12,
                ]
            })
            .collect();
        for far in [false, true] {
            if far {
                points.push([1000.0, 0.0, 0.0]);
            }
            let ids: Vec<u32> = (0..points.len() as u32).collect();
            let cells = Cells::new(&points, &ids, 0.2, far).expect("fits");
            assert_eq!((cells.len(), cells.blocks.from_table), (points.len(), !far));
            let cell_of = |i: u32| {
                (0..cells.len())
                    .find(|&c| cells.ids[cells.points(c).start] == i)
                    .expect("a cell")
            };
            let around = |c: usize| {
                cells
                    .block(c)
                    .iter()
                    .map(|&r| cells.run_points(r).len())
                    .sum::<usize>()
            };
            assert_eq!(around(cell_of(555)), 125);
            assert_eq!(around(cell_of(0)), 27);
            if far {
                assert_eq!(around(cell_of(1000)), 1);
            }
        }
    }

    /// Whether [`Cells::new`] would find the runs with a table for these points (for the tests).
    pub(crate) fn uses_table(points: &[[f32; 3]], eps: f32) -> Option<bool> {
        let finite: Vec<u32> = (0..points.len() as u32)
            .filter(|&i| points[i as usize].iter().all(|c| c.is_finite()))
            .collect();
        Cells::new(points, &finite, eps, false).map(|cells| cells.blocks.from_table)
    }
}
