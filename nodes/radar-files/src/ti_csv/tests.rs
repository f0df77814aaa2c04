use super::*;
use crate::config::TimestampColumns;
use crate::test_frames::{read_to_end, seqs_and_sizes};
use runtime_sdk::schemas::{Header, Point};

/// Identity sensor, no timestamps: the rows' values as they are, no start-up note.
pub(super) fn plain() -> TiCsvOptions {
    let mut options = TiCsvOptions { sensor: SensorConfig::default(), ..TiCsvOptions::default() };
    options.columns.timestamp = TimestampColumns::None;
    options
}

const HEADER: &str = "Frame #,# Obj,X,Y,Z,Doppler,Intensity\n";

fn reader(text: &str, options: TiCsvOptions) -> TiCsvReader<&[u8]> {
    TiCsvReader::new(text.as_bytes(), "cap.csv", options).unwrap()
}

fn read_all(text: &str, options: TiCsvOptions) -> (Vec<PointCloud>, TiCsvReader<&[u8]>) {
    let mut r = reader(text, options);
    (read_to_end(|| r.next_frame()), r)
}

#[test]
fn rows_are_grouped_into_frames_by_frame_number() {
    let text =
        format!("{HEADER}1,2,0.5,1.5,0.2,-0.3,12.5\n1,2,0.6,1.6,0.1,-0.2,11\n2,1,1,2,3,4,5\n3,1,-1,-2,-3,-4,6\n");
    let (frames, r) = read_all(&text, plain());
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 2), (1, 1), (2, 1)]);
    assert_eq!(frames[0].points[0], Point { x: 0.5, y: 1.5, z: 0.2, v: -0.3, power: 12.5 });
    assert_eq!(frames[2].header, Header { seq: 2, stamp_ns: 200_000_000, frame_id: "radar".into() });
    assert!(r.warnings.shown().is_empty());
    assert_eq!(r.summary(), "cap.csv: 3 frames read (4 rows), 0 rows skipped; stamps seq × 100 ms (period_ms)");
}

#[test]
fn an_all_zero_row_is_an_empty_frame() {
    let text = format!("{HEADER}1,1,1,2,3,4,5\n2,0,0,0,0,0,0\n3,1,1,2,3,4,5\n4,0,0.0,0,0,0,0\n");
    let (frames, _) = read_all(&text, plain());
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1), (1, 0), (2, 1), (3, 0)]);
}

#[test]
fn seq_follows_frame_numbers_through_gaps_and_keeps_rising_when_they_wrap() {
    let text = format!(
        "{HEADER}65534,1,1,1,1,1,1\n65535,1,1,1,1,1,1\n0,1,1,1,1,1,1\n1,1,1,1,1,1,1\n4,1,1,1,1,1,1\n2,1,1,1,1,1,1\n\
         18446744073709551615,1,1,1,1,1,1\n0,1,1,1,1,1,1\n"
    );
    let (frames, _) = read_all(&text, plain());
    let seq: Vec<u64> = frames.iter().map(|f| f.header.seq).collect();
    // 65534 → 0, 65535 → 1, wrap to 0 → 2, 1 → 3, gap to 4 → 6, down to 2 → 7, a jump
    // too large to be dropped frames → 8, down → 9.
    assert_eq!(seq, vec![0, 1, 2, 3, 6, 7, 8, 9]);
}

#[test]
fn columns_are_renamed_by_config_matched_case_insensitively_and_timestamps_used() {
    let text = "frame , numObj, x ,y,z,VELOCITY,snr,Timestamp_MS\n7,1,1,2,3,4,5,1000\n7,1,1,2,3,4,5,1000\n8,1,1,2,3,4,5,1100.5\n";
    let mut options = plain();
    options.columns.frame = "Frame".into();
    options.columns.v = "velocity".into();
    options.columns.power = "SNR".into();
    options.columns.timestamp = "timestamp_ms".into();
    let (frames, r) = read_all(text, options);
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 2), (1, 1)]);
    assert_eq!(frames[0].header.stamp_ns, 1_000_000_000);
    assert_eq!(frames[1].header.stamp_ns, 1_100_500_000);
    assert_eq!(frames[0].points[0].v, 4.0);
    assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
}

#[test]
fn a_missing_column_names_the_file_the_column_and_the_columns_there_are() {
    let text = "Frame #,# Obj,X,Y,Z,Velocity,SNR\n1,1,1,1,1,1,1\n";
    let err = TiCsvReader::new(text.as_bytes(), "cap.csv", plain()).err().unwrap();
    assert_eq!(
        err,
        "cap.csv: columns.v: `Doppler` not found, columns.power: `Intensity` not found; the header row has \
         0 `Frame #`, 1 `# Obj`, 2 `X`, 3 `Y`, 4 `Z`, 5 `Velocity`, 6 `SNR`; set config.columns to the names used \
         or to 0-based indexes"
    );
    let err = TiCsvReader::new("Frame #;X;Y\n".as_bytes(), "cap.csv", plain()).err().unwrap();
    assert!(err.contains("(only one column: is the delimiter right? it is ',')"), "{err}");
    let err = TiCsvReader::new(&b""[..], "cap.csv", plain()).err().unwrap();
    assert!(err.starts_with("cap.csv: empty file; expected a header row"), "{err}");
}

/// A bad row among good ones: one warning naming file and line, the row skipped and
/// counted under `reason`, the frames around it complete.
fn assert_row_skipped(bad_row: &str, reason: &str, expected_text: &str) {
    let mut options = plain();
    options.columns.timestamp = "ts".into();
    let text = format!(
        "Frame #,# Obj,X,Y,Z,Doppler,Intensity,ts\n1,2,1,1,1,1,1,0\n{bad_row}\n1,2,2,2,2,2,2,0\n2,1,3,3,3,3,3,100\n"
    );
    let (frames, r) = read_all(&text, options);
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 2), (1, 1)], "for {bad_row}");
    assert_eq!(r.skipped_rows.get(reason), 1, "{:?}", r.warnings.shown());
    let w = r.warnings.shown();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("cap.csv:3: "), "{}", w[0]);
    assert!(w[0].ends_with("; row skipped"), "{}", w[0]);
    assert!(w[0].contains(expected_text), "{} does not contain {expected_text}", w[0]);
}

#[test]
fn each_kind_of_bad_row_is_one_warning_and_one_skipped_row() {
    assert_row_skipped("1,2,1,1,1", "wrong field count", "row has 5 fields, the header has 8");
    assert_row_skipped("1,2,1,1,1,1,1,0,9", "wrong field count", "row has 9 fields, the header has 8");
    assert_row_skipped("1,2,1,abc,1,1,1,0", "not a number", "column `Y`: `abc` is not a number");
    assert_row_skipped("1,2,1,1,,1,1,0", "not a number", "column `Z`: `` is not a number");
    assert_row_skipped("1,2,1,1,1,NaN,1,0", "non-finite number", "column `Doppler`: `NaN` is not a finite f32 number");
    assert_row_skipped("1,2,inf,1,1,1,1,0", "non-finite number", "column `X`: `inf` is not a finite");
    assert_row_skipped("1,2,1,1,1,1,1e39,0", "non-finite number", "column `Intensity`: `1e39`");
    assert_row_skipped("-1,2,1,1,1,1,1,0", "bad frame number", "column `Frame #`: `-1` is not a frame number");
    assert_row_skipped("1.5,2,1,1,1,1,1,0", "bad frame number", "`1.5` is not a frame number");
    assert_row_skipped(",,,,,,,", "bad frame number", "column `Frame #`: `` is not a frame number");
    assert_row_skipped("1,2,1,1,1,1,1,yesterday", "bad timestamp", "column `ts`: `yesterday` is not a timestamp");
    assert_row_skipped("1,2,1,1,1,1,1,-5", "bad timestamp", "`-5` is not a timestamp in milliseconds");
    assert_row_skipped("1,2,1,\u{fffd}\u{1},1,1,1,0", "not a number", "is not a number");
}

#[test]
fn invalid_utf8_is_a_bad_row() {
    let mut bytes = format!("{HEADER}1,1,1,1,1,1,1\n").into_bytes();
    bytes.extend_from_slice(b"1,1,\xff\xfe,1,1,1,1\n2,1,1,1,1,1,1\n");
    let mut r = TiCsvReader::new(&bytes[..], "cap.csv", plain()).unwrap();
    let mut frames = Vec::new();
    while let Some(f) = r.next_frame().unwrap() {
        frames.push(f);
    }
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1), (1, 1)]);
    assert_eq!(r.warnings.shown(), ["cap.csv:3: column `X` is not valid UTF-8; row skipped"]);
}

#[test]
fn a_truncated_last_row_is_skipped_and_the_frame_so_far_still_emitted() {
    let text = format!("{HEADER}1,1,1,1,1,1,1\n2,2,1,1,1,1,1\n2,2,1.5,2.");
    let (frames, r) = read_all(&text, plain());
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1), (1, 1)]);
    assert_eq!(r.warnings.shown(), ["cap.csv:4: row has 4 fields, the header has 7; row skipped"]);
    assert_eq!(
        r.summary(),
        "cap.csv: 2 frames read (2 rows), 1 rows skipped (1 wrong field count); stamps seq × 100 ms (period_ms)"
    );
}

#[test]
fn a_frame_over_max_points_is_skipped_with_its_line_range() {
    let mut text = HEADER.to_string();
    for _ in 0..5 {
        text.push_str("1,5,1,1,1,1,1\n");
    }
    text.push_str("2,1,1,1,1,1,1\n");
    let (frames, r) = read_all(&text, TiCsvOptions { max_points: 3, ..plain() });
    assert_eq!(seqs_and_sizes(&frames), vec![(1, 1)]);
    assert_eq!(r.warnings.shown(), ["cap.csv:2-6: frame 1 has 5 points, more than max_points = 3; frame skipped"]);
    assert!(r.summary().contains(", 1 frames skipped (more than max_points);"), "{}", r.summary());
}

#[test]
fn semicolons_bom_crlf_quotes_trailing_delimiters_and_blank_lines_are_accepted() {
    let text = "\u{feff}\"Frame #\";# Obj;X;Y;Z;Doppler;Intensity;\r\n1;1;1,5;1;1;1;1;\r\n\r\n2;1;\"2\";2;2;2;2;\r\n";
    let options = TiCsvOptions { delimiter: b';', ..plain() };
    let (frames, r) = read_all(text, options);
    // "1,5" (decimal comma) is not a number here: that row is reported, not misread.
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1)]);
    assert_eq!(frames[0].points[0].x, 2.0);
    assert_eq!(r.warnings.shown(), ["cap.csv:2: column `X`: `1,5` is not a number; row skipped"]);
}

#[test]
fn a_huge_line_is_cut_reported_and_the_rest_read() {
    let text = format!("{HEADER}1,1,1,1,1,1,1\n1,1,{}\n2,1,1,1,1,1,1\n", "9".repeat(MAX_LINE_BYTES * 3));
    let (frames, r) = read_all(&text, plain());
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1), (1, 1)]);
    assert_eq!(r.warnings.shown(), [format!("cap.csv:3: line is longer than {MAX_LINE_BYTES} bytes; row skipped")]);
}

#[test]
fn an_unbalanced_quote_does_not_swallow_the_file() {
    let text = format!("{HEADER}1,1,\"1,1,1,1,1\n2,1,1,\"a,1,1,1\n2,1,1,1,1,1,1\n3,1,1,1,1,1,1\n");
    let (frames, r) = read_all(&text, plain());
    assert_eq!(seqs_and_sizes(&frames), vec![(0, 1), (1, 1), (2, 1)]);
    assert_eq!(r.warnings.shown(), ["cap.csv:3: column `Y`: `a` is not a number; row skipped"]);
}

#[test]
fn a_header_only_file_has_no_frames() {
    let (frames, r) = read_all(HEADER, plain());
    assert!(frames.is_empty());
    assert_eq!(r.summary(), "cap.csv: 0 frames read (0 rows), 0 rows skipped; stamps seq × 100 ms (period_ms)");
}
