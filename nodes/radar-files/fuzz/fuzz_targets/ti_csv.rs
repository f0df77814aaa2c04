//! Arbitrary bytes as a TI mmWave CSV export, as is and behind a valid header: no panic,
//! finite points, bounded frames, rising seq (see `node_radar_files::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_radar_files::fuzzing::ti_csv_bytes(data);
});
