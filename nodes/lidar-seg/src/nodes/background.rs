use super::{Runner, filter_outputs, inputs};
use crate::background::BackgroundParams;
use crate::config::{BACKGROUND_DOCS, BackgroundConfig};
use crate::stage::BackgroundStage;
use runtime_sdk::prelude::*;

pub struct BackgroundSubtract(Runner<BackgroundStage>);

impl Node for BackgroundSubtract {
    type Config = BackgroundConfig;
    const KIND: &'static str = "background-subtract";
    const DESCRIPTION: &'static str = "removes points in cells the first frames occupied (voxel hash); foreground cloud, per-point labels, aligned truth";

    fn inputs() -> Vec<Port> {
        inputs()
    }
    fn outputs() -> Vec<Port> {
        filter_outputs()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        BACKGROUND_DOCS.to_vec()
    }
    fn validate(config: &BackgroundConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(c: BackgroundConfig) -> Result<Self, NodeError> {
        Self::validate(&c)?;
        let params = BackgroundParams {
            learn_frames: c.learn_frames,
            cell: c.cell,
            min_hits: c.min_hits,
            dilate: c.dilate,
        };
        Ok(BackgroundSubtract(Runner::new(
            Self::KIND,
            BackgroundStage::new(params, c.pass_while_learning),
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
