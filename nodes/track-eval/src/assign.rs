//! Maximum-weight bipartite assignment on top of `pathfinding`'s Kuhn–Munkres, for
//! rectangular matrices of either orientation.

use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;

/// The assignment of `rows` × `cols` that maximises the total `weight(row, col)`:
/// `result[row]` is the column given to that row, or `None` when the row got none
/// (only possible when rows > cols). Every row gets a column when rows ≤ cols, so callers
/// that want "no pair" must give such pairs weight 0 and drop them afterwards.
///
/// Kuhn–Munkres needs rows ≤ columns (it panics otherwise), so a tall matrix is solved
/// transposed. Weights are integers because the algorithm must not see NaN or ±∞ (it can
/// loop forever) and because exact arithmetic makes ties deterministic.
pub fn max_weight(
    rows: usize,
    cols: usize,
    weight: impl Fn(usize, usize) -> i64,
) -> Vec<Option<usize>> {
    let mut result = vec![None; rows];
    if rows == 0 || cols == 0 {
        return result;
    }
    if rows <= cols {
        let (_, cols_of_rows) = kuhn_munkres(&Matrix::from_fn(rows, cols, |(r, c)| weight(r, c)));
        for (r, c) in cols_of_rows.into_iter().enumerate() {
            result[r] = Some(c);
        }
    } else {
        let (_, rows_of_cols) = kuhn_munkres(&Matrix::from_fn(cols, rows, |(c, r)| weight(r, c)));
        for (c, r) in rows_of_cols.into_iter().enumerate() {
            result[r] = Some(c);
        }
    }
    result
}

/// A distance in `[0, max]` as an integer in `[0, SCALE]` (larger distances and NaN clamp
/// to `SCALE`). 1e9 steps keep the rounding far below any distance that matters (a
/// nanometre at a 1 m scale) while sums over thousands of pairs stay far from `i64::MAX`.
pub const SCALE: i64 = 1_000_000_000;

pub fn scaled(value: f64, max: f64) -> i64 {
    if value.is_finite() && value < max {
        ((value / max) * SCALE as f64).round().max(0.0) as i64
    } else {
        SCALE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_wide_tall_and_empty() {
        let w = [[1, 5], [4, 1]];
        assert_eq!(max_weight(2, 2, |r, c| w[r][c]), [Some(1), Some(0)]);
        // wide: each row gets a column, one column stays free.
        let w = [[1, 9, 2]];
        assert_eq!(max_weight(1, 3, |r, c| w[r][c]), [Some(1)]);
        // tall (rows > cols): solved transposed, one row left without a column.
        let w = [[1], [7], [3]];
        assert_eq!(max_weight(3, 1, |r, c| w[r][c]), [None, Some(0), None]);
        assert_eq!(max_weight(2, 0, |_, _| 0), [None, None]);
        assert!(max_weight(0, 4, |_, _| 0).is_empty());
    }

    #[test]
    fn scaling_clamps() {
        assert_eq!(scaled(0.0, 1.0), 0);
        assert_eq!(scaled(0.5, 1.0), SCALE / 2);
        assert_eq!(scaled(2.0, 1.0), SCALE);
        assert_eq!(scaled(f64::NAN, 1.0), SCALE);
    }
}
