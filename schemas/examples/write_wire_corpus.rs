//! Writes the hand-made seed corpus of the `wire` fuzz target (fuzz/corpus/wire/): valid
//! envelopes of every schema and the broken ones a foreign publisher could send.
//! `cargo run -p schemas --example write_wire_corpus` (the files are committed).

use schemas::envelope::{data, end_of_stream};
use schemas::*;

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/wire");
    std::fs::create_dir_all(&dir)?;
    let header = Header {
        seq: 7,
        stamp_ns: 350_000_000,
        frame_id: "radar".into(),
    };
    let cloud = PointCloud {
        header: header.clone(),
        points: vec![
            Point {
                x: 0.1,
                y: 1.9,
                z: 0.8,
                v: -0.4,
                power: 18.5,
            },
            Point {
                x: -1.0,
                y: 3.0,
                z: 1.2,
                v: 0.0,
                power: 9.0,
            },
        ],
    };
    let truth = GroundTruth {
        header,
        scenario: "walk".into(),
        objects: vec![TruthObject {
            id: 1,
            class: Class::Human,
            position: [0.0, 2.0, 0.9],
            ..Default::default()
        }],
        point_labels: vec![1, -1],
    };
    // An envelope of `schema` around an encoded body, whatever the body really is.
    let framed = |schema: SchemaId, body: &[u8]| data(schema.name, schema.version, body);
    let cloud_body = encode(&cloud).unwrap();
    let mut files: Vec<(&str, Vec<u8>)> = vec![
        ("cloud", framed(PointCloud::SCHEMA, &cloud_body)),
        (
            "truth",
            framed(GroundTruth::SCHEMA, &encode(&truth).unwrap()),
        ),
        ("eos", end_of_stream()),
        ("empty", Vec::new()),
        ("junk", b"hello, this is not a runtime message".to_vec()),
        ("unknown-schema", data("NoSuchSchema", 1, &cloud_body)),
        (
            "wrong-version",
            data(PointCloud::SCHEMA.name, 99, &cloud_body),
        ),
        ("cloud-named-tracks", framed(Tracks::SCHEMA, &cloud_body)),
    ];
    fn default_of<T: Message + Default>() -> (&'static str, Vec<u8>) {
        (
            T::SCHEMA.name,
            data(
                T::SCHEMA.name,
                T::SCHEMA.version,
                &encode(&T::default()).unwrap(),
            ),
        )
    }
    files.extend([
        default_of::<PointCloud>(),
        default_of::<GroundTruth>(),
        default_of::<ClusteredCloud>(),
        default_of::<ClusterFeatures>(),
        default_of::<Detections>(),
        default_of::<Tracks>(),
        default_of::<Metrics>(),
        default_of::<ClusterVectors>(),
    ]);
    let mut cut = data(PointCloud::SCHEMA.name, 1, &encode(&cloud).unwrap());
    cut.truncate(cut.len() - 5);
    files.push(("cloud-cut", cut));
    // A point count of 2^40 in a few bytes: must fail, not allocate.
    let mut huge = encode(&Header::default()).unwrap();
    huge.extend_from_slice(&[0xFD, 0, 0, 0, 0, 0, 1, 0, 0]);
    files.push(("huge-count", data(PointCloud::SCHEMA.name, 1, &huge)));
    let mut long_name = data("PointCloud", 1, b"");
    long_name[14] = 0xFF;
    long_name[15] = 0xFF;
    files.push(("name-length-past-end", long_name));
    let mut bad_name = data("Point\u{e9}", 1, b"");
    bad_name[16 + 5] = 0xFF;
    files.push(("name-not-utf8", bad_name));
    let mut kind = end_of_stream();
    kind[1] = 9;
    files.push(("unknown-kind", kind));
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes)?;
    }
    Ok(())
}
