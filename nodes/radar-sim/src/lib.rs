//! `radar-sim`: an indoor FMCW radar scene simulator with per-point ground truth, built
//! to reproduce the setting of the Dynamic-DBSCAN paper — and its hard cases: a walker's
//! cloud that falls apart into pieces, a drone hovering just above a head, few and noisy
//! points at range, clutter and multipath ghosts.
//!
//! Layers, each a plain library: [`path`] (where objects go), [`body`] (what scatters),
//! [`sensor`] (what the radar detects), [`scenario`] (the catalogue), [`sim`] (frames),
//! [`randomize`] (a different radar per scenario, for training data).

pub mod body;
mod node;
pub mod path;
pub mod randomize;
pub mod scenario;
pub mod sensor;
pub mod sim;

pub use randomize::{Randomization, RandomizeConfig, sampled};
pub use sim::{Frame, SimConfig, Simulator};

runtime_sdk::export_nodes!(node::RadarSim);

#[cfg(test)]
mod tests;
