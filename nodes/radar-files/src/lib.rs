//! Radar recordings on disk.
//!
//! - `recording-sink` joins clouds with their truth by seq and writes a recording
//!   (JSON Lines, [`recording`]); `jsonl-source` replays one.
//! - `ti-csv-source` reads TI mmWave demo CSV exports ([`ti_csv`]).
//!
//! The formats are plain libraries over `BufRead` / `Read` / `Write` (tests and the
//! fuzzers call them on bytes in memory); `nodes` only adapts them to the node ABI.

pub mod composition;
pub mod config;
pub mod fuzzing;
pub mod join;
pub mod recorder;
pub mod recording;
pub mod ti_csv;
pub mod warnings;

mod nodes;

#[cfg(test)]
mod corpus_tests;
#[cfg(test)]
mod node_tests;

pub use config::{JsonlSourceConfig, RecordingSinkConfig, TiColumns, TiCsvConfig};

runtime_sdk::export_nodes!(nodes::JsonlSource, nodes::TiCsvSource, nodes::RecordingSink);
