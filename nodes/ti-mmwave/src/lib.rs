//! TI mmWave radar boards as sources.
//!
//! - `ti-mmwave` configures a board over its CLI serial port with the user's `.cfg`
//!   ([`cli`], [`cfg`]) and decodes the TLV frames of its data port ([`tlv`]) live
//!   ([`live`]).
//! - `ti-tlv-file` replays a raw capture of a data port through the same decoder ([`file`]).
//!
//! Both convert every point once, through the `sensor:` block, into the pipeline frame
//! ([`emit`]). The decoder and the CLI exchange are plain libraries over bytes and
//! `Read + Write`, tested without hardware; `nodes` only adapts them to the node ABI.

pub mod cfg;
pub mod cli;
pub mod config;
pub mod emit;
pub mod file;
pub mod frames;
pub mod fuzzing;
pub mod live;
pub mod tlv;

mod nodes;

#[cfg(test)]
mod tests;

pub use config::{TiMmwaveConfig, TiTlvFileConfig};

runtime_sdk::export_nodes!(nodes::TiMmwave, nodes::TiTlvFile);
