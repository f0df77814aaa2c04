//! The fuzzers' regression corpus, run as a normal test: every file must go through both
//! parsers without a panic (and the recording round trip must hold).

use crate::fuzzing::{recording_bytes, ti_csv_bytes};
use std::path::PathBuf;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn recording_corpus_parses_without_panic() {
    let files = corpus("recording_line");
    assert!(files.len() >= 12, "only {} corpus files", files.len());
    for (path, bytes) in &files {
        let run = std::panic::catch_unwind(|| recording_bytes(bytes));
        assert!(run.is_ok(), "recording parser panicked on {}", path.display());
    }
}

#[test]
fn ti_csv_corpus_parses_without_panic() {
    let files = corpus("ti_csv");
    assert!(files.len() >= 12, "only {} corpus files", files.len());
    for (path, bytes) in &files {
        let run = std::panic::catch_unwind(|| ti_csv_bytes(bytes));
        assert!(run.is_ok(), "TI CSV parser panicked on {}", path.display());
    }
}

#[test]
fn every_corpus_file_is_also_fed_to_the_other_parser() {
    for (_, bytes) in corpus("recording_line").iter().chain(&corpus("ti_csv")) {
        recording_bytes(bytes);
        ti_csv_bytes(bytes);
    }
}
