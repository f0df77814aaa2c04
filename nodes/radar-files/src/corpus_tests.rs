//! The fuzzers' regression corpus, run as a normal test: every file must go through every
//! parser without a panic (and the recording round trip must hold).

use crate::fuzzing::{recording_bytes, rostopic_bytes, ti_csv_bytes, ti_csv_columns_bytes};
use runtime_sdk::testing::corpus::{self, Target};

/// Every file of `target`'s corpus through `parse`, which must not panic.
fn run(target: &str, parse: Target) {
    let files = corpus::files(env!("CARGO_MANIFEST_DIR"), target);
    assert!(files.len() >= 12, "only {} corpus files", files.len());
    for (path, bytes) in &files {
        let run = std::panic::catch_unwind(|| parse(bytes));
        assert!(run.is_ok(), "{target} panicked on {}", path.display());
    }
}

const TARGETS: [(&str, Target); 4] = [
    ("recording_line", recording_bytes),
    ("ti_csv", ti_csv_bytes),
    ("ti_csv_columns", ti_csv_columns_bytes),
    ("rostopic", rostopic_bytes),
];

#[test]
fn recording_corpus_parses_without_panic() {
    run("recording_line", recording_bytes);
}

#[test]
fn ti_csv_corpus_parses_without_panic() {
    run("ti_csv", ti_csv_bytes);
}

#[test]
fn ti_csv_columns_corpus_parses_without_panic() {
    run("ti_csv_columns", ti_csv_columns_bytes);
}

#[test]
fn rostopic_corpus_parses_without_panic() {
    run("rostopic", rostopic_bytes);
}

#[test]
fn every_corpus_file_is_also_fed_to_the_other_parsers() {
    for (target, _) in TARGETS {
        for (_, bytes) in corpus::files(env!("CARGO_MANIFEST_DIR"), target) {
            TARGETS.iter().for_each(|(_, parse)| parse(&bytes));
        }
    }
}
