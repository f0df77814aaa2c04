//! Loading a plugin library: its entry symbol, the declaration's ABI version, the host
//! services handed over, and each declared kind's ports checked against our schemas.

use super::instance::call_guarded;
use super::{Kind, PortInfo};
use runtime_sdk::abi::{self, NodeKindDecl, PluginDecl, RtStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a library could not be used. `runtime check` branches on it: a missing or foreign
/// file gets a build hint, a mismatch a rebuild hint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    #[error("plugin file {} does not exist", .0.display())]
    Missing(PathBuf),
    #[error("{} is not a loadable library ({reason})", file.display())]
    NotALibrary { file: PathBuf, reason: String },
    #[error(
        "{} is a library but not a node plugin: it exports none of the entry symbols {} \
         (a node crate declares its kinds with `runtime_sdk::export_nodes!(…)`, which names the entry \
         after the crate: keep the file name cargo gives the library, lib<crate>.so)",
        file.display(),
        entry_names(file)
    )]
    NoEntry { file: PathBuf },
    #[error(
        "{} was built for node ABI version {theirs}, but this runtime loads ABI versions {}–{ours}; \
         rebuild the plugin against the matching runtime-sdk",
        file.display(),
        abi::ABI_VERSION_MIN
    )]
    AbiMismatch {
        file: PathBuf,
        theirs: u32,
        ours: u32,
    },
    #[error(
        "{}: node kind `{kind}` port `{port}` uses schema {schema}@v{theirs}, but this runtime has \
         {schema}@v{ours}; rebuild the plugin against the same `schemas` crate",
        file.display()
    )]
    SchemaMismatch {
        file: PathBuf,
        kind: String,
        port: String,
        schema: String,
        theirs: u32,
        ours: u32,
    },
    #[error("{}: {reason}", file.display())]
    Broken { file: PathBuf, reason: String },
}

/// The entry symbols a library named like `file` may export, quoted, comma-separated.
fn entry_names(file: &Path) -> String {
    let names: Vec<String> =
        abi::entry_symbols(file.file_name().and_then(|n| n.to_str()).unwrap_or(""))
            .iter()
            .map(|n| format!("`{}`", String::from_utf8_lossy(&n[..n.len() - 1])))
            .collect();
    names.join(", ")
}

fn error_chain(e: &dyn std::error::Error) -> String {
    // libloading's Display says only "dlopen failed"; the reason is in source().
    let mut text = e.to_string();
    let mut cur = e.source();
    while let Some(s) = cur {
        text.push_str(": ");
        text.push_str(&s.to_string());
        cur = s.source();
    }
    text
}

/// Load a plugin library and read its declaration. Libraries are never unloaded:
/// unloading Rust code that may own thread-locals is not safe.
pub fn load_library(file: &Path) -> Result<Vec<Arc<Kind>>, LoadError> {
    let (decl_ptr, version) = declaration(file)?;
    // SAFETY: the version says which layout is behind the pointer; version 1 is version
    // 2's prefix (no `set_host`).
    let head = unsafe { &*(decl_ptr as *const DeclHead) };
    let set_host = if version >= 2 {
        unsafe { (*decl_ptr).set_host }
    } else {
        None
    };
    if let Some(set_host) = set_host {
        // SAFETY: the ABI's contract; the services are a static of this process.
        call_guarded(|| unsafe { set_host(crate::logging::host_services()) }).map_err(
            |reason| LoadError::Broken {
                file: file.to_path_buf(),
                reason: format!("its set_host failed: {reason}"),
            },
        )?;
    }
    let sdk_version = unsafe { head.sdk_version.as_str() }.to_string();
    slice(head.kinds, head.n_kinds)
        .iter()
        .map(|kd| kind_of(file, kd, &sdk_version).map(Arc::new))
        .collect()
}

/// Open the library, call its entry symbol and check the declaration's ABI version.
fn declaration(file: &Path) -> Result<(*const PluginDecl, u32), LoadError> {
    if !file.exists() {
        return Err(LoadError::Missing(file.to_path_buf()));
    }
    // SAFETY: loading a library runs its initialisers; plugins are trusted code from the
    // plugin search path or an explicit graph path (see the trust model in the README).
    let lib = unsafe { libloading::Library::new(file) }.map_err(|e| LoadError::NotALibrary {
        file: file.to_path_buf(),
        reason: error_chain(&e),
    })?;
    let lib: &'static libloading::Library = Box::leak(Box::new(lib));
    let file_name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let entry: libloading::Symbol<abi::EntryFn> = abi::entry_symbols(file_name)
        .iter()
        // SAFETY: the symbol is the plugin entry point by the ABI's naming contract.
        .find_map(|name| unsafe { lib.get(name.as_slice()) }.ok())
        .ok_or_else(|| LoadError::NoEntry {
            file: file.to_path_buf(),
        })?;
    let broken = |reason: String| LoadError::Broken {
        file: file.to_path_buf(),
        reason,
    };
    let decl_ptr = call_guarded(|| unsafe { entry() }).map_err(broken)?;
    if decl_ptr.is_null() {
        return Err(broken(
            "the entry symbol returned no declaration (it panicked?)".into(),
        ));
    }
    // Read only the version first: a declaration of another ABI may have another layout.
    let theirs = unsafe { std::ptr::read(decl_ptr as *const u32) };
    if !(abi::ABI_VERSION_MIN..=abi::ABI_VERSION).contains(&theirs) {
        return Err(LoadError::AbiMismatch {
            file: file.to_path_buf(),
            theirs,
            ours: abi::ABI_VERSION,
        });
    }
    Ok((decl_ptr, theirs))
}

/// One declared kind, its port schemas checked against ours.
fn kind_of(file: &Path, kd: &'static NodeKindDecl, sdk_version: &str) -> Result<Kind, LoadError> {
    let name = unsafe { kd.name.as_str() }.to_string();
    let inputs = ports(kd.inputs, kd.n_inputs);
    let outputs = ports(kd.outputs, kd.n_outputs);
    for p in inputs.iter().chain(&outputs) {
        if let Some(ours) = schemas::find(&p.schema)
            && ours.version != p.version
        {
            return Err(LoadError::SchemaMismatch {
                file: file.to_path_buf(),
                kind: name,
                port: p.name.clone(),
                schema: p.schema.clone(),
                theirs: p.version,
                ours: ours.version,
            });
        }
    }
    let parse =
        |s: RtStr| serde_json::from_str(unsafe { s.as_str() }).unwrap_or(serde_json::Value::Null);
    let docs = match parse(kd.config_docs) {
        serde_json::Value::Object(m) => m,
        _ => Default::default(),
    };
    Ok(Kind {
        name,
        description: unsafe { kd.description.as_str() }.to_string(),
        inputs,
        outputs,
        config_defaults: parse(kd.config_defaults),
        config_docs: docs,
        file: file.to_path_buf(),
        sdk_version: sdk_version.to_string(),
        decl: kd,
    })
}

fn slice<T>(ptr: *const T, len: usize) -> &'static [T] {
    if ptr.is_null() || len == 0 {
        &[]
    } else {
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

fn ports(ptr: *const abi::PortDecl, len: usize) -> Vec<PortInfo> {
    slice(ptr, len)
        .iter()
        .map(|p| PortInfo {
            name: unsafe { p.name.as_str() }.to_string(),
            schema: unsafe { p.schema.as_str() }.to_string(),
            version: p.schema_version,
            required: p.required,
        })
        .collect()
}

/// The fields every ABI version's [`PluginDecl`] starts with (version 1 is only these).
#[repr(C)]
struct DeclHead {
    _abi_version: u32,
    sdk_version: RtStr,
    kinds: *const NodeKindDecl,
    n_kinds: usize,
}
