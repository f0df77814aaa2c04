use super::*;

fn cloud(seq: u64, n: usize) -> PointCloud {
    PointCloud {
        header: Header { seq, stamp_ns: seq * 100, frame_id: "radar".into() },
        points: (0..n).map(|i| Point { x: i as f32, y: 1.0, z: 0.5, v: -0.25, power: 12.0 }).collect(),
    }
}

#[test]
fn round_trip_keeps_every_field() {
    let msg = cloud(7, 3);
    let back: PointCloud = decode(&encode(&msg).unwrap()).unwrap();
    assert_eq!(back, msg);
}

#[test]
fn trailing_bytes_are_refused() {
    let mut bytes = encode(&cloud(1, 2)).unwrap();
    bytes.push(0);
    let err = decode::<PointCloud>(&bytes).unwrap_err();
    assert!(matches!(err, CodecError::Trailing { .. }), "{err}");
}

#[test]
fn truncated_payload_is_an_error_not_a_panic() {
    let bytes = encode(&cloud(1, 4)).unwrap();
    for cut in 0..bytes.len() {
        assert!(decode::<PointCloud>(&bytes[..cut]).is_err(), "cut at {cut}");
    }
}

#[test]
fn to_json_checks_name_and_version() {
    let bytes = encode(&cloud(3, 1)).unwrap();
    let json = to_json("PointCloud", 1, &bytes).unwrap();
    assert_eq!(json["header"]["seq"], 3);
    assert!(matches!(to_json("PointCloud", 2, &bytes), Err(CodecError::Version { got: 2, ours: 1, .. })));
    assert!(matches!(to_json("Nope", 1, &bytes), Err(CodecError::UnknownSchema(_))));
}

#[test]
fn schema_names_are_unique() {
    let mut names: Vec<_> = ALL.iter().map(|s| s.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), ALL.len());
    assert!(find("Tracks").is_some() && find("any").is_none());
}

#[test]
fn json_text_keeps_f32_short() {
    let mut msg = cloud(1, 1);
    msg.points[0].x = 0.1;
    let text = to_json_text("PointCloud", 1, &encode(&msg).unwrap()).unwrap();
    assert!(text.contains("\"x\":0.1,"), "{text}");
}
