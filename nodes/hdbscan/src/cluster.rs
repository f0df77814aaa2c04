//! HDBSCAN (Campello et al. 2013) over `(x, y, z · z_scale)`, by the `hdbscan` crate.
//! This module only guards the call: it drops non-finite points, skips frames too small
//! to hold a cluster, turns a panic inside the crate into an error, and renumbers the
//! clusters `0..k` by their lowest point index.

use hdbscan::{Hdbscan, HdbscanHyperParams};
use serde::{Deserialize, Serialize};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Label of a point that belongs to no cluster.
pub const NOISE: i32 = -1;

/// Parameters; also the `hdbscan` node's config (hence the serde attributes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HdbscanParams {
    /// Smallest group of points that can be a cluster (≥ 2).
    pub min_cluster_size: usize,
    /// k of the core distance (k-th nearest neighbour, the point itself included);
    /// `None` = `min_cluster_size`, as the crate and scikit-learn do.
    pub min_samples: Option<usize>,
    /// Multiplies z before distances.
    pub z_scale: f32,
    /// Let the root (all points) be the one cluster; without it HDBSCAN never returns
    /// exactly one cluster.
    pub allow_single_cluster: bool,
    /// Clusters born below this distance (m) are merged up into their parent
    /// (scikit-learn's `cluster_selection_epsilon`); 0 = off.
    pub cluster_selection_epsilon: f32,
}

impl Default for HdbscanParams {
    fn default() -> Self {
        HdbscanParams {
            min_cluster_size: 4,
            min_samples: None,
            z_scale: 1.0,
            allow_single_cluster: true,
            cluster_selection_epsilon: 0.0,
        }
    }
}

impl HdbscanParams {
    /// The `min_samples` in force.
    pub fn min_samples(&self) -> usize {
        self.min_samples.unwrap_or(self.min_cluster_size)
    }

    pub fn validate(&self) -> Result<(), String> {
        if self.min_cluster_size < 2 {
            return Err(format!(
                "config.min_cluster_size: must be >= 2 (got {})",
                self.min_cluster_size
            ));
        }
        if self.min_samples == Some(0) {
            return Err("config.min_samples: must be >= 1 or null (got 0)".into());
        }
        if !(self.z_scale.is_finite() && self.z_scale > 0.0) {
            return Err(format!(
                "config.z_scale: must be finite and > 0 (got {})",
                self.z_scale
            ));
        }
        let eps = self.cluster_selection_epsilon;
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(format!(
                "config.cluster_selection_epsilon: must be finite and >= 0 (got {eps})"
            ));
        }
        Ok(())
    }
}

/// The result: one label per input point, in input order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Clustering {
    /// Cluster number per point (`0..n_clusters`, by lowest point index), [`NOISE`] for noise.
    pub labels: Vec<i32>,
    pub n_clusters: usize,
}

/// Clusters `points` (`[x, y, z]` in metres). Points with a non-finite coordinate are
/// noise and not passed on; fewer finite points than `min_cluster_size` or `min_samples`
/// make an all-noise frame. Errors on invalid parameters, or when the crate panics or
/// returns an error (the message says which).
pub fn hdbscan(points: &[[f32; 3]], params: &HdbscanParams) -> Result<Clustering, String> {
    params.validate()?;
    let mut labels = vec![NOISE; points.len()];
    let finite: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].iter().all(|c| c.is_finite()))
        .collect();
    if finite.len() < params.min_cluster_size.max(params.min_samples()) {
        return Ok(Clustering {
            labels,
            n_clusters: 0,
        });
    }
    // f64: squared distances of finite f32 coordinates cannot overflow.
    let z_scale = f64::from(params.z_scale);
    let data: Vec<Vec<f64>> = finite
        .iter()
        .map(|&i| points[i])
        .map(|[x, y, z]| vec![f64::from(x), f64::from(y), f64::from(z) * z_scale])
        .collect();
    let hyper = HdbscanHyperParams::builder()
        .min_cluster_size(params.min_cluster_size)
        .min_samples(params.min_samples())
        .allow_single_cluster(params.allow_single_cluster)
        .epsilon(f64::from(params.cluster_selection_epsilon))
        .build();
    let raw =
        guarded(|| Hdbscan::new(&data, hyper).cluster())?.map_err(|e| format!("hdbscan: {e}"))?;
    if raw.len() != finite.len() {
        return Err(format!(
            "hdbscan: {} labels for {} points",
            raw.len(),
            finite.len()
        ));
    }
    // Renumber in order of first appearance, i.e. of each cluster's lowest point index.
    let mut renumber: Vec<Option<i32>> = Vec::new();
    let mut n_clusters = 0;
    for (&i, &label) in finite.iter().zip(&raw) {
        let Ok(label) = usize::try_from(label) else {
            continue;
        };
        if renumber.len() <= label {
            renumber.resize(label + 1, None);
        }
        labels[i] = *renumber[label].get_or_insert_with(|| {
            n_clusters += 1;
            n_clusters - 1
        });
    }
    Ok(Clustering {
        labels,
        n_clusters: n_clusters as usize,
    })
}

/// Runs `f`, turning a panic into an error carrying the panic message.
pub(crate) fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let message = runtime_sdk::export::panic_text(payload.as_ref());
        format!("hdbscan panicked: {message}")
    })
}
