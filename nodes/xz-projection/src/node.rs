//! Thin adapter from [`Projector`] to the node ABI as kind `xz-projection`.

use crate::config::{XZ_CONFIG_DOCS, XzConfig};
use crate::projection::Projector;
use runtime_sdk::prelude::*;

pub struct XzProjection {
    projector: Projector,
}

impl Node for XzProjection {
    node_spec!(config: XzConfig, kind: "xz-projection",
        description: "person-sized clusters projected onto their vertical plane, rasterised into a rows x cols image (ClusterVectors)",
        inputs: [Port::of::<ClusteredCloud>("clusters")],
        outputs: [Port::of::<ClusterVectors>("vectors")],
        docs: XZ_CONFIG_DOCS, validate: validate);
    fn new(config: XzConfig) -> Result<Self, NodeError> {
        Ok(XzProjection {
            projector: Projector::new(config).map_err(NodeError::new)?,
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let clusters: ClusteredCloud = input.decode()?;
        let vectors = self.projector.frame(&clusters).map_err(NodeError::new)?;
        out.send("vectors", &vectors)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let t = self.projector.tally;
        runtime_sdk::tracing::info!(
            "{}: {} frames, {} clusters, {} projected; skipped: {} too few points, {} footprint, {} height; {} non-finite points",
            Self::KIND,
            t.frames,
            t.clusters,
            t.projected,
            t.too_few_points,
            t.wrong_footprint,
            t.wrong_height,
            t.non_finite_points
        );
        Ok(())
    }
}
