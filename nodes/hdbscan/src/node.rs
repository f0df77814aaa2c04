//! Thin adapter from [`hdbscan`](crate::cluster::hdbscan) to the node ABI.

use crate::cluster::{HdbscanParams, hdbscan};
use runtime_sdk::NodeError;
use runtime_sdk::clusterer::{ClusterNode, Clusterer, Clustering};

/// The `hdbscan` node: the SDK's cluster node around [`Hdbscan`].
pub type HdbscanNode = ClusterNode<Hdbscan>;

pub struct Hdbscan {
    pub(crate) params: HdbscanParams,
}

impl Clusterer for Hdbscan {
    runtime_sdk::node_spec!(config: HdbscanParams, kind: "hdbscan",
    description: "HDBSCAN (variable density, `hdbscan` crate): a cluster label per point, -1 = noise; eps = 0",
    docs: [
        ("min_cluster_size", "smallest group of points that can be a cluster; >= 2"),
        ("min_samples",
            "k of the core distance (k-th nearest point, itself included); >= 1, null = min_cluster_size"),
        ("z_scale", "z is multiplied by this before distances (< 1 merges vertically); > 0"),
        ("allow_single_cluster",
            "the whole cloud may be one cluster (else a lone object is never found)"),
        ("cluster_selection_epsilon",
            "clusters split below this distance (m) stay merged; >= 0, 0 = off"),
    ], validate: validate);
    fn new(config: HdbscanParams) -> Result<Self, NodeError> {
        Ok(Hdbscan { params: config })
    }
    /// A label per point; `eps` is 0: HDBSCAN has no single radius. Errors name the frame.
    fn cluster(&mut self, positions: &[[f32; 3]], seq: u64) -> Result<Clustering, NodeError> {
        let clustering = hdbscan(positions, &self.params)
            .map_err(|e| NodeError::new(format!("frame {seq}: {e}")))?;
        if u32::try_from(clustering.n_clusters).is_err() {
            return Err(NodeError::new(format!("frame {seq}: too many clusters")));
        }
        Ok(Clustering {
            labels: clustering.labels,
            n_clusters: clustering.n_clusters,
            eps: 0.0,
        })
    }
}
