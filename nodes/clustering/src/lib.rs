//! Clustering nodes. [`dbscan`] is a plain library (exact DBSCAN with scikit-learn's
//! labelling, k-d-tree radius queries); `node` adapts it to the runtime as kind `dbscan`.
//! [`dynamic`] is Dynamic-DBSCAN (per-frame eps on top of [`dbscan`]); `dynamic_node`
//! adapts it as kind `dynamic-dbscan`.

pub mod dbscan;
pub mod dynamic;
mod dynamic_node;
mod grid;
mod neighbours;
mod node;
#[cfg(feature = "scenes")]
pub mod scenes;

pub use dbscan::{Clustering, DbscanParams, NOISE, dbscan};
pub use dynamic::{DistanceMode, DynamicClustering, DynamicDbscanParams, dynamic_dbscan};
pub use dynamic_node::DynamicDbscan;
pub use node::Dbscan;

runtime_sdk::export_nodes!(node::Dbscan, dynamic_node::DynamicDbscan);

#[cfg(test)]
mod tests;
