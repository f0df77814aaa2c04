use super::*;

fn cloud(seq: u64, n: usize) -> PointCloud {
    PointCloud {
        header: Header {
            seq,
            stamp_ns: seq * 100,
            frame_id: "radar".into(),
        },
        points: (0..n)
            .map(|i| Point {
                x: i as f32,
                y: 1.0,
                z: 0.5,
                v: -0.25,
                power: 12.0,
            })
            .collect(),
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

/// `convert` refuses PointCloud@v2 (naming both versions) and an unknown schema name.
fn assert_checks_name_and_version<T: std::fmt::Debug>(
    convert: impl Fn(&str, u32) -> Result<T, CodecError>,
) {
    assert!(matches!(
        convert("PointCloud", 2),
        Err(CodecError::Version {
            got: 2,
            ours: 1,
            ..
        })
    ));
    assert!(matches!(
        convert("Nope", 1),
        Err(CodecError::UnknownSchema(_))
    ));
}

#[test]
fn to_json_checks_name_and_version() {
    let bytes = encode(&cloud(3, 1)).unwrap();
    let json = to_json("PointCloud", 1, &bytes).unwrap();
    assert_eq!(json["header"]["seq"], 3);
    assert_checks_name_and_version(|name, version| to_json(name, version, &bytes));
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

/// f32 values whose decimal form is easy to get wrong: shortest forms that are not exact,
/// signed zero, the extremes, subnormals, integers past 2^24, and pseudo-random bit patterns.
fn tricky_f32s() -> Vec<f32> {
    let mut v = vec![
        0.1,
        0.2,
        0.3,
        1e-7,
        -1e-7,
        0.0,
        -0.0,
        1.0 / 3.0,
        2.0 / 3.0,
        16_777_217.0,
        1e10,
        -123_456.79,
        f32::MAX,
        f32::MIN,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
        f32::EPSILON,
        1e-45,
        1.4e-45,
        3.4028235e38,
        f32::from_bits(0x006c_e3ee),
        7.038531e-26,
        8.589973e9,
        0.000_012_345_678,
    ];
    let mut state = 0x2545_f491_u32;
    while v.len() < 4000 {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let x = f32::from_bits(state);
        if x.is_finite() {
            v.push(x);
        }
    }
    v
}

fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: u64::MAX - seq,
        frame_id: "radar \"front\" ✓".into(),
    }
}

/// One message of every schema, its float fields taken from `f`, as (name, version, payload).
fn samples(f: &[f32]) -> Vec<(SchemaId, Vec<u8>)> {
    let at = |i: usize| f[i % f.len()];
    let p3 = |i: usize| [at(i), at(i + 1), at(i + 2)];
    let n = f.len();
    let points: Vec<Point> = (0..n)
        .step_by(5)
        .map(|i| Point {
            x: at(i),
            y: at(i + 1),
            z: at(i + 2),
            v: at(i + 3),
            power: at(i + 4),
        })
        .collect();
    let classes = [
        Class::Unknown,
        Class::Noise,
        Class::Human,
        Class::Drone,
        Class::NonHuman,
    ];
    let states = [
        TrackState::Tentative,
        TrackState::Confirmed,
        TrackState::Coasting,
    ];
    let mut out = Vec::new();
    let mut push = |id: SchemaId, bytes: Vec<u8>| out.push((id, bytes));
    push(
        PointCloud::SCHEMA,
        encode(&PointCloud {
            header: header(1),
            points: points.clone(),
        })
        .unwrap(),
    );
    push(
        GroundTruth::SCHEMA,
        encode(&GroundTruth {
            header: header(2),
            scenario: "multi-02".into(),
            objects: (0..n / 9)
                .map(|i| TruthObject {
                    id: i as u32,
                    class: classes[i % 5],
                    position: p3(9 * i),
                    velocity: p3(9 * i + 3),
                    extent: p3(9 * i + 6),
                })
                .collect(),
            point_labels: (0..points.len() as i32).map(|i| i % 7 - 1).collect(),
        })
        .unwrap(),
    );
    push(
        ClusteredCloud::SCHEMA,
        encode(&ClusteredCloud {
            header: header(3),
            labels: (0..points.len() as i32).map(|i| i % 4 - 1).collect(),
            points,
            n_clusters: 3,
            eps: at(7),
        })
        .unwrap(),
    );
    push(
        ClusterFeatures::SCHEMA,
        encode(&ClusterFeatures {
            header: header(4),
            clusters: (0..n / N_FEATURES)
                .map(|i| ClusterFeature {
                    cluster_id: i as i32 - 1,
                    values: std::array::from_fn(|k| at(i * N_FEATURES + k)),
                    centre: p3(i),
                    extent: p3(i + 3),
                })
                .collect(),
            feature_set: if n.is_multiple_of(2) {
                FeatureSet::Paper
            } else {
                FeatureSet::Robust
            },
        })
        .unwrap(),
    );
    push(
        Detections::SCHEMA,
        encode(&Detections {
            header: header(5),
            detections: (0..n / 7)
                .map(|i| Detection {
                    cluster_id: i as i32,
                    class: classes[i % 5],
                    score: at(7 * i),
                    position: p3(7 * i + 1),
                    extent: p3(7 * i + 4),
                })
                .collect(),
        })
        .unwrap(),
    );
    push(
        Tracks::SCHEMA,
        encode(&Tracks {
            header: header(6),
            tracks: (0..n / 9)
                .map(|i| Track {
                    id: i as u32,
                    class: classes[i % 5],
                    state: states[i % 3],
                    position: p3(9 * i),
                    velocity: p3(9 * i + 3),
                    position_std: p3(9 * i + 6),
                    age: i as u32 * 3,
                    hits: i as u32,
                })
                .collect(),
        })
        .unwrap(),
    );
    push(
        Metrics::SCHEMA,
        encode(&Metrics {
            header: header(7),
            label: "eval".into(),
            values: f
                .iter()
                .enumerate()
                .map(|(i, &x)| Metric {
                    name: format!("m/{i}"),
                    value: x as f64 * 1.000_000_1,
                })
                .collect(),
        })
        .unwrap(),
    );
    push(
        ClusterVectors::SCHEMA,
        encode(&ClusterVectors {
            header: header(8),
            names: "xz52x30".into(),
            width: 6,
            clusters: (0..n / 12)
                .map(|i| ClusterVector {
                    cluster_id: i as i32,
                    position: p3(12 * i),
                    extent: p3(12 * i + 3),
                    values: (0..6).map(|k| at(12 * i + 6 + k)).collect(),
                })
                .collect(),
        })
        .unwrap(),
    );
    out
}

#[test]
fn every_schema_round_trips_through_json_text_bit_for_bit() {
    let floats = tricky_f32s();
    let samples = samples(&floats);
    for id in ALL {
        assert!(
            samples.iter().any(|(s, _)| s == id),
            "no sample message of {id}: add one to `samples`"
        );
    }
    for (id, bytes) in &samples {
        let json = to_json_text(id.name, id.version, bytes).unwrap();
        let back =
            from_json_text(id.name, id.version, &json).unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(
            back == *bytes,
            "{id}: JSON → bincode differs from the original payload"
        );
    }
    // The values are really in there: -0.0 keeps its sign, 0.1 stays short.
    let json = to_json_text("PointCloud", 1, &samples[0].1).unwrap();
    assert!(
        json.contains("\"x\":0.1,") && json.contains("-0.0"),
        "{}",
        &json[..200]
    );
}

#[test]
fn from_json_text_checks_name_version_and_fields() {
    let bytes = encode(&cloud(3, 2)).unwrap();
    let json = to_json_text("PointCloud", 1, &bytes).unwrap();
    assert_eq!(from_json_text("PointCloud", 1, &json).unwrap(), bytes);
    assert_checks_name_and_version(|name, version| from_json_text(name, version, &json));
    let err = from_json_text("Tracks", 1, &json).unwrap_err();
    assert!(
        matches!(&err, CodecError::Decode(e) if e.contains("tracks")),
        "{err}"
    );
    assert!(from_json_text("PointCloud", 1, "{\"header\":").is_err());
}

#[test]
fn json_schemas_name_the_top_level_fields() {
    for id in ALL {
        let schema = json_schema(id.name).unwrap();
        assert_eq!(schema["title"], id.name);
        assert_eq!(schema["type"], "object");
        assert_eq!(
            schema["properties"]["header"]["properties"]["stamp_ns"]["type"], "integer",
            "{id}"
        );
    }
    let cloud = json_schema("PointCloud").unwrap();
    assert_eq!(cloud["properties"]["points"]["type"], "array");
    let tracks = json_schema("Tracks").unwrap();
    assert!(tracks["properties"]["tracks"].is_object());
    let clusters = json_schema("ClusteredCloud").unwrap();
    assert_eq!(clusters["properties"]["eps"]["type"], "number");
    assert_eq!(clusters["properties"]["n_clusters"]["type"], "integer");
    assert!(json_schema("Nope").is_none());
}

#[test]
fn metrics_from_rows_name_breakdowns_and_put_the_overall_figures_first() {
    let m = Metrics::from_rows(
        "eval",
        [
            ("human", [("acc", 0.9), ("n", 3.0)]),
            ("all", [("acc", 0.8), ("n", 5.0)]),
        ],
    );
    let names: Vec<&str> = m.values.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["acc", "n", "acc/human", "n/human"]);
    assert_eq!(
        (m.label.as_str(), m.get("acc"), m.get("n/human")),
        ("eval", Some(0.8), Some(3.0))
    );
}

#[test]
fn peek_header_reads_the_header_of_every_registered_schema() {
    let bytes = encode(&cloud(42, 5)).unwrap();
    assert_eq!(peek_header("PointCloud", &bytes).unwrap().seq, 42);
    let tracks = encode(&Tracks {
        header: Header {
            seq: 9,
            ..Default::default()
        },
        tracks: vec![],
    })
    .unwrap();
    assert_eq!(peek_header("Tracks", &tracks).unwrap().seq, 9);
    // The rest of the payload is not read: a cut-off cloud still has its header...
    assert_eq!(
        peek_header("PointCloud", &bytes[..bytes.len() - 3])
            .unwrap()
            .seq,
        42
    );
    // ...but a payload too short for a header, or an unknown schema, is an error.
    assert!(peek_header("PointCloud", &[]).is_err());
    assert!(matches!(
        peek_header("Custom", &bytes),
        Err(CodecError::UnknownSchema(_))
    ));
}

#[test]
fn cluster_vectors_start_with_the_header_and_leave_other_layouts_alone() {
    let msg = ClusterVectors {
        header: Header {
            seq: 77,
            stamp_ns: 5,
            frame_id: "lidar".into(),
        },
        names: "xz52x30".into(),
        width: 2,
        clusters: vec![ClusterVector {
            cluster_id: 3,
            position: [1.0, 2.0, 0.9],
            extent: [0.5, 0.4, 1.8],
            values: vec![0.0, 1.0],
        }],
    };
    let bytes = encode(&msg).unwrap();
    assert_eq!(peek_header("ClusterVectors", &bytes).unwrap().seq, 77);
    assert_eq!(decode::<ClusterVectors>(&bytes).unwrap(), msg);
    // The existing messages keep their bytes: a Detections payload is what it always was
    // (header, then a length-prefixed list), checked against a hand-written encoding.
    let det = Detections {
        header: Header {
            seq: 1,
            stamp_ns: 2,
            frame_id: "r".into(),
        },
        detections: vec![],
    };
    assert_eq!(encode(&det).unwrap(), vec![1, 2, 1, b'r', 0]);
}

#[test]
fn a_payload_claiming_a_huge_string_is_an_error_not_an_allocation() {
    // seq 0, stamp 0, then a frame_id length of 2^40 (varint 0xFD + u64) and nothing else.
    let bytes = [0u8, 0, 0xFD, 0, 0, 0, 0, 0, 1, 0, 0];
    let err = crate::decode::<PointCloud>(&bytes).unwrap_err();
    assert!(
        err.to_string().starts_with("cannot decode message:"),
        "{err}"
    );
    let too_big = PointCloud {
        points: vec![Point::default(); crate::MAX_MESSAGE_BYTES / 5 + 1],
        ..Default::default()
    };
    assert!(crate::encode(&too_big).is_err());
}

#[test]
fn both_feature_sets_keep_the_point_count_at_n_points_index() {
    assert_eq!(FEATURE_NAMES[N_POINTS_INDEX], "n_points");
    assert_eq!(ROBUST_FEATURE_NAMES[N_POINTS_INDEX], "n_points");
}
