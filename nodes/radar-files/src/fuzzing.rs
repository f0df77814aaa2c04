//! Entry points of the cargo-fuzz targets in `fuzz/`, also run by a unit test over the
//! regression corpus (`fuzz/corpus/`), so CI exercises it without cargo-fuzz.
//!
//! They panic only if a parser breaks a promise: panicking itself, or producing a frame
//! that does not survive a write → read round trip unchanged.

use crate::config::{ColumnRef, TimestampColumns, TimestampUnit};
use crate::recording::{LineDefaults, ReadOptions, RecordingReader, frame_line, parse_line};
use crate::rostopic::{RostopicOptions, RostopicReader};
use crate::ti_csv::{TiCsvOptions, TiCsvReader};
use runtime_sdk::schemas::PointCloud;
use runtime_sdk::sensor::{Axes, PowerUnits, SensorConfig};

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
    for (input, timestamp) in
        [(data, TimestampColumns::None), (&with_header[..], TimestampColumns::One("timestamp_ms".into()))]
    {
        let mut options = TiCsvOptions { max_points: FUZZ_MAX_POINTS, ..TiCsvOptions::default() };
        options.columns.timestamp = timestamp;
        read_ti(input, options);
    }
}

/// Frames must be bounded, finite and in rising seq order.
fn check_frames(mut next: impl FnMut() -> Option<PointCloud>) {
    let mut last_seq = None;
    while let Some(cloud) = next() {
        assert!(cloud.points.len() <= FUZZ_MAX_POINTS);
        assert!(cloud.points.iter().all(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite())));
        assert!(last_seq.is_none_or(|last| cloud.header.seq > last), "seq must increase");
        last_seq = Some(cloud.header.seq);
    }
}

fn read_ti(input: &[u8], options: TiCsvOptions) {
    let Ok(mut reader) = TiCsvReader::new(input, "fuzz.csv", options) else { return };
    check_frames(|| reader.next_frame().ok().flatten());
    let _ = reader.summary();
}

/// A mounted, turned sensor, so that the transform meets every value.
fn tilted(axes: Axes, power_units: PowerUnits) -> SensorConfig {
    SensorConfig { height: 1.2, yaw: 30.0, pitch: -10.0, roll: 2.0, axes, power_units, ..SensorConfig::default() }
}

/// The TI reader with the column and timestamp options: the first byte picks a header
/// (blank names, split date/time columns, `Abs Time`, indexes, units), the rest is rows.
pub fn ti_csv_columns_bytes(data: &[u8]) {
    let Some((&pick, rows)) = data.split_first() else { return };
    let mut options = TiCsvOptions { max_points: FUZZ_MAX_POINTS, ..TiCsvOptions::default() };
    // `0`…`4` pick the headers in the hand-made corpus.
    let pick = pick.wrapping_sub(b'0');
    let header: &[u8] = match pick % 5 {
        0 => {
            options.sensor = tilted(Axes::Ros, PowerUnits::DbTenths);
            b""
        }
        1 => {
            options.columns.power = ColumnRef::Index(6);
            b"Frame #,# Obj,X,Y,Z,Doppler,,Abs Time\n"
        }
        2 => {
            let c = &mut options.columns;
            [c.frame, c.x, c.y, c.z, c.v, c.power] = [0, 1, 2, 3, 4, 5].map(ColumnRef::Index);
            options.sensor = tilted(Axes::Ti, PowerUnits::Linear);
            b",,,,,,y,m,d,h,m,s\n"
        }
        3 => {
            options.columns.timestamp = TimestampColumns::One(ColumnRef::Index(7));
            options.timestamp_unit =
                [TimestampUnit::S, TimestampUnit::Ms, TimestampUnit::Us, TimestampUnit::Ns][usize::from(pick / 5) % 4];
            b"Frame #,# Obj,X,Y,Z,Doppler,Intensity,t\n"
        }
        _ => {
            let names = ["Year", "Month", "Day", "Hour", "Minute", "Second"];
            options.columns.timestamp = TimestampColumns::Split(Box::new(names.map(ColumnRef::from)));
            b"Frame #,X,Y,Z,Doppler,Intensity,Year,Month,Day,Hour,Minute,Second\n"
        }
    };
    read_ti(&[header, rows].concat(), options);
}

/// `rostopic echo` text, with the default keys and with renamed ones on a turned sensor.
pub fn rostopic_bytes(data: &[u8]) {
    let mut renamed = RostopicOptions { max_points: FUZZ_MAX_POINTS, ..RostopicOptions::default() };
    renamed.fields.power = "bearing".into();
    renamed.fields.v = "header.seq".into();
    renamed.sensor = tilted(Axes::Ros, PowerUnits::Linear);
    for options in [RostopicOptions { max_points: FUZZ_MAX_POINTS, ..RostopicOptions::default() }, renamed] {
        let mut reader = RostopicReader::new(data, "fuzz.txt", options);
        check_frames(|| reader.next_frame().ok().flatten());
        let _ = reader.summary();
    }
}
