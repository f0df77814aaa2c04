//! Thin adapter from [`features_of`] to the node ABI as kind `features`.

use crate::features::features_of;
use crate::robust::robust_features_of;
use runtime_sdk::prelude::*;
use runtime_sdk::schemas::FeatureSet;
use serde::{Deserialize, Serialize};

/// Unknown keys are errors, so a typo'd key in a graph is not silently ignored.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FeaturesConfig {
    /// `paper` (the paper's ten) or `robust` (unit- and mount-free); the classifier's
    /// model must have been trained on the same set, which `classify` checks.
    pub set: FeatureSet,
}

impl FeaturesConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[(
        "set",
        "paper (the paper's ten: centre, extents, mean power, mean doppler, points, doppler spread) or robust (no absolute position, height, power or doppler sign; see nodes/features/README.md); the model must be trained on the same set",
    )];
}

pub struct Features {
    set: FeatureSet,
}

impl Features {
    /// One frame with the paper's set; see [`Features::compute_set`].
    pub fn compute(cloud: &ClusteredCloud) -> Result<ClusterFeatures, NodeError> {
        Self::compute_set(cloud, FeatureSet::Paper)
    }

    /// One frame: what `on_input` sends. A cloud whose label count differs from its point
    /// count is refused: pairing them up would attribute points to the wrong clusters.
    pub fn compute_set(
        cloud: &ClusteredCloud,
        set: FeatureSet,
    ) -> Result<ClusterFeatures, NodeError> {
        runtime_sdk::labels::check_labels(cloud, "clusters message")?;
        let clusters = match set {
            FeatureSet::Paper => features_of(cloud),
            FeatureSet::Robust => robust_features_of(cloud),
        };
        Ok(ClusterFeatures {
            header: cloud.header.clone(),
            clusters,
            feature_set: set,
        })
    }
}

impl Node for Features {
    node_spec!(config: FeaturesConfig, kind: "features",
        description: "per-cluster features: the paper's (centre, extent, mean power, mean doppler, point count, doppler spread) or a unit- and mount-free set",
        inputs: [Port::of::<ClusteredCloud>("clusters")],
        outputs: [Port::of::<ClusterFeatures>("features")],
        docs: FeaturesConfig::DOCS);

    fn new(config: FeaturesConfig) -> Result<Self, NodeError> {
        Ok(Features { set: config.set })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let features = Self::compute_set(&input.decode()?, self.set)?;
        out.send("features", &features)
    }
}
