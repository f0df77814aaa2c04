//! Thin adapter from `BlobScene` to the node ABI.

use crate::blobs::{BlobScene, SceneConfig};
use runtime_sdk::prelude::*;

pub struct CloudSource {
    scene: BlobScene,
    seq: u64,
}

impl Node for CloudSource {
    node_spec!(config: SceneConfig, kind: "cloud-source",
    description: "deterministic moving blobs plus clutter (a test source)",
    outputs: [Port::of::<PointCloud>("cloud")],
    docs: [
        ("frames", "frames before end of stream (0 = endless)"),
        ("blobs", "number of moving objects"),
        ("points_per_blob", "points per object per frame"),
        ("clutter_points", "uniform clutter points per frame"),
        ("seed", "random seed: the same seed gives identical frames"),
        ("period_ms", "sensor frame period used for timestamps"),
        ("frame_id", "frame id written into every header"),
    ], validate: check);

    fn new(config: SceneConfig) -> Result<Self, NodeError> {
        Ok(CloudSource {
            scene: BlobScene::new(config),
            seq: 0,
        })
    }

    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let frames = self.scene.config().frames;
        if frames != 0 && self.seq >= frames {
            return Ok(Poll::Done);
        }
        out.send("cloud", &self.scene.frame(self.seq))?;
        self.seq += 1;
        Ok(Poll::Ready)
    }
}
