use super::{Runner, cluster_outputs, inputs};
use crate::config::{REGION_DOCS, RegionConfig};
use crate::region_growing::RegionParams;
use crate::stage::ClusterStage;
use runtime_sdk::prelude::*;

pub struct RegionGrowing(Runner<ClusterStage>);

impl Node for RegionGrowing {
    type Config = RegionConfig;
    const KIND: &'static str = "region-growing";
    const DESCRIPTION: &'static str = "PCL-style region growing on k-NN normals and curvature (smooth surfaces); labelled cloud, truth passed through";

    fn inputs() -> Vec<Port> {
        inputs()
    }
    fn outputs() -> Vec<Port> {
        cluster_outputs()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        REGION_DOCS.to_vec()
    }
    fn validate(config: &RegionConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(c: RegionConfig) -> Result<Self, NodeError> {
        Self::validate(&c)?;
        let params = RegionParams {
            k: c.k,
            smoothness_deg: c.smoothness_deg,
            curvature_threshold: c.curvature_threshold,
            min_size: c.min_size,
            max_size: c.max_size,
        };
        Ok(RegionGrowing(Runner::new(
            Self::KIND,
            ClusterStage::region_growing(params),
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
