//! The per-cluster features, as a plain function: the classifier's input contract
//! (order `schemas::FEATURE_NAMES`; formulas in README.md).

use runtime_sdk::schemas::{ClusterFeature, ClusteredCloud, N_FEATURES, Point};
use std::collections::BTreeMap;

/// Index of each feature in [`ClusterFeature::values`], tied to `FEATURE_NAMES` by a test.
pub const CENTER_X: usize = 0;
pub const EXTENT_X: usize = 3;
pub const MEAN_POWER: usize = 6;
pub const MEAN_VELOCITY: usize = 7;
pub const N_POINTS: usize = runtime_sdk::schemas::N_POINTS_INDEX;
pub const VELOCITY_SPREAD: usize = 9;

/// A point takes part in features (and in dataset labelling) only when every field is
/// finite: one NaN would otherwise poison every sum and extent of its cluster.
pub fn is_finite(p: &Point) -> bool {
    [p.x, p.y, p.z, p.v, p.power].iter().all(|f| f.is_finite())
}

/// Running sums of one cluster. f64 so that long clusters and the variance do not lose
/// precision before the final cast to f32. The robust set builds on it (`robust::Acc`).
pub(crate) struct Acc {
    pub(crate) n: u64,
    pub(crate) sum: [f64; 3],
    pub(crate) min: [f32; 3],
    pub(crate) max: [f32; 3],
    sum_power: f64,
    /// Welford's running mean and sum of squared deviations of v: one pass, stable.
    mean_v: f64,
    m2_v: f64,
}

impl Default for Acc {
    fn default() -> Acc {
        Acc::new()
    }
}

impl Acc {
    pub(crate) fn new() -> Acc {
        Acc {
            n: 0,
            sum: [0.0; 3],
            min: [f32::INFINITY; 3],
            max: [f32::NEG_INFINITY; 3],
            sum_power: 0.0,
            mean_v: 0.0,
            m2_v: 0.0,
        }
    }

    pub(crate) fn add(&mut self, p: &Point) {
        self.n += 1;
        for (axis, value) in [p.x, p.y, p.z].into_iter().enumerate() {
            self.sum[axis] += f64::from(value);
            self.min[axis] = self.min[axis].min(value);
            self.max[axis] = self.max[axis].max(value);
        }
        self.sum_power += f64::from(p.power);
        let v = f64::from(p.v);
        let delta = v - self.mean_v;
        self.mean_v += delta / self.n as f64;
        self.m2_v += delta * (v - self.mean_v);
    }

    pub(crate) fn values(&self) -> [f32; N_FEATURES] {
        let n = self.n as f64;
        let mut values = [0.0f32; N_FEATURES];
        for axis in 0..3 {
            values[CENTER_X + axis] = (self.sum[axis] / n) as f32;
            // In f64: max − min of two large f32 of opposite sign can overflow f32.
            values[EXTENT_X + axis] =
                (f64::from(self.max[axis]) - f64::from(self.min[axis])) as f32;
        }
        values[MEAN_POWER] = (self.sum_power / n) as f32;
        values[MEAN_VELOCITY] = self.mean_v as f32;
        values[N_POINTS] = self.n as f32;
        // Population (not sample) deviation: a one-point cluster has spread 0, not NaN.
        values[VELOCITY_SPREAD] = (self.m2_v / n).max(0.0).sqrt() as f32;
        values
    }
}

/// One [`ClusterFeature`] per cluster label ≥ 0, in ascending label order, over the
/// cluster's finite points; a cluster without any finite point is omitted, and so are
/// noise points (label < 0). Points and labels are paired by index; extra entries of the
/// longer list are ignored (the `features` node refuses such a message first).
pub fn features_of(cloud: &ClusteredCloud) -> Vec<ClusterFeature> {
    let mut clusters: BTreeMap<i32, Acc> = BTreeMap::new();
    for (p, &label) in cloud.points.iter().zip(&cloud.labels) {
        if label >= 0 && is_finite(p) {
            clusters.entry(label).or_default().add(p);
        }
    }
    clusters
        .into_iter()
        .map(|(cluster_id, acc)| {
            let values = acc.values();
            with_placement(cluster_id, values, &values)
        })
        .collect()
}

/// A feature of `values` whose `centre` / `extent` are those of the paper set's `paper`
/// values (its first six are exactly these): how both sets place their clusters.
pub(crate) fn with_placement(
    cluster_id: i32,
    values: [f32; N_FEATURES],
    paper: &[f32; N_FEATURES],
) -> ClusterFeature {
    let (centre, extent) = ClusterFeature {
        values: *paper,
        ..Default::default()
    }
    .placement(runtime_sdk::schemas::FeatureSet::Paper);
    ClusterFeature {
        cluster_id,
        values,
        centre,
        extent,
    }
}
