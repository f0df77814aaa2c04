//! The `robust` feature set (`schemas::ROBUST_FEATURE_NAMES`): the same clusters described
//! without anything a board or its mounting decides. Absolute height, x/y position, power
//! level and doppler sign all move when the sensor is mounted, configured or calibrated
//! differently (issue #15: a real TI walk classed all `Noise`, its power in other units and
//! its floor 1 m off). What stays is shape, relative height, motion magnitude and how
//! strong a cluster is compared with the rest of its own frame.

use crate::features::{self, is_finite};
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
// The last two columns are the paper set's, at the same indices.
pub use crate::features::{N_POINTS, VELOCITY_SPREAD};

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

/// The paper set's sums (count, centre, min/max, doppler mean and spread) plus the second
/// moments, power ranks and speeds the robust set needs.
#[derive(Default)]
struct Acc {
    paper: features::Acc,
    /// Sums of xx, yy, xy, zz about the origin; centred at the end. Radar clusters are
    /// metres from the origin and centimetres wide, so f64 keeps the difference exact
    /// enough (1e-16 relative).
    sxx: f64,
    syy: f64,
    sxy: f64,
    szz: f64,
    sum_rank: f64,
    sum_speed: f64,
}

impl Acc {
    fn add(&mut self, p: &Point, rank: f64) {
        self.paper.add(p);
        let (x, y, z) = (f64::from(p.x), f64::from(p.y), f64::from(p.z));
        self.sxx += x * x;
        self.syy += y * y;
        self.sxy += x * y;
        self.szz += z * z;
        self.sum_rank += rank;
        self.sum_speed += f64::from(p.v).abs();
    }

    /// The robust values, and the paper values (for the cluster's centre and extent).
    fn values(&self) -> ([f32; N_FEATURES], [f32; N_FEATURES]) {
        let paper = self.paper.values();
        let n = self.paper.n as f64;
        let min_z = f64::from(self.paper.min[2]);
        let [mx, my, mz] = self.paper.sum.map(|s| s / n);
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
        values[EXTENT_Z] = paper[features::EXTENT_X + 2];
        values[SPREAD_MAJOR] = (half_trace + root).max(0.0).sqrt() as f32;
        values[SPREAD_MINOR] = (half_trace - root).max(0.0).sqrt() as f32;
        values[SPREAD_Z] = (self.szz / n - mz * mz).max(0.0).sqrt() as f32;
        values[POWER_RANK] = (self.sum_rank / n) as f32;
        values[MEAN_SPEED] = (self.sum_speed / n) as f32;
        values[N_POINTS] = paper[features::N_POINTS];
        values[VELOCITY_SPREAD] = paper[features::VELOCITY_SPREAD];
        (values, paper)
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
        .map(|(cluster_id, acc)| {
            let (values, paper) = acc.values();
            features::with_placement(cluster_id, values, &paper)
        })
        .collect()
}
