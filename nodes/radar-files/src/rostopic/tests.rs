//! The rostopic echo reader on small texts.

use super::*;
use crate::test_frames::{read_to_end, seqs_and_sizes};
use runtime_sdk::sensor::{Axes, PowerUnits};
use std::io::Cursor;

/// One block as `rostopic echo` prints it.
fn block(id: u64, secs: u64, nsecs: u64, xyz: [f32; 3], v: f32, power: f32) -> String {
    format!(
        "header: \n  seq: {}\n  stamp: \n    secs: {secs}\n    nsecs: {nsecs}\n  frame_id: \"ti_mmwave\"\n\
         point_id: {id}\nx: {}\ny: {}\nz: {}\nrange: 1.0\nvelocity: {v}\ndoppler_bin: 8\nbearing: -3.5\n\
         intensity: {power}\n---\n",
        1000 + id,
        xyz[0],
        xyz[1],
        xyz[2]
    )
}

/// Blocks have 16 lines: block `i` (from 0) starts on line 16·i + 1.
const BLOCK_LINES: u64 = 16;

/// The reader owns its input, so that tests can pass a text made on the spot.
fn read_all(text: &[u8], options: RostopicOptions) -> (Vec<PointCloud>, RostopicReader<Cursor<Vec<u8>>>) {
    let mut r = RostopicReader::new(Cursor::new(text.to_vec()), "walk.txt", options);
    (read_to_end(|| r.next_frame()), r)
}

/// Two frames: points 0, 1, 2 at t = 5 s, points 0, 1 at t = 5.0333 s.
fn two_frames() -> String {
    let mut text = String::new();
    for (i, id) in [0, 1, 2].into_iter().enumerate() {
        text += &block(id, 5, 100 + i as u64, [2.0, 1.0, 0.5], -0.25, 30.0);
    }
    for id in [0, 1] {
        text += &block(id, 5, 33_333_333 + id, [3.0, -1.0, 0.0], 0.5, 27.5);
    }
    text
}

#[test]
fn blocks_become_frames_in_the_pipeline_frame() {
    let (frames, r) = read_all(two_frames().as_bytes(), RostopicOptions::default());
    assert_eq!(seqs_and_sizes(&frames), [(0, 3), (1, 2)]);
    assert_eq!(frames[0].header, Header { seq: 0, stamp_ns: 5_000_000_100, frame_id: "radar".into() });
    assert_eq!(frames[1].header.stamp_ns, 5_033_333_333);
    // ROS: 2 m ahead, 1 m to the left → x = −1 (left), y = 2 (ahead).
    assert_eq!(frames[0].points[0], Point { x: -1.0, y: 2.0, z: 0.5, v: -0.25, power: 30.0 });
    assert_eq!(frames[1].points[1], Point { x: 1.0, y: 3.0, z: 0.0, v: 0.5, power: 27.5 });
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
    assert_eq!(
        r.summary(),
        "walk.txt: 2 frames read (5 points), 0 blocks skipped; stamps over 0.03 s: mean period 33.3 ms (30.0 fps), \
         steps 33.3–33.3 ms"
    );
    assert!((r.mean_period_ns().unwrap() - 33_333_233.0).abs() < 1.0);
}

#[test]
fn a_point_id_that_does_not_increase_starts_a_frame_even_without_point_0() {
    let mut text = String::new();
    for id in [0, 1, 2, 1, 2, 5, 3] {
        text += &block(id, 1, 0, [1.0, 0.0, 0.0], 0.0, 20.0);
    }
    let (frames, _) = read_all(text.as_bytes(), RostopicOptions::default());
    assert_eq!(seqs_and_sizes(&frames), [(0, 3), (1, 3), (2, 1)]);
}

#[test]
fn a_known_pose_and_power_units_through_the_sensor_block() {
    // A ROS sensor 1.5 m up at x = 1, turned 90° left, tilted 10° down; power in 0.1 dB.
    let options = RostopicOptions {
        sensor: SensorConfig {
            x: 1.0,
            height: 1.5,
            yaw: 90.0,
            pitch: -10.0,
            axes: Axes::Ros,
            power_units: PowerUnits::DbTenths,
            ..SensorConfig::default()
        },
        ..RostopicOptions::default()
    };
    let (frames, _) = read_all(block(0, 1, 0, [3.0, 0.0, 0.0], 0.0, 215.0).as_bytes(), options);
    let p = frames[0].points[0];
    let (c, s) = (3.0 * 10f32.to_radians().cos(), 3.0 * 10f32.to_radians().sin());
    assert!((p.x - (1.0 - c)).abs() < 1e-5 && p.y.abs() < 1e-5 && (p.z - (1.5 - s)).abs() < 1e-5, "{p:?}");
    assert!((p.power - 21.5).abs() < 1e-5);
}

#[test]
fn implausible_power_gives_one_warning() {
    let mut text = String::new();
    for i in 0..600u64 {
        text += &block(i % 20, 1, i, [1.0, 0.0, 0.0], 0.0, 150.0 + (i % 140) as f32);
    }
    let (frames, r) = read_all(text.as_bytes(), RostopicOptions::default());
    assert_eq!(frames.len(), 30);
    let w = r.warnings.shown();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("walk.txt: power values"), "{}", w[0]);
    assert!(w[0].contains("`sensor.power_units: linear`"), "{}", w[0]);
}

#[test]
fn field_names_are_configurable_and_ros2_stamps_are_read() {
    let text = "header:\n  seq: 42\n  stamp:\n    sec: 7\n    nanosec: 5\n  frame_id: radar\npoint_id: 0\nx: 1\ny: 0\nz: 0\n\
                doppler: 0.5\nsnr: 12.5\n---\n";
    let mut options = RostopicOptions::default();
    options.fields.v = "doppler".into();
    options.fields.power = "snr".into();
    let (frames, r) = read_all(text.as_bytes(), options);
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
    assert_eq!(frames[0].header.stamp_ns, 7_000_000_005);
    assert_eq!((frames[0].points[0].v, frames[0].points[0].power), (0.5, 12.5));
    // A nested key is named with dots.
    let mut options = RostopicOptions::default();
    options.fields.power = "header.seq".into();
    options.fields.v = "doppler".into();
    assert_eq!(read_all(text.as_bytes(), options).0[0].points[0].power, 42.0);
}

/// The third of five frame-0-only blocks replaced by `bad`: one warning naming
/// `walk.txt:<line>`, one skipped block under `reason`, the other four points read.
fn assert_block_skipped(bad: &str, reason: &str, line: u64, expected: &str) {
    let good = |i: u64| block(0, 1, i, [1.0, 0.0, 0.0], 0.0, 20.0);
    let text = [good(0), good(1), bad.to_string(), good(3), good(4)].concat();
    let (frames, r) = read_all(text.as_bytes(), RostopicOptions::default());
    assert_eq!(frames.len(), 4, "for {bad}: {:?}", r.warnings.shown());
    assert_eq!(r.skipped_blocks.get(reason), 1, "{:?}", r.warnings.shown());
    let w = r.warnings.shown();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with(&format!("walk.txt:{}: ", 2 * BLOCK_LINES + line)), "{}", w[0]);
    assert!(w[0].ends_with("; point skipped") && w[0].contains(expected), "{} does not contain {expected}", w[0]);
}

#[test]
fn each_kind_of_bad_block_is_one_warning_and_one_skipped_block() {
    let b = block(0, 1, 2, [1.0, 0.0, 0.0], 0.0, 20.0);
    let long = format!("bearing: {}", "9".repeat(MAX_LINE_BYTES));
    // (replaced, by, skip reason, line of the warning in the block, what it says)
    for (from, to, reason, line, expected) in [
        // A key left out.
        ("x: 1\n", "", "missing field", 1, "block has no `x`"),
        ("intensity: 20\n", "", "missing field", 1, "block has no `intensity`"),
        ("    nsecs: 2\n", "", "missing field", 1, "block has no `header.stamp` (secs, nsecs)"),
        // A value that is not a number, or not one of the field's type.
        ("x: 1", "x: abc", "not a number", 8, "`x: abc` is not a number"),
        ("x: 1", "x: 1e39", "non-finite number", 8, "`x: 1e39` is not a finite f32"),
        ("y: 0", "y: nan", "non-finite number", 9, "`y: nan` is not a finite f32"),
        (
            "nsecs: 2",
            "nsecs: 1000000000",
            "bad integer",
            5,
            "`header.stamp.nsecs: 1000000000` is not nanoseconds (0 to 999999999)",
        ),
        ("secs: 1\n", "secs: -1\n", "bad integer", 4, "`header.stamp.secs: -1` is not whole seconds"),
        ("secs: 1\n", "secs: 99999999999999999999\n", "bad integer", 4, "is not whole seconds"),
        ("secs: 1\n", "secs: 18446744074\n", "bad integer", 1, "stamp 18446744074 s is past what"),
        // Lines that are not `key: value` once.
        ("range: 1.0", "this is junk", "junk line", 11, "`this is junk` is not `key: value`"),
        ("range: 1.0", ": 1", "junk line", 11, "`: 1` is not `key: value`"),
        ("range: 1.0", "x: 2", "duplicate key", 11, "`x` given twice in the block"),
        ("point_id: 0", "point_id: zero", "bad integer", 7, "`point_id: zero` is not a point id"),
        ("bearing: -3.5", long.as_str(), "line too long", 14, "line is longer than 65536 bytes"),
    ] {
        assert_block_skipped(&b.replacen(from, to, 1), reason, line, expected);
    }
}

#[test]
fn invalid_utf8_crlf_and_a_truncated_last_block() {
    let mut text = block(0, 1, 0, [1.0, 0.0, 0.0], 0.0, 20.0).replace('\n', "\r\n").into_bytes();
    text.extend_from_slice(b"header:\n  seq: \xff\xfe\n");
    text.extend_from_slice(block(0, 1, 1, [1.0, 0.0, 0.0], 0.0, 20.0).as_bytes());
    // The last block, cut in the middle of a number.
    let cut = block(0, 1, 2, [1.0, 0.0, 0.0], 0.0, 20.0);
    text.extend_from_slice(&cut.as_bytes()[..cut.len() - 8]);
    let (frames, r) = read_all(&text, RostopicOptions::default());
    assert_eq!(frames.len(), 1, "the second block merged with the bad one: {:?}", r.warnings.shown());
    assert_eq!(
        r.warnings.shown(),
        [
            "walk.txt:18: line is not valid UTF-8; point skipped".to_string(),
            "walk.txt:35: last block is incomplete (no `---` after it); point skipped".to_string(),
        ]
    );
    assert_eq!(r.skipped_blocks.total(), 2);
}

#[test]
fn junk_and_empty_input_never_panic_and_frames_of_bad_blocks_only_are_counted() {
    for text in [
        &b""[..],
        b"---\n---\n",
        b"\n\n",
        b"garbage",
        b"a:\n b:\n  c:\n   d:\n    e:\n     f:\n      g:\n       h:\n        i:\n",
    ] {
        let (frames, r) = read_all(text, RostopicOptions::default());
        assert!(frames.is_empty());
        let _ = r.summary();
    }
    // Frame 1's only block is bad but its point id is read: frame 1 is counted, frame 2
    // keeps its own seq.
    let text = [
        block(0, 1, 0, [1.0, 0.0, 0.0], 0.0, 20.0),
        block(0, 1, 0, [1.0, 0.0, 0.0], 0.0, 20.0).replace("y: 0", "y: ?"),
        block(0, 1, 0, [1.0, 0.0, 0.0], 0.0, 20.0),
    ]
    .concat();
    let (frames, r) = read_all(text.as_bytes(), RostopicOptions::default());
    assert_eq!(seqs_and_sizes(&frames), [(0, 1), (2, 1)]);
    assert!(
        r.summary().contains("1 blocks skipped (1 not a number), 1 frames skipped (1 no good point)"),
        "{}",
        r.summary()
    );
}

#[test]
fn a_frame_over_max_points_is_skipped() {
    let mut text = String::new();
    for id in [0, 1, 2, 3, 0] {
        text += &block(id, 1, id, [1.0, 0.0, 0.0], 0.0, 20.0);
    }
    let (frames, r) = read_all(text.as_bytes(), RostopicOptions { max_points: 3, ..RostopicOptions::default() });
    assert_eq!(seqs_and_sizes(&frames), [(1, 1)]);
    assert_eq!(r.warnings.shown(), ["walk.txt:1: frame 0 has 4 points, more than max_points = 3; frame skipped"]);
}
