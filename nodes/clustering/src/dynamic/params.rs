//! The constants of Dynamic-DBSCAN; also the `dynamic-dbscan` node's config.

use crate::dbscan::DbscanParams;
use runtime_sdk::checks::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Which distances feed the step-1 histograms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistanceMode {
    /// Each point's distance to its nearest neighbour: n samples, O(n log n).
    Nearest,
    /// Every pair's distance within `max_distance`: n(n−1)/2 samples, O(n²).
    #[default]
    AllPairs,
}

/// Which points' height step 3 compares with `z_h`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeightOf {
    /// Every finite point of the frame (clutter and floor ghosts included).
    Cloud,
    /// Only the points in a cluster after step 2 (what DBSCAN found as objects).
    #[default]
    Clustered,
}

/// Histograms with more bins than this are a config mistake, not a wish.
const MAX_BINS: f32 = 1.0e6;
/// Step 3 re-runs DBSCAN per decrement; more than this many per frame is a config mistake.
const MAX_LOWER_STEPS: f32 = 1000.0;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicDbscanParams {
    pub distances: DistanceMode,
    pub bin_width: f32,
    pub max_distance: f32,
    pub alpha: f32,
    pub beta: f32,
    pub eps_default: f32,
    pub min_pts: usize,
    pub z_scale: f32,
    pub eps_step_up: f32,
    pub max_raise_steps: usize,
    pub eps_high: f32,
    pub z_h: f32,
    pub height_of: HeightOf,
    pub delta_e: f32,
    pub eps_low: f32,
    pub merge_distance: f32,
    pub merge_in_2d: bool,
    /// Step 4 guard (any distance mode): two clusters merge only if the vertical gap
    /// between their z ranges is at most this (m); `None` = no guard.
    pub merge_max_gap: Option<f32>,
}

impl Default for DynamicDbscanParams {
    fn default() -> Self {
        DynamicDbscanParams {
            distances: DistanceMode::AllPairs,
            bin_width: 0.02,
            max_distance: 1.0,
            alpha: 1.0,
            beta: 2.0,
            eps_default: 0.35,
            min_pts: 3,
            z_scale: 0.5,
            eps_step_up: 0.03,
            max_raise_steps: 20,
            eps_high: 0.5,
            z_h: 1.95,
            height_of: HeightOf::Clustered,
            delta_e: 0.03,
            eps_low: 0.35,
            merge_distance: 0.47,
            merge_in_2d: true,
            merge_max_gap: Some(0.5),
        }
    }
}

impl DynamicDbscanParams {
    /// Errors name the node's config keys, so the runtime can show them unchanged.
    pub fn validate(&self) -> Result<(), String> {
        positive("bin_width", self.bin_width)?;
        positive("max_distance", self.max_distance)?;
        if self.max_distance / self.bin_width > MAX_BINS {
            return Err(format!(
                "config.bin_width: max_distance / bin_width must be at most {MAX_BINS} bins"
            ));
        }
        non_negative("alpha", self.alpha)?;
        non_negative("beta", self.beta)?;
        if self.alpha + self.beta <= 0.0 {
            return Err("config.alpha: alpha + beta must be > 0".to_string());
        }
        for (key, value) in [
            ("eps_default", self.eps_default),
            ("eps_step_up", self.eps_step_up),
            ("eps_high", self.eps_high),
            ("delta_e", self.delta_e),
            ("eps_low", self.eps_low),
        ] {
            positive(key, value)?;
        }
        non_negative("z_h", self.z_h)?;
        non_negative("merge_distance", self.merge_distance)?;
        if let Some(gap) = self.merge_max_gap {
            non_negative("merge_max_gap", gap)?;
        }
        if self.eps_low >= self.eps_high {
            return Err(format!(
                "config.eps_low: must be below eps_high (got {} >= {})",
                self.eps_low, self.eps_high
            ));
        }
        if (self.eps_high - self.eps_low) / self.delta_e > MAX_LOWER_STEPS {
            return Err(format!(
                "config.delta_e: (eps_high - eps_low) / delta_e must be at most {MAX_LOWER_STEPS} steps"
            ));
        }
        if !(self.eps_low..=self.eps_high).contains(&self.eps_default) {
            return Err(format!(
                "config.eps_default: must lie within [eps_low, eps_high] (got {})",
                self.eps_default
            ));
        }
        self.dbscan(self.eps_default).validate()
    }

    /// The plain DBSCAN parameters of one run at `eps`.
    pub(crate) fn dbscan(&self, eps: f32) -> DbscanParams {
        DbscanParams {
            eps,
            min_pts: self.min_pts,
            z_scale: self.z_scale,
        }
    }
}
