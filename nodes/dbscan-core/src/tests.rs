use crate::dbscan::{DbscanParams, NOISE, Search, dbscan, dbscan_with};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

mod crossover;
mod grid;
mod sparse;
mod threads;

pub(crate) fn params(eps: f32, min_pts: usize) -> DbscanParams {
    DbscanParams {
        eps,
        min_pts,
        z_scale: 1.0,
    }
}

/// The first `n` points of a lattice of spacing `step` from the origin, filled `side` ×
/// `side` layer by layer upwards.
pub(crate) fn lattice_points(n: usize, side: usize, step: f32) -> Vec<[f32; 3]> {
    (0..n)
        .map(|i| {
            [
                (i % side) as f32 * step,
                (i / side % side) as f32 * step,
                (i / side / side) as f32 * step,
            ]
        })
        .collect()
}

/// `side³` points on a lattice of spacing `step`.
pub(crate) fn lattice(side: usize, step: f32) -> Vec<[f32; 3]> {
    lattice_points(side * side * side, side, step)
}

/// `n` points uniform in the cube `[0, side)³`.
pub(crate) fn uniform_cube(rng: &mut ChaCha8Rng, n: usize, side: f32) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| [0; 3].map(|_| rng.random_range(0.0..side)))
        .collect()
}

/// The origin and 40 points around it in the xy plane, 0.04 % beyond `eps`: inside the
/// tree's slack radius, so its min_pts-nearest shortcut must fall back to an exact count.
pub(crate) fn origin_in_a_ring_just_beyond(eps: f32) -> Vec<[f32; 3]> {
    let ring = (0..40).map(|k| {
        let a = k as f32 * std::f32::consts::TAU / 40.0;
        [eps * 1.0004 * a.cos(), eps * 1.0004 * a.sin(), 0.0]
    });
    std::iter::once([0.0; 3]).chain(ring).collect()
}

fn on_x_axis(xs: &[f32]) -> Vec<[f32; 3]> {
    xs.iter().map(|&x| [x, 0.0, 0.0]).collect()
}

/// Runs all three search paths, checks they agree, returns (labels, core).
fn labels_and_core(points: &[[f32; 3]], p: &DbscanParams) -> (Vec<i32>, Vec<bool>) {
    let brute = dbscan_with(points, p, Search::BruteForce).expect("valid params");
    let tree = dbscan_with(points, p, Search::KdTree).expect("valid params");
    assert_eq!(brute, tree, "brute force and k-d tree disagree");
    for search in [Search::Grid, Search::SparseGrid, Search::DenseGrid] {
        let grid = dbscan_with(points, p, search).expect("valid params");
        assert_eq!(grid, tree, "{search:?} and k-d tree disagree");
    }
    assert_eq!(dbscan(points, p).expect("valid params"), tree);
    (tree.labels, tree.core)
}

#[test]
fn core_border_and_noise_on_a_line() {
    // eps 1, min_pts 3: 0 and 3 are borders (2 neighbours each, themselves included),
    // 4.5 is 1.5 from the nearest point; a distance of exactly eps counts.
    let points = on_x_axis(&[0.0, 1.0, 2.0, 3.0, 4.5, 10.0, 20.0, 20.5, 21.0, 30.0]);
    let (labels, core) = labels_and_core(&points, &params(1.0, 3));
    assert_eq!(labels, [0, 0, 0, 0, -1, -1, 1, 1, 1, -1]);
    assert_eq!(
        core,
        [
            false, true, true, false, false, false, true, true, true, false
        ]
    );
}

#[test]
fn a_bridge_of_core_points_merges_two_clusters() {
    // 5 and 7 each have 4 points within 3 (themselves included): core, so A and B connect.
    let points = on_x_axis(&[0.0, 1.0, 2.0, 3.0, 5.0, 7.0, 9.0, 10.0, 11.0, 12.0]);
    let (labels, core) = labels_and_core(&points, &params(3.0, 4));
    assert_eq!(labels, [0; 10]);
    assert!(core.iter().all(|&c| c));
}

#[test]
fn a_bridge_of_border_points_does_not_merge() {
    // 6 has only 3 points within 3 (3, 6, 9): a border of both clusters, which stay apart;
    // it takes the lower-numbered one.
    let points = on_x_axis(&[0.0, 1.0, 2.0, 3.0, 6.0, 9.0, 10.0, 11.0, 12.0]);
    let (labels, core) = labels_and_core(&points, &params(3.0, 4));
    assert_eq!(labels, [0, 0, 0, 0, 0, 1, 1, 1, 1]);
    assert!(!core[4]);
}

#[test]
fn a_border_tie_goes_to_the_cluster_discovered_first() {
    // Same layout, B listed first: B becomes cluster 0 and wins the bridge point, even
    // though A's core point 3 comes before B's core point 9 in the bridge's neighbourhood.
    let points = on_x_axis(&[12.0, 11.0, 10.0, 9.0, 6.0, 0.0, 1.0, 2.0, 3.0]);
    let (labels, _) = labels_and_core(&points, &params(3.0, 4));
    assert_eq!(labels, [0, 0, 0, 0, 0, 1, 1, 1, 1]);
    // The bridge listed before both clusters does not change that: it is no seed.
    let points = on_x_axis(&[6.0, 12.0, 11.0, 10.0, 9.0, 0.0, 1.0, 2.0, 3.0]);
    let (labels, _) = labels_and_core(&points, &params(3.0, 4));
    assert_eq!(labels, [0, 0, 0, 0, 0, 1, 1, 1, 1]);
}

#[test]
fn points_just_beyond_eps_do_not_count() {
    let eps = 0.5;
    let mut points = origin_in_a_ring_just_beyond(eps);
    let (labels, core) = labels_and_core(&points, &params(eps, 2));
    assert!(!core[0] && labels[0] == NOISE);
    points.push([0.0, 0.0, 0.25]); // one real neighbour makes the centre core
    let (labels, core) = labels_and_core(&points, &params(eps, 2));
    assert!(core[0] && labels[0] == 0);
}

#[test]
fn identical_points_form_one_cluster() {
    // 100 copies: more than a k-d-tree leaf holds on one coordinate.
    let points = vec![[1.5, -2.0, 0.25]; 100];
    let (labels, core) = labels_and_core(&points, &params(0.2, 4));
    assert_eq!(labels, vec![0; 100]);
    assert!(core.iter().all(|&c| c));
}

#[test]
fn empty_input() {
    let c = dbscan(&[], &params(0.2, 4)).expect("valid params");
    assert_eq!((c.labels.len(), c.core.len(), c.n_clusters), (0, 0, 0));
    assert_eq!(dbscan_with(&[], &params(0.2, 4), Search::KdTree), Ok(c));
}

#[test]
fn all_noise_when_min_pts_exceeds_the_set() {
    let points = vec![[0.0, 0.0, 0.0]; 10];
    let (labels, core) = labels_and_core(&points, &params(0.2, 11));
    assert_eq!(labels, [NOISE; 10]);
    assert_eq!(core, [false; 10]);
}

#[test]
fn a_single_point_with_min_pts_1_is_its_own_cluster() {
    let (labels, core) = labels_and_core(&[[3.0, 4.0, 5.0]], &params(0.2, 1));
    assert_eq!((labels, core), (vec![0], vec![true]));
    // And with min_pts 1 every isolated point is a cluster, numbered in input order.
    let (labels, _) = labels_and_core(&on_x_axis(&[0.0, 5.0, 10.0]), &params(0.2, 1));
    assert_eq!(labels, [0, 1, 2]);
}

#[test]
fn z_scale_stretches_or_squeezes_height() {
    let with_scale = |points: &[[f32; 3]], z_scale| {
        labels_and_core(
            points,
            &DbscanParams {
                eps: 0.2,
                min_pts: 2,
                z_scale,
            },
        )
        .0
    };
    let stacked = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.25]];
    assert_eq!(with_scale(&stacked, 1.0), [NOISE, NOISE]);
    assert_eq!(with_scale(&stacked, 0.5), [0, 0]); // 0.125 apart
    let close = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.125]];
    assert_eq!(with_scale(&close, 1.0), [0, 0]);
    assert_eq!(with_scale(&close, 2.0), [NOISE, NOISE]); // 0.25 apart
    // Horizontal distances are untouched.
    let side = [[0.0, 0.0, 0.0], [0.125, 0.0, 0.0]];
    assert_eq!(with_scale(&side, 8.0), [0, 0]);
}

#[test]
fn non_finite_points_are_noise_and_count_for_no_one() {
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    // Three good points and min_pts 4: only the bad ones could make them core.
    let points = [
        [nan, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, inf, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, 0.0, -inf],
        [0.0, 0.1, 0.0],
    ];
    let (labels, core) = labels_and_core(&points, &params(0.2, 4));
    assert_eq!(labels, [NOISE; 6]);
    assert_eq!(core, [false; 6]);
    let (labels, core) = labels_and_core(&points, &params(0.2, 3));
    assert_eq!(labels, [-1, 0, -1, 0, -1, 0]);
    assert_eq!(core, [false, true, false, true, false, true]);
    // Many NaN "duplicates" are not a cluster, and a huge eps (eps² = inf) admits no NaN.
    let many = vec![[nan; 3]; 50];
    assert_eq!(labels_and_core(&many, &params(0.2, 1)).0, vec![NOISE; 50]);
    assert_eq!(labels_and_core(&points, &params(1e30, 4)).0, [NOISE; 6]);
    // z overflowing to infinity through z_scale is non-finite too.
    let tall = [[0.0, 0.0, 3e38], [0.0, 0.0, 3e38]];
    assert_eq!(
        labels_and_core(
            &tall,
            &DbscanParams {
                eps: 0.2,
                min_pts: 1,
                z_scale: 2.0
            }
        )
        .0,
        [NOISE; 2]
    );
}

#[test]
fn invalid_params_are_errors_naming_the_key() {
    let points = [[0.0; 3]];
    for (p, key) in [
        (params(0.0, 4), "config.eps"),
        (params(-1.0, 4), "config.eps"),
        (params(f32::NAN, 4), "config.eps"),
        (params(f32::INFINITY, 4), "config.eps"),
        (params(0.2, 0), "config.min_pts"),
        (
            DbscanParams {
                z_scale: 0.0,
                ..params(0.2, 4)
            },
            "config.z_scale",
        ),
        (
            DbscanParams {
                z_scale: f32::NAN,
                ..params(0.2, 4)
            },
            "config.z_scale",
        ),
    ] {
        let err = dbscan(&points, &p).expect_err("invalid params");
        assert!(err.starts_with(key), "{err:?} should name {key}");
    }
}

#[test]
fn a_long_chain_does_not_overflow_the_stack() {
    // 100k points 0.1 apart: one cluster reached point by point from the first.
    let points: Vec<[f32; 3]> = (0..100_000).map(|i| [i as f32 * 0.1, 0.0, 0.0]).collect();
    let c = dbscan(&points, &params(0.15, 3)).expect("valid params");
    assert_eq!(c.n_clusters, 1);
    assert!(c.labels.iter().all(|&l| l == 0));
}

/// O(n²) reference, written differently from the library on purpose: neighbourhoods as
/// lists, core components by label propagation, then the numbering and border rules
/// stated in the module docs (clusters in order of their lowest core index; a border
/// point takes the lowest cluster number among its core neighbours).
fn reference(points: &[[f32; 3]], p: &DbscanParams) -> (Vec<i32>, Vec<bool>) {
    let scaled: Vec<[f32; 3]> = points
        .iter()
        .map(|&[x, y, z]| [x, y, z * p.z_scale])
        .collect();
    let finite = |a: &[f32; 3]| a.iter().all(|c| c.is_finite());
    let eps2 = p.eps * p.eps;
    let close = |a: &[f32; 3], b: &[f32; 3]| {
        let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        finite(a) && finite(b) && dx * dx + dy * dy + dz * dz <= eps2
    };
    let n = scaled.len();
    let hood: Vec<Vec<usize>> = (0..n)
        .map(|i| (0..n).filter(|&j| close(&scaled[i], &scaled[j])).collect())
        .collect();
    let core: Vec<bool> = hood.iter().map(|h| h.len() >= p.min_pts).collect();
    // Component id of each core point = the smallest core index reachable (fixpoint).
    let mut root: Vec<usize> = (0..n).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for i in (0..n).filter(|&i| core[i]) {
            for &j in hood[i].iter().filter(|&&j| core[j]) {
                if root[j] < root[i] {
                    root[i] = root[j];
                    changed = true;
                }
            }
        }
    }
    let mut roots: Vec<usize> = (0..n).filter(|&i| core[i]).map(|i| root[i]).collect();
    roots.sort_unstable();
    roots.dedup();
    let number = |r: usize| roots.binary_search(&r).map_or(NOISE, |k| k as i32);
    let labels = (0..n)
        .map(|i| {
            if core[i] {
                number(root[i])
            } else {
                hood[i]
                    .iter()
                    .filter(|&&j| core[j])
                    .map(|&j| number(root[j]))
                    .min()
                    .unwrap_or(NOISE)
            }
        })
        .collect();
    (labels, core)
}

/// A few blobs plus uniform noise, optionally snapped to a grid so that exact ties
/// (distances equal to eps, duplicates) are common.
fn random_cloud(rng: &mut ChaCha8Rng) -> Vec<[f32; 3]> {
    let n = rng.random_range(0..400);
    let blobs: Vec<[f32; 3]> = (0..rng.random_range(1..5))
        .map(|_| {
            [
                rng.random_range(0.0..3.0),
                rng.random_range(0.0..2.0),
                rng.random_range(0.0..1.5),
            ]
        })
        .collect();
    let spread = Normal::new(0.0f32, rng.random_range(0.05..0.3)).expect("valid sigma");
    let grid = if rng.random_bool(0.3) {
        Some(rng.random_range(0.02f32..0.1))
    } else {
        None
    };
    (0..n)
        .map(|_| {
            let mut p = if rng.random_bool(0.2) {
                [
                    rng.random_range(0.0..3.0),
                    rng.random_range(0.0..2.0),
                    rng.random_range(0.0..1.5),
                ]
            } else {
                let c = blobs[rng.random_range(0..blobs.len())];
                [
                    c[0] + spread.sample(rng),
                    c[1] + spread.sample(rng),
                    c[2] + spread.sample(rng),
                ]
            };
            if let Some(g) = grid {
                p = p.map(|c| (c / g).round() * g);
            }
            p
        })
        .collect()
}

#[test]
fn tree_brute_force_and_reference_agree_on_random_clouds() {
    let mut rng = ChaCha8Rng::seed_from_u64(20240611);
    let mut clusters_seen = 0;
    for round in 0..300 {
        let points = random_cloud(&mut rng);
        let p = DbscanParams {
            eps: rng.random_range(0.02..0.4),
            min_pts: rng.random_range(1..9),
            z_scale: if rng.random_bool(0.3) {
                rng.random_range(0.3..3.0)
            } else {
                1.0
            },
        };
        let got = labels_and_core(&points, &p);
        assert_eq!(
            got,
            reference(&points, &p),
            "round {round}: {p:?}, {} points",
            points.len()
        );
        clusters_seen += got.0.iter().copied().max().map_or(0, |m| m + 1);
    }
    assert!(
        clusters_seen > 300,
        "the random sets should exercise clustering ({clusters_seen} clusters)"
    );
}
