//! LiDAR segmentation, four node kinds over plain library modules:
//! [`ransac`] (`ground-ransac`: constrained RANSAC ground removal), [`background`]
//! (`background-subtract`: voxel-hash background model), [`euclidean`]
//! (`euclidean-cluster`: PCL-style Euclidean cluster extraction) and [`region_growing`]
//! (`region-growing`: PCL-style smooth-surface segmentation on [`normals`]).
//! [`stage`] turns a cloud into the node's outputs, [`join`] keeps truth aligned by seq,
//! `nodes` adapts both to the runtime.

pub mod background;
pub mod candidates;
pub mod config;
pub mod euclidean;
pub mod grid;
pub mod join;
pub mod neighbours;
mod nodes;
pub mod normals;
pub mod points;
pub mod range_aware;
pub mod ransac;
pub mod region_growing;
pub mod scene;
pub mod stage;

pub use nodes::{
    BackgroundSubtract, EuclideanCluster, GroundRansac, PersonCandidates, RegionGrowing, candidates,
};

runtime_sdk::export_nodes!(
    GroundRansac,
    BackgroundSubtract,
    EuclideanCluster,
    RegionGrowing,
    PersonCandidates
);

#[cfg(test)]
mod tests;
