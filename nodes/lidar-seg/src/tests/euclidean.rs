use super::{Xorshift, assert_two_clusters_split_at};
use crate::euclidean::{ClusterParams, euclidean_clusters, flood_fill_clusters};

fn params() -> ClusterParams {
    ClusterParams {
        tolerance: 0.3,
        min_size: 10,
        max_size: 25_000,
        range_factor: 0.0,
    }
}

/// `n` points in a cube of side 0.4 at `center` (dense: neighbours well within 0.3).
fn blob(center: [f32; 3], n: usize, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| center.map(|c| c + rng.range(-0.2, 0.2)))
        .collect()
}

#[test]
fn two_blobs_a_metre_apart_are_two_clusters() {
    let mut rng = Xorshift(1);
    let mut xyz = blob([0.0, 0.0, 0.0], 200, &mut rng);
    xyz.extend(blob([1.4, 0.0, 0.0], 150, &mut rng)); // edges 1.0 m apart
    let clusters = euclidean_clusters(&xyz, &params());
    assert_two_clusters_split_at(&clusters, 200);
}

#[test]
fn labels_follow_the_first_point_index() {
    let mut rng = Xorshift(2);
    let (a, b) = (
        blob([0.0, 0.0, 0.0], 50, &mut rng),
        blob([5.0, 0.0, 0.0], 50, &mut rng),
    );
    // Interleaved, b's point first: b is cluster 0.
    let xyz: Vec<[f32; 3]> = b.iter().zip(&a).flat_map(|(p, q)| [*p, *q]).collect();
    let clusters = euclidean_clusters(&xyz, &params());
    assert_eq!(clusters.n_clusters, 2);
    assert!(clusters.labels.iter().step_by(2).all(|&l| l == 0));
    assert!(clusters.labels.iter().skip(1).step_by(2).all(|&l| l == 1));
}

#[test]
fn min_and_max_size_make_noise_without_using_up_ids() {
    let mut rng = Xorshift(4);
    let mut xyz = blob([0.0, 0.0, 0.0], 9, &mut rng); // too small
    xyz.extend(blob([3.0, 0.0, 0.0], 10, &mut rng)); // exactly min_size
    xyz.extend(blob([6.0, 0.0, 0.0], 41, &mut rng)); // too large for max_size 40
    xyz.extend(blob([9.0, 0.0, 0.0], 40, &mut rng)); // exactly max_size
    let clusters = euclidean_clusters(
        &xyz,
        &ClusterParams {
            max_size: 40,
            range_factor: 0.0,
            ..params()
        },
    );
    assert_eq!(clusters.n_clusters, 2);
    let expected: Vec<i32> = [(-1, 9), (0, 10), (-1, 41), (1, 40)]
        .iter()
        .flat_map(|&(l, n)| vec![l; n])
        .collect();
    assert_eq!(clusters.labels, expected);
}

#[test]
fn tolerance_is_inclusive_and_chains_link() {
    // A chain of points 0.3 apart is one cluster; 0.31 apart it falls apart.
    for (step, expected) in [(0.25, 1), (0.31, 0)] {
        let xyz: Vec<[f32; 3]> = (0..20).map(|i| [i as f32 * step, 0.0, 0.0]).collect();
        assert_eq!(
            euclidean_clusters(&xyz, &params()).n_clusters,
            expected,
            "step {step}"
        );
    }
    let pair = [[0.0, 0.0, 0.0], [0.25, 0.0, 0.0]];
    assert_eq!(
        euclidean_clusters(
            &pair,
            &ClusterParams {
                tolerance: 0.25,
                min_size: 2,
                max_size: 2,
                range_factor: 0.0
            }
        )
        .n_clusters,
        1
    );
}

#[test]
fn empty_and_single_point_clouds() {
    assert_eq!(euclidean_clusters(&[], &params()).n_clusters, 0);
    let one = euclidean_clusters(
        &[[1.0, 2.0, 3.0]],
        &ClusterParams {
            min_size: 1,
            ..params()
        },
    );
    assert_eq!((one.n_clusters, one.labels), (1, vec![0]));
}

/// The former implementation: one k-d-tree radius query per point (kiddo), as reference.
fn kd_tree_clusters(xyz: &[[f32; 3]], params: &ClusterParams) -> crate::euclidean::Clusters {
    let neighbours = crate::neighbours::Neighbours::new(xyz);
    let mut visited = vec![false; xyz.len()];
    let (mut components, mut found) = (Vec::new(), Vec::new());
    for seed in 0..xyz.len() {
        if visited[seed] {
            continue;
        }
        visited[seed] = true;
        let mut members = vec![seed];
        let mut next = 0;
        while next < members.len() {
            neighbours.within(members[next], params.tolerance, &mut found);
            for &j in &found {
                if !visited[j] {
                    visited[j] = true;
                    members.push(j);
                }
            }
            next += 1;
        }
        components.push(members);
    }
    crate::euclidean::label_components(xyz.len(), components, params.min_size, params.max_size)
}

#[test]
fn grid_dbscan_and_flood_fill_labels_equal_the_kd_tree_ones() {
    // Random clouds with blobs, sparse clutter, exact duplicates, points on cell borders
    // (multiples of the tolerance) and far-off coordinates: identical labels.
    for seed in 1..=6u64 {
        let mut rng = Xorshift(seed);
        let mut xyz: Vec<[f32; 3]> = Vec::new();
        for b in 0..8 {
            let n = 5 + (rng.range(0.0, 60.0) as usize);
            xyz.extend(blob(
                [b as f32 * 0.9, rng.range(-2.0, 2.0), 0.0],
                n,
                &mut rng,
            ));
        }
        xyz.extend((0..300).map(|_| {
            [
                rng.range(-3.0, 10.0),
                rng.range(-3.0, 3.0),
                rng.range(-1.0, 2.0),
            ]
        }));
        xyz.extend((0..40).map(|k| [k as f32 * 0.3, 0.3, -0.3]));
        xyz.extend((0..20).map(|k| [1e6 + k as f32 * 0.0625, -1e6, 0.0]));
        let dup = xyz[7];
        xyz.push(dup);
        for tolerance in [0.05, 0.3, 0.45, 2.0] {
            let p = ClusterParams {
                tolerance,
                min_size: 3,
                max_size: 200,
                range_factor: 0.0,
            };
            let (dbscan, kd) = (euclidean_clusters(&xyz, &p), kd_tree_clusters(&xyz, &p));
            assert_eq!(
                dbscan, kd,
                "seed {seed}, tolerance {tolerance}: grid DBSCAN"
            );
            assert_eq!(
                flood_fill_clusters(&xyz, &p),
                kd,
                "seed {seed}, tolerance {tolerance}: flood fill"
            );
            assert!(dbscan.n_clusters > 0);
        }
    }
}
