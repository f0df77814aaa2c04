//! Thin adapter from [`dbscan`](crate::dbscan::dbscan) to the node ABI.

use crate::dbscan::{DbscanParams, dbscan};
use runtime_sdk::prelude::*;

pub struct Dbscan {
    params: DbscanParams,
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
        let clustering = dbscan(positions_of(&mut self.positions, &cloud), &self.params)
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
    type Config = DbscanParams;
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
        ]
    }
    fn validate(config: &DbscanParams) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: DbscanParams) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        Ok(Dbscan {
            params: config,
            positions: Vec::new(),
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clustered = self.cluster(input.decode()?)?;
        out.send("clusters", &clustered)
    }
}
