//! Arbitrary bytes as a recording: no panic, and every frame read survives a write →
//! read round trip unchanged (see `node_radar_files::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_radar_files::fuzzing::recording_bytes(data);
});
