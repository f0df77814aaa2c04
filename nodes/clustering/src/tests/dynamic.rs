//! Dynamic-DBSCAN: each step alone on hand-made layouts, then the whole algorithm.

use crate::dbscan::{Clustering, NOISE};
use crate::dynamic::estimate::{combine, estimate, histogram_peak, nearest_distances_with};
use crate::dynamic::merge::{merge, vertical_gap};
use crate::dynamic::steps::{height, height_for, lower, raise, run};
use crate::dynamic::{DistanceMode, DynamicDbscanParams, HeightOf, dynamic_dbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn defaults() -> DynamicDbscanParams {
    DynamicDbscanParams::default()
}

/// Nearest-neighbour distances in unscaled 3-D: the layouts of the step-1 tests below were
/// made for these (the defaults are all-pairs with z_scale 0.5 since the why_wrong study).
fn nearest_unscaled() -> DynamicDbscanParams {
    DynamicDbscanParams {
        distances: DistanceMode::Nearest,
        z_scale: 1.0,
        ..defaults()
    }
}

/// DBSCAN in unscaled 3-D with min_pts 4: the geometry the step-3 layouts were made for.
/// The paper's geometry and bounds: unscaled z, min_pts 4, eps in [0.05, 0.5].
fn unscaled_min_pts_4() -> DynamicDbscanParams {
    DynamicDbscanParams {
        min_pts: 4,
        z_scale: 1.0,
        eps_low: 0.05,
        eps_default: 0.2,
        ..defaults()
    }
}

/// A `side × side` grid of spacing `step` in the plane z = `z`, starting at `origin`.
fn grid(side: usize, step: f32, origin: [f32; 3]) -> Vec<[f32; 3]> {
    (0..side * side)
        .map(|i| {
            [
                origin[0] + (i % side) as f32 * step,
                origin[1] + (i / side) as f32 * step,
                origin[2],
            ]
        })
        .collect()
}

/// A column of 4 points (a 0.1 m square) every 0.1 m from `bottom` to `top`.
fn column(bottom: f32, top: f32) -> Vec<[f32; 3]> {
    let levels = ((top - bottom) / 0.1).round() as usize + 1;
    (0..levels)
        .flat_map(|k| {
            let z = bottom + k as f32 * 0.1;
            [[0.0, 0.0, z], [0.1, 0.0, z], [0.0, 0.1, z], [0.1, 0.1, z]]
        })
        .collect()
}

fn clustered_and_noise(labels: &[i32]) -> (usize, usize) {
    let noise = labels.iter().filter(|&&l| l == NOISE).count();
    (labels.len() - noise, noise)
}

// ---- Step 1 ----

#[test]
fn a_grid_of_spacing_0_1_peaks_near_0_1_on_both_search_paths() {
    // 25 points take the pairwise scan, 289 the k-d trees.
    for side in [5, 17] {
        let e = estimate(&grid(side, 0.1, [0.0, 0.0, 1.0]), &nearest_unscaled());
        for peak in [e.peak_2d, e.peak_3d] {
            let peak = peak.expect("distances in range");
            assert!((peak - 0.1).abs() <= 0.02, "side {side}: peak {peak}");
        }
        assert!((e.eps - 0.1).abs() <= 0.02, "side {side}: eps {}", e.eps);
    }
}

#[test]
fn pairwise_scan_and_trees_find_the_same_nearest_distances() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for n in [2, 3, 50, 120] {
        let mut points: Vec<[f32; 3]> = (0..n)
            .map(|_| [0.0f32; 3].map(|_| rng.random_range(0.0..2.0)))
            .collect();
        points.push(points[0]); // a duplicate: both see each other at 0
        let (scan, tree) = (
            nearest_distances_with(&points, false),
            nearest_distances_with(&points, true),
        );
        for (a, b) in scan
            .0
            .iter()
            .chain(&scan.1)
            .zip(tree.0.iter().chain(&tree.1))
        {
            assert!((a - b).abs() < 1e-6, "n {n}: {a} vs {b}");
        }
        assert_eq!((scan.0[0], scan.1[n]), (0.0, 0.0));
    }
}

#[test]
fn two_d_and_three_d_peaks_are_weighted_alpha_beta() {
    assert!((combine(0.1, 0.4, 1.0, 2.0) - 0.3).abs() < 1e-6);
    assert!((combine(0.1, 0.4, 1.0, 0.0) - 0.1).abs() < 1e-6);
    // Vertical pairs 0.25 m apart, pairs 2 m apart: in 2-D each point's nearest is its
    // twin at 0 (bin centre 0.01), in 3-D at 0.25 (bin 12, centre 0.25).
    let points: Vec<[f32; 3]> = (0..10)
        .flat_map(|i| [[i as f32 * 2.0, 0.0, 0.0], [i as f32 * 2.0, 0.0, 0.25]])
        .collect();
    let e = estimate(&points, &nearest_unscaled());
    let (p2, p3) = (e.peak_2d.expect("2-D peak"), e.peak_3d.expect("3-D peak"));
    assert!(
        (p2 - 0.01).abs() < 1e-6 && (p3 - 0.25).abs() < 1e-6,
        "{p2} {p3}"
    );
    assert!(
        (e.eps - (0.01 + 2.0 * 0.25) / 3.0).abs() < 1e-6,
        "{}",
        e.eps
    );
}

#[test]
fn histogram_ties_go_to_the_smaller_distance_and_far_samples_are_ignored() {
    assert_eq!(histogram_peak(&[0.05, 0.15], 0.1, 1.0), Some(0.05));
    assert_eq!(
        histogram_peak(&[0.15, 0.15, 0.05, 3.0, 3.0, 3.0], 0.1, 1.0),
        Some(0.15)
    );
    assert_eq!(histogram_peak(&[2.0, f32::NAN], 0.1, 1.0), None);
    assert_eq!(histogram_peak(&[], 0.1, 1.0), None);
}

#[test]
fn all_pairs_counts_every_pair_within_max_distance() {
    // A line of spacing 0.1: pairs at 0.1 outnumber those at 0.2, 0.3, …
    let points: Vec<[f32; 3]> = (0..6).map(|i| [i as f32 * 0.1, 0.0, 0.0]).collect();
    let params = DynamicDbscanParams {
        distances: DistanceMode::AllPairs,
        bin_width: 0.04,
        ..defaults()
    };
    let e = estimate(&points, &params);
    for peak in [e.peak_2d, e.peak_3d] {
        assert!((peak.expect("a peak") - 0.1).abs() < 1e-6, "{peak:?}"); // bin 2's centre
    }
    // Points farther apart than max_distance leave no sample: eps_default stands in.
    let far = [[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]];
    let e = estimate(&far, &params);
    assert_eq!(
        (e.peak_2d, e.peak_3d, e.eps),
        (None, None, params.eps_default)
    );
}

// ---- Step 2 ----

#[test]
fn eps_rises_until_clustered_points_outnumber_noise() {
    // A grid of spacing 0.15: all noise below eps 0.15, all clustered from there.
    let points = grid(5, 0.15, [0.0, 0.0, 1.0]);
    let raised = raise(&points, &defaults(), 0.05).expect("valid");
    // 0.05 → 0.08 → 0.11 → 0.14 → 0.17.
    assert_eq!(raised.steps, 4);
    assert!((raised.run.eps - 0.17).abs() < 1e-5, "{}", raised.run.eps);
    let (clustered, noise) = clustered_and_noise(&raised.run.clustering.labels);
    assert!(clustered > noise, "{clustered} vs {noise}");
    // Already clustered: no step.
    assert_eq!(raise(&points, &defaults(), 0.2).expect("valid").steps, 0);
}

#[test]
fn a_frame_of_uniform_noise_stops_after_max_raise_steps_or_at_eps_high() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let noise: Vec<[f32; 3]> = (0..40)
        .map(|_| {
            [
                rng.random_range(0.0..30.0),
                rng.random_range(0.0..30.0),
                rng.random_range(0.0..3.0),
            ]
        })
        .collect();
    // eps_high 1 (the default is 0.5): room for all 20 steps.
    let high = DynamicDbscanParams {
        eps_high: 1.0,
        ..defaults()
    };
    let raised = raise(&noise, &high, 0.2).expect("valid");
    assert_eq!(raised.steps, 20);
    assert!((raised.run.eps - 0.8).abs() < 1e-5, "{}", raised.run.eps);
    assert_eq!(raised.run.clustering.n_clusters, 0);
    // Exact binary steps: 0.25 → 0.375 → 0.5 → 0.625 → 0.75 = eps_high, then stop.
    let capped = DynamicDbscanParams {
        eps_step_up: 0.125,
        eps_high: 0.75,
        ..defaults()
    };
    let raised = raise(&noise, &capped, 0.25).expect("valid");
    assert_eq!((raised.steps, raised.run.eps), (4, 0.75));
    // A step that would overshoot lands on eps_high.
    let uneven = DynamicDbscanParams {
        eps_step_up: 0.4,
        eps_high: 0.75,
        ..defaults()
    };
    let raised = raise(&noise, &uneven, 0.25).expect("valid");
    assert_eq!((raised.steps, raised.run.eps), (2, 0.75));
    // max_raise_steps 0 disables the step.
    let off = DynamicDbscanParams {
        max_raise_steps: 0,
        ..defaults()
    };
    assert_eq!(raise(&noise, &off, 0.2).expect("valid").steps, 0);
}

// ---- Step 3 ----

#[test]
fn a_blob_above_a_tall_person_is_split_off_by_lowering_eps() {
    // A person 0–1.8 m and a small blob 0.4 m above its top (2.2–2.3 m): 2.3 m tall.
    let mut points = column(0.0, 1.8);
    points.extend(column(2.2, 2.3));
    assert!(height(&points) > 1.95);
    let start = run(&points, &unscaled_min_pts_4(), 0.45).expect("valid");
    assert_eq!(
        start.clustering.n_clusters, 1,
        "the 0.4 m gap is within 0.45"
    );
    let lowered = lower(&points, &unscaled_min_pts_4(), start, height(&points)).expect("valid");
    // 0.45 → 0.42 → 0.39 < 0.4: two clusters.
    assert_eq!((lowered.steps, lowered.reverted), (2, false));
    assert!(lowered.run.clustering.n_clusters >= 2);
    let labels = &lowered.run.clustering.labels;
    assert_ne!(
        labels[0],
        labels[labels.len() - 1],
        "person and blob differ"
    );
}

#[test]
fn a_short_cloud_is_left_alone() {
    // The same shape, 1.7 m tall.
    let mut points = column(0.0, 1.2);
    points.extend(column(1.6, 1.7));
    let start = run(&points, &unscaled_min_pts_4(), 0.45).expect("valid");
    assert_eq!(start.clustering.n_clusters, 1);
    let lowered = lower(
        &points,
        &unscaled_min_pts_4(),
        start.clone(),
        height(&points),
    )
    .expect("valid");
    assert_eq!((lowered.steps, lowered.reverted), (0, false));
    assert_eq!(lowered.run, start);
}

#[test]
fn lowering_stops_at_eps_low_and_keeps_the_input_when_it_never_splits() {
    // A uniform 2.5 m column is one cluster down to eps 0.1: lowering cannot split it.
    let points = column(0.0, 2.5);
    let params = DynamicDbscanParams {
        delta_e: 0.125,
        eps_low: 0.125,
        ..unscaled_min_pts_4()
    };
    let start = run(&points, &params, 0.5).expect("valid");
    let lowered = lower(&points, &params, start.clone(), height(&points)).expect("valid");
    // 0.5 → 0.375 → 0.25 → 0.125 = eps_low; 0.0 would be below it.
    assert_eq!((lowered.steps, lowered.reverted), (3, true));
    assert_eq!(lowered.run, start);
    // With the default floats the bound holds too: at most (0.2 − 0.05) / 0.03 = 5 steps.
    let start = run(&points, &unscaled_min_pts_4(), 0.2).expect("valid");
    let lowered = lower(&points, &unscaled_min_pts_4(), start, height(&points)).expect("valid");
    assert!(lowered.steps <= 5, "{}", lowered.steps);
}

// ---- Step 4 ----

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
    let spatial = DynamicDbscanParams {
        merge_in_2d: false,
        merge_max_gap: None,
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &spatial).n_clusters, 2);
    let flat = DynamicDbscanParams {
        merge_in_2d: true,
        merge_max_gap: None,
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &flat).n_clusters, 1);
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
    assert_eq!(defaults().merge_max_gap, Some(0.5));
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
    let unguarded = DynamicDbscanParams {
        merge_max_gap: None,
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &unguarded).n_clusters, 1);
    let tight = DynamicDbscanParams {
        merge_max_gap: Some(0.05),
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &tight).n_clusters, 3);
    // The guard is a gap, not a centroid distance: touching pieces merge at guard 0.
    let (points, clustering) = labelled(&[slab(0.0, 0.0, 0.0, 0.8), slab(0.0, 0.1, 0.8, 1.5)]);
    let zero = DynamicDbscanParams {
        merge_max_gap: Some(0.0),
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &zero).n_clusters, 1);
}

#[test]
fn the_gap_guard_also_applies_to_the_3d_distance() {
    // Two thin slabs 0.4 m apart in z (centroids 0.4 m apart, within 0.47 in 3-D).
    let (points, clustering) = labelled(&[slab(0.0, 0.0, 1.0, 1.0), slab(0.0, 0.0, 1.4, 1.4)]);
    let spatial = DynamicDbscanParams {
        merge_in_2d: false,
        merge_max_gap: None,
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &spatial).n_clusters, 1);
    let guarded = DynamicDbscanParams {
        merge_in_2d: false,
        merge_max_gap: Some(0.3),
        ..defaults()
    };
    assert_eq!(merge(&points, &clustering, &guarded).n_clusters, 2);
}

// ---- Step 3's height ----

#[test]
fn height_of_clustered_ignores_clutter_and_floor_ghosts() {
    // A 1.7 m walker (dense column) plus a floor ghost at −0.6 m and a clutter point at
    // 2.4 m: the cloud is 3 m tall, the walker 1.7 m.
    let mut points = column(0.0, 1.7);
    points.push([3.0, 3.0, -0.6]);
    points.push([-3.0, 2.0, 2.4]);
    let run = run(&points, &unscaled_min_pts_4(), 0.15).expect("valid");
    assert_eq!(run.clustering.n_clusters, 1);
    assert_eq!(run.clustering.labels[points.len() - 2..], [NOISE, NOISE]);
    assert!((height_for(&points, &run.clustering, HeightOf::Cloud) - 3.0).abs() < 1e-5);
    assert!((height_for(&points, &run.clustering, HeightOf::Clustered) - 1.7).abs() < 1e-5);
    // No cluster: height 0.
    let none = Clustering {
        labels: vec![NOISE; points.len()],
        n_clusters: 0,
        core: vec![false; points.len()],
    };
    assert_eq!(height_for(&points, &none, HeightOf::Clustered), 0.0);
    // The whole algorithm: measured on the clustered points, step 3 leaves the walker
    // alone; measured on the cloud, it lowers eps (and here reverts, the column never
    // splits).
    let clustered = dynamic_dbscan(&points, &unscaled_min_pts_4()).expect("valid");
    assert_eq!(
        (clustered.trace.lower_steps, clustered.n_clusters),
        (0, 1),
        "{:?}",
        clustered.trace
    );
    assert!(clustered.trace.height < 1.95);
    let cloud = DynamicDbscanParams {
        height_of: HeightOf::Cloud,
        ..unscaled_min_pts_4()
    };
    let whole = dynamic_dbscan(&points, &cloud).expect("valid");
    assert!(
        whole.trace.height > 1.95 && whole.trace.lower_steps > 0,
        "{:?}",
        whole.trace
    );
}

// ---- The whole algorithm ----

#[test]
fn empty_single_and_non_finite_frames_are_noise() {
    let eps = defaults().eps_default;
    let empty = dynamic_dbscan(&[], &defaults()).expect("valid");
    assert_eq!(
        (empty.labels.len(), empty.n_clusters, empty.eps),
        (0, 0, eps)
    );
    let single = DynamicDbscanParams {
        min_pts: 1,
        ..defaults()
    };
    let one = dynamic_dbscan(&[[1.0, 2.0, 0.5]], &single).expect("valid");
    assert_eq!((one.labels, one.n_clusters, one.eps), (vec![NOISE], 0, eps));
    let nan = [
        [f32::NAN, 0.0, 0.0],
        [0.0, f32::INFINITY, 0.0],
        [0.0, 0.0, f32::NAN],
        [1.0, 1.0, 1.0],
    ];
    let out = dynamic_dbscan(&nan, &defaults()).expect("valid");
    assert_eq!((out.labels, out.n_clusters), (vec![NOISE; 4], 0));
}

#[test]
fn two_blobs_with_clutter_and_nan_give_two_clusters() {
    // Two 3 × 3 × 3 blobs (spacing 0.1) 2 m apart, two far clutter points and a NaN.
    let blob = |x: f32| -> Vec<[f32; 3]> {
        (0..3)
            .flat_map(|k| grid(3, 0.1, [x, 0.0, 1.0 + 0.1 * k as f32]))
            .collect()
    };
    let mut points = blob(0.0);
    points.push([5.0, 5.0, 0.0]);
    points.extend(blob(2.0));
    points.push([f32::NAN, 0.0, 1.0]);
    points.push([-3.0, 2.0, 2.0]);
    let out = dynamic_dbscan(&points, &defaults()).expect("valid");
    assert_eq!(out.n_clusters, 2, "{:?}", out.trace);
    assert!(out.labels[..27].iter().all(|&l| l == 0));
    assert!(out.labels[28..55].iter().all(|&l| l == 1));
    assert_eq!([out.labels[27], out.labels[55], out.labels[56]], [NOISE; 3]);
    // The estimate (about 0.1–0.3 here) is clamped up to eps_low.
    assert_eq!(out.eps, defaults().eps_low, "{:?}", out.trace);
    assert_eq!((out.trace.lower_steps, out.trace.merges), (0, 0));
}

#[test]
fn invalid_params_are_errors_naming_the_key() {
    let cases = [
        (
            DynamicDbscanParams {
                alpha: 0.0,
                beta: 0.0,
                ..defaults()
            },
            "config.alpha",
        ),
        (
            DynamicDbscanParams {
                beta: -1.0,
                ..defaults()
            },
            "config.beta",
        ),
        (
            DynamicDbscanParams {
                eps_low: 1.0,
                ..defaults()
            },
            "config.eps_low: must be below eps_high",
        ),
        (
            DynamicDbscanParams {
                bin_width: 0.0,
                ..defaults()
            },
            "config.bin_width",
        ),
        (
            DynamicDbscanParams {
                bin_width: 1e-9,
                ..defaults()
            },
            "config.bin_width",
        ),
        (
            DynamicDbscanParams {
                eps_default: 2.0,
                ..defaults()
            },
            "config.eps_default",
        ),
        (
            DynamicDbscanParams {
                delta_e: f32::NAN,
                ..defaults()
            },
            "config.delta_e",
        ),
        (
            DynamicDbscanParams {
                delta_e: 1e-5,
                ..defaults()
            },
            "config.delta_e",
        ),
        (
            DynamicDbscanParams {
                min_pts: 0,
                ..defaults()
            },
            "config.min_pts",
        ),
        (
            DynamicDbscanParams {
                z_scale: 0.0,
                ..defaults()
            },
            "config.z_scale",
        ),
        (
            DynamicDbscanParams {
                merge_max_gap: Some(-0.1),
                ..defaults()
            },
            "config.merge_max_gap",
        ),
        (
            DynamicDbscanParams {
                merge_max_gap: Some(f32::NAN),
                ..defaults()
            },
            "config.merge_max_gap",
        ),
    ];
    for (params, key) in cases {
        let err = dynamic_dbscan(&[], &params).expect_err(key);
        assert!(err.starts_with(key), "{key}: {err}");
    }
}
