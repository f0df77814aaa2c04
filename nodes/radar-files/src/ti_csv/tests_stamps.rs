//! Timestamps, columns by index and the sensor block of TI CSV exports.

use super::tests::plain;
use super::*;
use crate::config::{ColumnRef, TimestampColumns};
use crate::test_frames::read_to_end;
use runtime_sdk::sensor::PowerUnits;
use std::io::Cursor;

const MS: u64 = 1_000_000;

/// The reader owns its input, so that tests can pass a text made on the spot.
fn read_all(text: &str, options: TiCsvOptions) -> (Vec<PointCloud>, TiCsvReader<Cursor<Vec<u8>>>) {
    let mut r = TiCsvReader::new(Cursor::new(text.as_bytes().to_vec()), "cap.csv", options).unwrap();
    (read_to_end(|| r.next_frame()), r)
}

fn stamps(frames: &[PointCloud]) -> Vec<u64> {
    frames.iter().map(|f| f.header.stamp_ns).collect()
}

/// Options as the node's defaults give them (`timestamp: auto`), identity sensor.
fn auto() -> TiCsvOptions {
    TiCsvOptions { sensor: SensorConfig::default(), ..TiCsvOptions::default() }
}

/// `n` frames of two rows each, the time column made by `time(i)`.
fn rows(header: &str, n: u64, time: impl Fn(u64) -> String) -> String {
    let mut text = format!("{header}\n");
    for i in 0..n {
        for _ in 0..2 {
            text += &format!("{},2,0.5,1.8,0.1,0,6,{}\n", 100 + i, time(i));
        }
    }
    text
}

const MARS_HEADER: &str = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,Abs Time";

#[test]
fn fine_abs_time_stamps_frames_in_epoch_seconds() {
    let text = rows(MARS_HEADER, 20, |i| format!("{:.3}", 1_617_100_000.0 + i as f64 * 0.05));
    let (frames, r) = read_all(&text, auto());
    assert_eq!(frames.len(), 20);
    assert_eq!(frames[0].header.stamp_ns, 1_617_100_000_000 * MS);
    assert_eq!(frames[19].header.stamp_ns, 1_617_100_000_950 * MS);
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
    assert!(r.summary().ends_with("; stamps from `Abs Time` (s)"), "{}", r.summary());
}

#[test]
fn coarse_abs_time_falls_back_to_period_ms_and_says_so_once() {
    // MARS: the visualizer printed epoch seconds with 5 digits, equal for minutes.
    let text = rows(MARS_HEADER, 40, |_| "1.6171e+09".into());
    let (frames, r) = read_all(&text, TiCsvOptions { period_ns: 50 * MS, ..auto() });
    assert_eq!(frames.len(), 40, "frames held back while judging are all released, in order");
    assert_eq!(stamps(&frames), (0..40).map(|i| i * 50 * MS).collect::<Vec<_>>());
    assert_eq!(
        r.warnings.shown(),
        ["cap.csv: `Abs Time` has 10^5 s resolution (printed as 1.6171e+09); stamps from period_ms = 50 ms — set \
          config.period_ms to the board's frame period"]
    );
    assert!(r.summary().ends_with("; stamps seq × 50 ms (period_ms)"), "{}", r.summary());

    // A short file is judged at its end.
    let (frames, r) = read_all(&rows(MARS_HEADER, 3, |_| "1.6171e+09".into()), auto());
    assert_eq!(stamps(&frames), [0, 100 * MS, 200 * MS]);
    assert_eq!(r.warnings.shown().len(), 1);

    // Fine printing that does not step with the frames is too coarse as well.
    let (_, r) = read_all(&rows(MARS_HEADER, 20, |i| format!("{}.5", 1_617_100_000 + i / 10)), auto());
    assert!(
        r.warnings.shown()[0].contains("`Abs Time` changes in only 1 of the first 16 frame steps"),
        "{:?}",
        r.warnings.shown()
    );
}

#[test]
fn without_a_timestamp_column_stamps_come_from_period_ms_said_once_at_start() {
    let header = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,other";
    let (frames, r) = read_all(&rows(header, 3, |_| "0".into()), auto());
    assert_eq!(stamps(&frames), [0, 100 * MS, 200 * MS]);
    assert_eq!(
        r.warnings.shown(),
        ["cap.csv: no timestamp column (no `Abs Time`, no year, month, day, hour, minute, second columns); stamps \
          are seq × period_ms = 100 ms — set config.period_ms to the board's frame period, or \
          config.columns.timestamp to the column that holds the time"]
    );
    // Saying `timestamp: none` is knowing it.
    let mut options = auto();
    options.columns.timestamp = TimestampColumns::None;
    let (_, r) = read_all(&rows(header, 3, |_| "0".into()), options);
    assert!(r.warnings.shown().is_empty());
}

#[test]
fn split_date_time_columns_are_combined() {
    let header = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,y,m,d,h,m,s";
    // 2021-03-31 12:34:56.5 UTC, then every 50 ms (over a minute boundary at 12:35).
    let time = |i: u64| {
        let ms = 56_500 + i * 50;
        format!("2021,3,31,12,{},{}.{:03}", 34 + ms / 60_000, ms % 60_000 / 1000, ms % 1000)
    };
    let (frames, r) = read_all(&rows(header, 80, time), auto());
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
    let start = 1_617_194_096_500 * MS;
    assert_eq!(stamps(&frames)[..3], [start, start + 50 * MS, start + 100 * MS]);
    assert_eq!(frames[79].header.stamp_ns, start + 79 * 50 * MS);
    assert!(r.summary().ends_with("; stamps from the time in `y`, `m`, `d`, `h`, `m`, `s`"), "{}", r.summary());

    // Full names in any case; whole seconds are too coarse for frames.
    let header = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,YEAR,Month,day,Hour,Minute,Second";
    let (frames, r) = read_all(&rows(header, 20, |i| format!("2021,3,31,12,0,{}", i / 10)), auto());
    assert_eq!(frames[1].header.stamp_ns, 100 * MS);
    assert_eq!(
        r.warnings.shown(),
        ["cap.csv: the time in `YEAR`, `Month`, `day`, `Hour`, `Minute`, `Second` has 1 s resolution (seconds \
          printed as 0); stamps from period_ms = 100 ms — set config.period_ms to the board's frame period"]
    );

    // Named by the user, and a bad date is a bad row.
    let mut options = auto();
    let names = ["yr", "mo", "dd", "hh", "mi", "ss"].map(ColumnRef::from);
    options.columns.timestamp = TimestampColumns::Split(Box::new(names));
    let header = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,yr,mo,dd,hh,mi,ss";
    let text = rows(header, 2, |i| format!("2021,3,31,12,0,0.{}", 25 + i * 5)) + "102,1,1,1,1,1,1,2021,13,1,0,0,0\n";
    let (frames, r) = read_all(&text, options);
    assert_eq!(frames.len(), 2);
    assert_eq!(
        r.warnings.shown(),
        [
            "cap.csv:6: the time in `yr`, `mo`, `dd`, `hh`, `mi`, `ss`: `2021 13 1 0 0 0` is not a date and time; row skipped"
        ]
    );
}

#[test]
fn a_timestamp_column_by_index_in_the_unit_given() {
    let header = "Frame #,# Obj,X,Y,Z,Doppler,Intensity,";
    for (unit, value, step) in [(TimestampUnit::Us, "1000", 33_333), (TimestampUnit::Ns, "1000000", 33_333_333)] {
        let mut options = auto();
        options.columns.timestamp = TimestampColumns::One(ColumnRef::Index(7));
        options.timestamp_unit = unit;
        let text = rows(header, 20, |i| format!("{}", value.parse::<u64>().unwrap() + i * step));
        let (frames, r) = read_all(&text, options);
        assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
        assert_eq!(frames[0].header.stamp_ns, MS);
        assert_eq!(frames[3].header.stamp_ns, MS + 3 * step * unit.ns());
    }
    // Other columns than `Abs Time` are milliseconds unless told.
    let mut options = auto();
    options.columns.timestamp = "ts".into();
    let (frames, _) = read_all(&rows("Frame #,# Obj,X,Y,Z,Doppler,Intensity,ts", 2, |i| (i * 50).to_string()), options);
    assert_eq!(stamps(&frames), [0, 50 * MS]);
}

const BLANK_POWER: &str = "Frame #,# Obj,X,Y,Z,Doppler,,Abs Time\n\
    925,3,0.35742,1.8652,0.12695,0,6,1.6171e+09\n\
    925,3,0.54395,1.8359,0.26758,0,19,1.6171e+09\n\
    925,3,0.49023,1.8662,0.35742,0,37,1.6171e+09\n\
    926,1,0.49805,1.8975,0.34277,-0.356,54,1.6171e+09\n";

#[test]
fn a_blank_header_name_is_named_by_index_and_the_error_says_so() {
    // The one nameless column is taken as power by default, and the reader says so.
    let (frames, r) = read_all(BLANK_POWER, TiCsvOptions::default());
    assert_eq!(frames.iter().map(|f| f.points.len()).collect::<Vec<_>>(), [3, 1]);
    assert!((frames[0].points[0].power - 10.0 * 6f32.log10()).abs() < 1e-5);
    assert_eq!(
        r.warnings.shown()[0],
        "cap.csv: no column `Intensity`; column 6 has no header name and is read as power (set `columns.power: 6` to say so, or the right column)"
    );
    // Two nameless columns: no guess, the error lists them.
    let two_blank = BLANK_POWER.replacen("# Obj", "", 1);
    let err = TiCsvReader::new(two_blank.as_bytes(), "mars.csv", TiCsvOptions::default()).err().unwrap();
    assert_eq!(
        err,
        "mars.csv: columns.power: `Intensity` not found; the header row has 0 `Frame #`, 1 (no name), 2 `X`, 3 `Y`, \
         4 `Z`, 5 `Doppler`, 6 (no name), 7 `Abs Time`; columns 1, 6 have no header name: set `columns.power` to the \
         index of the one that holds it; set config.columns to the names used or to 0-based indexes"
    );
    let mut options = TiCsvOptions::default();
    options.columns.power = ColumnRef::Index(6);
    let (frames, r) = read_all(BLANK_POWER, options);
    assert_eq!(frames.iter().map(|f| f.points.len()).collect::<Vec<_>>(), [3, 1]);
    // The default `power_units: linear`: 6 → 7.8 dB, 54 → 17.3 dB.
    assert!((frames[0].points[0].power - 10.0 * 6f32.log10()).abs() < 1e-5);
    assert!((frames[1].points[0].power - 10.0 * 54f32.log10()).abs() < 1e-5);
    assert_eq!(r.warnings.shown().len(), 1, "only the Abs Time note: {:?}", r.warnings.shown());

    // A bad value in it is named by its index.
    let mut options = TiCsvOptions::default();
    options.columns.power = ColumnRef::Index(6);
    let (_, r) = read_all(&format!("{BLANK_POWER}927,1,1,1,1,1,lots,1.6171e+09\n"), options);
    assert!(r.warnings.shown().contains(&"cap.csv:6: column 6: `lots` is not a number; row skipped".to_string()));
}

#[test]
fn an_index_may_point_at_a_trailing_blank_name_but_not_past_the_row() {
    let text = "Frame #,X,Y,Z,Doppler,\n1,1,2,3,4,20\n2,1,2,3,4,10\n";
    let mut options = plain();
    options.columns.power = 5.into();
    let (frames, r) = read_all(text, options.clone());
    assert_eq!(frames.iter().map(|f| f.points[0].power).collect::<Vec<_>>(), [20.0, 10.0]);
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());

    options.columns.power = 6.into();
    let err = TiCsvReader::new(text.as_bytes(), "cap.csv", options).err().unwrap();
    assert!(err.starts_with("cap.csv: columns.power: index 6 is past the last column (6 in the header);"), "{err}");
}

#[test]
fn frame_numbers_wrapping_at_16_bits_keep_seq_and_stamps_rising() {
    let mut text = format!("{MARS_HEADER}\n");
    for n in [65533u64, 65534, 65535, 0, 1, 2] {
        text += &format!("{n},1,1,1,1,1,6,1.6171e+09\n");
    }
    let (frames, _) = read_all(&text, auto());
    let seq: Vec<u64> = frames.iter().map(|f| f.header.seq).collect();
    assert_eq!(seq, [0, 1, 2, 3, 4, 5]);
    assert_eq!(stamps(&frames), (0..6).map(|i| i * 100 * MS).collect::<Vec<_>>());
}

#[test]
fn a_point_at_a_known_pose_comes_out_at_the_known_position() {
    // A TI board 1.2 m up, tilted 10° down, at x = 0.5: a point 2 m along its boresight
    // with linear power 100.
    let mut options = plain();
    options.sensor =
        SensorConfig { x: 0.5, height: 1.2, pitch: -10.0, power_units: PowerUnits::Linear, ..SensorConfig::default() };
    let (frames, _) = read_all(&format!("{HEADER}1,1,0,2,0,0.5,100\n"), options);
    let p = frames[0].points[0];
    let (c, s) = (2.0 * 10f32.to_radians().cos(), 2.0 * 10f32.to_radians().sin());
    assert!((p.x - 0.5).abs() < 1e-5 && (p.y - c).abs() < 1e-5 && (p.z - (1.2 - s)).abs() < 1e-5, "{p:?}");
    assert_eq!(p.v, 0.5);
    assert!((p.power - 20.0).abs() < 1e-5, "{}", p.power);
}

const HEADER: &str = "Frame #,# Obj,X,Y,Z,Doppler,Intensity\n";

#[test]
fn implausible_power_for_the_declared_units_gives_one_warning() {
    // Raw intensities 150–290 declared as dB.
    let mut text = HEADER.to_string();
    for i in 0..1500 {
        text += &format!("{},1,1,2,0,0,{}\n", i / 5, 150 + i % 141);
    }
    let (_, r) = read_all(&text, plain());
    let w = r.warnings.shown();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("cap.csv: power values 15"), "{}", w[0]);
    assert!(w[0].contains("set the source's `sensor.power_units: linear`"), "{}", w[0]);
    // The default for TI exports, linear, finds them plausible.
    let options = TiCsvOptions { columns: plain().columns, ..TiCsvOptions::default() };
    assert!(read_all(&text, options).1.warnings.shown().is_empty());
    // A short file is judged at its end.
    let (_, r) = read_all(&format!("{HEADER}1,1,1,2,0,0,200\n"), plain());
    assert_eq!(r.warnings.shown().len(), 1);
}

#[test]
fn a_value_the_transform_takes_past_f32_is_a_bad_row() {
    let mut options = plain();
    options.sensor = SensorConfig { yaw: 45.0, ..SensorConfig::default() };
    let (frames, r) = read_all(&format!("{HEADER}1,1,3e38,3e38,0,0,10\n1,1,1,1,1,1,10\n"), options);
    assert_eq!(frames[0].points.len(), 1);
    assert_eq!(r.warnings.shown(), ["cap.csv:2: `y` is not a finite f32 after the sensor transform; row skipped"]);
}
