//! Thin adapter from [`features_of`] to the node ABI as kind `features`.

use crate::features::features_of;
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};

/// No keys yet; the struct exists so that a typo'd key in a graph is an error rather than
/// silently ignored.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FeaturesConfig {}

pub struct Features;

impl Features {
    /// One frame: what `on_input` sends. A cloud whose label count differs from its point
    /// count is refused: pairing them up would attribute points to the wrong clusters.
    pub fn compute(cloud: &ClusteredCloud) -> Result<ClusterFeatures, NodeError> {
        if cloud.labels.len() != cloud.points.len() {
            return Err(NodeError::new(format!(
                "seq {}: clusters message has {} labels for {} points",
                cloud.header.seq,
                cloud.labels.len(),
                cloud.points.len()
            )));
        }
        Ok(ClusterFeatures { header: cloud.header.clone(), clusters: features_of(cloud) })
    }
}

impl Node for Features {
    type Config = FeaturesConfig;
    const KIND: &'static str = "features";
    const DESCRIPTION: &'static str = "per-cluster features (centre, extent, mean power, mean doppler, point count, doppler spread)";

    fn inputs() -> Vec<Port> {
        vec![Port::of::<ClusteredCloud>("clusters")]
    }
    fn outputs() -> Vec<Port> {
        vec![Port::of::<ClusterFeatures>("features")]
    }
    fn new(_config: FeaturesConfig) -> Result<Self, NodeError> {
        Ok(Features)
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let features = Self::compute(&input.decode()?)?;
        out.send("features", &features)
    }
}
