//! ROS 2 messages for our schemas, without ROS: CDR encoding written to the spec
//! ([`cdr`]), the `ros2msg` definitions ([`defs`]), their REP 2011 type hashes
//! ([`type_hash`], for rmw_zenoh's key expressions), and the MCAP channels of a ROS 2 bag
//! ([`bag`]).
//!
//! | ours | ROS 2 | direction |
//! |---|---|---|
//! | `PointCloud` | `sensor_msgs/msg/PointCloud2` | both ([`cloud`]) |
//! | `Tracks` | `visualization_msgs/msg/MarkerArray` | write ([`markers`]) |
//! | `Detections` | `vision_msgs/msg/Detection3DArray` | write ([`detections`]) |
//!
//! A plain library (no node, no zenoh) that `runtime record --format ros2` and
//! `mcap-source` share.

pub mod bag;
pub mod cdr;
pub mod cloud;
pub mod defs;
pub mod detections;
pub mod header;
pub mod markers;
pub mod type_hash;

pub use header::EncodeError;

#[cfg(test)]
mod tests;
