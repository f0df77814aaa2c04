//! Entry points for the fuzzers (`fuzz/`) and their corpus test: what a foreign publisher
//! can put on a link. Arbitrary bytes go through the envelope decoder and, for a data
//! message, through the decoder of every registered schema (not only the one it names: a
//! publisher can name any). Nothing may panic; what decodes must encode again.

use crate::envelope;
use crate::{ALL, find, peek_header, to_json_text};

/// One link message as a receiver sees it.
pub fn wire_bytes(bytes: &[u8]) {
    let Some((schema, version, payload)) = envelope::decode_data(bytes) else {
        return;
    };
    // What the runtime does with a message that names a registered schema.
    if find(schema).is_some() {
        let _ = peek_header(schema, payload);
        let _ = to_json_text(schema, version, payload);
    }
    for id in ALL {
        let _ = peek_header(id.name, payload);
        if let Ok(json) = to_json_text(id.name, id.version, payload) {
            // JSON has no NaN or infinity: such a message cannot come back, anything else must.
            if !json.contains("null") {
                let again = crate::from_json_text(id.name, id.version, &json);
                assert!(
                    again.is_ok(),
                    "{id}: decoded payload does not encode again: {again:?}"
                );
            }
        }
    }
}

#[cfg(test)]
mod corpus_tests {
    /// The fuzzer's seed corpus, run as a normal test: no file may panic.
    #[test]
    fn wire_corpus_decodes_without_panic() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/wire");
        let files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert!(
            files.len() >= 20,
            "only {} corpus files in {}",
            files.len(),
            dir.display()
        );
        for path in files {
            let bytes = std::fs::read(&path).unwrap();
            let run = std::panic::catch_unwind(|| super::wire_bytes(&bytes));
            assert!(
                run.is_ok(),
                "the wire decoders panicked on {}",
                path.display()
            );
        }
    }
}
