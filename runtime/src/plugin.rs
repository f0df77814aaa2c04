//! Host side of the node ABI: loading plugin libraries, reading their declarations and
//! calling into node instances. Nothing here knows a node kind by name.

use runtime_sdk::abi::{self, ErrorSink, Handle, NodeKindDecl, OutputSink, PluginDecl, RtStr};
use std::collections::BTreeMap;
use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Arc;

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

/// Why a library could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadError {
    Missing(PathBuf),
    NotALibrary {
        file: PathBuf,
        reason: String,
    },
    NoEntry {
        file: PathBuf,
    },
    AbiMismatch {
        file: PathBuf,
        theirs: u32,
        ours: u32,
    },
    SchemaMismatch {
        file: PathBuf,
        kind: String,
        port: String,
        schema: String,
        theirs: u32,
        ours: u32,
    },
    Broken {
        file: PathBuf,
        reason: String,
    },
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Missing(p) => write!(f, "plugin file {} does not exist", p.display()),
            LoadError::NotALibrary { file, reason } => {
                write!(f, "{} is not a loadable library ({reason})", file.display())
            }
            LoadError::NoEntry { file } => {
                let names: Vec<String> =
                    abi::entry_symbols(file.file_name().and_then(|n| n.to_str()).unwrap_or(""))
                        .iter()
                        .map(|n| format!("`{}`", String::from_utf8_lossy(&n[..n.len() - 1])))
                        .collect();
                write!(
                    f,
                    "{} is a library but not a node plugin: it exports none of the entry symbols {} \
                     (a node crate declares its kinds with `runtime_sdk::export_nodes!(…)`, which names the entry \
                     after the crate: keep the file name cargo gives the library, lib<crate>.so)",
                    file.display(),
                    names.join(", ")
                )
            }
            LoadError::AbiMismatch { file, theirs, ours } => write!(
                f,
                "{} was built for node ABI version {theirs}, but this runtime loads ABI versions {}–{ours}; \
                 rebuild the plugin against the matching runtime-sdk",
                file.display(),
                abi::ABI_VERSION_MIN
            ),
            LoadError::SchemaMismatch {
                file,
                kind,
                port,
                schema,
                theirs,
                ours,
            } => write!(
                f,
                "{}: node kind `{kind}` port `{port}` uses schema {schema}@v{theirs}, but this runtime has \
                 {schema}@v{ours}; rebuild the plugin against the same `schemas` crate",
                file.display()
            ),
            LoadError::Broken { file, reason } => write!(f, "{}: {reason}", file.display()),
        }
    }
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
    let decl_ptr = call_guarded(|| unsafe { entry() }).map_err(|reason| LoadError::Broken {
        file: file.to_path_buf(),
        reason,
    })?;
    if decl_ptr.is_null() {
        return Err(LoadError::Broken {
            file: file.to_path_buf(),
            reason: "the entry symbol returned no declaration (it panicked?)".into(),
        });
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
    // SAFETY: the version says which layout is behind the pointer; version 1 is version
    // 2's prefix (no `set_host`).
    let (head, set_host) = if theirs >= 2 {
        let decl: &'static PluginDecl = unsafe { &*decl_ptr };
        (unsafe { &*(decl_ptr as *const DeclHead) }, decl.set_host)
    } else {
        (unsafe { &*(decl_ptr as *const DeclHead) }, None)
    };
    if let Some(set_host) = set_host {
        // SAFETY: the ABI's contract; the services are a static of this process.
        if let Err(reason) = call_guarded(|| unsafe { set_host(crate::logging::host_services()) }) {
            return Err(LoadError::Broken {
                file: file.to_path_buf(),
                reason: format!("its set_host failed: {reason}"),
            });
        }
    }
    let sdk_version = unsafe { head.sdk_version.as_str() }.to_string();
    let decls = slice(head.kinds, head.n_kinds);
    let mut kinds = Vec::new();
    for kd in decls {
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
        let parse = |s: RtStr| {
            serde_json::from_str(unsafe { s.as_str() }).unwrap_or(serde_json::Value::Null)
        };
        let docs = match parse(kd.config_docs) {
            serde_json::Value::Object(m) => m,
            _ => Default::default(),
        };
        kinds.push(Arc::new(Kind {
            name,
            description: unsafe { kd.description.as_str() }.to_string(),
            inputs,
            outputs,
            config_defaults: parse(kd.config_defaults),
            config_docs: docs,
            file: file.to_path_buf(),
            sdk_version: sdk_version.clone(),
            decl: kd,
        }));
    }
    Ok(kinds)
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

/// The fields every ABI version's [`PluginDecl`] starts with (version 1 is only these).
#[repr(C)]
struct DeclHead {
    _abi_version: u32,
    sdk_version: RtStr,
    kinds: *const NodeKindDecl,
    n_kinds: usize,
}

fn call_guarded<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    // The SDK catches panics inside the plugin; this catches a plugin that did not use it
    // (or a host callback that panicked on our side of the boundary).
    catch_unwind(AssertUnwindSafe(f)).map_err(|_| "panicked across the plugin boundary".to_string())
}

unsafe extern "C" fn write_error(ctx: *mut c_void, msg: RtStr) {
    let target = unsafe { &mut *(ctx as *mut String) };
    target.push_str(unsafe { msg.as_str() });
}

fn error_sink(target: &mut String) -> ErrorSink {
    ErrorSink {
        ctx: target as *mut String as *mut c_void,
        write: write_error,
    }
}

/// The host's handler for a node's outputs: `(port index, payload) -> accepted`.
pub type EmitFn<'a> = dyn FnMut(u32, &[u8]) -> bool + 'a;

unsafe extern "C" fn emit_trampoline(
    ctx: *mut c_void,
    port: u32,
    data: *const u8,
    len: usize,
) -> i32 {
    let emit = unsafe { &mut *(ctx as *mut &mut EmitFn<'_>) };
    let bytes = if len == 0 {
        &[][..]
    } else {
        unsafe { std::slice::from_raw_parts(data, len) }
    };
    // Never unwind into the plugin.
    match catch_unwind(AssertUnwindSafe(|| emit(port, bytes))) {
        Ok(true) => abi::STATUS_OK,
        _ => abi::STATUS_ERROR,
    }
}

/// How a call into a node failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    Error(String),
    Panic(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Error(e) => write!(f, "error: {e}"),
            Failure::Panic(e) => f.write_str(e),
        }
    }
}

/// A live node. Used from one thread at a time.
pub struct Instance {
    pub kind: Arc<Kind>,
    handle: Handle,
}

// SAFETY: a node instance is `Send` by the SDK's `Node: Send` bound, and the runtime calls
// it from one thread at a time.
unsafe impl Send for Instance {}

impl Instance {
    pub fn create(kind: &Arc<Kind>, config: &serde_json::Value) -> Result<Instance, String> {
        let json = config.to_string();
        let mut err = String::new();
        let handle = call_guarded(|| unsafe {
            (kind.decl.create)(RtStr::new(&json), &error_sink(&mut err))
        })?;
        if handle.is_null() {
            return Err(if err.is_empty() {
                "the node refused its config".into()
            } else {
                err
            });
        }
        Ok(Instance {
            kind: kind.clone(),
            handle,
        })
    }

    /// Call into the node with an output sink and an error sink; map the status.
    fn call(
        &mut self,
        emit: &mut EmitFn<'_>,
        f: impl FnOnce(Handle, *const OutputSink, *const ErrorSink) -> i32,
    ) -> Result<i32, Failure> {
        let mut err = String::new();
        let mut emit_ref: &mut EmitFn<'_> = emit;
        let out = OutputSink {
            ctx: &mut emit_ref as *mut _ as *mut c_void,
            emit: emit_trampoline,
        };
        let handle = self.handle;
        let status = call_guarded(|| f(handle, &out, &error_sink(&mut err)));
        match status {
            Ok(s) if s >= 0 => Ok(s),
            Ok(abi::STATUS_PANIC) => Err(Failure::Panic(err)),
            Ok(_) => Err(Failure::Error(err)),
            Err(p) => Err(Failure::Panic(p)),
        }
    }

    pub fn on_input(
        &mut self,
        port: u32,
        schema: &str,
        data: &[u8],
        emit: &mut EmitFn<'_>,
    ) -> Result<(), Failure> {
        let on_input = self.kind.decl.on_input;
        self.call(emit, |h, out, err| unsafe {
            on_input(
                h,
                port,
                RtStr::new(schema),
                data.as_ptr(),
                data.len(),
                out,
                err,
            )
        })
        .map(|_| ())
    }

    /// `Ok(true)` while the source has more to give.
    pub fn next(&mut self, emit: &mut EmitFn<'_>) -> Result<bool, Failure> {
        let next = self.kind.decl.next;
        self.call(emit, |h, out, err| unsafe { next(h, out, err) })
            .map(|s| s != abi::STATUS_END)
    }

    pub fn finish(&mut self, emit: &mut EmitFn<'_>) -> Result<(), Failure> {
        let finish = self.kind.decl.finish;
        self.call(emit, |h, out, err| unsafe { finish(h, out, err) })
            .map(|_| ())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let _ = call_guarded(|| unsafe { (self.kind.decl.destroy)(self.handle) });
    }
}
