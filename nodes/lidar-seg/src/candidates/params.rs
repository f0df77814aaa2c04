//! The checks' bounds (`CandidateParams`, the node's config), their docs and validation.

use runtime_sdk::checks;
use serde::{Deserialize, Serialize};

/// The checks' bounds; also the `person-candidates` node's config (every key documented in
/// [`CANDIDATE_DOCS`], validated by [`CandidateParams::validate`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CandidateParams {
    /// Fewer points: not a candidate.
    pub min_points: usize,
    /// Points a candidate needs at 10 m, scaled by (10 / range)², never below `min_points`.
    pub min_points_at_10m: f32,
    /// The cluster's top above the ground (m).
    pub min_top: f32,
    pub max_top: f32,
    /// The cluster's lowest point above the ground (m): tree crowns and sign plates float.
    pub max_bottom: f32,
    /// The larger horizontal (x or y) extent must be at least this; both at most `max_footprint`.
    pub min_footprint: f32,
    pub max_footprint: f32,
    /// Vertical extent / larger horizontal extent.
    pub min_aspect: f32,
    /// Horizontal range of the centre from the sensor (m); 0 = no limit.
    pub max_range: f32,
    pub ground_cell: f32,
    pub ground_radius: f32,
    /// Split too-wide clusters at their heads.
    pub split_wide: bool,
    /// Also try a cluster that passes as one person at its heads when it is this wide (m).
    pub split_min_width: f32,
    /// ... and at least this deep across its principal axis (m): walls are flat.
    pub split_min_depth: f32,
    /// Without two heads, cut at empty gaps this wide (m) along the footprint; 0 = never.
    pub split_gap: f32,
    pub head_separation: f32,
    pub head_valley: f32,
    /// Node only: clusters and ground messages waiting for their partner of the same seq.
    pub max_pending: usize,
}

impl Default for CandidateParams {
    fn default() -> Self {
        CandidateParams {
            min_points: 5,
            min_points_at_10m: 10.0,
            min_top: 0.8,
            max_top: 2.3,
            max_bottom: 1.0,
            min_footprint: 0.2,
            max_footprint: 1.2,
            min_aspect: 0.8,
            max_range: 0.0,
            ground_cell: 1.0,
            ground_radius: 2.0,
            split_wide: true,
            split_min_width: 0.7,
            split_min_depth: 0.1,
            split_gap: 0.15,
            head_separation: 0.4,
            head_valley: 0.2,
            max_pending: 100,
        }
    }
}

pub const CANDIDATE_DOCS: &[(&str, &str)] = &[
    ("min_points", "fewer points: not a candidate; >= 1"),
    (
        "min_points_at_10m",
        "points a candidate needs at 10 m horizontal range, scaled by (10 / range)^2 with range taken as at least 5 m (nearer, the voxel grid caps density); 0 = off; >= 0",
    ),
    (
        "min_top",
        "lowest allowed top of the cluster above the ground under it (m); >= 0",
    ),
    (
        "max_top",
        "highest allowed top above the ground (m); >= min_top",
    ),
    (
        "max_bottom",
        "highest allowed lowest point above the ground (m): tree crowns and sign plates float; >= 0",
    ),
    (
        "min_footprint",
        "the larger horizontal (x or y) extent must be at least this (m): poles are thinner; >= 0",
    ),
    (
        "max_footprint",
        "both horizontal extents at most this (m): cars, walls, hedges are wider; >= min_footprint",
    ),
    (
        "min_aspect",
        "vertical extent / larger horizontal extent at least this: people stand upright; >= 0",
    ),
    (
        "max_range",
        "horizontal range of the centre (m); 0 = no limit",
    ),
    (
        "ground_cell",
        "cell size (m) of the ground-height map built from the ground points; > 0",
    ),
    (
        "ground_radius",
        "ground cells within this distance (m) of a cluster's centre give its ground height; > 0",
    ),
    (
        "split_wide",
        "cut too-wide, person-tall clusters at their heads (people side by side) before judging the parts",
    ),
    (
        "split_min_width",
        "with split_wide, a cluster that passes as one person but is at least this wide (m) is tried at its heads too (two people abreast far away, linked by the range-aware tolerance, fit in one person's footprint); it becomes the parts only if two or more pass; 0 = only too-wide clusters; >= 0",
    ),
    (
        "split_min_depth",
        "... and only if it is at least this deep across its footprint's principal axis (m): two people are bodies, a piece of wall or fence is flat and its parts would pass as thin people; >= 0",
    ),
    (
        "split_gap",
        "a cluster tried for a split that has no two heads is cut at empty gaps at least this wide (m) along its footprint's principal axis, if two or more parts pass (two far people on a 16-beam sensor: too few rings for a head valley, but a gap between the bodies); 0 = never; >= 0",
    ),
    (
        "head_separation",
        "two heads are at least this far apart horizontally (m); > 0",
    ),
    (
        "head_valley",
        "the height between two heads dips at least this far below the lower one (m); > 0",
    ),
    (
        "max_pending",
        "clusters and ground messages waiting for their partner of the same seq, per input; oldest evicted; >= 1",
    ),
];

impl CandidateParams {
    pub fn validate(&self) -> Result<(), String> {
        let non_negative = runtime_sdk::keyed![self;
            min_points_at_10m, min_top, max_bottom, min_footprint, min_aspect, max_range,
            split_min_width, split_gap, split_min_depth
        ];
        checks::each(&non_negative, checks::non_negative)?;
        let positive = runtime_sdk::keyed![self;
            ground_cell, ground_radius, head_separation, head_valley
        ];
        checks::each(&positive, checks::positive)?;
        let ordered = [
            ("max_top", self.max_top, "min_top", self.min_top),
            (
                "max_footprint",
                self.max_footprint,
                "min_footprint",
                self.min_footprint,
            ),
        ];
        for (key, high, low_key, low) in ordered {
            if !(high.is_finite() && high >= low) {
                return Err(format!(
                    "config.{key}: must be a finite number >= {low_key} ({low}) (got {high})"
                ));
            }
        }
        if self.min_points == 0 {
            return Err("config.min_points: must be >= 1 (got 0)".into());
        }
        if self.max_pending == 0 {
            return Err("config.max_pending: must be >= 1 (got 0)".into());
        }
        Ok(())
    }
}
