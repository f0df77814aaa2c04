//! Arbitrary bytes as a TI data-port stream, in arbitrary read splits, through every
//! layout: no panic, finite points, every byte accounted for, bounded buffer, and the
//! same frames however the stream was split (see `node_ti_mmwave::fuzzing`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    node_ti_mmwave::fuzzing::tlv_stream(data);
});
