//! Radar recordings on disk.
//!
//! - `recording-sink` joins clouds with their truth by seq and writes a recording
//!   (JSON Lines, [`recording`]); `jsonl-source` replays one.
//! - `ti-csv-source` reads TI mmWave demo CSV exports ([`ti_csv`]).
//! - `rostopic-source` reads the `rostopic echo` text of a ti_mmwave_rospkg point topic
//!   ([`rostopic`]).
//! - Every source converts its points once, through its `sensor:` block, into the
//!   pipeline frame ([`convert`]).
//!
//! The formats are plain libraries over `BufRead` / `Read` / `Write` (tests and the
//! fuzzers call them on bytes in memory); `nodes` only adapts them to the node ABI.

pub mod any_file;
pub mod composition;
pub mod config;
pub mod convert;
pub mod fuzzing;
pub mod join;
pub mod kinect;
pub(crate) mod lines;
pub mod recorder;
pub mod recording;
pub mod rostopic;
pub mod skeleton_fit;
pub mod ti_csv;
pub mod warnings;

mod nodes;

#[cfg(test)]
mod corpus_tests;
#[cfg(test)]
mod node_tests;
#[cfg(test)]
mod real_data_tests;
#[cfg(test)]
mod test_frames;

pub use config::{JsonlSourceConfig, RecordingSinkConfig, RostopicSourceConfig, TiColumns, TiCsvConfig};

runtime_sdk::export_nodes!(
    nodes::JsonlSource,
    nodes::TiCsvSource,
    nodes::RostopicSource,
    any_file::RadarFile,
    nodes::KinectTruth,
    nodes::RecordingSink
);
