//! Where the named models (`dnn`, `resnet`, …) are found when `models_dir` is not set.
//!
//! Never a path of the build machine: a built tree, or a `runtime dist` folder, must keep
//! working when copied to another host where the source tree does not exist. So
//! `build.rs` copies `models/*.onnx` next to the plugin library
//! (`<target>/<profile>/models/`), `runtime dist` copies that folder beside the libraries
//! it collects, and a named model `<name>` is `<name>.onnx` in the first of these folders
//! that holds it:
//!
//! 1. the environment variable `RUNTIME_MODELS_DIR`, when set (it then decides alone: a
//!    missing file gives the usual "no such file" error naming it);
//! 2. `models/` beside this plugin's own library file (found with `dladdr`); for a test
//!    or example executable, which cargo puts in `<profile>/deps/`, `<profile>/models/`;
//! 3. each folder of the environment variable `RUNTIME_MODEL_PATH` (a `:`-separated
//!    list, like `PATH`).
//!
//! After `tools/train` writes a model into `nodes/classify/models/`, the next `cargo
//! build` (or the runtime's own rebuild of stale node crates) copies it beside the library.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// A config's `model:` as a path: one of the `named` models is `<models_dir>/<name>.onnx`,
/// or, without `models_dir`, where [`named_model`] finds it; anything else is a path.
pub fn model_path(model: &str, models_dir: Option<&str>, named: &[&str]) -> PathBuf {
    if named.contains(&model) {
        match models_dir {
            Some(dir) => PathBuf::from(dir).join(format!("{model}.onnx")),
            None => named_model(model),
        }
    } else {
        PathBuf::from(model)
    }
}

/// `<name>.onnx` as this process finds it (see the module docs).
pub fn named_model(name: &str) -> PathBuf {
    let beside = crate::library::plugin_file()
        .and_then(|f| f.parent().map(Path::to_path_buf))
        .map(|dir| beside_library(&dir))
        .unwrap_or_default();
    locate(
        &format!("{name}.onnx"),
        std::env::var_os("RUNTIME_MODELS_DIR").filter(|v| !v.is_empty()),
        beside,
        std::env::var_os("RUNTIME_MODEL_PATH"),
    )
}

/// The `models/` folders that may sit beside a library in `dir`.
pub fn beside_library(dir: &Path) -> Vec<PathBuf> {
    let mut folders = vec![dir.join("models")];
    if dir.file_name().is_some_and(|n| n == "deps")
        && let Some(profile) = dir.parent()
    {
        folders.push(profile.join("models"));
    }
    folders
}

/// The lookup order above, on given candidates (tests call it directly). When no folder
/// holds `file`, the first candidate's path, which the load error then names.
pub fn locate(
    file: &str,
    override_dir: Option<OsString>,
    beside: Vec<PathBuf>,
    search_path: Option<OsString>,
) -> PathBuf {
    if let Some(dir) = override_dir {
        return PathBuf::from(dir).join(file);
    }
    let searched: Vec<PathBuf> = search_path
        .map(|v| {
            std::env::split_paths(&v)
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        })
        .unwrap_or_default();
    let candidates: Vec<PathBuf> = beside
        .into_iter()
        .chain(searched)
        .map(|dir| dir.join(file))
        .collect();
    candidates
        .iter()
        .find(|p| p.is_file())
        .or(candidates.first())
        .cloned()
        .unwrap_or_else(|| PathBuf::from("models").join(file))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn override_then_beside_the_library_then_the_search_path() {
        let dir = tempfile::tempdir().unwrap();
        let (beside, mine, other) = (
            dir.path().join("release/models"),
            dir.path().join("mine"),
            dir.path().join("other"),
        );
        for d in [&beside, &mine, &other] {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(other.join("dnn.onnx"), b"x").unwrap();
        let path = || Some(std::env::join_paths([&mine, &other]).unwrap());
        // Only on the search path: its second folder.
        assert_eq!(
            locate("dnn.onnx", None, vec![beside.clone()], path()),
            other.join("dnn.onnx")
        );
        // Beside the library wins over the search path.
        std::fs::write(beside.join("dnn.onnx"), b"x").unwrap();
        assert_eq!(
            locate("dnn.onnx", None, vec![beside.clone()], path()),
            beside.join("dnn.onnx")
        );
        // The override decides, even where it lacks the file.
        assert_eq!(
            locate(
                "dnn.onnx",
                Some(mine.clone().into()),
                vec![beside.clone()],
                path()
            ),
            mine.join("dnn.onnx")
        );
        // Nowhere: the first candidate, for the error.
        assert_eq!(
            locate("lstm.onnx", None, vec![beside.clone()], path()),
            beside.join("lstm.onnx")
        );
    }

    #[test]
    fn a_test_executable_in_deps_looks_in_its_profile_folder() {
        let got = beside_library(Path::new("/t/release/deps"));
        assert_eq!(
            got,
            [
                PathBuf::from("/t/release/deps/models"),
                PathBuf::from("/t/release/models")
            ]
        );
        assert_eq!(
            beside_library(Path::new("/opt/runtime")),
            [PathBuf::from("/opt/runtime/models")]
        );
    }

    #[test]
    fn the_build_copies_the_models_beside_the_plugin_library() {
        // The test executable lives in <target>/<profile>/deps; the plugin in <profile>.
        let exe = std::env::current_exe().unwrap();
        let profile = exe.parent().and_then(Path::parent).unwrap();
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
        for name in crate::NAMED_MODELS {
            let copied = profile.join("models").join(format!("{name}.onnx"));
            let original = source.join(format!("{name}.onnx"));
            if original.is_file() {
                assert_eq!(
                    std::fs::read(&copied).ok(),
                    std::fs::read(&original).ok(),
                    "{} is a copy of {}",
                    copied.display(),
                    original.display()
                );
                // And this process finds the copy, not the source tree's file.
                if std::env::var_os("RUNTIME_MODELS_DIR").is_none() {
                    assert_eq!(named_model(name), copied);
                }
            }
        }
    }
}
