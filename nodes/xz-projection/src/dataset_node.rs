//! Thin adapter from [`Dataset`] to the node ABI as kind `vector-dataset`.

use crate::config::{DATASET_CONFIG_DOCS, VectorDatasetConfig};
use crate::dataset::Dataset;
use runtime_sdk::schemas::ClusterVectors;
use std::fs::File;
use std::io::BufWriter;

runtime_sdk::dataset_node!(
    VectorDataset(Dataset<BufWriter<File>>), items: ClusterVectors,
    config: VectorDatasetConfig, kind: "vector-dataset",
    description: "writes cluster vectors labelled by their majority truth object (non-human 0, human 1, noise -1) as CSV",
    docs: DATASET_CONFIG_DOCS,
    validate: validate
);
