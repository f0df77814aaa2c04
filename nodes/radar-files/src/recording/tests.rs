use super::*;
use crate::test_frames::read_to_end;
use runtime_sdk::schemas::{Class, GroundTruth, Header, Point, PointCloud, TruthObject};

fn cloud(seq: u64, points: Vec<Point>) -> PointCloud {
    PointCloud { header: Header { seq, stamp_ns: seq * 50_000_000, frame_id: "radar".into() }, points }
}

fn truth_for(cloud: &PointCloud, scenario: &str) -> GroundTruth {
    GroundTruth {
        header: cloud.header.clone(),
        scenario: scenario.into(),
        objects: vec![TruthObject {
            id: 7,
            class: Class::Drone,
            position: [1.1, -2.25, 0.3],
            velocity: [0.1, 0.0, -1e-7],
            extent: [0.4, 0.4, 0.2],
        }],
        point_labels: (0..cloud.points.len() as i32).map(|i| if i % 3 == 0 { -1 } else { 7 }).collect(),
    }
}

/// Tricky but finite f32 values: extremes, subnormals, negative zero, values with no
/// short decimal form.
fn tricky_points() -> Vec<Point> {
    let values = [
        0.1f32,
        1.0 / 3.0,
        -0.0,
        f32::MAX,
        f32::MIN,
        f32::MIN_POSITIVE,
        f32::from_bits(1),
        f32::EPSILON,
        16_777_217.0,
        -123.456_79,
    ];
    values.chunks(5).map(|c| Point { x: c[0], y: c[1], z: c[2], v: c[3], power: c[4] }).collect()
}

fn read_all(text: &[u8], options: ReadOptions) -> (Vec<RecordedFrame>, RecordingReader<&[u8]>) {
    let mut reader = RecordingReader::new(text, "rec.jsonl", options);
    (read_to_end(|| reader.next_frame()), reader)
}

fn written(frames: &[(PointCloud, Option<GroundTruth>)]) -> Vec<u8> {
    let mut writer = RecordingWriter::new(Vec::new(), false);
    for (cloud, truth) in frames {
        writer.write_frame(cloud, truth.as_ref()).unwrap().unwrap();
    }
    writer.get_ref().clone()
}

#[test]
fn frames_with_truth_read_back_exactly() {
    let a = cloud(0, tricky_points());
    let b = cloud(1, vec![]);
    let c = cloud(2, vec![Point { x: 1.5, y: 2.0, z: 0.25, v: -0.75, power: 18.0 }; 4]);
    let frames =
        vec![(a.clone(), Some(truth_for(&a, "walk"))), (b.clone(), None), (c.clone(), Some(truth_for(&c, "")))];
    let bytes = written(&frames);
    let (back, reader) = read_all(&bytes, ReadOptions::default());
    assert_eq!(reader.skipped.total(), 0);
    let expected: Vec<RecordedFrame> =
        frames.into_iter().map(|(cloud, truth)| RecordedFrame { cloud, truth }).collect();
    assert_eq!(back, expected);
    // Bit for bit, not only ==: -0.0 and subnormals survive.
    for (p, q) in back[0].cloud.points.iter().zip(&expected[0].cloud.points) {
        assert_eq!([p.x, p.y, p.z, p.v, p.power].map(f32::to_bits), [q.x, q.y, q.z, q.v, q.power].map(f32::to_bits));
    }
}

#[test]
fn any_finite_f32_reads_back_bit_for_bit() {
    // A cheap deterministic walk over bit patterns across the whole range.
    let mut state = 0x2545_f491_u32;
    let mut values = Vec::new();
    while values.len() < 100_000 {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let v = f32::from_bits(state);
        if v.is_finite() {
            values.push(v);
        }
    }
    let points: Vec<Point> =
        values.chunks(5).map(|c| Point { x: c[0], y: c[1], z: c[2], v: c[3], power: c[4] }).collect();
    let line = frame_line(&cloud(0, points.clone()), None).unwrap();
    let defaults = LineDefaults { frame_id: "radar", seq: 0, period_ns: 1, max_points: 100_000 };
    let back = parse_line(line.as_bytes(), &defaults).unwrap();
    for (p, q) in back.cloud.points.iter().zip(&points) {
        assert_eq!([p.x, p.y, p.z, p.v, p.power].map(f32::to_bits), [q.x, q.y, q.z, q.v, q.power].map(f32::to_bits));
    }
}

#[test]
fn lines_are_written_in_the_documented_form_with_short_numbers() {
    let c = cloud(3, vec![Point { x: 0.1, y: 1.0, z: -2.5, v: 0.0, power: 12.3 }]);
    let t = truth_for(&c, "walk");
    let line = frame_line(&c, Some(&t)).unwrap();
    assert_eq!(
        line,
        r#"{"seq":3,"stamp_ns":150000000,"frame_id":"radar","points":[[0.1,1.0,-2.5,0.0,12.3]],"truth":{"scenario":"walk","objects":[{"id":7,"class":"Drone","position":[1.1,-2.25,0.3],"velocity":[0.1,0.0,-1e-7],"extent":[0.4,0.4,0.2]}],"labels":[-1]}}"#
    );
    assert!(!frame_line(&c, None).unwrap().contains("truth"));
}

#[test]
fn the_writer_refuses_frames_that_would_not_read_back() {
    let nan = cloud(0, vec![Point { y: f32::NAN, ..Point::default() }]);
    let err = frame_line(&nan, None).unwrap_err();
    assert_eq!(err.to_string(), "point 0 y = NaN is not finite (JSON cannot hold NaN or infinity)");
    let c = cloud(0, vec![Point::default(); 2]);
    let mut t = truth_for(&c, "walk");
    t.point_labels.pop();
    assert_eq!(frame_line(&c, Some(&t)).unwrap_err(), FrameProblem::LabelCount { labels: 1, points: 2 });
    let mut writer = RecordingWriter::new(Vec::new(), true);
    assert!(writer.write_frame(&nan, None).unwrap().is_err());
    assert!(writer.get_ref().is_empty(), "nothing written for a refused frame");
}

#[test]
fn missing_seq_stamp_and_frame_id_get_defaults() {
    let text = b"{\"points\":[]}\n{\"seq\":40,\"points\":[]}\n{\"points\":[],\"frame_id\":\"lidar\",\"stamp_ns\":5}\n";
    let options = ReadOptions { frame_id: "radar".into(), period_ns: 1000, ..ReadOptions::default() };
    let (frames, _) = read_all(text, options);
    let headers: Vec<_> = frames.iter().map(|f| f.cloud.header.clone()).collect();
    assert_eq!(
        headers,
        vec![
            Header { seq: 0, stamp_ns: 0, frame_id: "radar".into() },
            Header { seq: 40, stamp_ns: 40_000, frame_id: "radar".into() },
            Header { seq: 2, stamp_ns: 5, frame_id: "lidar".into() },
        ]
    );
}

#[test]
fn blank_lines_crlf_and_unknown_keys_are_fine_and_max_frames_stops() {
    let text = b"\n{\"points\":[[1,2,3,4,5]],\"note\":{\"a\":[1,2]}}\r\n   \n{\"points\":[]}\n{\"points\":[]}\n";
    let (frames, reader) = read_all(text, ReadOptions::default());
    assert_eq!((frames.len(), reader.skipped.total()), (3, 0));
    assert_eq!(frames[0].cloud.points, vec![Point { x: 1.0, y: 2.0, z: 3.0, v: 4.0, power: 5.0 }]);
    let (frames, _) = read_all(text, ReadOptions { max_frames: 2, ..ReadOptions::default() });
    assert_eq!(frames.len(), 2);
}

/// One bad line between two good ones: one warning naming file and line, the frame
/// skipped and counted under `reason`, the frames around it read.
fn assert_skipped(bad: &str, reason: SkipReason, expected_text: &str) {
    let text = format!("{{\"seq\":10,\"points\":[]}}\n{bad}\n{{\"seq\":12,\"points\":[[1,1,1,1,1]]}}\n");
    let (frames, reader) = read_all(text.as_bytes(), ReadOptions::default());
    let seqs: Vec<u64> = frames.iter().map(|f| f.cloud.header.seq).collect();
    assert_eq!(seqs, vec![10, 12], "for {bad:.80}");
    assert_eq!(reader.skipped.get(reason.label()), 1, "{:?} for {bad:.80}", reader.warnings.shown());
    let warnings = reader.warnings.shown();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].starts_with("rec.jsonl:2: "), "{}", warnings[0]);
    assert!(warnings[0].ends_with("; frame skipped"), "{}", warnings[0]);
    assert!(warnings[0].contains(expected_text), "{} does not contain {expected_text}", warnings[0]);
    assert!(reader.summary().contains("2 frames read, 1 skipped"), "{}", reader.summary());
}

#[test]
fn each_kind_of_bad_line_is_one_warning_and_one_skipped_frame() {
    use SkipReason::*;
    assert_skipped(r#"{"seq":11,"points":[[1,2,3,4,5]"#, InvalidJson, "invalid JSON: EOF while parsing");
    assert_skipped("\u{1}\u{2}\u{fffd}junk", InvalidJson, "invalid JSON: expected value (column 1)");
    assert_skipped(r#"{"seq":11,"points":[]} trailing"#, InvalidJson, "trailing characters");
    assert_skipped(
        r#"{"seq":11,"points":[[1,2,3,4,5],[1,2,3,4,5],[1,2,3,4,5],[1,2,3,4]]}"#,
        BadPoint,
        "point 3 has 4 values, expected 5 (x, y, z, v, power)",
    );
    assert_skipped(r#"{"points":[[1,2,3,4,5,6]]}"#, BadPoint, "point 0 has 6 values");
    assert_skipped(
        r#"{"points":[[1,"NaN",3,4,5]]}"#,
        BadPoint,
        r#"string "NaN", expected a finite number for y of point 0"#,
    );
    assert_skipped(r#"{"points":[[1,2,null,4,5]]}"#, BadPoint, "null, expected a finite number for z of point 0");
    assert_skipped(r#"{"points":[{"x":1}]}"#, BadPoint, "expected point 0 as an array");
    assert_skipped(r#"{"points":[[1,2,3,4,1e999]]}"#, NonFinite, "point 0 power: number out of the f32 range");
    assert_skipped(r#"{"points":[[1e39,2,3,4,5]]}"#, NonFinite, "point 0 x: number out of the f32 range");
    assert_skipped(r#"{"seq":1e999,"points":[]}"#, NonFinite, "seq: number out of the f32 range");
    assert_skipped(r#"{"seq":"eleven","points":[]}"#, BadField, r#"invalid type: string "eleven", expected u64"#);
    assert_skipped(r#"{"seq":11}"#, BadField, "missing field `points`");
    assert_skipped(r#"{"points":[],"points":[]}"#, BadField, "duplicate field `points`");
    assert_skipped(r#"[1,2,3]"#, BadField, "expected a frame object");
    assert_skipped(
        r#"{"points":[[1,2,3,4,5]],"truth":{"scenario":"s","objects":[],"labels":[1,2]}}"#,
        LabelCount,
        "truth has 2 labels but the frame has 1 points",
    );
    assert_skipped(r#"{"points":[[1,2,3,4,5]],"truth":{"objects":[]}}"#, LabelCount, "truth has no `labels`");
    assert_skipped(
        r#"{"points":[],"truth":{"objects":[{"id":1,"class":"Cat","position":[0,0,0],"velocity":[0,0,0],"extent":[0,0,0]}],"labels":[]}}"#,
        BadTruth,
        "truth: unknown variant `Cat`",
    );
    assert_skipped(r#"{"points":[],"truth":{"objects":[{"id":1}],"labels":[]}}"#, BadTruth, "missing field `class`");
    let deep = format!(r#"{{"points":{}{}}}"#, "[".repeat(5000), "]".repeat(5000));
    assert_skipped(&deep, BadPoint, "invalid type: sequence, expected a finite number for x of point 0");
}

#[test]
fn deep_nesting_in_an_unknown_key_is_skipped_over_without_recursion() {
    // serde_json ignores unknown values iteratively: no stack to overflow.
    let deep = format!("{{\"points\":[],\"extra\":{}{}}}\n", "[".repeat(100_000), "]".repeat(100_000));
    let (frames, reader) = read_all(deep.as_bytes(), ReadOptions::default());
    assert_eq!((frames.len(), reader.skipped.total()), (1, 0));
}

#[test]
fn a_frame_with_a_million_points_is_refused_by_max_points() {
    let mut line = String::with_capacity(12_000_100);
    line.push_str(r#"{"seq":11,"points":["#);
    for i in 0..1_000_000 {
        line.push_str(if i == 0 { "[0,0,0,0,0]" } else { ",[0,0,0,0,0]" });
    }
    line.push_str("]}");
    assert_skipped(&line, SkipReason::TooManyPoints, "frame has 1000000 points, more than max_points = 100000");
}

#[test]
fn a_line_far_past_the_size_bound_is_skipped_unread() {
    let options = ReadOptions { max_points: 10, ..ReadOptions::default() };
    let limit = options.max_line_bytes();
    let text = format!("{{\"points\":[]}}\n{}\n{{\"points\":[]}}\n", "x".repeat(limit + 10));
    let (frames, reader) = read_all(text.as_bytes(), options);
    assert_eq!(frames.len(), 2);
    assert_eq!(reader.skipped.get(SkipReason::LineTooLong.label()), 1);
    assert!(reader.warnings.shown()[0].starts_with(&format!("rec.jsonl:2: line is {} bytes", limit + 10)));
}

#[test]
fn a_cut_off_last_line_is_reported_as_truncated_but_a_complete_one_is_kept() {
    let text = b"{\"points\":[]}\n{\"points\":[[1,2,3,4";
    let (frames, reader) = read_all(text, ReadOptions::default());
    assert_eq!(frames.len(), 1);
    assert_eq!(reader.skipped.get(SkipReason::Truncated.label()), 1);
    let w = &reader.warnings.shown()[0];
    assert!(w.starts_with("rec.jsonl:2: last line is incomplete (no newline at end of file)"), "{w}");
    assert!(reader.summary().contains("1 frames read, 1 skipped (1 truncated last line)"), "{}", reader.summary());

    let (frames, reader) = read_all(b"{\"points\":[]}\n{\"points\":[]}", ReadOptions::default());
    assert_eq!((frames.len(), reader.skipped.total()), (2, 0));
}

#[test]
fn a_broken_file_shows_twenty_warnings_and_counts_the_rest() {
    let mut text = String::new();
    for _ in 0..50 {
        text.push_str("not json\n{\"points\":[]}\n");
    }
    let (frames, reader) = read_all(text.as_bytes(), ReadOptions::default());
    assert_eq!(frames.len(), 50);
    assert_eq!(reader.warnings.shown().len(), crate::warnings::WARNING_LIMIT);
    assert_eq!(reader.warnings.total(), 50);
    assert!(reader.warnings.shown()[19].starts_with("rec.jsonl:39:"));
    let summary = reader.summary();
    assert!(summary.contains("50 frames read, 50 skipped (50 invalid JSON); 30 more warnings not shown"), "{summary}");
}

#[test]
fn the_reader_reads_a_real_file_line_by_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deep/rec.jsonl");
    let c = cloud(5, tricky_points());
    let mut writer = RecordingWriter::create(&path, true).unwrap();
    writer.write_frame(&c, Some(&truth_for(&c, "walk"))).unwrap().unwrap();
    writer.close().unwrap();
    let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut reader = RecordingReader::new(file, path.display().to_string(), ReadOptions::default());
    let frame = reader.next_frame().unwrap().unwrap();
    assert_eq!(frame.cloud, c);
    assert_eq!(frame.truth.unwrap().scenario, "walk");
    assert!(reader.next_frame().unwrap().is_none());
}

#[test]
fn a_sensor_block_moves_points_and_truth_alike_and_the_identity_keeps_bits() {
    use runtime_sdk::sensor::{Axes, SensorConfig};
    let c = cloud(3, vec![Point { x: 2.0, y: 1.0, z: 0.0, v: -0.5, power: 20.0 }]);
    let mut truth = truth_for(&c, "walk");
    truth.objects[0].position = [2.0, 1.0, 0.0];
    truth.objects[0].velocity = [1.0, 0.0, 0.0];
    truth.objects[0].extent = [0.4, 0.6, 1.8];
    let line = format!("{}\n", frame_line(&c, Some(&truth)).unwrap());
    // A recording made in ROS axes by a sensor 1 m up.
    let sensor = SensorConfig { height: 1.0, axes: Axes::Ros, ..SensorConfig::default() };
    let options = ReadOptions { sensor, ..ReadOptions::default() };
    let mut r = RecordingReader::new(line.as_bytes(), "rec.jsonl", options);
    let frame = r.next_frame().unwrap().unwrap();
    assert_eq!(frame.cloud.points[0], Point { x: -1.0, y: 2.0, z: 1.0, v: -0.5, power: 20.0 });
    let o = &frame.truth.unwrap().objects[0];
    assert_eq!((o.position, o.velocity), ([-1.0, 2.0, 1.0], [0.0, 1.0, 0.0]));
    assert!(o.extent.iter().zip([0.6, 0.4, 1.8]).all(|(a, b)| (a - b).abs() < 1e-6), "{:?}", o.extent);

    let tricky = cloud(0, tricky_points());
    let line = format!("{}\n", frame_line(&tricky, None).unwrap());
    let mut r = RecordingReader::new(line.as_bytes(), "rec.jsonl", ReadOptions::default());
    let again = r.next_frame().unwrap().unwrap().cloud;
    let bits = |c: &PointCloud| {
        c.points.iter().flat_map(|p| [p.x, p.y, p.z, p.v, p.power].map(f32::to_bits)).collect::<Vec<_>>()
    };
    assert_eq!(bits(&again), bits(&tricky));
}
