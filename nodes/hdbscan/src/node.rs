//! Thin adapter from [`hdbscan`](crate::cluster::hdbscan) to the node ABI.

use crate::cluster::{HdbscanParams, hdbscan};
use runtime_sdk::prelude::*;

pub struct HdbscanNode {
    pub(crate) params: HdbscanParams,
    /// Reused between frames: positions only, in the cloud's order.
    pub(crate) positions: Vec<[f32; 3]>,
}

impl HdbscanNode {
    /// One frame: the cloud with a label per point (what `on_input` sends). `eps` is 0:
    /// HDBSCAN has no single radius.
    pub fn cluster(&mut self, cloud: PointCloud) -> Result<ClusteredCloud, NodeError> {
        self.positions.clear();
        self.positions
            .extend(cloud.points.iter().map(|p| [p.x, p.y, p.z]));
        let seq = cloud.header.seq;
        let clustering = hdbscan(&self.positions, &self.params)
            .map_err(|e| NodeError::new(format!("frame {seq}: {e}")))?;
        let n = u32::try_from(clustering.n_clusters)
            .map_err(|_| NodeError::new(format!("frame {seq}: too many clusters")))?;
        Ok(ClusteredCloud {
            header: cloud.header,
            points: cloud.points,
            labels: clustering.labels,
            n_clusters: n,
            eps: 0.0,
        })
    }
}

impl Node for HdbscanNode {
    type Config = HdbscanParams;
    const KIND: &'static str = "hdbscan";
    const DESCRIPTION: &'static str = "HDBSCAN (variable density, `hdbscan` crate): a cluster label per point, -1 = noise; eps = 0";

    fn inputs() -> Vec<Port> {
        vec![Port::of::<PointCloud>("cloud")]
    }
    fn outputs() -> Vec<Port> {
        vec![Port::of::<ClusteredCloud>("clusters")]
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        vec![
            (
                "min_cluster_size",
                "smallest group of points that can be a cluster; >= 2",
            ),
            (
                "min_samples",
                "k of the core distance (k-th nearest point, itself included); >= 1, null = min_cluster_size",
            ),
            (
                "z_scale",
                "z is multiplied by this before distances (< 1 merges vertically); > 0",
            ),
            (
                "allow_single_cluster",
                "the whole cloud may be one cluster (else a lone object is never found)",
            ),
            (
                "cluster_selection_epsilon",
                "clusters split below this distance (m) stay merged; >= 0, 0 = off",
            ),
        ]
    }
    fn validate(config: &HdbscanParams) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: HdbscanParams) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        Ok(HdbscanNode {
            params: config,
            positions: Vec::new(),
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clustered = self.cluster(input.decode()?)?;
        out.send("clusters", &clustered)
    }
}
