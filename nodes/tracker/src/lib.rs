//! Multi-object tracking for the radar / LiDAR pipelines.
//!
//! - `tracker`: `detections: Detections` → `tracks: Tracks`, one message per frame with
//!   the input's header. A constant-velocity Kalman filter per track ([`kalman`]),
//!   global nearest neighbour association on Mahalanobis distance ([`association`]),
//!   class-aware gating, an M-of-N lifecycle and a smoothed class vote ([`tracker`]).
//! - `track-csv`: `tracks: Tracks` → one CSV row per track and frame ([`csv`]).
//! - `tracks-truth`: `tracks: Tracks` → `truth: GroundTruth`, to label the clusters of a
//!   recording without positions by its tracks ([`tracks_truth`]).
//!
//! The algorithm is a plain library ([`Tracker`]); [`node`] is the thin runtime adapter.
//! See README.md for the model, the lifecycle and every config key.

pub mod association;
pub mod class_vote;
pub mod config;
pub mod csv;
pub mod kalman;
pub mod motion;
pub mod node;
pub mod tracker;
pub mod tracks_truth;

pub use config::{Association, Emit, Model, TrackerConfig};
pub use csv::{TrackCsv, TrackCsvConfig, TrackCsvWriter};
pub use node::TrackerNode;
pub use tracker::Tracker;

runtime_sdk::export_nodes!(TrackerNode, TrackCsv, tracks_truth::TracksTruth);

#[cfg(test)]
mod tests;
