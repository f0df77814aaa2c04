//! Arbitrary bytes as a whole VLP-16 pcap capture, in every return mode: no panic,
//! finite points within the range limits (see `node_lidar_io::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_lidar_io::fuzzing::pcap_bytes(data);
});
