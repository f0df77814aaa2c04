//! The fuzzer's regression corpus, run as a normal test: every file through every layout,
//! whole, byte by byte and in its own chunks, without a broken promise.

use crate::fuzzing::tlv_stream;
use std::path::PathBuf;

#[test]
fn tlv_stream_corpus_decodes_without_a_broken_promise() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/tlv_stream");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(files.len() >= 12, "only {} corpus files", files.len());
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let run = std::panic::catch_unwind(|| tlv_stream(&bytes));
        assert!(run.is_ok(), "the decoder broke a promise on {}", path.display());
    }
}
