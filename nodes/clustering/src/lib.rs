//! Clustering nodes. [`dbscan`] is a plain library (exact DBSCAN with scikit-learn's
//! labelling; crate `dbscan-core`); `node` adapts it to the runtime as kind `dbscan`.
//! [`dynamic`] is Dynamic-DBSCAN (per-frame eps on top of [`dbscan`]); `dynamic_node`
//! adapts it as kind `dynamic-dbscan`.

pub mod dynamic;
mod dynamic_node;
mod node;

/// DBSCAN lives in `dbscan-core` (a plain library other node crates can link); these
/// re-exports keep `node_clustering::dbscan`, `node_clustering::dbscan::*` and
/// `node_clustering::scenes` where they were.
pub use dbscan_core::dbscan;
pub use dbscan_core::scenes;
pub use dbscan_core::{
    Clustering, DbscanParams, DbscanPool, MAX_THREADS, NOISE, THREADS_FROM, dbscan_threads,
};
pub use dynamic::{DistanceMode, DynamicClustering, DynamicDbscanParams, dynamic_dbscan};
pub use dynamic_node::DynamicDbscan;
pub use node::{Dbscan, DbscanConfig};

runtime_sdk::export_nodes!(node::Dbscan, dynamic_node::DynamicDbscan);

#[cfg(test)]
mod tests;
