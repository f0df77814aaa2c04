//! Host side of the node ABI: loading plugin libraries, reading their declarations and
//! calling into node instances. Nothing here knows a node kind by name.

use runtime_sdk::abi::{self, NodeKindDecl, RtStr};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod instance;
mod load;

pub use instance::{Emit, Failure, Instance};
use instance::{call_guarded, error_sink};
pub use load::{LoadError, load_library};

/// One port as declared by a plugin.
#[derive(Clone, Debug, PartialEq)]
pub struct PortInfo {
    pub name: String,
    pub schema: String,
    pub version: u32,
    pub required: bool,
}

impl PortInfo {
    pub fn schema_id(&self) -> String {
        format!("{}@v{}", self.schema, self.version)
    }
    pub fn accepts_any(&self) -> bool {
        self.schema == schemas::ANY.name
    }
}

/// A node kind found in a library.
pub struct Kind {
    pub name: String,
    pub description: String,
    pub inputs: Vec<PortInfo>,
    pub outputs: Vec<PortInfo>,
    pub config_defaults: serde_json::Value,
    pub config_docs: serde_json::Map<String, serde_json::Value>,
    pub file: PathBuf,
    pub sdk_version: String,
    decl: &'static NodeKindDecl,
}

// SAFETY: `decl` points into the immutable static declaration table of a plugin library
// the runtime keeps loaded for the whole process; its raw pointers are never written, so
// sharing a `Kind` between threads (nodes run on their own threads) is sound.
unsafe impl Send for Kind {}
unsafe impl Sync for Kind {}

impl Kind {
    pub fn is_source(&self) -> bool {
        self.inputs.is_empty()
    }
    pub fn input(&self, name: &str) -> Option<(usize, &PortInfo)> {
        self.inputs.iter().enumerate().find(|(_, p)| p.name == name)
    }
    pub fn output(&self, name: &str) -> Option<(usize, &PortInfo)> {
        self.outputs
            .iter()
            .enumerate()
            .find(|(_, p)| p.name == name)
    }

    /// Ask the node whether it accepts `config`, without creating it.
    pub fn validate(&self, config: &serde_json::Value) -> Result<(), String> {
        let json = config.to_string();
        let mut err = String::new();
        let status = call_guarded(|| unsafe {
            (self.decl.validate)(RtStr::new(&json), &error_sink(&mut err))
        });
        match status {
            Ok(abi::STATUS_OK) => Ok(()),
            Ok(_) => Err(err),
            Err(p) => Err(p),
        }
    }
}

/// Every node kind found on the plugin search path.
#[derive(Default)]
pub struct Registry {
    pub dirs: Vec<PathBuf>,
    pub kinds: BTreeMap<String, Arc<Kind>>,
    /// Libraries on the search path that could not be used, and shadowed kinds.
    pub problems: Vec<String>,
    explicit: BTreeMap<PathBuf, Result<Vec<Arc<Kind>>, LoadError>>,
}

/// The plugin search path: `RUNTIME_PLUGIN_PATH` entries first, then the runtime binary's folder.
pub fn search_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::env::var_os("RUNTIME_PLUGIN_PATH")
        .map(|v| {
            std::env::split_paths(&v)
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        })
        .unwrap_or_default();
    if let Some(dir) = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        dirs.push(dir);
    }
    dirs
}

fn is_library(p: &Path) -> bool {
    let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
    name.starts_with(std::env::consts::DLL_PREFIX) && name.ends_with(std::env::consts::DLL_SUFFIX)
}

impl Registry {
    pub fn scan(dirs: Vec<PathBuf>) -> Registry {
        let mut reg = Registry {
            dirs,
            ..Registry::default()
        };
        for dir in reg.dirs.clone() {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut files: Vec<PathBuf> = entries
                .flatten()
                .map(|e| e.path())
                .filter(|p| is_library(p))
                .collect();
            files.sort();
            for file in files {
                match load_library(&file) {
                    Ok(kinds) => {
                        for kind in kinds {
                            if let Some(first) = reg.kinds.get(&kind.name) {
                                reg.problems.push(format!(
                                    "node kind `{}` in {} is shadowed by the one in {}",
                                    kind.name,
                                    file.display(),
                                    first.file.display()
                                ));
                            } else {
                                reg.kinds.insert(kind.name.clone(), kind);
                            }
                        }
                    }
                    Err(e) => reg.problems.push(e.to_string()),
                }
            }
        }
        reg
    }

    /// Kinds of an explicit library file (loaded once per file).
    pub fn explicit(&mut self, file: &Path) -> Result<Vec<Arc<Kind>>, LoadError> {
        let key = file.canonicalize().unwrap_or_else(|_| file.to_path_buf());
        self.explicit
            .entry(key)
            .or_insert_with(|| load_library(file))
            .clone()
    }
}

// ---- calling into node instances ----
