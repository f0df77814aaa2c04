//! MCAP recordings (<https://mcap.dev>), as `runtime record` writes them: one channel per
//! link, JSON messages with a JSON Schema, so Foxglove opens them.
//!
//! - `mcap-source` replays a recording into a graph at recorded or max speed
//!   ([`node::McapSource`]), re-encoding each message JSON → wire encoding
//!   (`schemas::from_json_text`), so a replayed message is byte for byte the recorded one.
//! - [`reader`] is the plain library underneath (routing channels to ports, reading in
//!   log-time order, damaged files).

pub mod config;
pub mod node;
pub mod reader;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_ros2;

pub use config::{McapSourceConfig, Speed};

runtime_sdk::export_nodes!(node::McapSource);
