//! Arbitrary bytes as one VLP-16 data packet (as is and sized to 1206 bytes), through
//! the packet decoder and the scan decoder: no panic, sane firings, finite points within
//! the range limits (see `node_lidar_io::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_lidar_io::fuzzing::vlp16_packet_bytes(data);
});
