//! `cloud-source`: a deterministic stream of point clouds — a few blobs moving on straight
//! lines through the radar's tracking area plus uniform clutter. It exists to exercise the
//! runtime; the physically modelled radar scene is the `radar-sim` node.

mod blobs;
mod node;

pub use blobs::{BlobScene, SceneConfig};

runtime_sdk::export_nodes!(node::CloudSource);
