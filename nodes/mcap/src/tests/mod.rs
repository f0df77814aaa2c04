//! The reader and the node on files written here with the mcap crate the way `runtime
//! record` writes them: the shared writers and frames; the tests in the submodules.

mod node;
mod reader;

use crate::node::ports;
use crate::reader::{ENCODING, Order, Replay, SCHEMA_KEY, VERSION_KEY};
use runtime_sdk::schemas::{self, GroundTruth, Header, Message, Point, PointCloud, Tracks};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A channel to write: topic, our schema name and version (`None`: no version metadata).
struct Ch<'a>(&'a str, &'a str, Option<u32>);

fn cloud(seq: u64, stamp_ns: u64) -> PointCloud {
    PointCloud {
        header: Header {
            seq,
            stamp_ns,
            frame_id: "radar".into(),
        },
        points: (0..3)
            .map(|i| Point {
                x: 0.1 * i as f32,
                y: -0.0,
                z: 1e-7,
                v: seq as f32 / 3.0,
                power: 12.5,
            })
            .collect(),
    }
}

fn truth(seq: u64, stamp_ns: u64) -> GroundTruth {
    GroundTruth {
        header: Header {
            seq,
            stamp_ns,
            frame_id: "radar".into(),
        },
        scenario: "walk".into(),
        objects: vec![],
        point_labels: vec![-1, 1, 1],
    }
}

fn json_of<T: Message>(msg: &T) -> Vec<u8> {
    let bytes = schemas::encode(msg).unwrap();
    schemas::to_json_text(T::SCHEMA.name, T::SCHEMA.version, &bytes)
        .unwrap()
        .into_bytes()
}

/// Write an MCAP like `runtime record` does; messages are (channel index, log time, JSON).
fn write(
    path: &Path,
    channels: &[Ch],
    messages: &[(usize, u64, Vec<u8>)],
    chunk_size: Option<u64>,
) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let options = mcap::WriteOptions::new()
        .compression(None)
        .chunk_size(chunk_size)
        .profile("");
    let mut w = options.create(file).unwrap();
    let mut ids = Vec::new();
    for Ch(topic, schema, version) in channels {
        let schema_id = w
            .add_schema(schema, "jsonschema", br#"{"type":"object"}"#)
            .unwrap();
        let mut meta = BTreeMap::new();
        meta.insert(SCHEMA_KEY.to_string(), schema.to_string());
        if let Some(v) = version {
            meta.insert(VERSION_KEY.to_string(), v.to_string());
        }
        ids.push(w.add_channel(schema_id, topic, ENCODING, &meta).unwrap());
    }
    for (i, (ch, t, data)) in messages.iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: ids[*ch],
            sequence: i as u32,
            log_time: *t,
            publish_time: *t,
        };
        w.write_to_known_channel(&header, data).unwrap();
    }
    w.finish().unwrap();
}

/// `n` frames of cloud + truth, 100 ms apart.
fn frames(n: u64) -> Vec<(usize, u64, Vec<u8>)> {
    (0..n)
        .flat_map(|s| {
            [
                (0, s * 100_000_000, json_of(&cloud(s, s * 100_000_000))),
                (1, s * 100_000_000, json_of(&truth(s, s * 100_000_000))),
            ]
        })
        .collect()
}

fn std_channels() -> Vec<Ch<'static>> {
    vec![
        Ch("source/cloud", "PointCloud", Some(1)),
        Ch("source/truth", "GroundTruth", Some(1)),
    ]
}

fn open(path: &Path, mapping: &[(&str, &str)]) -> Result<Replay, String> {
    let mapping = mapping
        .iter()
        .map(|(p, t)| (p.to_string(), t.to_string()))
        .collect();
    Replay::open(path, &ports(), &mapping)
}

fn drain(r: &mut Replay) -> Vec<(usize, u64, Vec<u8>)> {
    let mut out = Vec::new();
    while let Some(m) = r.next_message().unwrap() {
        out.push((m.port, m.log_time, m.bytes));
    }
    assert!(r.next_message().unwrap().is_none(), "stays at the end");
    out
}

fn tmp() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    (dir, path)
}
