//! `runtime dist OUT`: one folder that runs anywhere — the runtime binary, every node
//! library on the plugin search path, the files nodes ship beside their libraries
//! (`models/`), the project-local ONNX Runtime, and the graphs with what they reference
//! (`graphs/`, `deploy/`). Nothing in it points back at the build tree: the runtime finds
//! plugins beside itself, `classify` finds its models and ONNX Runtime beside its library.
//! Copy the folder (or `tar czf runtime.tar.gz -C OUT .`) to each host of a graph.

use crate::plugin::{Registry, search_dirs};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// What a dist folder holds, for the summary line.
#[derive(Debug, Default)]
pub struct Contents {
    pub libraries: usize,
    pub kinds: usize,
    pub shipped_files: usize,
    pub onnx_runtime: bool,
    pub folders: Vec<String>,
    pub bytes: u64,
    pub warnings: Vec<String>,
}

impl Contents {
    /// "included", else `missing`: the command's summary and README.txt word the lack
    /// differently (only the README tells how to supply it).
    fn onnx_runtime_or(&self, missing: &'static str) -> &'static str {
        if self.onnx_runtime {
            "included"
        } else {
            missing
        }
    }
}

/// Builds the folder `out` (which must not exist or be empty).
pub fn dist(out: &Path) -> Result<Contents, String> {
    check_empty(out)?;
    let exe = std::env::current_exe()
        .map_err(|e| format!("dist: cannot locate this runtime binary: {e}"))?;
    let workspace = crate::autobuild::detect();
    if let Some(ws) = &workspace
        && std::env::var_os("RUNTIME_NO_BUILD").is_none()
    {
        // A complete folder: every node crate of the workspace, built now if stale.
        let kinds: Vec<&str> = ws
            .crates
            .iter()
            .flat_map(|c| c.kinds.iter().map(String::as_str))
            .collect();
        ws.ensure(&kinds)?;
    }
    std::fs::create_dir_all(out)
        .map_err(|e| format!("dist: cannot create {}: {e}", out.display()))?;
    let mut c = Contents::default();
    let name = exe.file_name().unwrap_or_default();
    c.bytes += copy_file(&exe, &out.join(name))?;

    let registry = Registry::scan(search_dirs());
    c.warnings.extend(registry.problems.iter().cloned());
    let libraries: BTreeSet<PathBuf> = registry.kinds.values().map(|k| k.file.clone()).collect();
    c.kinds = registry.kinds.len();
    for lib in &libraries {
        let to = out.join(lib.file_name().unwrap_or_default());
        if to.exists() {
            c.warnings.push(format!(
                "{} has the name of a library already copied: skipped",
                lib.display()
            ));
            continue;
        }
        c.bytes += copy_file(lib, &to)?;
        c.libraries += 1;
    }
    // Files nodes ship beside their libraries (`classify`'s models/).
    let lib_dirs: BTreeSet<PathBuf> = libraries
        .iter()
        .filter_map(|l| l.parent().map(Path::to_path_buf))
        .collect();
    for dir in &lib_dirs {
        let models = dir.join("models");
        if models.is_dir() {
            let (files, bytes) = copy_tree(&models, &out.join("models"), &mut c.warnings)?;
            c.shipped_files += files;
            c.bytes += bytes;
        }
    }
    c.onnx_runtime = copy_onnx_runtime(&exe, out, &mut c)?;
    // The graphs and the files they refer to (`deploy/` for Zenoh configs and TLS).
    let root = workspace
        .as_ref()
        .map(|w| w.root.clone())
        .or_else(|| exe.parent().map(Path::to_path_buf));
    if let Some(root) = root {
        for folder in ["graphs", "deploy"] {
            let from = root.join(folder);
            if from.is_dir() {
                let (_, bytes) = copy_tree(&from, &out.join(folder), &mut c.warnings)?;
                c.bytes += bytes;
                c.folders.push(folder.to_string());
            }
        }
    }
    std::fs::write(out.join("README.txt"), readme(&c)).map_err(|e| {
        format!(
            "dist: cannot write {}: {e}",
            out.join("README.txt").display()
        )
    })?;
    Ok(c)
}

/// `runtime dist OUT`: pack, then say what went in and how to run it there.
pub fn command(out: &Path) -> Result<std::process::ExitCode, String> {
    let c = dist(out)?;
    for w in &c.warnings {
        tracing::warn!("dist: {w}");
    }
    println!(
        "{}: the runtime, {} node libraries ({} kinds), {} model files, ONNX Runtime {}, {}; {:.1} MB",
        out.display(),
        c.libraries,
        c.kinds,
        c.shipped_files,
        c.onnx_runtime_or("not found"),
        if c.folders.is_empty() {
            "no graphs".to_string()
        } else {
            c.folders.join("/ and ") + "/"
        },
        c.bytes as f64 / 1e6
    );
    println!(
        "run it there: {}/runtime run graphs/indoor.yaml  (ship it: tar czf runtime.tar.gz -C {} .)",
        out.display(),
        out.display()
    );
    Ok(std::process::ExitCode::SUCCESS)
}

fn check_empty(out: &Path) -> Result<(), String> {
    match std::fs::read_dir(out).map(|mut entries| entries.next().is_some()) {
        Ok(true) => Err(format!(
            "dist: {} exists and is not empty; give a new folder (nothing was written)",
            out.display()
        )),
        Ok(false) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) if out.is_file() => Err(format!(
            "dist: {} is a file, not a folder ({e})",
            out.display()
        )),
        Err(e) => Err(format!("dist: cannot read {}: {e}", out.display())),
    }
}

/// `<base>/onnxruntime/onnxruntime/capi/lib*.so*` of the build (`target/`, beside
/// `target/release`) or of this folder (a dist of a dist), into the same layout under `out`.
fn copy_onnx_runtime(exe: &Path, out: &Path, c: &mut Contents) -> Result<bool, String> {
    let capi = |base: &Path| runtime_sdk::layout::onnx_runtime_dir(base);
    let bases: Vec<PathBuf> = exe
        .ancestors()
        .skip(1)
        .take(2)
        .map(Path::to_path_buf)
        .collect();
    let Some(from) = bases.iter().map(|b| capi(b)).find(|d| d.is_dir()) else {
        c.warnings.push(
            "no project-local ONNX Runtime next to this build: `classify` nodes will need RUNTIME_ORT_DYLIB (or `ort_library`) on each host".into(),
        );
        return Ok(false);
    };
    let to = capi(out);
    std::fs::create_dir_all(&to)
        .map_err(|e| format!("dist: cannot create {}: {e}", to.display()))?;
    let entries = std::fs::read_dir(&from)
        .map_err(|e| format!("dist: cannot read {}: {e}", from.display()))?;
    let mut any = false;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with("lib") && name.contains(".so") {
            c.bytes += copy_file(&entry.path(), &to.join(&name))?;
            any = true;
        }
    }
    Ok(any)
}

/// Copies `from` (a file, following links) to `to`, keeping its permissions; returns its size.
fn copy_file(from: &Path, to: &Path) -> Result<u64, String> {
    std::fs::copy(from, to).map_err(|e| {
        format!(
            "dist: cannot copy {} to {}: {e}",
            from.display(),
            to.display()
        )
    })
}

/// Copies the folder `from` into `to` (merging with what is there: a file of the same name
/// and other content is kept and warned about). Returns files copied and bytes.
fn copy_tree(from: &Path, to: &Path, warnings: &mut Vec<String>) -> Result<(usize, u64), String> {
    std::fs::create_dir_all(to)
        .map_err(|e| format!("dist: cannot create {}: {e}", to.display()))?;
    let entries = std::fs::read_dir(from)
        .map_err(|e| format!("dist: cannot read {}: {e}", from.display()))?;
    let (mut files, mut bytes) = (0, 0);
    for entry in entries.flatten() {
        let (path, target) = (entry.path(), to.join(entry.file_name()));
        if path.is_dir() {
            let (f, b) = copy_tree(&path, &target, warnings)?;
            (files, bytes) = (files + f, bytes + b);
        } else if target.exists() {
            if std::fs::read(&path).ok() != std::fs::read(&target).ok() {
                warnings.push(format!(
                    "{} differs from the {} already copied: kept the first",
                    path.display(),
                    target.display()
                ));
            }
        } else {
            bytes += copy_file(&path, &target)?;
            files += 1;
        }
    }
    Ok((files, bytes))
}

fn readme(c: &Contents) -> String {
    format!(
        "runtime, packed by `runtime dist`: {} node libraries ({} node kinds), {} shipped files (models), ONNX Runtime {}.\n\
         \n\
         Run from this folder (or anywhere: the runtime finds its plugins beside itself):\n\
         \n  ./runtime nodes\n  ./runtime run graphs/indoor.yaml\n\
         \n\
         Outputs such as out/indoor.jsonl go to the working directory. Graphs that read\n\
         ../shared/data expect that folder beside the working directory. For a graph over\n\
         several hosts, copy this folder to every host (each process loads every node\n\
         library of the graph) and run `./runtime run G.yaml --host NAME` on each.\n",
        c.libraries,
        c.kinds,
        c.shipped_files,
        c.onnx_runtime_or("not included (set RUNTIME_ORT_DYLIB)")
    )
}
