use super::*;
use pcd_rs::{DataKind, DynRecord, DynWriter, Field, Schema, ValueKind, WriterInit};

const ASCII: &str = "# .PCD v0.7 - Point Cloud Data file format
VERSION 0.7
FIELDS x y z intensity
SIZE 4 4 4 1
TYPE F F F U
COUNT 1 1 1 1
WIDTH 3
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 3
DATA ascii
1.5 2 -3 200
nan nan nan 0
-0.25 0 7 5
";

fn point(x: f32, y: f32, z: f32, power: f32) -> Point {
    Point {
        x,
        y,
        z,
        v: 0.0,
        power,
    }
}

#[test]
fn ascii_points_with_intensity_and_nan_points_dropped() {
    let frame = decode(ASCII.as_bytes(), "a.pcd").unwrap();
    assert_eq!(
        frame.points,
        [point(1.5, 2.0, -3.0, 200.0), point(-0.25, 0.0, 7.0, 5.0)]
    );
    assert_eq!(frame.dropped_non_finite, 1);
}

/// A file written by pcd-rs (the crate's own writer, for the binary encodings) in
/// `kind`: one record per row, one line high.
pub(crate) fn pcd_file(
    kind: DataKind,
    schema: Vec<(&str, ValueKind, u64)>,
    rows: Vec<Vec<Field>>,
) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.pcd");
    let mut writer: DynWriter<_> = WriterInit {
        width: rows.len() as u64,
        height: 1,
        viewpoint: Default::default(),
        data_kind: kind,
        schema: Some(Schema::from_iter(schema)),
        version: None,
    }
    .create(&path)
    .unwrap();
    for fields in rows {
        writer.push(&DynRecord(fields)).unwrap();
    }
    writer.finish().unwrap();
    std::fs::read(&path).unwrap()
}

/// 300 points: x = i, y = −i, z = 0.5 (as f64), intensity i mod 7 if `with_intensity`.
fn written(kind: DataKind, with_intensity: bool) -> Vec<u8> {
    let mut schema = vec![
        ("x", ValueKind::F32, 1),
        ("y", ValueKind::F32, 1),
        ("z", ValueKind::F64, 1),
    ];
    if with_intensity {
        schema.push(("intensity", ValueKind::F32, 1));
    }
    let rows = (0..300)
        .map(|i| {
            let mut fields = vec![
                Field::F32(vec![i as f32]),
                Field::F32(vec![-(i as f32)]),
                Field::F64(vec![0.5]),
            ];
            if with_intensity {
                fields.push(Field::F32(vec![(i % 7) as f32]));
            }
            fields
        })
        .collect();
    pcd_file(kind, schema, rows)
}

#[test]
fn binary_and_binary_compressed_read_the_same_points() {
    for kind in [
        DataKind::Binary,
        DataKind::BinaryCompressed,
        DataKind::Ascii,
    ] {
        let frame = decode(&written(kind, true), "w.pcd").unwrap();
        assert_eq!(frame.points.len(), 300, "{kind:?}");
        assert_eq!(
            frame.points[299],
            point(299.0, -299.0, 0.5, (299 % 7) as f32),
            "{kind:?}"
        );
    }
    let frame = decode(&written(DataKind::Binary, false), "w.pcd").unwrap();
    assert_eq!(frame.points[3].power, 0.0, "no intensity field: power 0");
}

#[test]
fn a_missing_field_names_the_file_and_fields() {
    let text = ASCII.replace("FIELDS x y z intensity", "FIELDS x y q intensity");
    assert_eq!(
        decode(text.as_bytes(), "b.pcd").unwrap_err(),
        "b.pcd: no field `z` (FIELDS x y q intensity); x, y and z are required"
    );
    let text = ASCII
        .replace("COUNT 1 1 1 1", "COUNT 1 1 1 2")
        .replace("1.5 2 -3 200", "1.5 2 -3 200 1");
    assert_eq!(
        decode(text.as_bytes(), "c.pcd").unwrap_err(),
        "c.pcd: field `intensity` has COUNT 2; one value per point is read"
    );
}

#[test]
fn bad_rows_headers_and_cut_files_are_errors_naming_the_file_and_place() {
    let short_row = ASCII.replace("-0.25 0 7 5", "-0.25 0 7");
    let err = decode(short_row.as_bytes(), "d.pcd").unwrap_err();
    assert_eq!(
        err,
        "d.pcd: point 2 (line 14) of 3: record has 4 fields, but the line has 3 tokens"
    );
    // A value or a header line that does not parse: the error says where.
    for (from, to, name, start) in [
        (
            "-0.25 0 7 5",
            "-0.25 zero 7 5",
            "e.pcd",
            "e.pcd: point 2 (line 14) of 3: ",
        ),
        (
            "TYPE F F F U",
            "TYPE F F F Q",
            "h.pcd",
            "h.pcd: parsing error at line",
        ),
    ] {
        let err = decode(ASCII.replace(from, to).as_bytes(), name).unwrap_err();
        assert!(err.starts_with(start), "{name}: {err}");
    }

    assert_eq!(
        decode(b"hello\n", "f.pcd").unwrap_err(),
        "f.pcd: no DATA line: not a PCD file, or its header is cut"
    );
    assert_eq!(
        decode(b"", "g.pcd").unwrap_err(),
        "g.pcd: no DATA line: not a PCD file, or its header is cut"
    );

    let binary = written(DataKind::Binary, true);
    let err = decode(&binary[..binary.len() - 10], "i.pcd").unwrap_err();
    assert!(err.starts_with("i.pcd: point 299 (byte "), "{err}");

    let compressed = written(DataKind::BinaryCompressed, true);
    let err = decode(&compressed[..compressed.len() - 10], "j.pcd").unwrap_err();
    assert!(err.contains("compressed bytes, but the file has"), "{err}");
    // An uncompressed size that disagrees with POINTS would make pcd-rs index out of range.
    let data_at = scan_header(&compressed).unwrap().data_offset;
    let mut lying = compressed.clone();
    lying[data_at + 4..data_at + 8].copy_from_slice(&100u32.to_le_bytes());
    let err = decode(&lying, "k.pcd").unwrap_err();
    assert!(
        err.ends_with("says 100 uncompressed bytes, but POINTS 300 × 20 bytes per point is 6000"),
        "{err}"
    );
}

#[test]
fn a_panic_inside_pcd_rs_becomes_an_error_naming_the_file() {
    let err = guard_panics("p.pcd", || panic!("index out of bounds")).unwrap_err();
    assert_eq!(
        err,
        "p.pcd: pcd-rs panicked reading it (index out of bounds): a malformed PCD file"
    );
    assert_eq!(
        guard_panics("q.pcd", || Ok(PcdFrame::default())),
        Ok(PcdFrame::default())
    );
}
