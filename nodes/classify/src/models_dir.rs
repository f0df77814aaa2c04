//! Where the named models (`dnn`, `resnet`, …) are found when `models_dir` is not set.
//!
//! A built tree must keep working when it is copied to another host (issue #7's
//! deployment copies `target/release`), where the source tree the path was baked from
//! does not exist. So `build.rs` copies `models/*.onnx` next to the plugin library
//! (`<target>/<profile>/models/`), and the lookup is, first that exists:
//!
//! 1. the environment variable `RUNTIME_MODELS_DIR` (when set it decides: a missing
//!    folder then gives the usual "no such file" error naming it);
//! 2. this crate's `models/` as baked in at compile time (the freshest in a source tree:
//!    `tools/train` writes there);
//! 3. `models/` beside this plugin's own library file (found with `dladdr`).

use std::path::{Path, PathBuf};

/// This crate's `models/` folder at compile time.
pub const BAKED_MODELS_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models");

/// The folder of the named models for this process.
pub fn default_models_dir() -> PathBuf {
    let env = std::env::var_os("RUNTIME_MODELS_DIR")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from);
    let beside = crate::library::plugin_file().and_then(|f| Some(f.parent()?.join("models")));
    pick(env, Path::new(BAKED_MODELS_DIR), beside)
}

/// The lookup order above, on given candidates (tests call it directly).
pub fn pick(env: Option<PathBuf>, baked: &Path, beside_plugin: Option<PathBuf>) -> PathBuf {
    if let Some(dir) = env {
        return dir;
    }
    if baked.is_dir() {
        return baked.to_path_buf();
    }
    match beside_plugin {
        Some(dir) if dir.is_dir() => dir,
        // Neither exists: name the baked folder, which is what a user's tree should have.
        _ => baked.to_path_buf(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn env_then_baked_then_beside_the_plugin() {
        let dir = std::env::temp_dir().join(format!("classify-models-dir-{}", std::process::id()));
        let (baked, beside) = (dir.join("src/models"), dir.join("release/models"));
        std::fs::create_dir_all(&beside).unwrap();
        // A moved tree: the baked source folder is gone, the copy beside the plugin is used.
        assert_eq!(pick(None, &baked, Some(beside.clone())), beside);
        std::fs::create_dir_all(&baked).unwrap();
        assert_eq!(pick(None, &baked, Some(beside.clone())), baked);
        assert_eq!(
            pick(Some(dir.join("mine")), &baked, Some(beside.clone())),
            dir.join("mine")
        );
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            pick(None, &baked, Some(beside)),
            baked,
            "nothing exists: the baked path, for the error"
        );
    }

    #[test]
    fn the_build_copies_the_models_beside_the_plugin_library() {
        // The test executable lives in <target>/<profile>/deps; the plugin in <profile>.
        let exe = std::env::current_exe().unwrap();
        let profile = exe.parent().and_then(Path::parent).unwrap();
        let copied = profile.join("models");
        for name in crate::NAMED_MODELS {
            let file = copied.join(format!("{name}.onnx"));
            let source = Path::new(BAKED_MODELS_DIR).join(format!("{name}.onnx"));
            if source.is_file() {
                assert_eq!(
                    std::fs::read(&file).ok(),
                    std::fs::read(&source).ok(),
                    "{} is a copy of {}",
                    file.display(),
                    source.display()
                );
            }
        }
    }
}
