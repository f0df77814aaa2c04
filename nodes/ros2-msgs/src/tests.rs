use crate::cdr::{CDR_LE, Reader, Writer};
use crate::{bag, cloud, defs, detections, markers};
use schemas::*;

fn header() -> Header {
    Header {
        seq: 7,
        stamp_ns: 1_700_000_000_123_456_789,
        frame_id: "radar".into(),
    }
}

fn sample_cloud() -> PointCloud {
    PointCloud {
        header: header(),
        points: vec![
            Point {
                x: 1.0,
                y: -2.5,
                z: 0.25,
                v: 0.5,
                power: 12.0,
            },
            Point {
                x: 0.1,
                y: 3.0,
                z: 1.75,
                v: -1.25,
                power: 30.5,
            },
        ],
    }
}

/// A PointCloud2 with any layout: `fields` as (name, offset, datatype), `points` as the
/// raw bytes of each point.
fn raw_cloud(
    fields: &[(&str, u32, u8)],
    bigendian: bool,
    step: u32,
    rows: u32,
    width: u32,
    row_step: u32,
    data: &[u8],
) -> Vec<u8> {
    let mut w = Writer::new();
    w.i32(5);
    w.u32(6);
    w.string("lidar");
    w.u32(rows);
    w.u32(width);
    w.len(fields.len());
    for (name, offset, datatype) in fields {
        w.string(name);
        w.u32(*offset);
        w.u8(*datatype);
        w.u32(1);
    }
    w.bool(bigendian);
    w.u32(step);
    w.u32(row_step);
    w.bytes(data);
    w.bool(true);
    w.finish()
}

#[test]
fn cloud_round_trips_with_header_and_seq() {
    let c = sample_cloud();
    let bytes = cloud::encode(&c).unwrap();
    assert_eq!(bytes[..4], CDR_LE);
    let back = cloud::to_cloud(&bytes, 7).unwrap();
    assert_eq!(back, c);
    let raw = cloud::decode(&bytes, 0).unwrap();
    assert_eq!(
        (raw.height, raw.width, raw.point_step, raw.row_step),
        (1, 2, 20, 40)
    );
    let names: Vec<&str> = raw.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "z", "doppler", "power"]);
    assert!(
        raw.fields
            .iter()
            .all(|f| f.datatype == cloud::FLOAT32 && f.count == 1)
    );
    assert!(raw.is_dense && !raw.is_bigendian);
}

#[test]
fn cloud_layout_is_the_spec_bytes() {
    // Header: sec, nanosec, "ab\0" (len 3); then height at offset 4+4+4+3 → padded to 16.
    let c = PointCloud {
        header: Header {
            seq: 0,
            stamp_ns: 2_000_000_003,
            frame_id: "ab".into(),
        },
        points: vec![],
    };
    let b = cloud::encode(&c).unwrap();
    assert_eq!(b[4..8], 2i32.to_le_bytes());
    assert_eq!(b[8..12], 3u32.to_le_bytes());
    assert_eq!(b[12..16], 3u32.to_le_bytes());
    assert_eq!(&b[16..19], b"ab\0");
    assert_eq!(b[19], 0, "padding to 4 (relative to after the header)");
    assert_eq!(b[20..24], 1u32.to_le_bytes(), "height");
}

#[test]
fn cloud_reads_other_datatypes_byte_orders_and_strides() {
    // x FLOAT64, y INT16, z UINT8, intensity UINT16, velocity INT8; 4 bytes of padding per
    // point, two rows with 3 spare bytes each; big-endian.
    let fields = [
        ("x", 0, cloud::FLOAT64),
        ("y", 8, cloud::INT16),
        ("z", 10, cloud::UINT8),
        ("intensity", 12, cloud::UINT16),
        ("velocity", 14, cloud::INT8),
    ];
    let step = 20;
    let mut data = Vec::new();
    for row in 0..2 {
        for col in 0..2 {
            let mut p = vec![0u8; step];
            let i = (row * 2 + col) as i16;
            p[0..8].copy_from_slice(&(1.5 + i as f64).to_be_bytes());
            p[8..10].copy_from_slice(&(-3 - i).to_be_bytes());
            p[10] = 200;
            p[12..14].copy_from_slice(&(1000u16 + i as u16).to_be_bytes());
            p[14] = (-2i8) as u8;
            data.extend(p);
        }
        data.extend([9, 9, 9]);
    }
    let bytes = raw_cloud(&fields, true, step as u32, 2, 2, 43, &data);
    let c = cloud::to_cloud(&bytes, 3).unwrap();
    assert_eq!(
        c.header,
        Header {
            seq: 3,
            stamp_ns: 5_000_000_006,
            frame_id: "lidar".into()
        }
    );
    assert_eq!(c.points.len(), 4);
    assert_eq!(
        c.points[3],
        Point {
            x: 4.5,
            y: -6.0,
            z: 200.0,
            v: -2.0,
            power: 1003.0
        }
    );
}

#[test]
fn cloud_without_doppler_or_power_reads_zeros_and_uint32_int32_work() {
    let fields = [
        ("x", 0, cloud::INT32),
        ("y", 4, cloud::UINT32),
        ("z", 8, cloud::FLOAT32),
    ];
    let mut data = Vec::new();
    data.extend((-4i32).to_le_bytes());
    data.extend(7u32.to_le_bytes());
    data.extend(0.5f32.to_le_bytes());
    let c = cloud::to_cloud(&raw_cloud(&fields, false, 12, 1, 1, 12, &data), 0).unwrap();
    assert_eq!(
        c.points,
        [Point {
            x: -4.0,
            y: 7.0,
            z: 0.5,
            v: 0.0,
            power: 0.0
        }]
    );
}

#[test]
fn cloud_errors_name_what_is_wrong() {
    let xyz = [
        ("x", 0, cloud::FLOAT32),
        ("y", 4, cloud::FLOAT32),
        ("z", 8, cloud::FLOAT32),
    ];
    let data = vec![0u8; 12];
    let err = |bytes: Vec<u8>| cloud::to_cloud(&bytes, 0).unwrap_err();
    let e = err(raw_cloud(&xyz[..2], false, 12, 1, 1, 12, &data));
    assert!(e.contains("no field `z`") && e.contains("x, y"), "{e}");
    let e = err(raw_cloud(&xyz, false, 8, 1, 1, 8, &data));
    assert!(
        e.contains("field `z` (FLOAT32 at offset 8) ends at byte 12") && e.contains("point_step 8"),
        "{e}"
    );
    let e = err(raw_cloud(
        &[xyz[0], xyz[1], ("z", 8, 9)],
        false,
        12,
        1,
        1,
        12,
        &data,
    ));
    assert!(e.contains("field `z` has datatype 9"), "{e}");
    let e = err(raw_cloud(&xyz, false, 12, 1, 2, 12, &data));
    assert!(
        e.contains("row_step 12 is less than width 2 × point_step 12"),
        "{e}"
    );
    let e = err(raw_cloud(&xyz, false, 12, 2, 1, 12, &data));
    assert!(
        e.contains("data holds 12 bytes, less than height 2 × row_step 12"),
        "{e}"
    );
    let e = err(raw_cloud(
        &[xyz[0], xyz[1], xyz[2], ("power", 10, cloud::FLOAT64)],
        false,
        12,
        1,
        1,
        12,
        &data,
    ));
    assert!(e.contains("field `power` (FLOAT64 at offset 10)"), "{e}");
}

#[test]
fn every_truncation_of_a_cloud_is_an_error_naming_a_field() {
    let bytes = cloud::encode(&sample_cloud()).unwrap();
    for n in 0..bytes.len() {
        let e = cloud::to_cloud(&bytes[..n], 0).unwrap_err();
        assert!(e.contains("at byte"), "{n}: {e}");
        if n >= 4 {
            assert!(e.contains('`'), "{n}: names no field: {e}");
        }
    }
}

#[test]
fn bad_cdr_headers_strings_and_counts_are_errors() {
    let e = cloud::to_cloud(&[0x00, 0x07, 0, 0, 0, 0, 0, 0], 0).unwrap_err();
    assert!(e.contains("encapsulation 00 07 is not plain CDR"), "{e}");
    let mut b = cloud::encode(&sample_cloud()).unwrap();
    // frame_id length: 6 ("radar\0") at offset 12; claim 0, then a missing NUL.
    b[12..16].copy_from_slice(&0u32.to_le_bytes());
    assert!(
        cloud::to_cloud(&b, 0)
            .unwrap_err()
            .contains("`header.frame_id` (string) has length 0")
    );
    let mut b = cloud::encode(&sample_cloud()).unwrap();
    b[21] = b'x';
    assert!(
        cloud::to_cloud(&b, 0)
            .unwrap_err()
            .contains("does not end with a NUL")
    );
    let mut b = cloud::encode(&sample_cloud()).unwrap();
    // fields count at 32: a huge count is refused before allocating.
    b[32..36].copy_from_slice(&u32::MAX.to_le_bytes());
    let e = cloud::to_cloud(&b, 0).unwrap_err();
    assert!(e.contains("`fields` claims 4294967295 elements"), "{e}");
    let mut b = cloud::encode(&sample_cloud()).unwrap();
    let last = b.len() - 1;
    b[last] = 2;
    assert!(
        cloud::to_cloud(&b, 0)
            .unwrap_err()
            .contains("`is_dense` (bool) is 2")
    );
}

#[test]
fn big_endian_cdr_is_read() {
    let mut w = Vec::from([0x00, 0x00, 0, 0]);
    w.extend(5i32.to_be_bytes());
    w.extend(6u32.to_be_bytes());
    w.extend(1u32.to_be_bytes());
    w.push(0);
    let mut r = Reader::new(&w).unwrap();
    assert_eq!((r.i32("a").unwrap(), r.u32("b").unwrap()), (5, 6));
    assert_eq!(r.string("c").unwrap(), "");
}

#[test]
fn stamps_past_2038_and_negative_seconds_are_errors() {
    let mut c = sample_cloud();
    c.header.stamp_ns = (i32::MAX as u64 + 1) * 1_000_000_000;
    assert!(cloud::encode(&c).unwrap_err().0.contains("past 2038"));
    let mut b = cloud::encode(&sample_cloud()).unwrap();
    b[4..8].copy_from_slice(&(-1i32).to_le_bytes());
    assert!(
        cloud::to_cloud(&b, 0)
            .unwrap_err()
            .contains("header.stamp.sec is -1")
    );
}

#[test]
fn markers_and_detections_encode_and_refuse_ids_beyond_int32() {
    let mut t = Tracks {
        header: header(),
        tracks: vec![Track {
            id: 3,
            ..Track::default()
        }],
    };
    let b = markers::encode(&t).unwrap();
    assert_eq!(b[4..8], 3u32.to_le_bytes(), "DELETEALL, sphere, label");
    assert_eq!(b[8..12], 1_700_000_000i32.to_le_bytes());
    t.tracks[0].id = u32::MAX;
    assert!(
        markers::encode(&t)
            .unwrap_err()
            .0
            .contains("track id 4294967295")
    );
    let d = Detections {
        header: header(),
        detections: vec![Detection::default()],
    };
    assert_eq!(detections::encode(&d).unwrap()[..4], CDR_LE);
}

#[test]
fn definitions_are_complete_and_delimited() {
    assert_eq!(defs::missing_dependencies(), []);
    assert_eq!(defs::DELIMITER.len(), 80);
    for ty in [cloud::TYPE, markers::TYPE, detections::TYPE] {
        let text = defs::ros2msg(ty).unwrap();
        let sections = text.matches(&format!("{}\nMSG: ", defs::DELIMITER)).count();
        assert!(sections >= 2, "{ty}");
    }
    let pc2 = defs::ros2msg(cloud::TYPE).unwrap();
    assert!(pc2.starts_with("std_msgs/Header header\n"));
    // Each dependency once, depth first.
    let msgs: Vec<&str> = pc2
        .lines()
        .filter_map(|l| l.strip_prefix("MSG: "))
        .collect();
    assert_eq!(
        msgs,
        [
            "std_msgs/msg/Header",
            "builtin_interfaces/msg/Time",
            "sensor_msgs/msg/PointField"
        ]
    );
    assert!(defs::ros2msg("std_msgs/msg/String").is_none());
    assert!(defs::all().count() > 10);
}

#[test]
fn topics_are_ros_names() {
    assert_eq!(bag::topic("source/cloud"), "/source/cloud");
    assert_eq!(bag::topic("my-radar/3d"), "/my_radar/_3d");
    assert_eq!(bag::topic(""), "/_");
}

#[test]
fn to_cdr_dispatches_and_refuses_other_schemas_and_versions() {
    let payload = encode(&sample_cloud()).unwrap();
    assert_eq!(
        bag::to_cdr("PointCloud", 1, &payload).unwrap(),
        cloud::encode(&sample_cloud()).unwrap()
    );
    assert!(
        bag::to_cdr("PointCloud", 2, &payload)
            .unwrap_err()
            .contains("PointCloud@v2")
    );
    assert!(
        bag::to_cdr("GroundTruth", 1, &payload)
            .unwrap_err()
            .contains("no ROS 2 message")
    );
    assert!(bag::to_cdr("PointCloud", 1, &payload[..3]).is_err());
    for s in bag::supported() {
        assert!(defs::ros2msg(bag::ros2_type(s).unwrap()).is_some());
    }
}
