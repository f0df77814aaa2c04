//! Dynamic-DBSCAN: DBSCAN whose eps is chosen per frame (the paper's Algorithm 1).
//!
//! 1. [`estimate`]: eps from the peaks of the 2-D and 3-D nearest-neighbour (or all-pairs)
//!    distance histograms, weighted `(α·eps2D + β·eps3D)/(α+β)`;
//! 2. [`steps::raise`]: raise eps until clustered points outnumber noise (bounded);
//! 3. [`steps::lower`]: when the clustered points (or, with `height_of: cloud`, the whole
//!    cloud) are taller than `z_h` with fewer than 2 clusters, lower eps to split stacked
//!    objects (bounded by `eps_low`);
//! 4. [`merge`]: merge clusters whose centroids are within `merge_distance` (in (x, y) by
//!    default), unless the vertical gap between them exceeds `merge_max_gap`.
//!
//! The defaults were chosen on the simulated dataset by `nodes/eval/examples/why_wrong/`
//! (see the crate README, "Defaults, and why").
//!
//! Every constant is a field of [`DynamicDbscanParams`]; each step's outcome is recorded
//! in a [`Trace`] so tests (and users) can see why a frame got its eps.

pub mod estimate;
pub mod merge;
mod params;
pub mod steps;

pub use params::{DistanceMode, DynamicDbscanParams, HeightOf};

use crate::dbscan::NOISE;

/// What each step did on one frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Step 1: histogram peaks (`None` when no distance fell in `[0, max_distance]`,
    /// in which case `eps_default` stood in for that peak).
    pub peak_2d: Option<f32>,
    pub peak_3d: Option<f32>,
    /// Step 1: the weighted estimate, before clamping into `[eps_low, eps_high]`.
    pub eps_estimate: f32,
    /// Step 2: eps after raising and how many times DBSCAN was re-run to get there.
    pub eps_after_raise: f32,
    pub raise_steps: usize,
    /// Step 3: the height compared with `z_h` (finite points, real z; the whole cloud or
    /// the clustered points, per `height_of`) and how many lowering re-runs.
    pub height: f32,
    pub lower_steps: usize,
    /// Step 3 reached `eps_low` without 2 clusters and fell back to the step-2 result.
    pub lowering_reverted: bool,
    /// Step 4: clusters going in, and pairwise unions that merged two groups.
    pub clusters_before_merge: usize,
    pub merges: usize,
}

/// One frame's result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DynamicClustering {
    /// Cluster per point in input order, [`NOISE`] for noise.
    pub labels: Vec<i32>,
    pub n_clusters: usize,
    /// The eps of the DBSCAN run the labels come from.
    pub eps: f32,
    pub trace: Trace,
}

/// Clusters one frame. Errors only on invalid parameters or more than `i32::MAX` points;
/// empty, single-point and non-finite input are data, never errors or panics.
pub fn dynamic_dbscan(
    points: &[[f32; 3]],
    params: &DynamicDbscanParams,
) -> Result<DynamicClustering, String> {
    params.validate()?;
    let finite = points
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .count();
    if finite < 2 {
        // No distance to estimate from, and a lone point is not a cluster (even with
        // min_pts 1: one radar return is not an object).
        let eps = params.eps_default;
        let trace = Trace {
            eps_estimate: eps,
            eps_after_raise: eps,
            ..Trace::default()
        };
        return Ok(DynamicClustering {
            labels: vec![NOISE; points.len()],
            n_clusters: 0,
            eps,
            trace,
        });
    }

    let estimate = estimate::estimate(points, params);
    let start = estimate.eps.clamp(params.eps_low, params.eps_high);
    let raised = steps::raise(points, params, start)?;
    let height = steps::height_for(points, &raised.run.clustering, params.height_of);
    let lowered = steps::lower(points, params, raised.run.clone(), height)?;
    let merged = merge::merge(points, &lowered.run.clustering, params);

    let trace = Trace {
        peak_2d: estimate.peak_2d,
        peak_3d: estimate.peak_3d,
        eps_estimate: estimate.eps,
        eps_after_raise: raised.run.eps,
        raise_steps: raised.steps,
        height,
        lower_steps: lowered.steps,
        lowering_reverted: lowered.reverted,
        clusters_before_merge: lowered.run.clustering.n_clusters,
        merges: merged.merges,
    };
    Ok(DynamicClustering {
        labels: merged.labels,
        n_clusters: merged.n_clusters,
        eps: lowered.run.eps,
        trace,
    })
}
