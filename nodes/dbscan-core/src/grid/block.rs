//! The runs of cells around each cell (the 5 × 5 × 5 block), in one of two forms.
//!
//! - **Table**, where the padded bounding box has few cells per point: `prefix[v]` is the
//!   number of occupied cells before linear cell index `v` (x, then y, then z, as in the
//!   keys). Cells are numbered in key order, which is linear order, so the occupied cells
//!   of column `(ix + dx, iy + dy)` with `iz − 2 ..= iz + 2` are exactly the cell indices
//!   `prefix[v] .. prefix[v + 5]`, `v` the linear index of `(ix + dx, iy + dy, iz − 2)`:
//!   two loads per column, nothing searched, nothing stored per cell.
//! - **Lists**, for clouds spread thin over a large box (where a table would be mostly
//!   empty): the runs of every cell, found once by forward-only cursors over the sorted
//!   keys ([`block_runs`]) and stored.

use super::cells::PAD;

/// A table is used while the padded box has at most this many cells per point, plus
/// [`TABLE_BASE`]: beyond that, filling it costs more than the list cursors.
const TABLE_CELLS_PER_POINT: u64 = 64;
const TABLE_BASE: u64 = 1 << 16;

pub(crate) enum Blocks {
    Table {
        prefix: Vec<u32>,
        /// Linear index of each cell's block corner `(ix − 2, iy − 2, iz − 2)`.
        corner: Vec<usize>,
        /// Linear offsets of the 25 columns `(dx, dy) ∈ 0..5 × 0..5` from a corner, the
        /// centre column first, then its 8 neighbours, then the outer ring.
        columns: [usize; 25],
    },
    Lists {
        runs: Vec<[u32; 2]>,
        run_start: Vec<u32>,
    },
}

/// The runs of one block, as [`Blocks::around`] yields them.
pub(crate) enum Runs<'a> {
    Table { prefix: &'a [u32], corner: usize, columns: std::slice::Iter<'a, usize> },
    Lists(std::slice::Iter<'a, [u32; 2]>),
}

impl Iterator for Runs<'_> {
    type Item = [u32; 2];

    fn next(&mut self) -> Option<[u32; 2]> {
        match self {
            Runs::Table { prefix, corner, columns } => {
                for &column in columns.by_ref() {
                    let v = *corner + column;
                    let (first, end) = (prefix[v], prefix[v + 5]);
                    if first < end {
                        return Some([first, end]);
                    }
                }
                None
            }
            Runs::Lists(runs) => runs.next().copied(),
        }
    }
}

impl Blocks {
    /// `keys`: the occupied cells' keys, ascending, fields at bit offsets `shift`;
    /// `dims`: cells per axis, padding included; `points`: how many points the cells hold.
    pub(crate) fn new(keys: &[u64], shift: [u32; 3], dims: [u64; 3], points: usize) -> Blocks {
        let volume = dims.iter().try_fold(1u64, |v, &d| v.checked_mul(d));
        let budget = TABLE_CELLS_PER_POINT.saturating_mul(points as u64).saturating_add(TABLE_BASE).min(u64::from(u32::MAX));
        match volume {
            Some(volume) if volume <= budget => Blocks::table(keys, shift, dims, volume as usize),
            _ => {
                let (runs, run_start) = block_runs(keys, shift[0], shift[1]);
                Blocks::Lists { runs, run_start }
            }
        }
    }

    fn table(keys: &[u64], shift: [u32; 3], dims: [u64; 3], volume: usize) -> Blocks {
        let [_, ny, nz] = dims.map(|d| d as usize);
        let y_mask = (1u64 << (shift[0] - shift[1])) - 1;
        let z_mask = (1u64 << shift[1]) - 1;
        let linear = |key: u64| (((key >> shift[0]) as usize * ny) + ((key >> shift[1]) & y_mask) as usize) * nz + (key & z_mask) as usize;
        let mut prefix = Vec::with_capacity(volume + 1);
        for (c, &key) in keys.iter().enumerate() {
            prefix.resize(linear(key) + 1, c as u32); // entries up to cell c's: c cells before
        }
        prefix.resize(volume + 1, keys.len() as u32);
        let pad = PAD as usize;
        let to_corner = (pad * ny + pad) * nz + pad;
        // Padding: every cell is ≥ 2 from the box's low faces, so no corner underflows,
        // and ≥ 2 from the high faces, so `corner + column + 5 ≤ volume`.
        let corner = keys.iter().map(|&key| linear(key) - to_corner).collect();
        // Nearest columns first: the core test stops as soon as it has counted min_pts.
        let mut around: Vec<(usize, usize)> = (0..5).flat_map(|dx| (0..5).map(move |dy| (dx, dy))).collect();
        around.sort_by_key(|&(dx, dy)| dx.abs_diff(2).max(dy.abs_diff(2)));
        let mut columns = [0usize; 25];
        for (column, (dx, dy)) in columns.iter_mut().zip(around) {
            *column = (dx * ny + dy) * nz;
        }
        Blocks::Table { prefix, corner, columns }
    }

    /// The runs of cells around cell `c` (each neighbour column's once; in no set order).
    pub(crate) fn around(&self, c: usize) -> Runs<'_> {
        match self {
            Blocks::Table { prefix, corner, columns } => Runs::Table { prefix, corner: corner[c], columns: columns.iter() },
            Blocks::Lists { runs, run_start } => Runs::Lists(runs[run_start[c] as usize..run_start[c + 1] as usize].iter()),
        }
    }

    #[cfg(test)]
    pub(crate) fn is_table(&self) -> bool {
        matches!(self, Blocks::Table { .. })
    }
}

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
    let mut column_start: Vec<u32> = (0..keys.len()).filter(|&c| c == 0 || column_key(c) != column_key(c - 1)).map(|c| c as u32).collect();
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
