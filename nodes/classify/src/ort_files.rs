//! What `build.rs` and [`crate::library`] share (build.rs includes this file with
//! `#[path]`): the ONNX Runtime version installed, and which library of a `capi` folder
//! counts, so the install and the lookup cannot disagree.

use std::path::{Path, PathBuf};

/// The ONNX Runtime version `build.rs` installs (keep in sync with the README).
pub const ORT_VERSION: &str = "1.31.1";

/// The highest-sorting `libonnxruntime.so*` file in `capi`, if any.
pub fn newest_library(capi: &Path) -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(capi)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libonnxruntime.so"))
                && p.is_file()
        })
        .collect();
    found.sort();
    found.pop()
}
