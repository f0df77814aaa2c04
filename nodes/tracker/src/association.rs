//! Pairing tracks (rows) with detections (columns) on a cost matrix.
//!
//! A pair is allowed when its cost is finite and below `gate`; anything else (gated out,
//! or forbidden by class or height, written as `f64::INFINITY`) is never returned.
//!
//! Hungarian: minimum total cost where each track may also stay unassigned at a cost of
//! `gate`, so a pair is made only when it beats leaving its track alone, and the solution
//! is globally best (not merely the largest number of pairs). Solved by `pathfinding`'s
//! Kuhn–Munkres on integers, on a matrix padded with one "unassigned" column per track.

use crate::config::Association;
use pathfinding::prelude::{Matrix, kuhn_munkres_min};

/// Row-major cost matrix: `rows` tracks × `cols` detections.
#[derive(Clone, Debug, PartialEq)]
pub struct Costs {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

impl Costs {
    /// All pairs forbidden.
    pub fn new(rows: usize, cols: usize) -> Self {
        Costs {
            rows,
            cols,
            data: vec![f64::INFINITY; rows * cols],
        }
    }

    pub fn from_rows(rows: &[&[f64]]) -> Self {
        let cols = rows.first().map_or(0, |r| r.len());
        assert!(rows.iter().all(|r| r.len() == cols), "ragged cost rows");
        Costs {
            rows: rows.len(),
            cols,
            data: rows.concat(),
        }
    }

    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    pub fn set(&mut self, r: usize, c: usize, v: f64) {
        self.data[r * self.cols + c] = v;
    }

    fn allowed(&self, r: usize, c: usize, gate: f64) -> bool {
        let v = self.get(r, c);
        v.is_finite() && v < gate
    }
}

/// The (row, col) pairs `method` picks, sorted by row.
pub fn assign(method: Association, costs: &Costs, gate: f64) -> Vec<(usize, usize)> {
    match method {
        Association::Hungarian => hungarian(costs, gate),
        Association::Greedy => greedy(costs, gate),
    }
}

/// Integer units per `gate` of cost: resolution 1e-6 of the gate, far below any
/// meaningful difference of Mahalanobis distances, and far from i64 overflow.
const SCALE: f64 = 1e6;

/// Global nearest neighbour (see the module doc). Sorted by row.
pub fn hungarian(costs: &Costs, gate: f64) -> Vec<(usize, usize)> {
    let (n, m) = (costs.rows, costs.cols);
    if n == 0 || m == 0 || gate.is_nan() || gate <= 0.0 {
        return Vec::new();
    }
    // Columns 0..m are detections, m..m+n the "unassigned" column of each track, so
    // rows ≤ columns always holds (kuhn_munkres panics otherwise) and no transpose is
    // needed. Staying unassigned costs SCALE (= the gate); a forbidden cell costs more
    // than all tracks staying unassigned together, so the optimum never uses one.
    let unassigned = SCALE as i64;
    let forbidden = unassigned * (n as i64 + 1);
    let weights = Matrix::from_fn(n, m + n, |(r, c)| {
        if c >= m {
            if c - m == r { unassigned } else { forbidden }
        } else if costs.allowed(r, c, gate) {
            // < gate, so < SCALE: a pair never costs more than leaving its track alone.
            (costs.get(r, c) / gate * SCALE).round() as i64
        } else {
            forbidden
        }
    });
    let (_, columns) = kuhn_munkres_min(&weights);
    // Keep real pairs only, and re-check the gate: rounding must not let one through.
    columns
        .into_iter()
        .enumerate()
        .filter(|&(r, c)| c < m && costs.allowed(r, c, gate))
        .collect()
}

/// Nearest pair first, then the nearest of what is left, and so on. Sorted by row.
pub fn greedy(costs: &Costs, gate: f64) -> Vec<(usize, usize)> {
    let mut pairs: Vec<(f64, usize, usize)> = (0..costs.rows)
        .flat_map(|r| (0..costs.cols).map(move |c| (r, c)))
        .filter(|&(r, c)| costs.allowed(r, c, gate))
        .map(|(r, c)| (costs.get(r, c), r, c))
        .collect();
    // Ties by row then column, so the result never depends on sort stability.
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let (mut row_used, mut col_used) = (vec![false; costs.rows], vec![false; costs.cols]);
    let mut out = Vec::new();
    for (_, r, c) in pairs {
        if !row_used[r] && !col_used[c] {
            row_used[r] = true;
            col_used[c] = true;
            out.push((r, c));
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    /// Tracks at x = 0 and x = 1 both moved +0.6: detections at 0.6 and 1.6 (cost =
    /// squared distance). Greedy takes the nearest pair first, track 1 ↔ 0.6 (0.16), and
    /// leaves track 0 with 1.6 (2.56, outside a gate of 1): one pair, track 0 lost.
    /// Hungarian pairs both at 0.36 each.
    #[test]
    fn hungarian_beats_greedy_where_greedy_is_wrong() {
        let c = Costs::from_rows(&[&[0.36, 2.56], &[0.16, 0.36]]);
        assert_eq!(greedy(&c, 1.0), vec![(1, 0)]);
        assert_eq!(hungarian(&c, 1.0), vec![(0, 0), (1, 1)]);
        // With a wide gate greedy takes the far pair: total 2.72 against 0.72.
        assert_eq!(greedy(&c, 10.0), vec![(0, 1), (1, 0)]);
        assert_eq!(hungarian(&c, 10.0), vec![(0, 0), (1, 1)]);
    }

    #[test]
    fn gated_pairs_are_never_assigned() {
        // Every pair gated out: nothing, even though a full matching exists.
        let c = Costs::from_rows(&[&[9.3, 12.0], &[50.0, 9.21]]);
        assert!(hungarian(&c, 9.21).is_empty());
        assert!(greedy(&c, 9.21).is_empty());
        // Just inside the gate passes; forbidden (∞) never.
        let c = Costs::from_rows(&[&[9.2, INF], &[INF, INF]]);
        assert_eq!(hungarian(&c, 9.21), vec![(0, 0)]);
        assert_eq!(greedy(&c, 9.21), vec![(0, 0)]);
    }

    #[test]
    fn more_tracks_than_detections_and_the_reverse() {
        // 3 tracks, 1 detection: the nearest track gets it.
        let c = Costs::from_rows(&[&[4.0], &[1.0], &[2.0]]);
        assert_eq!(hungarian(&c, 9.0), vec![(1, 0)]);
        // 1 track, 3 detections.
        let c = Costs::from_rows(&[&[4.0, 0.5, 2.0]]);
        assert_eq!(hungarian(&c, 9.0), vec![(0, 1)]);
        // Empty sides.
        assert!(hungarian(&Costs::new(0, 3), 9.0).is_empty());
        assert!(hungarian(&Costs::new(3, 0), 9.0).is_empty());
        assert!(greedy(&Costs::new(0, 0), 9.0).is_empty());
    }

    /// Leaving a track unassigned costs the gate: one near-certain pair (0.1) plus one
    /// track alone (9) beats two mediocre pairs (8 + 8.5).
    #[test]
    fn a_pair_is_made_only_when_it_beats_leaving_the_track_alone() {
        let c = Costs::from_rows(&[&[0.1, 8.5], &[8.0, INF]]);
        assert_eq!(hungarian(&c, 9.0), vec![(0, 0)]);
        // With an easier second pair both are made.
        let c = Costs::from_rows(&[&[0.1, 2.0], &[1.0, INF]]);
        assert_eq!(hungarian(&c, 9.0), vec![(0, 1), (1, 0)]);
    }

    #[test]
    fn hungarian_finds_the_minimum_on_a_larger_case() {
        // Brute force over all permutations of 5 columns for 4 rows.
        let data = [
            [3.1, 0.4, 7.7, 2.2, 5.0],
            [0.9, 2.6, 1.1, 6.3, 0.7],
            [4.4, 1.3, 0.8, 0.6, 2.9],
            [2.0, 5.5, 3.3, 1.9, 0.2],
        ];
        let rows: Vec<&[f64]> = data.iter().map(|r| r.as_slice()).collect();
        let c = Costs::from_rows(&rows);
        let got: f64 = hungarian(&c, 100.0)
            .iter()
            .map(|&(r, col)| c.get(r, col))
            .sum();
        let mut best = f64::INFINITY;
        for a in 0..5 {
            for b in 0..5 {
                for d in 0..5 {
                    for e in 0..5 {
                        let cols = [a, b, d, e];
                        if (1..4).any(|i| cols[..i].contains(&cols[i])) {
                            continue;
                        }
                        best = best.min((0..4).map(|r| data[r][cols[r]]).sum());
                    }
                }
            }
        }
        assert!((got - best).abs() < 1e-9, "{got} vs {best}");
    }
}
