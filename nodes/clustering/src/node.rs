//! Thin adapter from [`dbscan`](crate::dbscan::dbscan) to the node ABI.

use crate::dbscan::{DbscanParams, dbscan};
use runtime_sdk::prelude::*;

pub struct Dbscan {
    params: DbscanParams,
    /// Reused between frames: positions only, in the cloud's order.
    positions: Vec<[f32; 3]>,
}

impl Dbscan {
    /// One frame: the cloud with a label per point (what `on_input` sends).
    pub fn cluster(&mut self, cloud: PointCloud) -> Result<ClusteredCloud, NodeError> {
        self.positions.clear();
        self.positions.extend(cloud.points.iter().map(|p| [p.x, p.y, p.z]));
        let clustering = dbscan(&self.positions, &self.params).map_err(NodeError::new)?;
        let n_clusters = u32::try_from(clustering.n_clusters)
            .map_err(|_| NodeError::new(format!("{} clusters do not fit the message", clustering.n_clusters)))?;
        Ok(ClusteredCloud {
            header: cloud.header,
            points: cloud.points,
            labels: clustering.labels,
            n_clusters,
            eps: self.params.eps,
        })
    }
}

impl Node for Dbscan {
    type Config = DbscanParams;
    const KIND: &'static str = "dbscan";
    const DESCRIPTION: &'static str = "exact DBSCAN (scikit-learn labelling): a cluster label per point, -1 = noise";

    fn inputs() -> Vec<Port> {
        vec![Port::of::<PointCloud>("cloud")]
    }
    fn outputs() -> Vec<Port> {
        vec![Port::of::<ClusteredCloud>("clusters")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        vec![
            ("eps", "neighbourhood radius (m, in the z-scaled space); > 0"),
            ("min_pts", "points within eps, the point itself included, that make a core point; >= 1"),
            ("z_scale", "z is multiplied by this before distances (< 1 merges vertically); > 0"),
        ]
    }
    fn validate(config: &DbscanParams) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: DbscanParams) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        Ok(Dbscan { params: config, positions: Vec::new() })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clustered = self.cluster(input.decode()?)?;
        out.send("clusters", &clustered)
    }
}
