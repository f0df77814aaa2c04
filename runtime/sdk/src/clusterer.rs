//! The clustering node skeleton: a node that takes a `PointCloud` on `cloud` and sends
//! it back as a `ClusteredCloud` on `clusters`, with a label per point (−1 = noise). A
//! [`Clusterer`] labels positions; [`ClusterNode`] does the ports, the position buffer
//! (reused between frames) and the output message, the same way for every clusterer.
//!
//! ```ignore
//! pub type HdbscanNode = ClusterNode<Hdbscan>;
//! runtime_sdk::export_nodes!(HdbscanNode);
//! ```

use crate::{Input, Node, NodeError, Output, Port};
use schemas::{ClusteredCloud, PointCloud};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// One frame's clustering: a label per position (−1 = noise), the number of clusters and
/// the eps that produced them (0 for a clusterer without a single radius).
#[derive(Clone, Debug, PartialEq)]
pub struct Clustering {
    pub labels: Vec<i32>,
    pub n_clusters: usize,
    pub eps: f32,
}

/// What a clustering algorithm provides; [`ClusterNode`] makes it a node.
pub trait Clusterer: Sized + Send + 'static {
    type Config: Serialize + DeserializeOwned + Default + Send;
    const KIND: &'static str;
    const DESCRIPTION: &'static str;

    fn config_docs() -> Vec<(&'static str, &'static str)>;
    fn validate(config: &Self::Config) -> Result<(), NodeError>;
    /// Called with a validated config.
    fn new(config: Self::Config) -> Result<Self, NodeError>;
    /// Labels `positions` (x, y, z of the cloud's points, in its order) of frame `seq`.
    fn cluster(&mut self, positions: &[[f32; 3]], seq: u64) -> Result<Clustering, NodeError>;
}

pub struct ClusterNode<C> {
    clusterer: C,
    /// Reused between frames: positions only, in the cloud's order.
    positions: Vec<[f32; 3]>,
}

impl<C: Clusterer> ClusterNode<C> {
    /// Around a clusterer built without [`Node::new`] (tests, benches).
    pub fn from_clusterer(clusterer: C) -> Self {
        ClusterNode {
            clusterer,
            positions: Vec::new(),
        }
    }

    pub fn clusterer(&self) -> &C {
        &self.clusterer
    }

    /// One frame: the cloud with a label per point (what `on_input` sends).
    pub fn cluster(&mut self, cloud: PointCloud) -> Result<ClusteredCloud, NodeError> {
        self.positions.clear();
        self.positions
            .extend(cloud.points.iter().map(|p| [p.x, p.y, p.z]));
        let c = self.clusterer.cluster(&self.positions, cloud.header.seq)?;
        clustered(cloud, c)
    }
}

/// The output message: the cloud with its labels and the eps that produced them.
pub fn clustered(cloud: PointCloud, c: Clustering) -> Result<ClusteredCloud, NodeError> {
    let n = u32::try_from(c.n_clusters)
        .map_err(|_| NodeError::new(format!("{} clusters do not fit the message", c.n_clusters)))?;
    Ok(ClusteredCloud {
        header: cloud.header,
        points: cloud.points,
        labels: c.labels,
        n_clusters: n,
        eps: c.eps,
    })
}

impl<C: Clusterer> Node for ClusterNode<C> {
    crate::node_spec!(config: C::Config, kind: C::KIND, description: C::DESCRIPTION,
        inputs: [Port::of::<PointCloud>("cloud")],
        outputs: [Port::of::<ClusteredCloud>("clusters")],
        docs: C::config_docs());

    fn validate(config: &C::Config) -> Result<(), NodeError> {
        C::validate(config)
    }
    fn new(config: C::Config) -> Result<Self, NodeError> {
        Ok(Self::from_clusterer(C::new(config)?))
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clustered = self.cluster(input.decode()?)?;
        out.send("clusters", &clustered)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use schemas::{Header, Point};

    /// Clusters by the sign of x; refuses a negative `limit`.
    #[derive(Default)]
    struct BySign {
        calls: usize,
    }
    #[derive(Default, Serialize, serde::Deserialize)]
    struct Limit {
        limit: i32,
    }

    impl Clusterer for BySign {
        crate::node_spec!(config: Limit, kind: "by-sign", description: "test",
            docs: [("limit", ">= 0")]);

        fn validate(config: &Limit) -> Result<(), NodeError> {
            match config.limit {
                0.. => Ok(()),
                _ => Err(NodeError::new("config.limit: >= 0")),
            }
        }
        fn new(_: Limit) -> Result<Self, NodeError> {
            Ok(BySign::default())
        }
        fn cluster(&mut self, positions: &[[f32; 3]], seq: u64) -> Result<Clustering, NodeError> {
            self.calls += 1;
            if seq == 99 {
                return Err(NodeError::new("frame 99"));
            }
            Ok(Clustering {
                labels: positions.iter().map(|p| (p[0] > 0.0) as i32).collect(),
                n_clusters: 2,
                eps: 0.5,
            })
        }
    }

    fn cloud(seq: u64, xs: &[f32]) -> PointCloud {
        PointCloud {
            header: Header {
                seq,
                ..Default::default()
            },
            points: xs
                .iter()
                .map(|&x| Point {
                    x,
                    ..Default::default()
                })
                .collect(),
        }
    }

    #[test]
    fn a_cluster_node_labels_the_cloud_it_was_given_and_keeps_its_header() {
        let mut node = ClusterNode::<BySign>::new(Limit::default()).expect("valid");
        let out = node.cluster(cloud(4, &[-1.0, 2.0, 3.0])).unwrap();
        assert_eq!(
            (
                out.header.seq,
                out.labels,
                out.n_clusters,
                out.eps,
                out.points.len()
            ),
            (4, vec![0, 1, 1], 2, 0.5, 3)
        );
        // The buffer is reused: a smaller frame gets only its own positions.
        let out = node.cluster(cloud(5, &[1.0])).unwrap();
        assert_eq!(out.labels, vec![1]);
        assert_eq!(node.clusterer().calls, 2);
        assert!(node.cluster(cloud(99, &[1.0])).is_err());
    }

    #[test]
    fn a_cluster_node_declares_cloud_in_clusters_out_and_validates_before_new() {
        let inputs = ClusterNode::<BySign>::inputs();
        let outputs = ClusterNode::<BySign>::outputs();
        assert_eq!((inputs.len(), outputs.len()), (1, 1));
        assert_eq!((inputs[0].name, outputs[0].name), ("cloud", "clusters"));
        let err = ClusterNode::<BySign>::checked(Limit { limit: -1 })
            .err()
            .expect("invalid");
        assert_eq!(err.0, "config.limit: >= 0");
    }

    #[test]
    fn too_many_clusters_for_the_message_is_an_error() {
        let c = Clustering {
            labels: vec![],
            n_clusters: u32::MAX as usize + 1,
            eps: 0.0,
        };
        let err = clustered(cloud(1, &[]), c).unwrap_err();
        assert!(
            err.0.ends_with("clusters do not fit the message"),
            "{err:?}"
        );
    }
}
