//! The nodes and Dynamic-DBSCAN; DBSCAN itself is tested in dbscan-core.

mod dynamic;
mod dynamic_node;
mod node;
