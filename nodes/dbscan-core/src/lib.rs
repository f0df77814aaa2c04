//! Exact DBSCAN with scikit-learn's labelling, as a plain library: no node, no plugin
//! entry point, so that any node crate can link it (a crate that exports a plugin cannot
//! be a dependency of another plugin: both would define the entry point).
//!
//! [`dbscan`] picks the path by size and occupancy: a pairwise scan for tiny frames; from
//! [`dbscan::GRID_FROM`] points on a grid (module `grid`): cells of eps tested pair by
//! pair where they hold few points each (module `grid::sparse`), cells of eps/√3 with
//! cell-level shortcuts where they crowd or where min_pts is 1; a k-d tree where no grid
//! can hold the points.
//! All give identical labels (tested). `node-clustering`
//! re-exports all of it (the `dbscan` node), `node-lidar-seg` uses it for
//! `euclidean-cluster` (DBSCAN with min_pts 1). [`dbscan_threads`] and [`DbscanPool`]
//! run the grid's per-cell phases on several threads (rayon) for large clouds, with the
//! same labels.

pub mod dbscan;
mod grid;
mod neighbours;
pub mod scenes;
mod threads;

#[doc(hidden)]
pub use dbscan::dbscan_on_path;
pub use dbscan::{Clustering, DbscanParams, NOISE, dbscan};
pub use threads::{DbscanPool, MAX_THREADS, THREADS_FROM, dbscan_threads};

#[cfg(test)]
mod tests;
