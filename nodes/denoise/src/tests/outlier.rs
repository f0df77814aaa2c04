use super::Xorshift;
use crate::outlier::{PAIRWISE_BELOW, Search, radius, statistical};

const BOTH: [Search; 2] = [Search::Pairwise, Search::KdTree];

fn on_x_axis(xs: &[f64]) -> Vec<[f64; 3]> {
    xs.iter().map(|&x| [x, 0.0, 0.0]).collect()
}

/// A 2 × 2 × 2 cube of 0.1 m plus one point 3 m away.
fn cube_and_stray() -> Vec<[f64; 3]> {
    let mut points: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            [
                (i & 1) as f64 * 0.1,
                (i >> 1 & 1) as f64 * 0.1,
                (i >> 2) as f64 * 0.1,
            ]
        })
        .collect();
    points.push([3.0, 0.0, 0.0]);
    points
}

#[test]
fn statistical_removes_the_stray_point() {
    for search in BOTH {
        let keep = statistical(&cube_and_stray(), 3, 1.0, search);
        assert_eq!(
            keep,
            [true, true, true, true, true, true, true, true, false],
            "{search:?}"
        );
    }
}

#[test]
fn statistical_threshold_follows_pcl() {
    // On a line at 0, 1, 2, 4 (k = 1): nearest distances 1, 1, 1, 2 → mean 1.25, sample
    // std 0.5. std_ratio 1 → threshold 1.75: only the last goes; std_ratio 1.5 → 2.0,
    // and "greater than" removes, so equality keeps it.
    let line = on_x_axis(&[0.0, 1.0, 2.0, 4.0]);
    for search in BOTH {
        assert_eq!(
            statistical(&line, 1, 1.0, search),
            [true, true, true, false]
        );
        assert_eq!(statistical(&line, 1, 1.5, search), [true; 4]);
    }
}

#[test]
fn statistical_keeps_clouds_of_at_most_k_points() {
    let far_apart = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [0.0, 50.0, 0.0],
        [0.0, 0.0, 900.0],
    ];
    assert_eq!(
        statistical(&far_apart, 4, 0.0, Search::Pairwise),
        [true; 4],
        "n = k: no statistics"
    );
    assert_eq!(
        statistical(&far_apart[..1], 4, 0.0, Search::Pairwise),
        [true]
    );
    assert!(statistical(&[], 4, 0.0, Search::Pairwise).is_empty());
    // n = k + 1 is scored.
    assert_eq!(
        statistical(&far_apart, 3, 0.0, Search::Pairwise)
            .iter()
            .filter(|&&k| !k)
            .count(),
        1
    );
}

#[test]
fn radius_counts_other_points_within_the_radius_inclusive() {
    // 0, 0.5, 1.5 on a line, radius 0.5: the first two are exactly 0.5 apart.
    let line = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.5, 0.0, 0.0]];
    for search in BOTH {
        assert_eq!(radius(&line, 0.5, 1, search), [true, true, false]);
        assert_eq!(
            radius(&line, 1.0, 2, search),
            [false, true, false],
            "the middle one has two"
        );
        assert_eq!(
            radius(&line, 0.1, 0, search),
            [true; 3],
            "min_neighbours 0 keeps all"
        );
    }
    assert_eq!(
        radius(&line[..1], 5.0, 1, Search::Pairwise),
        [false],
        "a lone point has no neighbours"
    );
    assert!(radius(&[], 5.0, 1, Search::KdTree).is_empty());
}

#[test]
fn duplicates_are_neighbours_at_distance_zero() {
    let same = vec![[1.0, 2.0, 3.0]; 100];
    for search in BOTH {
        assert_eq!(radius(&same, 0.01, 99, search), vec![true; 100]);
        assert_eq!(radius(&same, 0.01, 100, search), vec![false; 100]);
        assert_eq!(
            statistical(&same, 8, 0.0, search),
            vec![true; 100],
            "all mean distances 0 = the mean"
        );
    }
}

#[test]
fn huge_coordinates_do_not_panic() {
    let max = f32::MAX as f64;
    let mut points = vec![
        [max, max, max],
        [-max, -max, -max],
        [1.0e30, 0.0, 0.0],
        [0.0; 3],
        [0.0, 0.0, 0.1],
    ];
    points.extend((0..40).map(|i| [i as f64 * 0.05, 0.0, 0.0]));
    for search in BOTH {
        let keep = radius(&points, 0.2, 1, search);
        assert_eq!(&keep[..3], [false; 3]);
        let keep = statistical(&points, 2, 1.0, search);
        assert_eq!(&keep[..2], [false; 2]);
        assert!(keep[3..].iter().all(|&k| k));
    }
}

/// Clumps with duplicates and scattered points, for comparing the two searches.
fn random_cloud(rng: &mut Xorshift, n: usize) -> Vec<[f64; 3]> {
    let mut points = Vec::with_capacity(n);
    while points.len() < n {
        let p = [
            rng.uniform() as f64 * 6.0,
            rng.uniform() as f64 * 6.0,
            rng.uniform() as f64 * 2.0,
        ];
        points.push(p);
        if rng.uniform() < 0.3 {
            points.push(p); // an exact duplicate
        }
        for _ in 0..(rng.uniform() * 6.0) as usize {
            points.push([
                p[0] + rng.uniform() as f64 * 0.3,
                p[1] + rng.uniform() as f64 * 0.3,
                p[2],
            ]);
        }
    }
    points.truncate(n);
    points
}

#[test]
fn tree_and_pairwise_agree_on_random_clouds() {
    let mut rng = Xorshift(0x5eed);
    for round in 0..60 {
        let n = PAIRWISE_BELOW / 2 + round * 5;
        let points = random_cloud(&mut rng, n);
        let (r, m) = (0.1 + rng.uniform() * 0.5, 1 + round % 4);
        assert_eq!(
            radius(&points, r, m, Search::Pairwise),
            radius(&points, r, m, Search::KdTree),
            "radius, round {round}"
        );
        let (k, s) = (1 + round % 6, rng.uniform() * 2.0 - 0.5);
        let pairwise = statistical(&points, k, s, Search::Pairwise);
        assert_eq!(
            pairwise,
            statistical(&points, k, s, Search::KdTree),
            "statistical, round {round}"
        );
    }
}
