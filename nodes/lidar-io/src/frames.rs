//! The frames of a folder (or the one file) that `path` names, in the order they play.

use std::path::{Path, PathBuf};

/// `path` itself if it is a file (whatever its extension); if a folder, its files ending
/// `.{extension}` (any case), sorted by file name — byte order, so unpadded numbers sort
/// as text (`10.bin` before `2.bin`); KITTI's names are zero-padded.
pub fn list(path: &Path, extension: &str) -> Result<Vec<PathBuf>, String> {
    let meta = std::fs::metadata(path)
        .map_err(|e| format!("config.path: cannot read {}: {e}", path.display()))?;
    if meta.is_file() {
        return Ok(vec![path.to_path_buf()]);
    }
    let entries = std::fs::read_dir(path)
        .map_err(|e| format!("config.path: cannot list {}: {e}", path.display()))?;
    let mut files = Vec::new();
    for entry in entries {
        let entry =
            entry.map_err(|e| format!("config.path: cannot list {}: {e}", path.display()))?;
        let file = entry.path();
        let matches = file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case(extension));
        if matches && file.is_file() {
            files.push(file);
        }
    }
    if files.is_empty() {
        return Err(format!(
            "config.path: folder {} has no .{extension} files",
            path.display()
        ));
    }
    files.sort_by(|a, b| a.file_name().cmp(&b.file_name()));
    Ok(files)
}

pub fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_lists_its_matching_files_sorted_and_a_file_is_itself() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["000002.bin", "000000.BIN", "000001.bin", "notes.txt"] {
            std::fs::write(dir.path().join(name), b"").unwrap();
        }
        std::fs::create_dir(dir.path().join("sub.bin")).unwrap();
        let names: Vec<String> = list(dir.path(), "bin")
            .unwrap()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into())
            .collect();
        assert_eq!(names, ["000000.BIN", "000001.bin", "000002.bin"]);
        let one = dir.path().join("notes.txt");
        assert_eq!(list(&one, "bin").unwrap(), std::slice::from_ref(&one));
    }

    #[test]
    fn missing_paths_and_empty_folders_are_errors_naming_them() {
        let dir = tempfile::tempdir().unwrap();
        let err = list(dir.path(), "pcd").unwrap_err();
        assert_eq!(
            err,
            format!(
                "config.path: folder {} has no .pcd files",
                dir.path().display()
            )
        );
        let missing = dir.path().join("nope");
        let err = list(&missing, "pcd").unwrap_err();
        assert!(
            err.starts_with(&format!("config.path: cannot read {}: ", missing.display())),
            "{err}"
        );
    }
}
