//! Optimal one-to-one matching of two point sets in the ground plane within a gate, on top
//! of `pathfinding`'s Kuhn–Munkres.

use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;

/// Distances are handed to the solver as integers in `[0, SCALE]` per gate: Kuhn–Munkres
/// must not see NaN or ±∞ (it can loop forever), and exact arithmetic makes ties
/// deterministic. 1e9 steps per gate keep rounding far below a millimetre.
const SCALE: i64 = 1_000_000_000;

/// Distance in the XY plane; NaN or ±∞ in any coordinate gives +∞ (never within a gate).
pub fn distance_xy(a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    if d.is_finite() { d } else { f64::INFINITY }
}

/// The pairs `(left index, right index, distance)` of the matching with the most pairs
/// at distance ≤ `gate` and, among those, the smallest sum of distances. Each point is in
/// at most one pair. Sorted by left index.
pub fn match_within(left: &[[f64; 2]], right: &[[f64; 2]], gate: f64) -> Vec<(usize, usize, f64)> {
    if left.is_empty() || right.is_empty() {
        return Vec::new();
    }
    let distance = |l: usize, r: usize| distance_xy(left[l], right[r]);
    // A gated pair is worth `big` minus its scaled distance, an ungated one 0: one pair
    // more always outweighs any saving in distance, as `big` > (pairs possible) × SCALE.
    let big = (left.len().min(right.len()) as i64 + 1) * SCALE;
    let weight = |l: usize, r: usize| {
        let d = distance(l, r);
        if d <= gate {
            big - ((d / gate) * SCALE as f64).round() as i64
        } else {
            0
        }
    };
    // Kuhn–Munkres needs rows ≤ columns (it panics otherwise): put the shorter side in rows.
    let transpose = left.len() > right.len();
    let (rows, cols) = if transpose {
        (right.len(), left.len())
    } else {
        (left.len(), right.len())
    };
    let matrix = Matrix::from_fn(rows, cols, |(r, c)| {
        if transpose {
            weight(c, r)
        } else {
            weight(r, c)
        }
    });
    let (_, col_of_row) = kuhn_munkres(&matrix);
    let mut pairs: Vec<(usize, usize, f64)> = col_of_row
        .into_iter()
        .enumerate()
        .map(|(r, c)| if transpose { (c, r) } else { (r, c) })
        .filter_map(|(l, r)| {
            let d = distance(l, r);
            // Every row gets a column; pairs outside the gate are "no pair".
            (d <= gate).then_some((l, r, d))
        })
        .collect();
    pairs.sort_unstable_by_key(|p| p.0);
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn most_pairs_beats_least_distance() {
        // Greedy nearest-first would pair left 0 with right 0 (0.1 m) and leave left 1
        // (0.4 m from right 0, 0.9 m from right 1) unmatched at a 0.5 m gate; the optimum
        // is two pairs: (0, 1) at 0.45 and (1, 0) at 0.4.
        let left = [[0.0, 0.0], [0.5, 0.0]];
        let right = [[0.1, 0.0], [-0.45, 0.0]];
        let pairs = match_within(&left, &right, 0.5);
        assert_eq!(
            pairs.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(),
            [(0, 1), (1, 0)]
        );
        assert!((pairs[0].2 - 0.45).abs() < 1e-12 && (pairs[1].2 - 0.4).abs() < 1e-12);
    }

    #[test]
    fn among_equal_counts_the_least_total_distance() {
        // Two truths, two detections, all four pairs within the gate: (0,0)+(1,1) = 0.2
        // beats (0,1)+(1,0) = 0.6.
        let left = [[0.0, 0.0], [0.4, 0.0]];
        let right = [[0.1, 0.0], [0.3, 0.0]];
        let pairs = match_within(&left, &right, 0.5);
        assert_eq!(
            pairs.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(),
            [(0, 0), (1, 1)]
        );
    }

    #[test]
    fn gate_is_inclusive() {
        assert_eq!(match_within(&[[0.0, 0.0]], &[[0.0, 0.5]], 0.5).len(), 1);
        assert!(match_within(&[[0.0, 0.0]], &[[0.0, 0.500001]], 0.5).is_empty());
    }

    #[test]
    fn one_point_never_takes_two() {
        // One left point between two right points, both within the gate: one pair only,
        // with the nearer one; either orientation of the matrix.
        let pairs = match_within(&[[0.0, 0.0]], &[[0.3, 0.0], [-0.2, 0.0]], 0.5);
        assert_eq!(
            pairs.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(),
            [(0, 1)]
        );
        let pairs = match_within(&[[0.3, 0.0], [-0.2, 0.0]], &[[0.0, 0.0]], 0.5);
        assert_eq!(
            pairs.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(),
            [(1, 0)]
        );
    }

    #[test]
    fn empty_sides_and_non_finite_points() {
        assert!(match_within(&[], &[[0.0, 0.0]], 0.5).is_empty());
        assert!(match_within(&[[0.0, 0.0]], &[], 0.5).is_empty());
        assert!(match_within(&[[f64::NAN, 0.0]], &[[0.0, 0.0]], 0.5).is_empty());
        assert!(match_within(&[[f64::INFINITY, 0.0]], &[[f64::INFINITY, 0.0]], 0.5).is_empty());
        assert_eq!(distance_xy([f64::NAN, 0.0], [0.0, 0.0]), f64::INFINITY);
    }
}
