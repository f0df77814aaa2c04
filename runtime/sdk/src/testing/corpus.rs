//! A crate's fuzz regression corpus (`fuzz/corpus/<target>/`), for the tests that run it
//! as normal tests so that CI exercises the fuzz targets without cargo-fuzz.
//!
//! ```ignore
//! for (path, bytes) in corpus::files(env!("CARGO_MANIFEST_DIR"), "pcap") {
//!     assert!(std::panic::catch_unwind(|| pcap_bytes(&bytes)).is_ok(), "{}", path.display());
//! }
//! ```

use std::path::{Path, PathBuf};

/// A fuzz target's entry point: it must not panic, whatever the bytes.
pub type Target = fn(&[u8]);

/// `<crate_dir>/fuzz/corpus/<target>`; `crate_dir` is the crate's `CARGO_MANIFEST_DIR`.
pub fn dir(crate_dir: &str, target: &str) -> PathBuf {
    Path::new(crate_dir).join("fuzz/corpus").join(target)
}

/// The files of `target`'s corpus with their bytes, in path order (so a failure names the
/// same file each run). Panics, naming the folder, when it cannot be read.
pub fn files(crate_dir: &str, target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = dir(crate_dir, target);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| {
            entry
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .path()
        })
        .filter(|p| p.is_file())
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p, bytes)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_read_in_path_order_and_folders_skipped() {
        // No tempfile dependency here: a folder of this process's own, removed after.
        let root = std::env::temp_dir().join(format!("sdk-corpus-test-{}", std::process::id()));
        let crate_dir = root.to_str().unwrap();
        let corpus = dir(crate_dir, "t");
        std::fs::create_dir_all(corpus.join("sub")).unwrap();
        std::fs::write(corpus.join("b"), [2u8]).unwrap();
        std::fs::write(corpus.join("a"), [1u8, 1]).unwrap();
        let read = files(crate_dir, "t");
        std::fs::remove_dir_all(&root).unwrap();
        assert_eq!(
            read,
            [(corpus.join("a"), vec![1, 1]), (corpus.join("b"), vec![2])]
        );
    }

    #[test]
    #[should_panic(expected = "fuzz/corpus/none")]
    fn a_missing_corpus_panics_naming_the_folder() {
        files(env!("CARGO_MANIFEST_DIR"), "none");
    }
}
