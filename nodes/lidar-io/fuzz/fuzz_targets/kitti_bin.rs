//! Arbitrary bytes as a KITTI .bin frame: no panic, one finite point per 16 bytes (see
//! `node_lidar_io::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_lidar_io::fuzzing::kitti_bytes(data);
});
