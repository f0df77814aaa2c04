//! Dynamic-DBSCAN: each step alone on hand-made layouts (the submodules), then the whole
//! algorithm.

mod estimate;
mod merge;
mod steps;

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
