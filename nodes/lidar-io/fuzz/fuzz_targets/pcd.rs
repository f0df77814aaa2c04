//! Arbitrary bytes as a PCD file: no panic (pcd-rs included), finite points (see
//! `node_lidar_io::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_lidar_io::fuzzing::pcd_bytes(data);
});
