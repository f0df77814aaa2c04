//! Thin adapter from [`Dataset`] to the node ABI as kind `feature-dataset`.

use crate::config::FeatureDatasetConfig;
use crate::dataset::Dataset;
use runtime_sdk::schemas::ClusterFeatures;
use std::fs::File;
use std::io::BufWriter;

runtime_sdk::dataset_node!(
    FeatureDataset(Dataset<BufWriter<File>>), items: ClusterFeatures,
    config: FeatureDatasetConfig, kind: "feature-dataset",
    description: "writes cluster features labelled by their majority truth object (drone 0, human 1, noise -1) as CSV",
    docs: FeatureDatasetConfig::DOCS,
    validate: check
);
