//! The reader on files written here with the mcap crate the way `runtime record` writes
//! them, plus damaged and foreign files; then the node through its C declaration.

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

#[test]
fn replays_every_message_byte_for_byte_to_the_port_of_its_schema() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(5), None);
    let mut r = open(&path, &[]).unwrap();
    assert_eq!(
        (r.order, r.total, r.notes.len()),
        (Order::LogTime, 10, 0),
        "{:?}",
        r.notes
    );
    let got = drain(&mut r);
    assert_eq!(got.len(), 10);
    for (i, (port, t, bytes)) in got.iter().enumerate() {
        let seq = i as u64 / 2;
        assert_eq!(*t, seq * 100_000_000);
        let want = if i % 2 == 0 {
            schemas::encode(&cloud(seq, *t))
        } else {
            schemas::encode(&truth(seq, *t))
        };
        assert_eq!((*port, bytes), (i % 2, &want.unwrap()), "message {i}");
    }
    assert!(r.take_warnings().is_empty());
    let summary = r.summary();
    assert!(summary.contains("10 messages replayed in log-time order (cloud 5 ← source/cloud, truth 5 ← source/truth)"), "{summary}");
}

#[test]
fn messages_come_in_log_time_order_then_file_order() {
    let (_dir, path) = tmp();
    // Written out of order, in small chunks: 300, 100, 200 (truth), 200 (cloud), 100.
    let msgs = vec![
        (0, 300, json_of(&cloud(3, 300))),
        (0, 100, json_of(&cloud(1, 100))),
        (1, 200, json_of(&truth(2, 200))),
        (0, 200, json_of(&cloud(2, 200))),
        (1, 100, json_of(&truth(1, 100))),
    ];
    write(&path, &std_channels(), &msgs, Some(300));
    let got: Vec<(usize, u64)> = drain(&mut open(&path, &[]).unwrap())
        .into_iter()
        .map(|(p, t, _)| (p, t))
        .collect();
    assert_eq!(got, vec![(0, 100), (1, 100), (1, 200), (0, 200), (0, 300)]);
}

#[test]
fn the_first_channel_of_a_schema_wins_and_a_mapping_picks_another() {
    let (_dir, path) = tmp();
    let channels = vec![
        Ch("source/cloud", "PointCloud", Some(1)),
        Ch("denoise/cloud", "PointCloud", Some(1)),
        Ch("eval/metrics", "Metrics", Some(1)),
    ];
    let msgs = vec![(0, 1, json_of(&cloud(0, 1))), (1, 2, json_of(&cloud(7, 2)))];
    write(&path, &channels, &msgs, None);
    let mut r = open(&path, &[]).unwrap();
    let notes = r.notes.join("\n");
    assert!(
        notes.contains(
            "`denoise/cloud` (PointCloud@v1) not replayed: output `cloud` replays `source/cloud`"
        ),
        "{notes}"
    );
    assert!(
        notes.contains("`eval/metrics` (Metrics@v1) not replayed: no output port sends Metrics"),
        "{notes}"
    );
    assert_eq!(drain(&mut r).len(), 1);

    let mut r = open(&path, &[("cloud", "denoise/cloud")]).unwrap();
    let got = drain(&mut r);
    assert_eq!(got, vec![(0, 2, schemas::encode(&cloud(7, 2)).unwrap())]);
    assert!(
        r.notes
            .join("\n")
            .contains("not replayed (not in config.channels): source/cloud, eval/metrics"),
        "{:?}",
        r.notes
    );
}

#[test]
fn a_mapped_topic_must_exist_and_hold_the_port_schema() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(1), None);
    let err = open(&path, &[("cloud", "radar/cloud")]).err().unwrap();
    assert!(
        err.starts_with("config.channels.cloud: topic `radar/cloud` is not in "),
        "{err}"
    );
    assert!(
        err.contains("its topics: `source/cloud` (PointCloud@v1), `source/truth` (GroundTruth@v1)"),
        "{err}"
    );
    let err = open(&path, &[("cloud", "source/truth")]).err().unwrap();
    assert!(
        err.contains(
            "channel `source/truth` holds GroundTruth@v1, but output `cloud` sends PointCloud@v1"
        ),
        "{err}"
    );
}

#[test]
fn unknown_schemas_and_other_versions_are_errors_naming_the_channel() {
    let (_dir, path) = tmp();
    write(
        &path,
        &[
            Ch("source/cloud", "PointCloud", Some(1)),
            Ch("cam/image", "Image", Some(1)),
        ],
        &[],
        None,
    );
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains("channel `cam/image` holds schema `Image`, which this build does not know"),
        "{err}"
    );
    assert!(
        err.contains("fix: map the ports to replay with `channels:"),
        "{err}"
    );
    // Mapped away, the foreign channel is only a note.
    let r = open(&path, &[("cloud", "source/cloud")]).unwrap();
    assert!(r.notes.join("").contains("cam/image"));

    write(
        &path,
        &[Ch("source/cloud", "PointCloud", Some(2))],
        &[],
        None,
    );
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains(
            "channel `source/cloud` holds PointCloud@v2, but this build's PointCloud is v1"
        ),
        "{err}"
    );
    write(&path, &[Ch("source/cloud", "PointCloud", None)], &[], None);
    let err = open(&path, &[("cloud", "source/cloud")]).err().unwrap();
    assert!(
        err.contains("config.channels.cloud:") && err.contains("has no `runtime.version` metadata"),
        "{err}"
    );

    write(
        &path,
        &[Ch("source/tracks", "Tracks", Some(Tracks::SCHEMA.version))],
        &[],
        None,
    );
    assert!(open(&path, &[]).is_ok(), "tracks have a port");
    write(&path, &[Ch("eval/metrics", "Metrics", Some(1))], &[], None);
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains("nothing to replay") && err.contains("`eval/metrics` (Metrics@v1)"),
        "{err}"
    );
}

#[test]
fn missing_empty_and_foreign_files_are_clear_errors() {
    let (dir, path) = tmp();
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.starts_with("config.path: cannot open ") && err.contains("run.mcap for reading"),
        "{err}"
    );
    std::fs::write(&path, b"").unwrap();
    assert!(
        open(&path, &[])
            .err()
            .unwrap()
            .ends_with("run.mcap is empty, not an MCAP file")
    );
    std::fs::write(&path, b"{\"seq\":0,\"points\":[]}\n").unwrap();
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains("is not an MCAP file") && err.contains("jsonl-source"),
        "{err}"
    );
    std::fs::write(&path, b"\x89MC").unwrap();
    assert!(
        open(&path, &[])
            .err()
            .unwrap()
            .contains("is not an MCAP file")
    );
    // The magic, then garbage: nothing is readable.
    let mut junk = mcap::MAGIC.to_vec();
    junk.extend_from_slice(&[0xff; 100]);
    std::fs::write(&path, &junk).unwrap();
    let err = open(&path, &[]).err().unwrap();
    assert!(err.contains("not a readable MCAP file"), "{err}");
    drop(dir);
}

#[test]
fn a_truncated_file_replays_what_is_readable_with_a_warning() {
    let (_dir, path) = tmp();
    // Small chunks, so that a cut keeps whole chunks before it.
    write(&path, &std_channels(), &frames(40), Some(2000));
    let whole = std::fs::read(&path).unwrap();
    let summary_start = mcap::read::footer(&whole).unwrap().summary_start as usize;

    // Cut inside the summary: every message is there.
    std::fs::write(&path, &whole[..summary_start + 10]).unwrap();
    let mut r = open(&path, &[]).unwrap();
    assert_eq!(r.order, Order::File);
    let warnings = r.take_warnings().join("\n");
    assert!(
        warnings.contains("no valid footer") && warnings.contains("not closed"),
        "{warnings}"
    );
    assert_eq!(drain(&mut r).len(), 80);

    // Cut in the middle: the chunks before the cut.
    std::fs::write(&path, &whole[..whole.len() / 2]).unwrap();
    let mut r = open(&path, &[]).unwrap();
    let warnings = r.take_warnings().join("\n");
    assert!(
        warnings.contains("only the first") && warnings.contains("cut off"),
        "{warnings}"
    );
    let got = drain(&mut r);
    assert!(got.len() > 10 && got.len() < 80, "{}", got.len());
    assert_eq!(got.len() as u64, r.total);
    assert!(
        r.summary().contains("the rest of the file cannot be read"),
        "{}",
        r.summary()
    );
    for (i, (_, t, _)) in got.iter().enumerate() {
        assert_eq!(
            *t,
            (i as u64 / 2) * 100_000_000,
            "file order, nothing lost before the cut"
        );
    }
}

#[test]
fn a_message_that_does_not_decode_is_skipped_with_a_warning() {
    let (_dir, path) = tmp();
    let msgs = vec![
        (0, 1, json_of(&cloud(0, 1))),
        (0, 2, b"{\"header\":{}}".to_vec()),
        (0, 3, vec![0xff, 0xfe]),
        (0, 4, json_of(&cloud(3, 4))),
    ];
    write(&path, &std_channels(), &msgs, None);
    let mut r = open(&path, &[]).unwrap();
    let got = drain(&mut r);
    assert_eq!(got.iter().map(|m| m.1).collect::<Vec<_>>(), vec![1, 4]);
    let warnings = r.take_warnings();
    assert_eq!(warnings.len(), 2);
    assert!(
        warnings[0].contains(
            "channel `source/cloud` message 2 (log time 2 ns): cannot decode message: missing field"
        ),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("message 3") && warnings[1].contains("not UTF-8"),
        "{warnings:?}"
    );
    assert!(r.summary().contains("2 skipped"));
}

mod node {
    //! Through the exported C declaration, as the runtime drives it.
    use super::*;
    use runtime_sdk::abi::*;
    use std::ffi::c_void;
    use std::time::{Duration, Instant};

    fn kind() -> &'static NodeKindDecl {
        let plugin = unsafe { &*crate::runtime_plugin_declaration() };
        let kinds = unsafe { std::slice::from_raw_parts(plugin.kinds, plugin.n_kinds) };
        kinds
            .iter()
            .find(|k| unsafe { k.name.as_str() } == "mcap-source")
            .unwrap()
    }

    unsafe extern "C" fn collect_error(ctx: *mut c_void, msg: RtStr) {
        unsafe { (*(ctx as *mut String)).push_str(msg.as_str()) }
    }

    unsafe extern "C" fn collect_output(
        ctx: *mut c_void,
        port: u32,
        data: *const u8,
        len: usize,
    ) -> i32 {
        let out = unsafe { &mut *(ctx as *mut Vec<(u32, Vec<u8>, Instant)>) };
        out.push((
            port,
            unsafe { std::slice::from_raw_parts(data, len) }.to_vec(),
            Instant::now(),
        ));
        STATUS_OK
    }

    fn create(config: &str) -> Result<Handle, String> {
        let mut err = String::new();
        let sink = ErrorSink {
            ctx: &mut err as *mut String as *mut c_void,
            write: collect_error,
        };
        let h = unsafe { (kind().create)(RtStr::new(config), &sink) };
        if h.is_null() { Err(err) } else { Ok(h) }
    }

    /// Every output as (port index, payload, when), and the number of `next` calls.
    fn run(config: &str) -> (Vec<(u32, Vec<u8>, Instant)>, usize) {
        let h = create(config).unwrap();
        let mut outputs: Vec<(u32, Vec<u8>, Instant)> = Vec::new();
        let mut calls = 0;
        loop {
            let mut err = String::new();
            let err_sink = ErrorSink {
                ctx: &mut err as *mut String as *mut c_void,
                write: collect_error,
            };
            let out_sink = OutputSink {
                ctx: &mut outputs as *mut _ as *mut c_void,
                emit: collect_output,
            };
            let status = unsafe { (kind().next)(h, &out_sink, &err_sink) };
            calls += 1;
            match status {
                STATUS_OK => {}
                STATUS_END => break,
                _ => panic!("next failed: {err}"),
            }
        }
        unsafe { (kind().destroy)(h) };
        (outputs, calls)
    }

    fn config(path: &Path, speed: &str) -> String {
        format!(
            "{{\"path\":{:?},\"speed\":\"{speed}\"}}",
            path.display().to_string()
        )
    }

    #[test]
    fn keys_of_another_plugin_are_ignored_with_a_warning() {
        let (_dir, path) = tmp();
        write(&path, &std_channels(), &frames(2), None);
        let config = format!(
            "{{\"path\":{:?},\"speed\":\"max\",\"scenario\":\"walk\",\"frames\":200,\"seed\":7}}",
            path.display().to_string()
        );
        let parsed: crate::McapSourceConfig = runtime_sdk::export::parse_config(&config).unwrap();
        let w = parsed.ignored_warning().unwrap();
        assert!(w.starts_with("config keys `frames`, `scenario`, `seed` (did you mean `speed`?) are not mcap-source's"), "{w}");
        let typo: crate::McapSourceConfig =
            runtime_sdk::export::parse_config(r#"{"path":"x","chanels":{}}"#).unwrap();
        assert!(
            typo.ignored_warning()
                .unwrap()
                .contains("`chanels` (did you mean `channels`?)")
        );
        assert_eq!(run(&config).0.len(), 4);
        let defaults = unsafe { kind().config_defaults.as_str() };
        assert_eq!(
            defaults,
            r#"{"path":"","speed":"recorded","channels":{},"progress_every":0}"#
        );
    }

    #[test]
    fn declares_one_output_per_schema_with_radar_sim_names_first() {
        let k = kind();
        let outputs = unsafe { std::slice::from_raw_parts(k.outputs, k.n_outputs) };
        let names: Vec<&str> = outputs.iter().map(|p| unsafe { p.name.as_str() }).collect();
        assert_eq!(
            names,
            [
                "cloud",
                "truth",
                "clusters",
                "features",
                "detections",
                "tracks"
            ]
        );
        assert_eq!(k.n_inputs, 0);
    }

    #[test]
    fn max_speed_sends_one_log_time_per_call_at_once() {
        let (_dir, path) = tmp();
        write(&path, &std_channels(), &frames(10), None);
        let t0 = Instant::now();
        let (outputs, calls) = run(&config(&path, "max"));
        assert!(
            t0.elapsed() < Duration::from_millis(500),
            "{:?}",
            t0.elapsed()
        );
        assert_eq!(outputs.len(), 20);
        assert_eq!(calls, 11, "one call per frame, then the end");
        assert_eq!(
            outputs.iter().map(|o| o.0).collect::<Vec<_>>(),
            [0, 1].repeat(10)
        );
        assert_eq!(
            outputs[4].1,
            schemas::encode(&cloud(2, 200_000_000)).unwrap()
        );
    }

    #[test]
    fn recorded_speed_reproduces_the_gaps() {
        let (_dir, path) = tmp();
        write(&path, &std_channels(), &frames(4), None); // 100 ms apart: 300 ms in all
        let t0 = Instant::now();
        let (outputs, _) = run(&config(&path, "recorded"));
        let took = t0.elapsed();
        assert!(
            took >= Duration::from_millis(290) && took < Duration::from_millis(900),
            "{took:?}"
        );
        let gap = outputs[2].2 - outputs[0].2;
        assert!(
            gap >= Duration::from_millis(90) && gap < Duration::from_millis(250),
            "{gap:?}"
        );
        assert!(
            outputs[1].2 - outputs[0].2 < Duration::from_millis(20),
            "a cloud and its truth go out together"
        );
    }

    #[test]
    fn bad_configs_are_refused_with_the_key() {
        let err = create("{}").unwrap_err();
        assert!(err.contains("config.path: missing"), "{err}");
        let err = create("{\"path\":\"x.mcap\",\"speed\":\"fast\"}").unwrap_err();
        assert!(err.contains("speed") && err.contains("recorded"), "{err}");
        let err = create("{\"path\":\"x.mcap\",\"channels\":{\"clouds\":\"a/b\"}}").unwrap_err();
        assert!(
            err.contains("`clouds` is not an output port of mcap-source (its ports: cloud, truth,"),
            "{err}"
        );
        let err = create("{\"path\":\"/nonexistent/x.mcap\"}").unwrap_err();
        assert!(err.contains("cannot open /nonexistent/x.mcap"), "{err}");
    }
}
