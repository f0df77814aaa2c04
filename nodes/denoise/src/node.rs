//! Thin adapter from [`Denoiser`](crate::denoiser::Denoiser) to the node ABI.

use crate::config::{CONFIG_DOCS, DenoiseConfig};
use crate::denoiser::Denoiser;
use runtime_sdk::prelude::*;

pub struct Denoise {
    denoiser: Denoiser,
}

impl Node for Denoise {
    node_spec!(config: DenoiseConfig, kind: "denoise",
        description: "gate, static-clutter, voxel and outlier filters; kept cloud, per-point kept/removed labels, aligned truth",
        inputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth").optional()],
        outputs: [
            Port::of::<PointCloud>("cloud"),
            Port::of::<ClusteredCloud>("labels"),
            Port::of::<GroundTruth>("truth"),
        ],
        docs: CONFIG_DOCS, validate: validate);
    fn new(config: DenoiseConfig) -> Result<Self, NodeError> {
        Ok(Denoise {
            denoiser: Denoiser::new(&config),
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let aligned = match input.port {
            "truth" => self.denoiser.on_truth(input.decode()?)?,
            "cloud" => {
                let cloud: PointCloud = input.decode()?;
                let seq = cloud.header.seq;
                // The cloud goes out at once; its truth may still be on its way.
                let outputs = self.denoiser.on_cloud(cloud);
                out.send("cloud", &outputs.cloud)?;
                out.send("labels", &outputs.labels)?;
                self.denoiser.join(seq)?
            }
            other => return Err(NodeError::new(format!("denoise has no input `{other}`"))),
        };
        match aligned {
            Some(truth) => out.send("truth", &truth),
            None => Ok(()),
        }
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        if let Some(summary) = self.denoiser.summary() {
            runtime_sdk::tracing::info!("{summary}");
        }
        Ok(())
    }
}
