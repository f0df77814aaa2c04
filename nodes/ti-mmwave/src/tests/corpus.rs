//! The fuzzer's regression corpus, run as a normal test: every file through every layout,
//! whole, byte by byte and in its own chunks, without a broken promise.

use crate::fuzzing::tlv_stream;
use runtime_sdk::testing::corpus;

#[test]
fn tlv_stream_corpus_decodes_without_a_broken_promise() {
    let files = corpus::files(env!("CARGO_MANIFEST_DIR"), "tlv_stream");
    assert!(files.len() >= 12, "only {} corpus files", files.len());
    for (path, bytes) in &files {
        let run = std::panic::catch_unwind(|| tlv_stream(bytes));
        assert!(run.is_ok(), "the decoder broke a promise on {}", path.display());
    }
}
