//! `hdbscan`: variable-density clustering for the `cluster` slot, the peer of `dbscan`
//! and `dynamic-dbscan`. [`cluster`] is a plain library (a guarded call into the
//! `hdbscan` crate); `node` adapts it to the runtime.

pub mod cluster;
mod node;

pub use cluster::{Clustering, HdbscanParams, NOISE, hdbscan};
pub use node::HdbscanNode;

runtime_sdk::export_nodes!(node::HdbscanNode);

#[cfg(test)]
mod tests;
