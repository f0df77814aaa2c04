//! Arbitrary bytes as `rostopic echo` text, with default and renamed keys on a turned
//! sensor: no panic, finite points, bounded frames, rising seq (see
//! `node_radar_files::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_radar_files::fuzzing::rostopic_bytes(data);
});
