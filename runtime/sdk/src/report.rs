//! Writing a sink's report file: the one place evaluators share, so every report gets the
//! same behaviour (parent folders created, pretty JSON, errors naming the config key).

use crate::NodeError;
use serde::Serialize;
use std::path::Path;

/// Creates the parent folders of the output file `path` of config key `key`. Errors read
/// `config.<key>: cannot create folder <dir>: <why>`.
pub fn create_parent_dirs(key: &str, path: &Path) -> Result<(), NodeError> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|e| {
            NodeError::new(format!(
                "config.{key}: cannot create folder {}: {e}",
                dir.display()
            ))
        }),
        None => Ok(()),
    }
}

/// Writes `value` as pretty JSON (with a final newline) to `path`, creating parent
/// folders. Errors read `config.<key>: cannot write <path>: <why>`.
pub fn write_json_report<T: Serialize>(key: &str, path: &Path, value: &T) -> Result<(), NodeError> {
    let fail = |e: &dyn std::fmt::Display| {
        NodeError::new(format!(
            "config.{key}: cannot write {}: {e}",
            path.display()
        ))
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| fail(&e))?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| fail(&e))?;
    std::fs::write(path, text + "\n").map_err(|e| fail(&e))
}
