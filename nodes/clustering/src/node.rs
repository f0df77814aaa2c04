//! Thin adapter from [`dbscan`](crate::dbscan::dbscan) to the node ABI.

use crate::dbscan::DbscanParams;
use dbscan_core::{DbscanPool, MAX_THREADS};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};

/// The `dbscan` node's config: [`DbscanParams`] and the thread count. The keys are
/// spelt out rather than `#[serde(flatten)]`: serde ignores `deny_unknown_fields` under
/// `flatten` and loses the key path of errors, and a misspelt key must be an error.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DbscanConfig {
    pub eps: f32,
    pub min_pts: usize,
    pub z_scale: f32,
    /// Threads per frame from `dbscan_core::THREADS_FROM` points on: 0 = one per core,
    /// 1 (default) = none, at most [`MAX_THREADS`].
    pub threads: usize,
}

impl Default for DbscanConfig {
    fn default() -> Self {
        DbscanConfig::from(DbscanParams::default())
    }
}

impl From<DbscanParams> for DbscanConfig {
    /// One thread.
    fn from(p: DbscanParams) -> Self {
        DbscanConfig {
            eps: p.eps,
            min_pts: p.min_pts,
            z_scale: p.z_scale,
            threads: 1,
        }
    }
}

impl DbscanConfig {
    pub fn params(&self) -> DbscanParams {
        DbscanParams {
            eps: self.eps,
            min_pts: self.min_pts,
            z_scale: self.z_scale,
        }
    }
}

pub struct Dbscan {
    params: DbscanParams,
    /// Built once here, not per frame (starting threads costs more than a small frame).
    pool: DbscanPool,
    /// Reused between frames: positions only, in the cloud's order.
    positions: Vec<[f32; 3]>,
}

/// Copy a cloud's positions into `buffer` (reused between frames, in the cloud's order).
pub(crate) fn positions_of<'a>(
    buffer: &'a mut Vec<[f32; 3]>,
    cloud: &PointCloud,
) -> &'a [[f32; 3]] {
    buffer.clear();
    buffer.extend(cloud.points.iter().map(|p| [p.x, p.y, p.z]));
    buffer
}

/// The output message: the cloud with its labels and the eps that produced them.
pub(crate) fn clustered(
    cloud: PointCloud,
    labels: Vec<i32>,
    n_clusters: usize,
    eps: f32,
) -> Result<ClusteredCloud, NodeError> {
    let n = u32::try_from(n_clusters)
        .map_err(|_| NodeError::new(format!("{n_clusters} clusters do not fit the message")))?;
    Ok(ClusteredCloud {
        header: cloud.header,
        points: cloud.points,
        labels,
        n_clusters: n,
        eps,
    })
}

impl Dbscan {
    /// One frame: the cloud with a label per point (what `on_input` sends).
    pub fn cluster(&mut self, cloud: PointCloud) -> Result<ClusteredCloud, NodeError> {
        let points = positions_of(&mut self.positions, &cloud);
        let clustering = self
            .pool
            .dbscan(points, &self.params)
            .map_err(NodeError::new)?;
        clustered(
            cloud,
            clustering.labels,
            clustering.n_clusters,
            self.params.eps,
        )
    }
}

impl Node for Dbscan {
    type Config = DbscanConfig;
    const KIND: &'static str = "dbscan";
    const DESCRIPTION: &'static str =
        "exact DBSCAN (scikit-learn labelling): a cluster label per point, -1 = noise";

    fn inputs() -> Vec<Port> {
        vec![Port::of::<PointCloud>("cloud")]
    }
    fn outputs() -> Vec<Port> {
        vec![Port::of::<ClusteredCloud>("clusters")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        vec![
            (
                "eps",
                "neighbourhood radius (m, in the z-scaled space); > 0",
            ),
            (
                "min_pts",
                "points within eps, the point itself included, that make a core point; >= 1",
            ),
            (
                "z_scale",
                "z is multiplied by this before distances (< 1 merges vertically); > 0",
            ),
            (
                "threads",
                "threads per frame for clouds of 50 000 points or more (same labels); 0 = all cores, 1 = none; <= 256",
            ),
        ]
    }
    fn validate(config: &DbscanConfig) -> Result<(), NodeError> {
        config.params().validate().map_err(NodeError::new)?;
        if config.threads > MAX_THREADS {
            return Err(NodeError::new(format!(
                "config.threads: at most {MAX_THREADS} (got {}); 0 = all cores",
                config.threads
            )));
        }
        Ok(())
    }
    fn new(config: DbscanConfig) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        Ok(Dbscan {
            params: config.params(),
            pool: DbscanPool::new(config.threads).map_err(NodeError::new)?,
            positions: Vec::new(),
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clustered = self.cluster(input.decode()?)?;
        out.send("clusters", &clustered)
    }
}
