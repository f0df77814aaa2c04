//! Arbitrary bytes as TI CSV rows behind a header the first byte picks (blank names,
//! columns by index, `Abs Time`, split date/time columns, timestamp units, a turned
//! sensor): no panic, finite points, bounded frames, rising seq (see
//! `node_radar_files::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_radar_files::fuzzing::ti_csv_columns_bytes(data);
});
