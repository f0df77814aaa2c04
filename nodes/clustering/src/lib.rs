//! Clustering nodes. [`dbscan`] is a plain library (exact DBSCAN with scikit-learn's
//! labelling, k-d-tree radius queries); `node` adapts it to the runtime as kind `dbscan`.

pub mod dbscan;
mod neighbours;
mod node;

pub use dbscan::{Clustering, DbscanParams, NOISE, dbscan};
pub use node::Dbscan;

runtime_sdk::export_nodes!(node::Dbscan);

#[cfg(test)]
mod tests;
