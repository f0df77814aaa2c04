//! The runs of cells around each cell (the 5 × 5 × 5 block), found once and stored per
//! cell (`runs[run_start[c]..run_start[c + 1]]`), in one of two ways:
//!
//! - **from a table**, where the padded bounding box has few cells per point: `prefix[v]`
//!   is the number of occupied cells before linear cell index `v` (x, then y, then z, as
//!   in the keys). Cells are numbered in key order, which is linear order, so the occupied
//!   cells of column `(ix + dx, iy + dy)` with `iz − 2 ..= iz + 2` are exactly the cell
//!   indices `prefix[v] .. prefix[v + 5]`, `v` the linear index of `(ix + dx, iy + dy,
//!   iz − 2)`: two loads per column, nothing searched. The table is dropped once the runs
//!   are out: the phases of `grid` read each cell's runs several times (per point, in
//!   the core and border tests), and a few compact runs stay in cache where table lines
//!   spread over a large box do not (measured on the LiDAR frame: 20–30 % less CPU);
//! - **by cursors** ([`block_runs`]), for clouds spread thin over a large box, where a
//!   table would be mostly empty.

use super::cells::PAD;
use rayon::prelude::*;

/// The table is used while the padded box has at most this many cells per point, plus
/// [`TABLE_BASE`] (1 MiB of table): beyond that, filling it costs more than the cursors,
/// which take about 200 ns per cell on sparse frames (measured at 600 points: 120 µs of
/// cursors against ~20 µs to fill and read a 2¹⁸-entry table). At most 256 bytes per
/// point plus 1 MiB.
const TABLE_CELLS_PER_POINT: u64 = 64;
const TABLE_BASE: u64 = 1 << 18;

pub(crate) struct Blocks {
    runs: Vec<[u32; 2]>,
    run_start: Vec<u32>,
    /// Whether the runs came from a table (for the tests, which must exercise both).
    #[cfg(test)]
    pub(crate) from_table: bool,
}

impl Blocks {
    /// `keys`: the occupied cells' keys, ascending, fields at bit offsets `shift`;
    /// `dims`: cells per axis, padding included; `points`: how many points the cells hold.
    /// `parallel`: read the table on the current rayon pool (the cursors stay sequential).
    pub(crate) fn new(
        keys: &[u64],
        shift: [u32; 3],
        dims: [u64; 3],
        points: usize,
        parallel: bool,
    ) -> Blocks {
        let volume = dims.iter().try_fold(1u64, |v, &d| v.checked_mul(d));
        let budget = TABLE_CELLS_PER_POINT
            .saturating_mul(points as u64)
            .saturating_add(TABLE_BASE)
            .min(u64::from(u32::MAX));
        let from_table = volume.is_some_and(|v| v <= budget);
        let (runs, run_start) = match volume {
            Some(volume) if from_table => table_runs(keys, shift, dims, volume as usize, parallel),
            _ => block_runs(keys, shift[0], shift[1]),
        };
        Blocks {
            runs,
            run_start,
            #[cfg(test)]
            from_table,
        }
    }

    /// The runs of cells around cell `c` (each neighbour column's once).
    pub(crate) fn around(&self, c: usize) -> &[[u32; 2]] {
        &self.runs[self.run_start[c] as usize..self.run_start[c + 1] as usize]
    }
}

/// Every cell's runs, read off a prefix-count table over the padded box.
fn table_runs(
    keys: &[u64],
    shift: [u32; 3],
    dims: [u64; 3],
    volume: usize,
    parallel: bool,
) -> (Vec<[u32; 2]>, Vec<u32>) {
    let [_, ny, nz] = dims.map(|d| d as usize);
    let y_mask = (1u64 << (shift[0] - shift[1])) - 1;
    let z_mask = (1u64 << shift[1]) - 1;
    let linear = |key: u64| {
        (((key >> shift[0]) as usize * ny) + ((key >> shift[1]) & y_mask) as usize) * nz
            + (key & z_mask) as usize
    };
    let mut prefix = Vec::with_capacity(volume + 1);
    for (c, &key) in keys.iter().enumerate() {
        prefix.resize(linear(key) + 1, c as u32); // entries up to cell c's: c cells before
    }
    prefix.resize(volume + 1, keys.len() as u32);
    // Nearest columns first: the core test stops as soon as it has counted min_pts.
    let mut around: Vec<(usize, usize)> = (0..5)
        .flat_map(|dx| (0..5).map(move |dy| (dx, dy)))
        .collect();
    around.sort_by_key(|&(dx, dy)| dx.abs_diff(2).max(dy.abs_diff(2)));
    let columns: Vec<usize> = around.iter().map(|&(dx, dy)| (dx * ny + dy) * nz).collect();
    let pad = PAD as usize;
    let to_corner = (pad * ny + pad) * nz + pad;
    // Appends the runs of `cells` to `runs` and, after each cell, its end to `run_start`.
    let runs_of = |cells: &[u64], runs: &mut Vec<[u32; 2]>, run_start: &mut Vec<u32>| {
        for &key in cells {
            // Padding: every cell is ≥ 2 from the box's low faces, so the block's corner
            // (ix − 2, iy − 2, iz − 2) does not underflow, and ≥ 2 from the high faces, so
            // `corner + column + 5 ≤ volume`.
            let corner = linear(key) - to_corner;
            for &column in &columns {
                let v = corner + column;
                let (first, end) = (prefix[v], prefix[v + 5]);
                if first < end {
                    runs.push([first, end]);
                }
            }
            run_start.push(runs.len() as u32);
        }
    };
    let mut runs = Vec::with_capacity(keys.len() * 8);
    let mut run_start = Vec::with_capacity(keys.len() + 1);
    run_start.push(0u32);
    if !parallel {
        runs_of(keys, &mut runs, &mut run_start);
        return (runs, run_start);
    }
    // Each piece from 0, then shifted by the runs before it: the same arrays.
    let pieces: Vec<(Vec<[u32; 2]>, Vec<u32>)> = keys
        .par_chunks(PIECE_CELLS)
        .map(|cells| {
            let mut piece = (Vec::with_capacity(cells.len() * 8), Vec::new());
            runs_of(cells, &mut piece.0, &mut piece.1);
            piece
        })
        .collect();
    for (piece_runs, piece_starts) in pieces {
        let before = runs.len() as u32;
        run_start.extend(piece_starts.iter().map(|&end| before + end));
        runs.extend_from_slice(&piece_runs);
    }
    (runs, run_start)
}

/// Cells per parallel piece of [`table_runs`]: large enough that the copy into one array
/// is a small share, small enough to balance two to a few dozen threads.
const PIECE_CELLS: usize = 4096;

/// For every cell (keys sorted ascending), the non-empty runs of cells with keys in
/// `key + (dx << x_shift) + (dy << y_shift) + (−2 ..= 2)` for `dx, dy ∈ −2 ..= 2`.
///
/// Two levels of forward-only cursors. Columns (cells of equal `(ix, iy)`, i.e. equal
/// `key >> y_shift`) come in key order, and the 5 columns `iy − 2 ..= iy + 2` of one `dx`
/// are adjacent in that order, so 5 cursors over the columns find a column's (up to) 25
/// neighbour columns. Then, as the column's cells are visited bottom to top, one
/// cursor pair per neighbour column tracks its cells with `iz` within ±2. A column is
/// found once for all its cells, and empty neighbour columns cost nothing per cell.
fn block_runs(keys: &[u64], x_shift: u32, y_shift: u32) -> (Vec<[u32; 2]>, Vec<u32>) {
    let column_key = |cell: usize| keys[cell] >> y_shift;
    let z_of = |cell: usize| keys[cell] & ((1u64 << y_shift) - 1);
    let mut column_start: Vec<u32> = (0..keys.len())
        .filter(|&c| c == 0 || column_key(c) != column_key(c - 1))
        .map(|c| c as u32)
        .collect();
    column_start.push(keys.len() as u32);
    let columns = column_start.len() - 1;
    let column_cells = |col: usize| column_start[col] as usize..column_start[col + 1] as usize;
    let dx_step = 1u64 << (x_shift - y_shift);

    let mut runs = Vec::with_capacity(keys.len() * 4);
    let mut run_start = Vec::with_capacity(keys.len() + 1);
    run_start.push(0u32);
    let mut row_cursor = [0usize; 5];
    // Per neighbour column of the current column: (cells of the column, window start, window end).
    let mut around: Vec<(std::ops::Range<usize>, usize, usize)> = Vec::with_capacity(25);
    for col in 0..columns {
        let key = column_key(column_start[col] as usize);
        around.clear();
        for (dx, cursor) in (-2i64..=2).zip(row_cursor.iter_mut()) {
            // Padding keeps ix + dx and iy ± 2 in range: no borrow or carry.
            let row = key.wrapping_add((dx as u64).wrapping_mul(dx_step));
            let (low, high) = (row - PAD, row + PAD);
            while *cursor < columns && column_key(column_start[*cursor] as usize) < low {
                *cursor += 1;
            }
            let mut other = *cursor;
            while other < columns && column_key(column_start[other] as usize) <= high {
                let cells = column_cells(other);
                around.push((cells.clone(), cells.start, cells.start));
                other += 1;
            }
        }
        for cell in column_cells(col) {
            let z = z_of(cell);
            for (cells, first, end) in around.iter_mut() {
                while *first < cells.end && z_of(*first) + PAD < z {
                    *first += 1;
                }
                *end = (*end).max(*first);
                while *end < cells.end && z_of(*end) <= z + PAD {
                    *end += 1;
                }
                if first < end {
                    runs.push([*first as u32, *end as u32]);
                }
            }
            run_start.push(runs.len() as u32);
        }
    }
    (runs, run_start)
}
