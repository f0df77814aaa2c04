//! Per-cluster features and a labelled feature dataset. [`features`] is a plain library
//! (the classifier's input contract, the paper's set) and [`robust`] the unit- and
//! mount-free set; `features_node` adapts it as kind `features`.
//! [`dataset`] joins features, clusters and truth and writes labelled CSV rows (with
//! [`join`], [`labels`], [`csv`]); `dataset_node` adapts it as kind `feature-dataset`.

pub mod config;
pub mod csv;
pub mod dataset;
mod dataset_node;
pub mod features;
mod features_node;
pub mod labels;
pub mod robust;

pub use config::FeatureDatasetConfig;
pub use dataset::Dataset;
pub use dataset_node::FeatureDataset;
pub use features::features_of;
pub use features_node::{Features, FeaturesConfig};
pub use robust::robust_features_of;

runtime_sdk::export_nodes!(features_node::Features, dataset_node::FeatureDataset);

#[cfg(test)]
mod tests;
