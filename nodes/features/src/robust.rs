//! The `robust` feature set (`schemas::ROBUST_FEATURE_NAMES`): the same clusters described
//! without anything a board or its mounting decides. Absolute height, x/y position, power
//! level and doppler sign all move when the sensor is mounted, configured or calibrated
//! differently (issue #15: a real TI walk classed all `Noise`, its power in other units and
//! its floor 1 m off). What stays is shape, relative height, motion magnitude and how
//! strong a cluster is compared with the rest of its own frame.

use crate::features::is_finite;
use runtime_sdk::schemas::{ClusterFeature, ClusteredCloud, N_FEATURES, Point};
use std::collections::BTreeMap;

/// Indices into the robust values, tied to `ROBUST_FEATURE_NAMES` by a test.
pub const RANGE_XY: usize = 0;
pub const HEIGHT_ABOVE_LOWEST: usize = 1;
pub const EXTENT_Z: usize = 2;
pub const SPREAD_MAJOR: usize = 3;
pub const SPREAD_MINOR: usize = 4;
pub const SPREAD_Z: usize = 5;
pub const POWER_RANK: usize = 6;
pub const MEAN_SPEED: usize = 7;
pub const N_POINTS: usize = 8;
pub const VELOCITY_SPREAD: usize = 9;

/// Powers of the frame's finite points, sorted, to rank a point's power among them.
struct PowerRanks(Vec<f32>);

impl PowerRanks {
    fn of(cloud: &ClusteredCloud) -> PowerRanks {
        let mut powers: Vec<f32> = cloud
            .points
            .iter()
            .filter(|p| is_finite(p))
            .map(|p| p.power)
            .collect();
        powers.sort_by(f32::total_cmp);
        PowerRanks(powers)
    }

    /// Mid-rank in [0, 1]: (points below + half the points equal) / points. Invariant to
    /// any increasing transform of power (dB, tenths of dB, linear, scale, offset), which
    /// is the point: the units of a board we have never seen do not matter.
    fn rank(&self, power: f32) -> f64 {
        let below = self.0.partition_point(|&q| q < power);
        let not_above = self.0.partition_point(|&q| q <= power);
        (below as f64 + 0.5 * (not_above - below) as f64) / self.0.len().max(1) as f64
    }
}

/// Sums of one cluster, in f64 like the paper set's.
#[derive(Default)]
struct Acc {
    n: u64,
    sum: [f64; 3],
    /// Sums of xx, yy, xy, zz about the origin; centred at the end. Radar clusters are
    /// metres from the origin and centimetres wide, so f64 keeps the difference exact
    /// enough (1e-16 relative).
    sxx: f64,
    syy: f64,
    sxy: f64,
    szz: f64,
    min: [f32; 3],
    max: [f32; 3],
    sum_rank: f64,
    sum_speed: f64,
    mean_v: f64,
    m2_v: f64,
}

impl Acc {
    fn add(&mut self, p: &Point, rank: f64) {
        let (x, y, z, v) = (
            f64::from(p.x),
            f64::from(p.y),
            f64::from(p.z),
            f64::from(p.v),
        );
        if self.n == 0 {
            (self.min, self.max) = ([p.x, p.y, p.z], [p.x, p.y, p.z]);
        }
        for (axis, value) in [p.x, p.y, p.z].into_iter().enumerate() {
            self.min[axis] = self.min[axis].min(value);
            self.max[axis] = self.max[axis].max(value);
        }
        self.n += 1;
        self.sum[0] += x;
        self.sum[1] += y;
        self.sum[2] += z;
        self.sxx += x * x;
        self.syy += y * y;
        self.sxy += x * y;
        self.szz += z * z;
        self.sum_rank += rank;
        self.sum_speed += v.abs();
        let delta = v - self.mean_v;
        self.mean_v += delta / self.n as f64;
        self.m2_v += delta * (v - self.mean_v);
    }

    fn centre(&self) -> [f32; 3] {
        self.sum.map(|s| (s / self.n as f64) as f32)
    }

    /// In f64, like the paper set's: max − min of two large f32 can overflow f32.
    fn extent(&self) -> [f32; 3] {
        std::array::from_fn(|axis| (f64::from(self.max[axis]) - f64::from(self.min[axis])) as f32)
    }

    fn values(&self) -> [f32; N_FEATURES] {
        let n = self.n as f64;
        let (min_z, max_z) = (f64::from(self.min[2]), f64::from(self.max[2]));
        let [mx, my, mz] = self.sum.map(|s| s / n);
        let cxx = (self.sxx / n - mx * mx).max(0.0);
        let cyy = (self.syy / n - my * my).max(0.0);
        let cxy = self.sxy / n - mx * my;
        // Eigenvalues of the 2×2 x-y covariance: the spread along the cluster's own
        // horizontal axes, so a yaw the user did not set does not change them.
        let half_trace = 0.5 * (cxx + cyy);
        let root = (0.25 * (cxx - cyy).powi(2) + cxy * cxy).sqrt();
        let mut values = [0.0f32; N_FEATURES];
        values[RANGE_XY] = mx.hypot(my) as f32;
        values[HEIGHT_ABOVE_LOWEST] = (mz - min_z).max(0.0) as f32;
        values[EXTENT_Z] = (max_z - min_z) as f32;
        values[SPREAD_MAJOR] = (half_trace + root).max(0.0).sqrt() as f32;
        values[SPREAD_MINOR] = (half_trace - root).max(0.0).sqrt() as f32;
        values[SPREAD_Z] = (self.szz / n - mz * mz).max(0.0).sqrt() as f32;
        values[POWER_RANK] = (self.sum_rank / n) as f32;
        values[MEAN_SPEED] = (self.sum_speed / n) as f32;
        values[N_POINTS] = self.n as f32;
        values[VELOCITY_SPREAD] = (self.m2_v / n).max(0.0).sqrt() as f32;
        values
    }
}

/// Like [`crate::features_of`] (same clusters, same order, same finite-point rule), with
/// the robust formulas (nodes/features/README.md).
pub fn robust_features_of(cloud: &ClusteredCloud) -> Vec<ClusterFeature> {
    let ranks = PowerRanks::of(cloud);
    let mut clusters: BTreeMap<i32, Acc> = BTreeMap::new();
    for (p, &label) in cloud.points.iter().zip(&cloud.labels) {
        if label >= 0 && is_finite(p) {
            clusters
                .entry(label)
                .or_default()
                .add(p, ranks.rank(p.power));
        }
    }
    clusters
        .into_iter()
        .map(|(cluster_id, acc)| ClusterFeature {
            cluster_id,
            values: acc.values(),
            centre: acc.centre(),
            extent: acc.extent(),
        })
        .collect()
}
