//! Entry points of the cargo-fuzz targets in `fuzz/`, also run by a unit test over the
//! regression corpus (`fuzz/corpus/`), so CI exercises it without cargo-fuzz.
//!
//! They panic only if a parser breaks a promise: panicking itself, or producing a frame
//! that does not survive a write → read round trip unchanged.

use crate::recording::{LineDefaults, ReadOptions, RecordingReader, frame_line, parse_line};
use crate::ti_csv::{TiCsvOptions, TiCsvReader};

/// Small limits, so that the fuzzer reaches them.
const FUZZ_MAX_POINTS: usize = 64;

/// Reads `data` as a recording; every frame read must be written and read back unchanged.
pub fn recording_bytes(data: &[u8]) {
    let options = ReadOptions { max_points: FUZZ_MAX_POINTS, max_frames: 0, ..ReadOptions::default() };
    let mut reader = RecordingReader::new(data, "fuzz.jsonl", options);
    while let Ok(Some(frame)) = reader.next_frame() {
        let line = match frame_line(&frame.cloud, frame.truth.as_ref()) {
            Ok(line) => line,
            Err(problem) => panic!("a frame the reader accepted cannot be written: {problem}"),
        };
        let defaults = LineDefaults { frame_id: "other", seq: u64::MAX, period_ns: 1, max_points: FUZZ_MAX_POINTS };
        match parse_line(line.as_bytes(), &defaults) {
            Ok(again) => assert_eq!(again, frame, "round trip changed the frame; line: {line}"),
            Err(e) => panic!("a written line does not read back: {e:?}; line: {line}"),
        }
    }
    let _ = reader.summary();
}

/// Reads `data` as a TI CSV export, once as is and once behind a valid header (so that
/// mutations of the rows are explored even when the data has no usable header).
pub fn ti_csv_bytes(data: &[u8]) {
    let header: &[u8] = b"Frame #,# Obj,X,Y,Z,Doppler,Intensity,timestamp_ms\n";
    let with_header = [header, data].concat();
    for (input, timestamp) in [(data, ""), (&with_header[..], "timestamp_ms")] {
        let mut options = TiCsvOptions { max_points: FUZZ_MAX_POINTS, ..TiCsvOptions::default() };
        options.columns.timestamp = timestamp.into();
        let Ok(mut reader) = TiCsvReader::new(input, "fuzz.csv", options) else { continue };
        let mut last_seq = None;
        while let Ok(Some(cloud)) = reader.next_frame() {
            assert!(cloud.points.len() <= FUZZ_MAX_POINTS);
            assert!(cloud.points.iter().all(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite())));
            assert!(last_seq.is_none_or(|last| cloud.header.seq > last), "seq must increase");
            last_seq = Some(cloud.header.seq);
        }
        let _ = reader.summary();
    }
}
