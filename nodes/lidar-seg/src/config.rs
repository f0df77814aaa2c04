//! The four kinds' configs. Every key is validated; errors name the key
//! (`config.max_distance: must be finite and > 0 (got -1)`), unknown keys are errors.

use crate::ransac::{RansacParams, with_ransac_params};
use runtime_sdk::checks::{count_in, positive};
use serde::{Deserialize, Serialize};

/// LiDAR frames are large (10⁵ points): a truth that never comes should not pin a
/// thousand of them, as `denoise`'s radar default would.
const DEFAULT_MAX_PENDING: usize = 1000;
/// Counts above these are config mistakes, not wishes.
const MAX_ITERATIONS: usize = 1_000_000;
const MAX_LEARN_FRAMES: usize = 100_000;
const MAX_K: usize = 1_000;

with_ransac_params! {
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(default, deny_unknown_fields)]
    pub struct GroundConfig {
        pub max_pending: usize,
    }
}

impl Default for GroundConfig {
    fn default() -> Self {
        GroundConfig {
            max_distance: 0.15,
            reference_normal: [0.0, 0.0, 1.0],
            max_angle_deg: 10.0,
            iterations: 100,
            seed: 0,
            refine: true,
            max_pending: DEFAULT_MAX_PENDING,
        }
    }
}

pub const GROUND_DOCS: &[(&str, &str)] = &[
    ("max_distance", "inlier distance to the plane (m); > 0"),
    (
        "reference_normal",
        "[x, y, z] the ground's normal should point along; finite, not all 0",
    ),
    (
        "max_angle_deg",
        "largest angle between the plane's normal and reference_normal (degrees); 0..=90",
    ),
    (
        "iterations",
        "plane hypotheses scored; draws outside the angle are redrawn (at most 10× in all); 1..=1000000",
    ),
    (
        "seed",
        "seed of the sampling: the same cloud and seed give the same plane",
    ),
    (
        "refine",
        "refit the best plane to its inliers by least squares, then recount them",
    ),
    (
        "max_pending",
        "clouds and truths waiting for their partner (each buffer); oldest evicted; >= 1",
    ),
];

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BackgroundConfig {
    pub learn_frames: usize,
    pub cell: f32,
    pub min_hits: usize,
    pub dilate: u8,
    pub pass_while_learning: bool,
    pub max_pending: usize,
}

impl Default for BackgroundConfig {
    fn default() -> Self {
        BackgroundConfig {
            learn_frames: 10,
            cell: 0.2,
            min_hits: 8,
            dilate: 0,
            pass_while_learning: false,
            max_pending: DEFAULT_MAX_PENDING,
        }
    }
}

pub const BACKGROUND_DOCS: &[(&str, &str)] = &[
    (
        "learn_frames",
        "first frames learnt as the static background; 1..=100000",
    ),
    ("cell", "cubic cell size (m); > 0"),
    (
        "min_hits",
        "learning frames a cell must be occupied in to be background; 1..=learn_frames",
    ),
    (
        "dilate",
        "0: background cells only; 1: also their 26 neighbours",
    ),
    (
        "pass_while_learning",
        "while learning, send every point (true) or none (false)",
    ),
    (
        "max_pending",
        "clouds and truths waiting for their partner (each buffer); oldest evicted; >= 1",
    ),
];

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EuclideanConfig {
    pub tolerance: f32,
    pub min_size: usize,
    pub max_size: usize,
    pub range_factor: f32,
    pub max_pending: usize,
}

impl Default for EuclideanConfig {
    fn default() -> Self {
        EuclideanConfig {
            tolerance: 0.3,
            min_size: 10,
            max_size: 25_000,
            range_factor: 0.0,
            max_pending: DEFAULT_MAX_PENDING,
        }
    }
}

pub const EUCLIDEAN_DOCS: &[(&str, &str)] = &[
    (
        "tolerance",
        "largest distance (m) between neighbouring points of a cluster, inclusive; > 0",
    ),
    ("min_size", "smaller clusters are noise (-1); >= 1"),
    ("max_size", "larger clusters are noise (-1); >= min_size"),
    (
        "range_factor",
        "0: one fixed tolerance (PCL's); > 0: the vertical link distance at horizontal range r is max(tolerance, range_factor * r) (horizontally it stays tolerance), so far people's rings stay one cluster (VLP-16: 0.045); 0-1",
    ),
    (
        "max_pending",
        "clouds and truths waiting for their partner (each buffer); oldest evicted; >= 1",
    ),
];

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegionConfig {
    pub k: usize,
    pub smoothness_deg: f32,
    pub curvature_threshold: f32,
    pub min_size: usize,
    pub max_size: usize,
    pub max_pending: usize,
}

impl Default for RegionConfig {
    /// PCL's region-growing tutorial values.
    fn default() -> Self {
        RegionConfig {
            k: 30,
            smoothness_deg: 3.0,
            curvature_threshold: 1.0,
            min_size: 50,
            max_size: 1_000_000,
            max_pending: DEFAULT_MAX_PENDING,
        }
    }
}

pub const REGION_DOCS: &[(&str, &str)] = &[
    (
        "k",
        "nearest neighbours (itself included) for normals and growing; 3..=1000",
    ),
    (
        "smoothness_deg",
        "largest angle between the normals of a point and the neighbour it takes in (degrees); > 0, <= 90",
    ),
    (
        "curvature_threshold",
        "a taken-in point grows the region further only if its curvature is below this; >= 0",
    ),
    ("min_size", "smaller regions are noise (-1); >= 1"),
    ("max_size", "larger regions are noise (-1); >= min_size"),
    (
        "max_pending",
        "clouds and truths waiting for their partner (each buffer); oldest evicted; >= 1",
    ),
];

fn within(key: &str, value: f32, low: f32, high: f32) -> Result<(), String> {
    if (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(format!(
            "config.{key}: must be within {low}..={high} (got {value})"
        ))
    }
}

fn sizes(min_size: usize, max_size: usize) -> Result<(), String> {
    count_in("min_size", min_size, 1, usize::MAX)?;
    if max_size >= min_size {
        Ok(())
    } else {
        Err(format!(
            "config.max_size: must be >= min_size (got {max_size} < {min_size})"
        ))
    }
}

impl GroundConfig {
    /// The RANSAC fit this config asks for.
    pub fn ransac(&self) -> RansacParams {
        RansacParams {
            max_distance: self.max_distance,
            reference_normal: self.reference_normal,
            max_angle_deg: self.max_angle_deg,
            iterations: self.iterations,
            seed: self.seed,
            refine: self.refine,
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        positive("max_distance", self.max_distance)?;
        let [x, y, z] = self.reference_normal;
        if ![x, y, z].iter().all(|c| c.is_finite()) || x == 0.0 && y == 0.0 && z == 0.0 {
            return Err(format!(
                "config.reference_normal: must be finite and not all 0 (got [{x}, {y}, {z}])"
            ));
        }
        within("max_angle_deg", self.max_angle_deg, 0.0, 90.0)?;
        count_in("iterations", self.iterations, 1, MAX_ITERATIONS)?;
        count_in("max_pending", self.max_pending, 1, usize::MAX)
    }
}

impl BackgroundConfig {
    pub fn validate(&self) -> Result<(), String> {
        count_in("learn_frames", self.learn_frames, 1, MAX_LEARN_FRAMES)?;
        positive("cell", self.cell)?;
        count_in("min_hits", self.min_hits, 1, self.learn_frames)?;
        count_in("dilate", self.dilate as usize, 0, 1)?;
        count_in("max_pending", self.max_pending, 1, usize::MAX)
    }
}

impl EuclideanConfig {
    pub fn validate(&self) -> Result<(), String> {
        positive("tolerance", self.tolerance)?;
        sizes(self.min_size, self.max_size)?;
        within("range_factor", self.range_factor, 0.0, 1.0)?;
        count_in("max_pending", self.max_pending, 1, usize::MAX)
    }
}

impl RegionConfig {
    pub fn validate(&self) -> Result<(), String> {
        count_in("k", self.k, 3, MAX_K)?;
        positive("smoothness_deg", self.smoothness_deg)?;
        within("smoothness_deg", self.smoothness_deg, 0.0, 90.0)?;
        if !(self.curvature_threshold.is_finite() && self.curvature_threshold >= 0.0) {
            return Err(format!(
                "config.curvature_threshold: must be finite and >= 0 (got {})",
                self.curvature_threshold
            ));
        }
        sizes(self.min_size, self.max_size)?;
        count_in("max_pending", self.max_pending, 1, usize::MAX)
    }
}
