//! LiDAR file sources, each format a plain library module:
//!
//! - `velodyne-pcap`: Velodyne VLP-16 captures — [`net`] (Ethernet/IPv4/UDP), [`vlp16`]
//!   (packet decoding), [`scan`] (revolution assembly), [`pcap_source`] (the pipeline);
//! - `kitti-bin`: KITTI `.bin` frames ([`kitti`]);
//! - `pcd`: PCD files via `pcd-rs` ([`pcd_source`]).
//!
//! [`frames`] lists a folder's frames; `node` adapts the sources to the runtime.

pub mod any_file;
pub mod config;
pub mod frames;
pub mod kitti;
pub mod net;
mod node;
pub mod pcap_source;
pub mod pcd_source;
pub mod scan;
pub mod tally;
pub mod vlp16;

pub use config::{FramesConfig, Model, ReturnMode, VelodyneConfig};
pub use node::{KittiBin, Pcd, VelodynePcap};

runtime_sdk::export_nodes!(node::VelodynePcap, node::KittiBin, node::Pcd, any_file::LidarFile);

#[cfg(test)]
mod node_tests;
