use super::{Runner, filter_outputs, inputs};
use crate::config::{GROUND_DOCS, GroundConfig};
use crate::ransac::RansacParams;
use crate::stage::GroundStage;
use runtime_sdk::prelude::*;

pub struct GroundRansac(Runner<GroundStage>);

impl Node for GroundRansac {
    type Config = GroundConfig;
    const KIND: &'static str = "ground-ransac";
    const DESCRIPTION: &'static str = "RANSAC ground-plane removal (normal within an angle of a reference); non-ground cloud, per-point labels, aligned truth";

    fn inputs() -> Vec<Port> {
        inputs()
    }
    fn outputs() -> Vec<Port> {
        filter_outputs()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        GROUND_DOCS.to_vec()
    }
    fn validate(config: &GroundConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(c: GroundConfig) -> Result<Self, NodeError> {
        Self::validate(&c)?;
        let params = RansacParams {
            max_distance: c.max_distance,
            reference_normal: c.reference_normal,
            max_angle_deg: c.max_angle_deg,
            iterations: c.iterations,
            seed: c.seed,
            refine: c.refine,
        };
        Ok(GroundRansac(Runner::new(
            Self::KIND,
            GroundStage::new(params),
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
