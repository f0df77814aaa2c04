//! Thin adapter from [`dynamic_dbscan`](crate::dynamic::dynamic_dbscan) to the node ABI.

use crate::dynamic::{DynamicDbscanParams, dynamic_dbscan};
use runtime_sdk::NodeError;
use runtime_sdk::clusterer::{ClusterNode, Clusterer, Clustering};

/// The `dynamic-dbscan` node: the SDK's cluster node around [`DynamicClusterer`].
pub type DynamicDbscan = ClusterNode<DynamicClusterer>;

pub struct DynamicClusterer {
    params: DynamicDbscanParams,
}

impl Clusterer for DynamicClusterer {
    runtime_sdk::node_spec!(config: DynamicDbscanParams, kind: "dynamic-dbscan",
    description: "Dynamic-DBSCAN: eps estimated per frame, raised/lowered, close clusters merged; -1 = noise",
    docs: [
        ("distances",
            "step 1 samples: nearest (each point's nearest-neighbour distance) or all-pairs"),
        ("bin_width", "step 1 histogram bin width (m); > 0"),
        ("max_distance", "step 1 histogram range [0, max_distance] (m); > 0"),
        ("alpha",
            "weight of the 2-D peak in eps = (alpha*eps2D + beta*eps3D)/(alpha+beta); >= 0"),
        ("beta", "weight of the 3-D peak; >= 0, alpha + beta > 0"),
        ("eps_default",
            "eps for frames with < 2 finite points, and for an empty histogram; in [eps_low, eps_high]"),
        ("min_pts", "DBSCAN: points within eps, itself included, that make a core point; >= 1"),
        ("z_scale", "DBSCAN and 3-D distances: z is multiplied by this; > 0"),
        ("eps_step_up", "step 2: eps increment while noise >= clustered points; > 0"),
        ("max_raise_steps", "step 2: at most this many increments"),
        ("eps_high", "step 2: eps never exceeds this; > eps_low"),
        ("z_h", "step 3: clouds taller than this (m) with < 2 clusters get eps lowered; >= 0"),
        ("height_of",
            "step 3: height compared with z_h: cloud (every point) or clustered (points in a step-2 cluster)"),
        ("delta_e", "step 3: eps decrement; > 0"),
        ("eps_low", "step 3: eps never goes below this; > 0"),
        ("merge_distance", "step 4: clusters with centroids this close (m) merge; >= 0"),
        ("merge_in_2d", "step 4: compare centroids in (x, y) only instead of 3-D"),
        ("merge_max_gap",
            "step 4 guard: merge only if the vertical gap between the clusters' z ranges is at most this (m); null = off"),
    ], validate: validate);
    fn new(config: DynamicDbscanParams) -> Result<Self, NodeError> {
        Ok(DynamicClusterer { params: config })
    }
    /// One frame: a label per point and the eps finally used.
    fn cluster(&mut self, positions: &[[f32; 3]], _seq: u64) -> Result<Clustering, NodeError> {
        let clustering = dynamic_dbscan(positions, &self.params).map_err(NodeError::new)?;
        Ok(Clustering {
            labels: clustering.labels,
            n_clusters: clustering.n_clusters,
            eps: clustering.eps,
        })
    }
}
