//! Step 1, the eps estimate: nearest-distance histograms, their peaks and weighting, all
//! pairs within `max_distance`.

use super::*;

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
