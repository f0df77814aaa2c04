//! Step 4, merging clusters: close centroids, transitivity, 2-D merging and the vertical
//! gap guard.

use super::*;

/// How many clusters step 4 leaves with the defaults but for its 2-D switch and gap guard.
fn merged_count(
    points: &[[f32; 3]],
    clustering: &Clustering,
    merge_in_2d: bool,
    merge_max_gap: Option<f32>,
) -> usize {
    let p = DynamicDbscanParams {
        merge_in_2d,
        merge_max_gap,
        ..defaults()
    };
    merge(points, clustering, &p).n_clusters
}

/// A cluster of 4 points around each centre, labelled in the order given.
fn clusters_at(centres: &[[f32; 3]]) -> (Vec<[f32; 3]>, Clustering) {
    let mut points = Vec::new();
    let mut labels = Vec::new();
    for (label, c) in centres.iter().enumerate() {
        for d in [
            [-0.05, 0.0, 0.0],
            [0.05, 0.0, 0.0],
            [0.0, -0.05, 0.0],
            [0.0, 0.05, 0.0],
        ] {
            points.push([c[0] + d[0], c[1] + d[1], c[2] + d[2]]);
            labels.push(label as i32);
        }
    }
    let core = vec![true; labels.len()];
    (
        points,
        Clustering {
            labels,
            n_clusters: centres.len(),
            core,
        },
    )
}

#[test]
fn clusters_with_close_centroids_merge() {
    let (points, clustering) = clusters_at(&[[0.0, 0.0, 1.0], [0.3, 0.0, 1.0]]);
    let merged = merge(&points, &clustering, &defaults());
    assert_eq!((merged.n_clusters, merged.merges), (1, 1));
    assert!(merged.labels.iter().all(|&l| l == 0));

    let (points, clustering) = clusters_at(&[[0.0, 0.0, 1.0], [0.6, 0.0, 1.0]]);
    let merged = merge(&points, &clustering, &defaults());
    assert_eq!((merged.n_clusters, merged.merges), (2, 0));
    assert_eq!(merged.labels, clustering.labels);
}

#[test]
fn merging_is_transitive_and_relabels_by_lowest_point_index() {
    // A–B and B–C are 0.4 apart, A–C 0.8: one cluster. D is far away.
    let (points, mut clustering) = clusters_at(&[
        [0.0, 0.0, 1.0],
        [5.0, 0.0, 1.0],
        [0.4, 0.0, 1.0],
        [0.8, 0.0, 1.0],
    ]);
    clustering.labels[1] = NOISE;
    let merged = merge(&points, &clustering, &defaults());
    assert_eq!((merged.n_clusters, merged.merges), (2, 2));
    let mut expected = vec![0; 4];
    expected.extend([1; 4]);
    expected.extend([0; 8]);
    expected[1] = NOISE;
    assert_eq!(merged.labels, expected);
}

#[test]
fn merge_in_2d_ignores_height() {
    // A drone 1 m above a person: apart in 3-D, the same place in 2-D.
    let (points, clustering) = clusters_at(&[[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]]);
    assert_eq!(merged_count(&points, &clustering, false, None), 2);
    assert_eq!(merged_count(&points, &clustering, true, None), 1);
}

/// 8 points: the corners of a 0.1 m box around (x, y) from `z_low` to `z_high`.
fn slab(x: f32, y: f32, z_low: f32, z_high: f32) -> Vec<[f32; 3]> {
    [z_low, z_high]
        .into_iter()
        .flat_map(|z| {
            [
                [x, y, z],
                [x + 0.1, y, z],
                [x, y + 0.1, z],
                [x + 0.1, y + 0.1, z],
            ]
        })
        .collect()
}

fn labelled(pieces: &[Vec<[f32; 3]>]) -> (Vec<[f32; 3]>, Clustering) {
    let points: Vec<[f32; 3]> = pieces.concat();
    let labels: Vec<i32> = pieces
        .iter()
        .enumerate()
        .flat_map(|(l, p)| vec![l as i32; p.len()])
        .collect();
    let core = vec![true; labels.len()];
    (
        points,
        Clustering {
            labels,
            n_clusters: pieces.len(),
            core,
        },
    )
}

#[test]
fn vertical_gap_is_zero_for_overlapping_or_touching_ranges() {
    assert_eq!(vertical_gap((0.0, 1.0), (0.5, 1.5)), 0.0);
    assert_eq!(vertical_gap((0.0, 1.0), (1.0, 1.5)), 0.0);
    assert_eq!(
        vertical_gap((0.2, 0.3), (0.0, 1.0)),
        0.0,
        "one inside the other"
    );
    assert!(
        (vertical_gap((1.8, 2.0), (0.0, 1.2)) - 0.6).abs() < 1e-6,
        "order does not matter"
    );
}

#[test]
fn the_gap_guard_merges_body_pieces_but_not_a_drone_above_the_head() {
    // Legs 0.1–0.8 m and torso 0.9–1.5 m of one walker, 0.1 m apart in (x, y): 0.1 m of
    // air between them; a drone 0.6 m above the head (2.1–2.15 m) right above the torso.
    let legs = slab(0.0, 0.0, 0.1, 0.8);
    let torso = slab(0.1, 0.0, 0.9, 1.5);
    let drone = slab(0.1, 0.0, 2.1, 2.15);
    let (points, clustering) = labelled(&[legs, torso, drone]);
    // The defaults: 2-D merge with a 0.5 m guard.
    let merged = merge(&points, &clustering, &defaults());
    assert_eq!(
        (defaults().merge_in_2d, defaults().merge_max_gap),
        (true, Some(0.5))
    );
    assert_eq!(
        (merged.n_clusters, merged.merges),
        (2, 1),
        "{:?}",
        merged.labels
    );
    assert!(
        merged.labels[..16].iter().all(|&l| l == 0) && merged.labels[16..].iter().all(|&l| l == 1)
    );
    // Without the guard the drone joins the walker; with a guard below the legs–torso
    // gap nothing merges.
    assert_eq!(merged_count(&points, &clustering, true, None), 1);
    assert_eq!(merged_count(&points, &clustering, true, Some(0.05)), 3);
    // The guard is a gap, not a centroid distance: touching pieces merge at guard 0.
    let (points, clustering) = labelled(&[slab(0.0, 0.0, 0.0, 0.8), slab(0.0, 0.1, 0.8, 1.5)]);
    assert_eq!(merged_count(&points, &clustering, true, Some(0.0)), 1);
}

#[test]
fn the_gap_guard_also_applies_to_the_3d_distance() {
    // Two thin slabs 0.4 m apart in z (centroids 0.4 m apart, within 0.47 in 3-D).
    let (points, clustering) = labelled(&[slab(0.0, 0.0, 1.0, 1.0), slab(0.0, 0.0, 1.4, 1.4)]);
    assert_eq!(merged_count(&points, &clustering, false, None), 1);
    assert_eq!(merged_count(&points, &clustering, false, Some(0.3)), 2);
}
