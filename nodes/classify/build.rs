//! Installs the ONNX Runtime shared library the node loads at run time, from the PyPI
//! `onnxruntime` wheel, into `<target dir>/onnxruntime` (next to the `release`/`debug`
//! folders), so that a plain `cargo build` gives a working node offline-from-then-on.
//!
//! - Does nothing when `<target dir>/onnxruntime/onnxruntime/capi/libonnxruntime.so*`
//!   exists, when `RUNTIME_ORT_DYLIB` names a library, or when `RUNTIME_NO_ORT_INSTALL=1`.
//! - Otherwise runs `python3 -m pip install --no-deps --target <dir> onnxruntime==VERSION`
//!   (into a temporary folder renamed into place, so concurrent builds cannot leave a half
//!   install behind).
//! - Never fails the build: if pip fails, a `cargo:warning` names the command to run by hand.
//!
//! Bakes `NODE_CLASSIFY_TARGET_DIR` (the folder that holds `onnxruntime/`) into the crate
//! as the last place the node looks for the library.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The version and the library pick the node's lookup uses too.
#[path = "src/ort_files.rs"]
mod ort_files;
use ort_files::{ORT_VERSION, newest_library as find_library};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/ort_files.rs");
    println!("cargo:rerun-if-env-changed=RUNTIME_ORT_DYLIB");
    println!("cargo:rerun-if-env-changed=RUNTIME_NO_ORT_INSTALL");

    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let base = target_base(&out_dir);
    println!(
        "cargo:rustc-env=NODE_CLASSIFY_TARGET_DIR={}",
        base.display()
    );
    copy_models(&out_dir);
    let install_dir = base.join("onnxruntime");
    let capi = install_dir.join("onnxruntime").join("capi");
    // Cargo reruns this script when a watched file changes or is missing: the library once
    // installed (deleting it reinstalls), or after a failed install the file it should have
    // made (the next build retries). Skipped installs watch only the environment.
    let watch = |file: &Path| println!("cargo:rerun-if-changed={}", file.display());

    if let Some(path) = env::var_os("RUNTIME_ORT_DYLIB").filter(|p| !p.is_empty()) {
        let path = PathBuf::from(path);
        if !path.is_file() {
            println!(
                "cargo:warning=RUNTIME_ORT_DYLIB={} does not exist; node-classify will fail to load it",
                path.display()
            );
        }
        return;
    }
    if let Some(found) = find_library(&capi) {
        watch(&found);
        return;
    }
    let command = format!(
        "python3 -m pip install --no-deps --target {} onnxruntime=={ORT_VERSION}",
        install_dir.display()
    );
    if env::var("RUNTIME_NO_ORT_INSTALL").is_ok_and(|v| v == "1") {
        println!(
            "cargo:warning=RUNTIME_NO_ORT_INSTALL=1: not installing ONNX Runtime; the classify node needs it at run time: {command}"
        );
        return;
    }
    if env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os != "linux") {
        println!(
            "cargo:warning=node-classify installs ONNX Runtime automatically on Linux only; set RUNTIME_ORT_DYLIB or the node's `ort_library` to your libonnxruntime"
        );
        return;
    }

    println!(
        "cargo:warning=installing ONNX Runtime {ORT_VERSION} for the classify node (once per target dir): {command}"
    );
    let started = Instant::now();
    match install(&install_dir) {
        Ok(()) => match find_library(&capi) {
            Some(lib) => {
                // Made during this run, the file looks changed to cargo: the next build runs
                // this script once more (quietly: it finds the library), and later builds
                // do not replay these install messages.
                watch(&lib);
                println!(
                    "cargo:warning=installed {} in {:.1} s",
                    lib.display(),
                    started.elapsed().as_secs_f64()
                );
            }
            None => {
                watch(&capi.join(format!("libonnxruntime.so.{ORT_VERSION}")));
                println!(
                    "cargo:warning=pip succeeded but {} holds no libonnxruntime.so*; the classify node will not find ONNX Runtime. Run by hand: {command}",
                    capi.display()
                );
            }
        },
        Err(why) => {
            watch(&capi.join(format!("libonnxruntime.so.{ORT_VERSION}")));
            println!(
                "cargo:warning=could not install ONNX Runtime ({why}); the build goes on (the next build retries), but the classify node needs it at run time. Run by hand: {command}"
            );
        }
    }
}

/// The folder holding the profile folders (`release`, `debug`): `OUT_DIR` is
/// `<base>/<profile>/build/<pkg>-<hash>/out`. With `--target T` it is `target/T`, which is
/// also where `current_exe()/..` of the runtime points.
/// Copies `models/*.onnx` into `<target>/<profile>/models/`, beside the plugin library,
/// so that a copied `target/release` finds its models (src/models_dir.rs). A failure is a
/// warning: the source tree's folder still serves this machine.
fn copy_models(out_dir: &Path) {
    // Read when the script runs, not baked in when it was compiled: cargo reuses a build
    // script compiled in another checkout of the same sources (a worktree sharing this
    // target folder), and its baked path would name that checkout.
    let Some(manifest) = std::env::var_os("CARGO_MANIFEST_DIR") else {
        return;
    };
    let source = Path::new(&manifest).join("models");
    println!("cargo:rerun-if-changed={}", source.display());
    // OUT_DIR is <target>/<profile>/build/<package>-<hash>/out.
    let Some(profile) = out_dir.ancestors().nth(3) else {
        return;
    };
    let dest = profile.join("models");
    let copy = || -> std::io::Result<usize> {
        std::fs::create_dir_all(&dest)?;
        let mut n = 0;
        for entry in std::fs::read_dir(&source)? {
            let path = entry?.path();
            if path.extension().is_some_and(|e| e == "onnx") {
                // Through a temporary name: a runtime reading the old copy never sees half a file.
                let (tmp, to) = (
                    dest.join(".copying"),
                    dest.join(path.file_name().unwrap_or_default()),
                );
                std::fs::copy(&path, &tmp)?;
                std::fs::rename(&tmp, &to)?;
                n += 1;
            }
        }
        Ok(n)
    };
    if let Err(e) = copy() {
        println!(
            "cargo:warning=could not copy {} to {}: {e} (a copied target folder will not find its models)",
            source.display(),
            dest.display()
        );
    }
}

fn target_base(out_dir: &Path) -> PathBuf {
    out_dir
        .ancestors()
        .nth(4)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| out_dir.to_path_buf())
}

fn install(install_dir: &Path) -> Result<(), String> {
    let parent = install_dir.parent().ok_or("install folder has no parent")?;
    std::fs::create_dir_all(parent)
        .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    let staging = parent.join(format!("onnxruntime.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    let output = Command::new("python3")
        .args([
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--disable-pip-version-check",
            "--no-input",
            "--target",
        ])
        .arg(&staging)
        .arg(format!("onnxruntime=={ORT_VERSION}"))
        .output()
        .map_err(|e| format!("cannot run python3: {e}"))?;
    if !output.status.success() {
        let _ = std::fs::remove_dir_all(&staging);
        let stderr = String::from_utf8_lossy(&output.stderr);
        let last: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = last[last.len().saturating_sub(3)..].join(" | ");
        return Err(format!("pip exited with {}: {tail}", output.status));
    }
    // A folder left by an interrupted or broken install would block the rename.
    if install_dir.exists() && find_library(&install_dir.join("onnxruntime/capi")).is_none() {
        let _ = std::fs::remove_dir_all(install_dir);
    }
    match std::fs::rename(&staging, install_dir) {
        Ok(()) => Ok(()),
        // Another build finished first: keep its install.
        Err(_) if find_library(&install_dir.join("onnxruntime/capi")).is_some() => {
            let _ = std::fs::remove_dir_all(&staging);
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            Err(format!(
                "cannot move the install into {}: {e}",
                install_dir.display()
            ))
        }
    }
}
