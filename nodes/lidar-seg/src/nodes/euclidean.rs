use super::{Runner, cluster_outputs, inputs};
use crate::config::{EUCLIDEAN_DOCS, EuclideanConfig};
use crate::euclidean::ClusterParams;
use crate::stage::ClusterStage;
use runtime_sdk::prelude::*;

pub struct EuclideanCluster(Runner<ClusterStage>);

impl Node for EuclideanCluster {
    type Config = EuclideanConfig;
    const KIND: &'static str = "euclidean-cluster";
    const DESCRIPTION: &'static str = "PCL-style Euclidean cluster extraction (connected components by grid DBSCAN, min_pts 1); labelled cloud, truth passed through";

    fn inputs() -> Vec<Port> {
        inputs()
    }
    fn outputs() -> Vec<Port> {
        cluster_outputs()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        EUCLIDEAN_DOCS.to_vec()
    }
    fn validate(config: &EuclideanConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(c: EuclideanConfig) -> Result<Self, NodeError> {
        Self::validate(&c)?;
        let params = ClusterParams {
            tolerance: c.tolerance,
            min_size: c.min_size,
            max_size: c.max_size,
            range_factor: c.range_factor,
        };
        Ok(EuclideanCluster(Runner::new(
            Self::KIND,
            ClusterStage::euclidean(params),
            c.max_pending,
        )))
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        self.0.on_input(input, out)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.0.finish();
        Ok(())
    }
}
