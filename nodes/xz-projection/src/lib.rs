//! LiDAR person candidates as images. [`projection`] is a plain library: it picks the
//! person-sized clusters of a `ClusteredCloud`, projects each onto its vertical plane and
//! rasterises it into a rows × cols image (the paper's 52 × 30 = 1,560 values); `node`
//! adapts it as kind `xz-projection`. [`dataset`] joins the vectors with the clusters and
//! the truth by seq and writes labelled CSV rows (with [`join`], [`labels`], [`csv`]);
//! `dataset_node` adapts it as kind `vector-dataset`.

pub mod config;
pub mod csv;
pub mod dataset;
mod dataset_node;
pub mod labels;
mod node;
pub mod projection;

pub use config::{Axis, Mode, VectorDatasetConfig, XzConfig};
pub use dataset::Dataset;
pub use dataset_node::VectorDataset;
pub use node::XzProjection;
pub use projection::{Projector, project};

runtime_sdk::export_nodes!(node::XzProjection, dataset_node::VectorDataset);

#[cfg(test)]
mod tests;
