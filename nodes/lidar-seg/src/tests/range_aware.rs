use super::{Xorshift, assert_two_clusters_split_at};
use crate::euclidean::{ClusterParams, euclidean_clusters, flood_fill_clusters};
use crate::range_aware::tolerance_at;

fn params(tolerance: f32, range_factor: f32) -> ClusterParams {
    ClusterParams {
        tolerance,
        min_size: 3,
        max_size: 25_000,
        range_factor,
    }
}

/// A far person as a VLP-16 sees it: `rings` short horizontal scan lines `gap` apart
/// in height, each 0.5 m wide with points 3 cm apart.
fn rings_at(x: f32, rings: usize, gap: f32) -> Vec<[f32; 3]> {
    (0..rings)
        .flat_map(|r| (0..16).map(move |k| [x, -0.25 + k as f32 * 0.033, 0.2 + r as f32 * gap]))
        .collect()
}

#[test]
fn a_far_person_whose_rings_are_half_a_metre_apart_stays_one_cluster() {
    // VLP-16 at 15 m: 2 degrees between lasers -> 0.52 m between rings.
    let person = rings_at(15.0, 3, 0.52);
    let fixed = euclidean_clusters(&person, &params(0.3, 0.0));
    assert_eq!(
        fixed.n_clusters, 3,
        "a fixed 0.3 m splits it into its rings"
    );
    let aware = euclidean_clusters(&person, &params(0.2, 0.045));
    assert_eq!(aware.n_clusters, 1);
    assert!(aware.labels.iter().all(|&l| l == 0));
}

#[test]
fn two_people_a_quarter_metre_apart_near_the_sensor_stay_two() {
    // Two dense blobs at 3 m whose nearest points are 0.25 m apart.
    let mut rng = Xorshift(7);
    let mut xyz: Vec<[f32; 3]> = (0..100)
        .map(|_| {
            [
                3.0 + rng.range(-0.1, 0.1),
                rng.range(-0.5, -0.125),
                rng.range(0.0, 1.7),
            ]
        })
        .collect();
    xyz.extend((0..100).map(|_| {
        [
            3.0 + rng.range(-0.1, 0.1),
            rng.range(0.125, 0.5),
            rng.range(0.0, 1.7),
        ]
    }));
    assert_eq!(euclidean_clusters(&xyz, &params(0.3, 0.0)).n_clusters, 1);
    let aware = euclidean_clusters(&xyz, &params(0.2, 0.045));
    assert_two_clusters_split_at(&aware, 100);
}

#[test]
fn only_the_vertical_link_distance_grows_with_range() {
    let p = params(0.2, 0.045);
    assert!((tolerance_at(&[20.0, 0.0, 1.0], &p) - 0.9).abs() < 1e-5);
    assert!((tolerance_at(&[0.0, 5.0, 1.0], &p) - 0.225).abs() < 1e-5);
    assert_eq!(tolerance_at(&[1.0, 0.0, 1.0], &p), 0.2);
    let one = |xyz: &[[f32; 3]]| {
        euclidean_clusters(
            xyz,
            &ClusterParams {
                min_size: 1,
                ..p.clone()
            },
        )
        .n_clusters
    };
    // At 20 m: 0.8 m apart vertically links (tol 0.9), 0.3 m apart horizontally does not.
    assert_eq!(one(&[[20.0, 0.0, 0.2], [20.0, 0.0, 1.0]]), 1);
    assert_eq!(one(&[[20.0, 0.0, 1.0], [20.0, 0.3, 1.0]]), 2);
    assert_eq!(one(&[[20.0, 0.3, 1.0], [20.0, 0.0, 1.0]]), 2);
    // Near the sensor the tolerance is the base one in every direction.
    assert_eq!(one(&[[2.0, 0.0, 0.2], [2.0, 0.0, 0.45]]), 2);
}

#[test]
fn two_far_people_a_third_of_a_metre_apart_stay_two() {
    // 15 m, three rings each, side by side with 0.33 m between their nearest points.
    let mut xyz = rings_at(15.0, 3, 0.52);
    xyz.extend(
        rings_at(15.0, 3, 0.52)
            .into_iter()
            .map(|p| [p[0], p[1] + 0.83, p[2]]),
    );
    let aware = euclidean_clusters(&xyz, &params(0.2, 0.045));
    assert_two_clusters_split_at(&aware, 48);
}

#[test]
fn with_a_constant_tolerance_it_matches_the_fixed_clustering() {
    // range_factor small enough that tolerance always wins: identical labels to PCL's.
    let mut rng = Xorshift(11);
    let xyz: Vec<[f32; 3]> = (0..3000)
        .map(|_| {
            [
                rng.range(-10.0, 10.0),
                rng.range(-10.0, 10.0),
                rng.range(0.0, 2.0),
            ]
        })
        .collect();
    let aware = euclidean_clusters(&xyz, &params(0.3, 1e-6));
    let fixed = flood_fill_clusters(&xyz, &params(0.3, 0.0));
    assert_eq!(aware, fixed);
}

#[test]
fn labels_do_not_depend_on_the_point_order_beyond_numbering() {
    let mut rng = Xorshift(5);
    let mut xyz = rings_at(12.0, 4, 0.42);
    xyz.extend(rings_at(4.0, 8, 0.14));
    xyz.extend((0..200).map(|_| {
        [
            rng.range(-15.0, 15.0),
            rng.range(-15.0, 15.0),
            rng.range(0.0, 2.0),
        ]
    }));
    let p = params(0.2, 0.045);
    let forward = euclidean_clusters(&xyz, &p);
    let reversed: Vec<[f32; 3]> = xyz.iter().rev().copied().collect();
    let backward = euclidean_clusters(&reversed, &p);
    assert_eq!(forward.n_clusters, backward.n_clusters);
    // Same partition: two points share a label forwards iff they do backwards.
    let n = xyz.len();
    let back = |i: usize| backward.labels[n - 1 - i];
    for i in (0..n).step_by(7) {
        for j in (0..n).step_by(13) {
            let same_f = forward.labels[i] >= 0 && forward.labels[i] == forward.labels[j];
            let same_b = back(i) >= 0 && back(i) == back(j);
            assert_eq!(same_f, same_b, "points {i} and {j}");
        }
    }
}
