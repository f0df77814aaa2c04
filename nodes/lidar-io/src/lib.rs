//! LiDAR sources, each format a plain library module:
//!
//! - `velodyne-pcap`: Velodyne VLP-16 captures — [`net`] (Ethernet/IPv4/UDP), [`vlp16`]
//!   (packet decoding), [`scan`] (revolution assembly), [`velodyne`] (payload → scans,
//!   shared with UDP), [`pcap_source`] (the records);
//! - `velodyne-udp`: the VLP-16 live on a UDP socket ([`udp_source`]), the same decoder;
//! - `kitti-bin`: KITTI `.bin` frames ([`kitti`]);
//! - `pcd`: PCD files via `pcd-rs` ([`pcd_source`]).
//!
//! [`frames`] lists a folder's frames; `node` adapts the sources to the runtime.
//! [`fuzzing`] holds the fuzz targets' entry points (their corpus runs in `cargo test`).

pub mod any_file;
pub mod config;
pub mod frames;
pub mod fuzzing;
pub mod kitti;
pub mod kitti_labels;
mod lenient;
pub mod net;
mod node;
pub mod pcap_source;
pub mod pcd_source;
pub mod scan;
pub mod udp_source;
pub mod velodyne;
pub mod vlp16;

pub use config::{FramesConfig, KittiConfig, Model, ReturnMode, VelodyneConfig, VelodyneUdpConfig};
pub use node::{KittiBin, Pcd, VelodynePcap, VelodyneUdp};
/// Counts per reason: the SDK's (`node_lidar_io::tally::Tally` as before).
pub use runtime_sdk::tally;

runtime_sdk::export_nodes!(
    node::VelodynePcap,
    node::VelodyneUdp,
    node::KittiBin,
    node::Pcd,
    any_file::LidarFile
);

#[cfg(test)]
mod corpus_tests;
#[cfg(test)]
mod node_tests;
