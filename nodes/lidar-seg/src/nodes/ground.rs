use super::{filter_outputs, stage_node};
use crate::config::{GROUND_DOCS, GroundConfig};
use crate::ransac::RansacParams;
use crate::stage::GroundStage;
use runtime_sdk::prelude::*;

stage_node!(
    GroundRansac(GroundStage), GroundConfig, "ground-ransac",
    "RANSAC ground-plane removal (normal within an angle of a reference); non-ground cloud, per-point labels, aligned truth",
    outputs: filter_outputs, docs: GROUND_DOCS,
    build: |c| GroundStage::new(RansacParams {
        max_distance: c.max_distance,
        reference_normal: c.reference_normal,
        max_angle_deg: c.max_angle_deg,
        iterations: c.iterations,
        seed: c.seed,
        refine: c.refine,
    })
);
