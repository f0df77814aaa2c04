//! The grid path against the k-d tree path (and the pairwise scan and the O(n²)
//! reference where the clouds are small enough), beyond the small random clouds that
//! `tests::tree_brute_force_and_reference_agree_on_random_clouds` runs through all three.

use super::{lattice, params, reference, uniform_cube};
use crate::dbscan::{Clustering, DbscanParams, NOISE, Search, dbscan, dbscan_with};
use crate::grid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// The grid's result, after checking it equals the tree's (and the pairwise scan's for
/// small clouds) and what `dbscan` returns.
fn grid_checked(points: &[[f32; 3]], p: &DbscanParams) -> Clustering {
    let grid = dbscan_with(points, p, Search::Grid).expect("valid params");
    for search in [Search::SparseGrid, Search::DenseGrid] {
        let forced = dbscan_with(points, p, search).expect("valid params");
        assert!(
            forced == grid,
            "{search:?} and Grid disagree ({p:?}, {} points)",
            points.len()
        );
    }
    let tree = dbscan_with(points, p, Search::KdTree).expect("valid params");
    if grid != tree {
        let i = (0..points.len())
            .find(|&i| grid.labels[i] != tree.labels[i] || grid.core[i] != tree.core[i]);
        let at = i.map(|i| {
            format!(
                "point {i} {:?}: grid {}/{}, tree {}/{}",
                points[i], grid.labels[i], grid.core[i], tree.labels[i], tree.core[i]
            )
        });
        panic!(
            "grid and k-d tree disagree ({p:?}, {} points): {}",
            points.len(),
            at.unwrap_or_else(|| "n_clusters".into())
        );
    }
    if points.len() <= 3000 {
        assert_eq!(
            grid,
            dbscan_with(points, p, Search::BruteForce).expect("valid params"),
            "grid and pairwise scan disagree"
        );
    }
    assert_eq!(dbscan(points, p).expect("valid params"), grid);
    grid
}

fn snap(points: &mut [[f32; 3]]) {
    for p in points {
        *p = p.map(|c| (c * 256.0).round() / 256.0);
    }
}

/// Blobs of random spread plus uniform clutter, with duplicates; sometimes on the 2⁻⁸ grid.
pub(super) fn cloud(rng: &mut ChaCha8Rng, n: usize) -> Vec<[f32; 3]> {
    let side = rng.random_range(1.0f32..20.0);
    let centres: Vec<[f32; 3]> = (0..rng.random_range(1..12))
        .map(|_| [0; 3].map(|_| rng.random_range(0.0..side)))
        .collect();
    let spread = Normal::new(0.0f32, rng.random_range(0.03..0.5)).expect("valid sigma");
    let clutter = rng.random_range(0.0..0.5);
    let mut points: Vec<[f32; 3]> = (0..n)
        .map(|_| {
            if rng.random_bool(clutter) {
                [0; 3].map(|_| rng.random_range(-1.0..side + 1.0))
            } else {
                let c = centres[rng.random_range(0..centres.len())];
                c.map(|c| c + spread.sample(rng))
            }
        })
        .collect();
    for i in 0..n {
        if rng.random_bool(0.05) {
            points[i] = points[rng.random_range(0..n)];
        }
    }
    if rng.random_bool(0.4) {
        snap(&mut points);
    }
    points
}

#[test]
fn grid_matches_the_tree_on_larger_random_clouds() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut clusters, mut borders, mut tables, mut lists) = (0, 0, 0, 0);
    for _ in 0..60 {
        let n = rng.random_range(400..12_000);
        let points = cloud(&mut rng, n);
        let eps = if rng.random_bool(0.3) {
            rng.random_range(10..100) as f32 / 256.0
        } else {
            rng.random_range(0.02..0.6)
        };
        let z_scale = [1.0, 1.0, 0.5, 2.0, rng.random_range(0.2..3.0)][rng.random_range(0..5)];
        let p = DbscanParams {
            eps,
            min_pts: rng.random_range(1..16),
            z_scale,
        };
        let scaled: Vec<[f32; 3]> = points
            .iter()
            .map(|&[x, y, z]| [x, y, z * z_scale])
            .collect();
        match grid::uses_table(&scaled, eps) {
            Some(true) => tables += 1,
            Some(false) => lists += 1,
            None => {}
        }
        let got = grid_checked(&points, &p);
        clusters += got.n_clusters;
        borders += (0..n)
            .filter(|&i| got.labels[i] != NOISE && !got.core[i])
            .count();
    }
    assert!(
        clusters > 1000 && borders > 1000,
        "weak sets: {clusters} clusters, {borders} border points"
    );
    assert!(
        tables > 10 && lists > 10,
        "both forms of blocks should be used ({tables} tables, {lists} lists)"
    );
}

#[test]
fn grid_matches_the_reference_with_pairs_at_exactly_eps() {
    // Coordinates multiples of 2⁻⁸ in a small box: differences and squared distances are
    // exact in f32, and with eps = 80/256, offsets like (48, 64, 0)/256 are exactly eps.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let eps = 80.0 / 256.0;
    let mut at_eps = 0;
    for round in 0..20 {
        let n = rng.random_range(400..1500);
        let steps = rng.random_range(10..30);
        let points: Vec<[f32; 3]> = (0..n)
            .map(|_| [0; 3].map(|_| (rng.random_range(0..steps) * 16) as f32 / 256.0))
            .collect();
        let p = DbscanParams {
            eps,
            min_pts: rng.random_range(1..8),
            z_scale: 1.0,
        };
        for (i, a) in points.iter().enumerate() {
            at_eps += points[i + 1..]
                .iter()
                .filter(|b| (0..3).map(|d| (a[d] - b[d]) * (a[d] - b[d])).sum::<f32>() == eps * eps)
                .count();
        }
        let got = grid_checked(&points, &p);
        assert_eq!(
            (got.labels, got.core),
            reference(&points, &p),
            "round {round}"
        );
    }
    assert!(at_eps > 1000, "only {at_eps} pairs at exactly eps");
}

#[test]
fn one_cluster_of_100k_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let points = uniform_cube(&mut rng, 100_000, 2.0);
    let got = grid_checked(&points, &params(0.2, 4));
    assert_eq!(got.n_clusters, 1);
    assert!(got.labels.iter().all(|&l| l == 0) && got.core.iter().all(|&c| c));
}

#[test]
fn all_noise() {
    // A lattice 0.5 m apart with eps 0.2: no point has a neighbour but itself.
    let points = lattice(20, 0.5);
    let got = grid_checked(&points, &params(0.2, 2));
    assert_eq!(
        (got.n_clusters, got.labels.iter().all(|&l| l == NOISE)),
        (0, true)
    );
    // Dense, but min_pts beyond any neighbourhood.
    let got = grid_checked(&points[..1000], &params(0.6, 100));
    assert_eq!((got.n_clusters, got.core.iter().any(|&c| c)), (0, false));
}

#[test]
fn min_pts_1_makes_every_finite_point_core() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut points = cloud(&mut rng, 5000);
    points[17] = [f32::NAN, 0.0, 0.0];
    let got = grid_checked(&points, &params(0.1, 1));
    assert_eq!(got.core.iter().filter(|&&c| !c).count(), 1);
    assert!(got.n_clusters > 10);
}

#[test]
fn non_finite_points_in_a_large_cloud() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut points = cloud(&mut rng, 6000);
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    for i in (0..points.len()).step_by(7) {
        points[i][rng.random_range(0..3)] = bad[rng.random_range(0..3)];
    }
    let got = grid_checked(&points, &params(0.3, 4));
    assert!(
        (0..points.len())
            .step_by(7)
            .all(|i| got.labels[i] == NOISE && !got.core[i])
    );
    assert!(got.n_clusters > 0);
    // z overflowing through z_scale is non-finite too; the rest still clusters.
    points[1] = [0.0, 0.0, 3e38];
    let got = grid_checked(
        &points,
        &DbscanParams {
            eps: 0.3,
            min_pts: 4,
            z_scale: 2.0,
        },
    );
    assert_eq!((got.labels[1], got.core[1]), (NOISE, false));
    assert!(got.n_clusters > 0);
}

#[test]
fn z_scale_is_applied_before_the_grid() {
    // Columns of points 0.15 m apart vertically, 1 m apart horizontally: eps 0.2 joins a
    // column with z_scale 1, z_scale 2 makes them 0.3 apart (noise), 0.5 keeps them joined.
    let points: Vec<[f32; 3]> = (0..2000)
        .map(|i| {
            [
                (i % 20) as f32,
                (i / 20 % 10) as f32,
                (i / 200) as f32 * 0.15,
            ]
        })
        .collect();
    let with_scale = |z_scale| {
        grid_checked(
            &points,
            &DbscanParams {
                eps: 0.2,
                min_pts: 3,
                z_scale,
            },
        )
    };
    assert_eq!(with_scale(1.0).n_clusters, 200);
    assert_eq!(with_scale(2.0).n_clusters, 0);
    assert_eq!(with_scale(0.5).n_clusters, 200);
}

const LAYOUTS: [grid::Layout; 3] = [
    grid::Layout::Auto,
    grid::Layout::Sparse,
    grid::Layout::Dense,
];

#[test]
fn what_the_grid_cannot_hold_goes_to_the_tree() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut points = cloud(&mut rng, 2000);
    points.push([1e30, 0.0, 0.0]); // 10³⁰ m across: too many cells for a 64-bit key
    for layout in LAYOUTS {
        assert!(grid::dbscan(&points, 0.2, 4, layout).is_none());
    }
    grid_checked(&points, &params(0.2, 4));
    // eps² below the normal f32 range.
    let tiny: Vec<[f32; 3]> = (0..500).map(|i| [i as f32 * 1e-20, 0.0, 0.0]).collect();
    for layout in LAYOUTS {
        assert!(grid::dbscan(&tiny, 1e-16, 2, layout).is_none());
    }
    assert_eq!(grid_checked(&tiny, &params(1.5e-20, 2)).n_clusters, 1);
    // Far from the origin, but compact: the grid holds it.
    let far: Vec<[f32; 3]> = points[..2000]
        .iter()
        .map(|p| [p[0] + 1e5, p[1] - 3e5, p[2]])
        .collect();
    for layout in LAYOUTS {
        assert!(grid::dbscan(&far, 0.2, 4, layout).is_some());
    }
    grid_checked(&far, &params(0.2, 4));
}

#[test]
fn crowded_cells_joined_only_by_a_pair_at_exactly_eps() {
    // Two tight groups of 18 points (one eps/√3 cell each, all core), whose only pairs
    // within eps = 0.25 are exactly eps apart along x (2⁻⁸ grid: exact in f32): the
    // bounding-box pruning of `cells_connected` must not drop them. Then 200 lone
    // points 1 m apart, so that `dbscan` takes a grid.
    let group = |x0: i32| -> Vec<[f32; 3]> {
        (0..18)
            .map(|i| {
                let (x, y, z) = (x0 + i % 3, i / 3 % 3, i / 9);
                [x as f32 / 256.0, y as f32 / 256.0, z as f32 / 256.0]
            })
            .collect()
    };
    let lone = (0..200).map(|i| [10.0 + (i % 10) as f32, (i / 10) as f32, 5.0]);
    for gap in [64, 65] {
        // Group A spans x ∈ [−2, 0]/256, group B [gap, gap + 2]/256: nearest pairs gap/256.
        let points: Vec<[f32; 3]> = group(-2)
            .into_iter()
            .chain(group(gap))
            .chain(lone.clone())
            .collect();
        let got = grid_checked(&points, &params(0.25, 4));
        assert_eq!((got.labels, got.core), reference(&points, &params(0.25, 4)));
        assert_eq!(
            got.n_clusters,
            if gap == 64 { 1 } else { 2 },
            "gap {gap}/256"
        );
    }
}
