//! The real recordings and captures in `../shared/data` beside the workspace (not in the
//! repository): tests that read them skip where they are missing, unless
//! `RUNTIME_REQUIRE_SHARED_DATA` is set (CI sets it when `../shared/data` exists, so that
//! a wrong path cannot pass as a skip).

use std::path::{Path, PathBuf};

/// `path` if `present(path)`; otherwise `None` with `skipped: <path> <missing>` on stderr,
/// or a panic when `RUNTIME_REQUIRE_SHARED_DATA` is set.
pub fn present_or_skip(
    path: PathBuf,
    present: fn(&Path) -> bool,
    missing: &str,
) -> Option<PathBuf> {
    if present(&path) {
        return Some(path);
    }
    assert!(
        std::env::var_os("RUNTIME_REQUIRE_SHARED_DATA").is_none(),
        "RUNTIME_REQUIRE_SHARED_DATA is set but {} is missing",
        path.display()
    );
    eprintln!("skipped: {} {missing}", path.display());
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_present_path_is_returned_and_a_missing_one_skips() {
        let dir = std::env::temp_dir();
        assert_eq!(
            present_or_skip(dir.clone(), Path::is_dir, "is missing"),
            Some(dir.clone())
        );
        if std::env::var_os("RUNTIME_REQUIRE_SHARED_DATA").is_none() {
            let absent = dir.join("runtime-sdk-no-such-shared-data");
            assert_eq!(present_or_skip(absent, Path::is_file, "not found"), None);
        }
    }
}
