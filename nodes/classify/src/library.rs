//! Finding and loading the ONNX Runtime shared library, once per process.
//!
//! Lookup order (the first one that is *set* decides; a set path that does not exist is
//! an error, never a silent fallback):
//!
//! 1. the node's config key `ort_library`;
//! 2. the environment variable `RUNTIME_ORT_DYLIB`;
//! 3. the environment variable `ORT_DYLIB_PATH` (ort's own);
//! 4. the project-local install that `build.rs` makes, `<base>/onnxruntime/onnxruntime/capi/libonnxruntime.so*`,
//!    for each `<base>` of [`install_bases`] of this plugin's own library file (found with
//!    `dladdr`) and of the running executable: their folder (a `runtime dist` folder) and
//!    the one above (`target/release` → `target`). Never a path baked in at compile time.
//!
//! Loading goes through `ort::init_from` inside `catch_unwind`: a file that is not a
//! library, a library without `OrtGetApiBase` or an ONNX Runtime older than 1.31 comes
//! back as an error naming the file. One process holds one ONNX Runtime: every classify
//! node of a process must resolve to the same file.

use crate::ort_files::newest_library;
use runtime_sdk::NodeError;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The ONNX Runtime version `build.rs` installs.
pub use crate::ort_files::ORT_VERSION;
/// The oldest ONNX Runtime minor version `ort` 2.0.0-rc.15 with `api-31` accepts.
pub const MIN_ORT_MINOR: u32 = 31;

/// The target folder `build.rs` installed into (it holds `onnxruntime/`): tests only, the
/// lookup never uses a path of the build machine.
#[cfg(test)]
pub const BAKED_TARGET_DIR: &str = env!("NODE_CLASSIFY_TARGET_DIR");

/// Where the library comes from, in lookup order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    Config,
    RuntimeEnv,
    OrtEnv,
    ProjectLocal,
}

impl Source {
    pub fn describe(&self) -> &'static str {
        match self {
            Source::Config => "config `ort_library`",
            Source::RuntimeEnv => "environment variable RUNTIME_ORT_DYLIB",
            Source::OrtEnv => "environment variable ORT_DYLIB_PATH",
            Source::ProjectLocal => "the project-local install",
        }
    }
}

/// The inputs of the lookup, separate from the process so that tests can build one.
#[derive(Clone, Debug, Default)]
pub struct Lookup {
    pub config: Option<PathBuf>,
    pub runtime_env: Option<PathBuf>,
    pub ort_env: Option<PathBuf>,
    /// Folders that may hold `onnxruntime/onnxruntime/capi/libonnxruntime.so*`, in order.
    pub local_bases: Vec<PathBuf>,
    /// The folder the install command targets (`<it>/onnxruntime`).
    pub install_base: PathBuf,
}

impl Lookup {
    /// The lookup of this process: `config` is the node's `ort_library`.
    pub fn from_process(config: Option<&str>) -> Lookup {
        let env_path = |name: &str| {
            std::env::var_os(name)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        let mut local_bases: Vec<PathBuf> = Vec::new();
        let files = [plugin_file(), std::env::current_exe().ok()];
        for base in files.iter().flatten().flat_map(|f| install_bases(f)) {
            if !local_bases.contains(&base) {
                local_bases.push(base);
            }
        }
        // Where the install command puts it: beside the build's target folder, or else
        // the plugin's own folder (never a path baked in on the build machine).
        let install_base = local_bases
            .get(1)
            .or(local_bases.first())
            .cloned()
            .unwrap_or_else(|| PathBuf::from("."));
        Lookup {
            config: config.filter(|c| !c.is_empty()).map(PathBuf::from),
            runtime_env: env_path("RUNTIME_ORT_DYLIB"),
            ort_env: env_path("ORT_DYLIB_PATH"),
            local_bases,
            install_base,
        }
    }

    /// The library file to load and where it came from.
    pub fn resolve(&self) -> Result<(PathBuf, Source), String> {
        let explicit = [
            (&self.config, Source::Config),
            (&self.runtime_env, Source::RuntimeEnv),
            (&self.ort_env, Source::OrtEnv),
        ];
        if let Some((Some(path), source)) = explicit.into_iter().find(|(p, _)| p.is_some()) {
            let path = std::path::absolute(path).unwrap_or_else(|_| path.clone());
            if path.is_file() {
                return Ok((path, source));
            }
            return Err(format!(
                "ONNX Runtime library {} (from {}) does not exist; point it at a libonnxruntime.so of version 1.{MIN_ORT_MINOR} or newer, \
                 or unset it to use the project-local install ({})",
                path.display(),
                source.describe(),
                install_command(&self.install_base)
            ));
        }
        let mut tried = Vec::new();
        for base in &self.local_bases {
            let capi = capi_dir(base);
            if let Some(lib) = find_in(&capi) {
                return Ok((lib, Source::ProjectLocal));
            }
            tried.push(format!("{}/libonnxruntime.so*", capi.display()));
        }
        Err(format!(
            "ONNX Runtime library not found: config `ort_library`, RUNTIME_ORT_DYLIB and ORT_DYLIB_PATH are unset, and none of these exists: {}. \
             `cargo build` installs it (unless RUNTIME_NO_ORT_INSTALL=1); to install it by hand run: {}",
            tried.join(", "),
            install_command(&self.install_base)
        ))
    }
}

/// The folders that may hold `onnxruntime/` for a library or executable `file`: its own
/// folder (a `runtime dist` folder), the one above (`target/release/x.so` → `target`, where
/// `build.rs` installs it) and, for a test or example executable in `<profile>/deps/`,
/// the one above the profile.
pub fn install_bases(file: &Path) -> Vec<PathBuf> {
    let dirs: Vec<&Path> = file.ancestors().skip(1).take(3).collect();
    let mut bases: Vec<PathBuf> = dirs.iter().take(2).map(|d| d.to_path_buf()).collect();
    if dirs
        .first()
        .and_then(|d| d.file_name())
        .is_some_and(|n| n == "deps")
        && let Some(target) = dirs.get(2)
    {
        bases.push(target.to_path_buf());
    }
    bases
}

/// `<base>/onnxruntime/onnxruntime/capi`: where the wheel puts the library (the layout
/// `runtime dist` copies, defined once in the SDK).
pub use runtime_sdk::layout::onnx_runtime_dir as capi_dir;

/// The command that installs the library into `<base>/onnxruntime`.
pub fn install_command(base: &Path) -> String {
    format!(
        "python3 -m pip install --no-deps --target {} onnxruntime=={ORT_VERSION}",
        base.join("onnxruntime").display()
    )
}

/// `libonnxruntime.so.<ORT_VERSION>` if present, else `libonnxruntime.so`, else the
/// highest-sorting other `libonnxruntime.so*`.
fn find_in(capi: &Path) -> Option<PathBuf> {
    let wanted = capi.join(format!("libonnxruntime.so.{ORT_VERSION}"));
    if wanted.is_file() {
        return Some(wanted);
    }
    let plain = capi.join("libonnxruntime.so");
    if plain.is_file() {
        return Some(plain);
    }
    newest_library(capi)
}

/// The file this code was loaded from (the plugin `.so`, or the test executable).
#[cfg(unix)]
pub(crate) fn plugin_file() -> Option<PathBuf> {
    use std::ffi::{CStr, OsStr, c_char, c_int, c_void};
    use std::os::unix::ffi::OsStrExt;

    #[repr(C)]
    struct DlInfo {
        fname: *const c_char,
        fbase: *mut c_void,
        sname: *const c_char,
        saddr: *mut c_void,
    }
    unsafe extern "C" {
        fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
    }
    let mut info = DlInfo {
        fname: std::ptr::null(),
        fbase: std::ptr::null_mut(),
        sname: std::ptr::null(),
        saddr: std::ptr::null_mut(),
    };
    let addr = plugin_file as fn() -> Option<PathBuf> as *const c_void;
    // SAFETY: dladdr only reads the address and fills `info`; `fname` points into the
    // loader's data, valid while the object stays loaded (we copy it at once).
    let found = unsafe { dladdr(addr, &mut info) };
    if found == 0 || info.fname.is_null() {
        return None;
    }
    let name = unsafe { CStr::from_ptr(info.fname) };
    let path = PathBuf::from(OsStr::from_bytes(name.to_bytes()));
    path.is_absolute().then_some(path)
}

#[cfg(not(unix))]
pub(crate) fn plugin_file() -> Option<PathBuf> {
    None
}

struct Loaded {
    path: PathBuf,
    environment: ort::environment::Environment,
}

static LOADED: Mutex<Option<Loaded>> = Mutex::new(None);

/// Load the library `lookup` resolves to (once per process) and return the ONNX Runtime
/// environment with the file it came from.
pub fn environment(lookup: &Lookup) -> Result<(ort::environment::Environment, PathBuf), NodeError> {
    let (path, source) = lookup.resolve().map_err(NodeError::new)?;
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(l) = loaded.as_ref() {
        if same_file(&l.path, &path) {
            return Ok((l.environment.clone(), l.path.clone()));
        }
        return Err(NodeError::new(format!(
            "this process already loaded ONNX Runtime from {}; it cannot load {} (from {}) as well: give every classify node of a process the same library",
            l.path.display(),
            path.display(),
            source.describe()
        )));
    }
    let init = catch_unwind(AssertUnwindSafe(
        || -> Result<ort::environment::Environment, String> {
            let builder = ort::init_from(&path).map_err(|e| describe(&e))?;
            builder
                .with_name("runtime-classify")
                .with_telemetry(false)
                .build()
                .map_err(|e| e.to_string())
        },
    ));
    let environment = match init {
        Ok(Ok(env)) => env,
        Ok(Err(why)) => return Err(load_error(&path, &source, &why, lookup)),
        Err(panic) => {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "ONNX Runtime initialisation panicked".into());
            return Err(load_error(&path, &source, &why, lookup));
        }
    };
    *loaded = Some(Loaded {
        path: path.clone(),
        environment: environment.clone(),
    });
    Ok((environment, path))
}

/// `e` with the error it wraps (libloading keeps dlerror's text, e.g. "invalid ELF
/// header", in its source).
fn describe(e: &ort::LoadDynamicError) -> String {
    let mut text = e.to_string();
    if let ort::LoadDynamicError::Dlopen { error, .. } = e {
        let mut source = std::error::Error::source(error);
        while let Some(s) = source {
            text.push_str(&format!(": {s}"));
            source = s.source();
        }
    }
    text
}

fn load_error(path: &Path, source: &Source, why: &str, lookup: &Lookup) -> NodeError {
    NodeError::new(format!(
        "cannot load ONNX Runtime from {} (from {}): {why}. It must be libonnxruntime.so of version 1.{MIN_ORT_MINOR} or newer; \
         the project-local one is installed by: {}",
        path.display(),
        source.describe(),
        install_command(&lookup.install_base)
    ))
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("node-classify-lib-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The local install's `capi` folder under `base`, holding (placeholders of) `files`.
    fn capi_with(base: &Path, files: &[&str]) -> PathBuf {
        let capi = capi_dir(base);
        std::fs::create_dir_all(&capi).unwrap();
        for f in files {
            std::fs::write(capi.join(f), b"x").unwrap();
        }
        capi
    }

    #[test]
    fn nothing_found_names_every_path_and_the_install_command() {
        let lookup = Lookup {
            local_bases: vec![
                PathBuf::from("/nonexistent/a"),
                PathBuf::from("/nonexistent/b"),
            ],
            install_base: PathBuf::from("/work/target"),
            ..Lookup::default()
        };
        let err = lookup.resolve().unwrap_err();
        for expected in [
            "/nonexistent/a/onnxruntime/onnxruntime/capi/libonnxruntime.so*",
            "/nonexistent/b/onnxruntime/onnxruntime/capi/libonnxruntime.so*",
            "python3 -m pip install --no-deps --target /work/target/onnxruntime onnxruntime==1.31.1",
        ] {
            assert!(err.contains(expected), "{expected:?} not in {err}");
        }
    }

    #[test]
    fn order_is_config_then_runtime_env_then_ort_env_then_local() {
        let dir = scratch("order");
        let files: Vec<PathBuf> = ["c.so", "r.so", "o.so"]
            .iter()
            .map(|f| dir.join(f))
            .collect();
        for f in &files {
            std::fs::write(f, b"x").unwrap();
        }
        let capi = capi_with(&dir.join("base"), &["libonnxruntime.so.1.31.1"]);
        let mut lookup = Lookup {
            config: Some(files[0].clone()),
            runtime_env: Some(files[1].clone()),
            ort_env: Some(files[2].clone()),
            local_bases: vec![dir.join("missing"), dir.join("base")],
            install_base: dir.clone(),
        };
        // Each source is found while set, then unset so that the next one is.
        type Unset = fn(&mut Lookup);
        let order: [(PathBuf, Source, Unset); 3] = [
            (files[0].clone(), Source::Config, |l| l.config = None),
            (files[1].clone(), Source::RuntimeEnv, |l| {
                l.runtime_env = None
            }),
            (files[2].clone(), Source::OrtEnv, |l| l.ort_env = None),
        ];
        for (path, source, unset) in order {
            let what = format!("{source:?}");
            assert_eq!(lookup.resolve().unwrap(), (path, source), "{what}");
            unset(&mut lookup);
        }
        assert_eq!(
            lookup.resolve().unwrap(),
            (capi.join("libonnxruntime.so.1.31.1"), Source::ProjectLocal)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_set_path_that_does_not_exist_is_an_error_not_a_fallback() {
        let dir = scratch("explicit");
        capi_with(&dir, &["libonnxruntime.so"]);
        let lookup = Lookup {
            runtime_env: Some(PathBuf::from("/nonexistent/libonnxruntime.so")),
            local_bases: vec![dir.clone()],
            install_base: dir.clone(),
            ..Lookup::default()
        };
        let err = lookup.resolve().unwrap_err();
        assert!(err.contains("/nonexistent/libonnxruntime.so"), "{err}");
        assert!(err.contains("RUNTIME_ORT_DYLIB"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn local_lookup_prefers_the_pinned_version() {
        let dir = scratch("versions");
        let capi = capi_with(
            &dir,
            &[
                "libonnxruntime.so.1.99.0",
                "libonnxruntime.so.1.31.1",
                "libonnxruntime_providers_shared.so",
            ],
        );
        assert_eq!(find_in(&capi), Some(capi.join("libonnxruntime.so.1.31.1")));
        std::fs::remove_file(capi.join("libonnxruntime.so.1.31.1")).unwrap();
        assert_eq!(find_in(&capi), Some(capi.join("libonnxruntime.so.1.99.0")));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_process_lookup_finds_the_build_install_without_a_baked_path() {
        let lookup = Lookup::from_process(None);
        assert!(
            lookup
                .local_bases
                .contains(&PathBuf::from(BAKED_TARGET_DIR)),
            "the test executable in <target>/release/deps reaches <target>: {:?}",
            lookup.local_bases
        );
        assert_eq!(
            install_bases(Path::new("/opt/rt/libnode_classify.so")),
            [PathBuf::from("/opt/rt"), PathBuf::from("/opt")]
        );
        assert_eq!(
            install_bases(Path::new("/w/target/release/deps/classify-1")),
            [
                PathBuf::from("/w/target/release/deps"),
                PathBuf::from("/w/target/release"),
                PathBuf::from("/w/target")
            ]
        );
        // dladdr finds the file this code is in: here, the test executable.
        let me = plugin_file().expect("dladdr");
        assert_eq!(
            me.canonicalize().unwrap(),
            std::env::current_exe().unwrap().canonicalize().unwrap()
        );
    }
}
