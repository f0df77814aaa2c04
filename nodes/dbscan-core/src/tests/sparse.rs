//! The sparse grid (`grid::sparse`, cells of eps, each pair once) against the O(n²)
//! reference and the other paths, on what is particular to it: the choice by occupancy
//! and by size (both sides of `sparse::DENSE_FROM` and of `dbscan::GRID_FROM`), the pair
//! budget, pairs at exactly eps across cell faces, duplicates, and buffers reused
//! between calls of different sizes.

use super::grid::cloud;
use super::{lattice, params, reference, uniform_cube};
use crate::dbscan::{GRID_FROM, Search, dbscan, dbscan_with};
use crate::grid::{GiveUp, sparse_dbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// All paths agree with each other and with the reference; returns the number of clusters.
fn checked(points: &[[f32; 3]], eps: f32, min_pts: usize) -> usize {
    let p = params(eps, min_pts);
    let expected = reference(points, &p);
    for search in [
        Search::Grid,
        Search::SparseGrid,
        Search::DenseGrid,
        Search::BruteForce,
        Search::KdTree,
    ] {
        let got = dbscan_with(points, &p, search).expect("valid params");
        assert!(
            (&got.labels, &got.core) == (&expected.0, &expected.1),
            "{search:?} differs from the reference ({p:?}, {} points)",
            points.len()
        );
        let clusters = got
            .labels
            .iter()
            .filter(|&&l| l >= 0)
            .max()
            .map_or(0, |&l| l + 1);
        assert_eq!(got.n_clusters, clusters as usize);
    }
    let got = dbscan(points, &p).expect("valid params");
    assert_eq!((got.labels, got.core), expected);
    got.n_clusters
}

/// What the sparse path does with these points: `Ok(())` if it clusters them, else why not.
fn sparse_outcome(points: &[[f32; 3]], eps: f32, check_occupancy: bool) -> Result<(), GiveUp> {
    let finite: Vec<u32> = (0..points.len() as u32).collect();
    sparse_dbscan(points, &finite, eps, 4, check_occupancy).map(|_| ())
}

#[test]
fn the_occupancy_picks_the_grid() {
    // Cells of eps = 0.2 (a hair more): a lattice of 0.07 puts about 3 × 3 × 3 = 27 points
    // in a cell (crowded, ≥ DENSE_FROM = 12), one of 0.1 about 2 × 2 × 2 = 8 (below), one
    // of 0.15 about 1–2.
    let crowded = lattice(17, 0.07);
    let medium = lattice(12, 0.1);
    let sparse = lattice(12, 0.15);
    assert_eq!(sparse_outcome(&crowded, 0.2, true), Err(GiveUp::Dense));
    assert_eq!(sparse_outcome(&medium, 0.2, true), Ok(()));
    assert_eq!(sparse_outcome(&sparse, 0.2, true), Ok(()));
    // Forced, the crowded lattice overflows the pair budget (~49 pairs per point).
    assert_eq!(sparse_outcome(&crowded, 0.2, false), Err(GiveUp::Dense));
    for points in [&crowded, &medium, &sparse] {
        assert_eq!(checked(points, 0.2, 4), 1);
        assert_eq!(checked(points, 0.2, 200), 0);
    }
}

#[test]
fn the_sampled_occupancy_picks_the_grid_of_large_clouds() {
    // As above with 13 824 and 39 304 points, over SAMPLE_FROM: the estimate from the sample. The
    // input order is a lattice's, which a strided sample would alias with.
    let crowded = lattice(34, 0.07);
    let sparse = lattice(24, 0.15);
    assert_eq!(sparse_outcome(&crowded, 0.2, true), Err(GiveUp::Dense));
    assert_eq!(sparse_outcome(&sparse, 0.2, true), Ok(()));
    let p = params(0.2, 4);
    for points in [&crowded, &sparse] {
        let got = dbscan(points, &p).expect("valid params");
        assert_eq!(
            got,
            dbscan_with(points, &p, Search::KdTree).expect("valid params")
        );
        assert_eq!(got.n_clusters, 1);
    }
}

#[test]
fn a_cloud_over_the_pair_budget_goes_to_the_eps_grid() {
    // 3000 points within a few mm: 4.5 million pairs, far over 32 per point.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let points = uniform_cube(&mut rng, 3000, 0.005);
    assert_eq!(sparse_outcome(&points, 0.2, false), Err(GiveUp::Dense));
    let p = params(0.2, 4);
    let got = dbscan_with(&points, &p, Search::SparseGrid).expect("valid params");
    assert_eq!(
        got,
        dbscan_with(&points, &p, Search::KdTree).expect("valid params")
    );
    assert_eq!(got.n_clusters, 1);
}

#[test]
fn pairs_at_exactly_eps_across_cell_faces() {
    // eps = 0.25 and coordinates multiples of 0.25 (exact in f32): neighbours along the
    // axes are exactly eps apart, in adjacent cells of edge 0.25 · (1 + 10⁻⁵); the
    // diagonals (0.354) are not neighbours. min_pts 7 = the point and its 6 axis
    // neighbours: only interior points are core.
    let points = lattice(8, 0.25);
    assert_eq!(checked(&points, 0.25, 7), 1);
    assert_eq!(checked(&points, 0.25, 8), 0);
    // Shifted off the origin and with z scaled, on the 2⁻⁸ grid: still exact.
    let moved: Vec<[f32; 3]> = points
        .iter()
        .map(|&[x, y, z]| [x + 3.0, y - 7.5, z * 0.5])
        .collect();
    // Now only the z neighbours (0.125 apart) are within eps: one chain per column.
    assert_eq!(checked(&moved, 0.125, 2), 64);
    // 200 pairs one ulp inside eps, and one ulp outside (squared, 2⁻⁴ ∓ 2⁻²⁷ and
    // 2⁻⁴ + 2⁻²⁶: exact either side of eps² = 2⁻⁴), each pair on its own line.
    let eps = 0.25f32;
    let pairs = |gap: f32| -> Vec<[f32; 3]> {
        (0..200)
            .flat_map(|k| [[0.0, k as f32, 0.0], [gap, k as f32, 0.0]])
            .collect()
    };
    assert_eq!(checked(&pairs(eps), eps, 2), 200);
    assert_eq!(
        checked(&pairs(f32::from_bits(eps.to_bits() - 1)), eps, 2),
        200
    );
    assert_eq!(
        checked(&pairs(f32::from_bits(eps.to_bits() + 1)), eps, 2),
        0
    );
}

#[test]
fn duplicates_and_all_noise() {
    // Clumps of identical points, 1 m apart: a clump of ≥ min_pts is a cluster, the rest
    // noise.
    let points: Vec<[f32; 3]> = (0..600)
        .map(|i| {
            let clump = i % 150;
            [clump as f32, (clump % 7) as f32, 0.0]
        })
        .collect(); // 150 clumps of 4 identical points
    assert_eq!(checked(&points, 0.2, 4), 150);
    assert_eq!(checked(&points, 0.2, 5), 0);
    // No point within eps of another.
    let apart = lattice(7, 0.5);
    assert_eq!(checked(&apart, 0.2, 2), 0);
    assert_eq!(checked(&apart, 0.2, 1), apart.len());
}

#[test]
fn both_sides_of_the_size_threshold() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for n in [
        GRID_FROM - 2,
        GRID_FROM - 1,
        GRID_FROM,
        GRID_FROM + 1,
        2 * GRID_FROM,
    ] {
        for _ in 0..10 {
            let points = cloud(&mut rng, n);
            let eps = rng.random_range(0.05..0.5);
            checked(&points, eps, rng.random_range(1..8));
        }
    }
}

#[test]
fn buffers_kept_between_calls_of_any_size() {
    // One thread, calls of growing and shrinking size: each result as from fresh buffers.
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let clouds: Vec<Vec<[f32; 3]>> = [5000, 300, 20_000, 160, 3000, 20_000, 1]
        .iter()
        .map(|&n| cloud(&mut rng, n))
        .collect();
    let p = params(0.2, 4);
    for points in &clouds {
        let got = dbscan_with(points, &p, Search::SparseGrid).expect("valid params");
        assert_eq!(
            got,
            dbscan_with(points, &p, Search::DenseGrid).expect("valid params")
        );
    }
    // The same clouds on another thread (its own buffers), and again here.
    let first: Vec<_> = clouds
        .iter()
        .map(|c| dbscan_with(c, &p, Search::SparseGrid).expect("valid params"))
        .collect();
    let other = std::thread::scope(|s| {
        s.spawn(|| {
            clouds
                .iter()
                .map(|c| dbscan_with(c, &p, Search::SparseGrid).expect("valid params"))
                .collect::<Vec<_>>()
        })
        .join()
        .expect("no panic")
    });
    assert_eq!(first, other);
}
