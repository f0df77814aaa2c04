//! The node adapters, driven through the exported C declaration as the runtime drives
//! them: recording-sink writes, jsonl-source replays, ti-csv-source reads a capture.

use runtime_sdk::abi::*;
use runtime_sdk::schemas::{self, Class, GroundTruth, Header, Point, PointCloud, TruthObject};
use std::ffi::c_void;

fn kind(name: &str) -> &'static NodeKindDecl {
    let plugin = unsafe { &*crate::runtime_plugin_declaration() };
    assert_eq!(plugin.abi_version, ABI_VERSION);
    let kinds = unsafe { std::slice::from_raw_parts(plugin.kinds, plugin.n_kinds) };
    kinds.iter().find(|k| unsafe { k.name.as_str() } == name).unwrap_or_else(|| panic!("no kind {name}"))
}

unsafe extern "C" fn collect_error(ctx: *mut c_void, msg: RtStr) {
    unsafe { (*(ctx as *mut String)).push_str(msg.as_str()) }
}

unsafe extern "C" fn collect_output(ctx: *mut c_void, port: u32, data: *const u8, len: usize) -> i32 {
    let out = unsafe { &mut *(ctx as *mut Vec<(u32, Vec<u8>)>) };
    out.push((port, unsafe { std::slice::from_raw_parts(data, len) }.to_vec()));
    STATUS_OK
}

/// One ABI call with fresh error and output collectors: (status, error text, outputs).
fn call(f: impl FnOnce(&OutputSink, &ErrorSink) -> i32) -> (i32, String, Vec<(u32, Vec<u8>)>) {
    let mut err = String::new();
    let mut outputs: Vec<(u32, Vec<u8>)> = Vec::new();
    let err_sink = ErrorSink { ctx: &mut err as *mut String as *mut c_void, write: collect_error };
    let out_sink = OutputSink { ctx: &mut outputs as *mut _ as *mut c_void, emit: collect_output };
    let status = f(&out_sink, &err_sink);
    (status, err, outputs)
}

fn create(kind: &NodeKindDecl, config: &str) -> Result<Handle, String> {
    let mut err = String::new();
    let sink = ErrorSink { ctx: &mut err as *mut String as *mut c_void, write: collect_error };
    let h = unsafe { (kind.create)(RtStr::new(config), &sink) };
    if h.is_null() { Err(err) } else { Ok(h) }
}

/// Runs a source to its end: every output as (port index, payload).
fn drain_source(kind: &NodeKindDecl, h: Handle) -> Vec<(u32, Vec<u8>)> {
    let mut all = Vec::new();
    loop {
        let (status, err, outputs) = call(|out, e| unsafe { (kind.next)(h, out, e) });
        all.extend(outputs);
        match status {
            STATUS_OK => {}
            STATUS_END => break,
            _ => panic!("next failed: {err}"),
        }
    }
    let (status, err, _) = call(|out, e| unsafe { (kind.finish)(h, out, e) });
    assert_eq!(status, STATUS_OK, "{err}");
    unsafe { (kind.destroy)(h) };
    all
}

fn frame(seq: u64) -> (PointCloud, GroundTruth) {
    let header = Header { seq, stamp_ns: seq * 50_000_000, frame_id: "radar".into() };
    let points = vec![Point { x: 0.1 * seq as f32, y: 2.0, z: 1.0 / 3.0, v: -0.5, power: 17.25 }; 3];
    let truth = GroundTruth {
        header: header.clone(),
        scenario: "walk".into(),
        objects: vec![TruthObject { id: 1, class: Class::Human, position: [0.1, 2.0, 0.9], ..TruthObject::default() }],
        point_labels: vec![1, 1, -1],
    };
    (PointCloud { header, points }, truth)
}

#[test]
fn the_library_declares_three_kinds_with_their_ports() {
    let sink = kind("recording-sink");
    let inputs = unsafe { std::slice::from_raw_parts(sink.inputs, sink.n_inputs) };
    let names: Vec<(&str, &str, bool)> =
        inputs.iter().map(|p| unsafe { (p.name.as_str(), p.schema.as_str(), p.required) }).collect();
    assert_eq!(names, vec![("cloud", "PointCloud", true), ("truth", "GroundTruth", false)]);
    let source = kind("jsonl-source");
    assert_eq!(source.n_outputs, 2);
    assert_eq!(kind("ti-csv-source").n_outputs, 1);
    let defaults: serde_json::Value =
        serde_json::from_str(unsafe { kind("ti-csv-source").config_defaults.as_str() }).unwrap();
    assert_eq!(defaults["columns"]["v"], "Doppler");
    assert_eq!(defaults["max_points"], 100_000);
}

#[test]
fn recording_sink_output_replays_through_jsonl_source_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out/rec.jsonl");
    let sink = kind("recording-sink");
    let config = serde_json::json!({ "path": path, "progress_every": 0 }).to_string();
    let h = create(sink, &config).unwrap();
    let frames: Vec<_> = (0..4).map(frame).collect();
    // Truth of 0 before its cloud, the others after.
    let deliveries: Vec<(u32, &str, Vec<u8>)> =
        std::iter::once((1, "GroundTruth", schemas::encode(&frames[0].1).unwrap()))
            .chain(frames.iter().enumerate().flat_map(|(i, (c, t))| {
                let mut d = vec![(0, "PointCloud", schemas::encode(c).unwrap())];
                if i > 0 {
                    d.push((1, "GroundTruth", schemas::encode(t).unwrap()));
                }
                d
            }))
            .collect();
    for (port, schema, bytes) in &deliveries {
        let (status, err, _) = call(|out, e| unsafe {
            (sink.on_input)(h, *port, RtStr::new(schema), bytes.as_ptr(), bytes.len(), out, e)
        });
        assert_eq!(status, STATUS_OK, "{err}");
    }
    let (status, err, _) = call(|out, e| unsafe { (sink.finish)(h, out, e) });
    assert_eq!(status, STATUS_OK, "{err}");
    unsafe { (sink.destroy)(h) };

    let source = kind("jsonl-source");
    let h = create(source, &serde_json::json!({ "path": path }).to_string()).unwrap();
    let outputs = drain_source(source, h);
    let clouds: Vec<PointCloud> =
        outputs.iter().filter(|(p, _)| *p == 0).map(|(_, b)| schemas::decode(b).unwrap()).collect();
    let truths: Vec<GroundTruth> =
        outputs.iter().filter(|(p, _)| *p == 1).map(|(_, b)| schemas::decode(b).unwrap()).collect();
    assert_eq!(clouds, frames.iter().map(|f| f.0.clone()).collect::<Vec<_>>());
    assert_eq!(truths, frames.iter().map(|f| f.1.clone()).collect::<Vec<_>>());
}

#[test]
fn sources_name_the_file_they_cannot_open_or_use() {
    let err = create(kind("jsonl-source"), r#"{"path":"/nonexistent/rec.jsonl"}"#).unwrap_err();
    assert!(err.starts_with("config.path: cannot open /nonexistent/rec.jsonl for reading:"), "{err}");
    let err = create(kind("jsonl-source"), "{}").unwrap_err();
    assert!(err.starts_with("config.path: missing;"), "{err}");
    let err = create(kind("ti-csv-source"), r#"{"max_pints":3}"#).unwrap_err();
    assert!(err.starts_with("config.max_pints: unknown field"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cap.csv");
    std::fs::write(&path, "Frame #,X,Y,Z,Velocity,Intensity\n1,1,1,1,1,1\n").unwrap();
    let err = create(kind("ti-csv-source"), &serde_json::json!({ "path": path }).to_string()).unwrap_err();
    assert!(err.starts_with(&format!("{}: columns.v: `Doppler` not found;", path.display())), "{err}");
}

#[test]
fn ti_csv_source_emits_one_cloud_per_frame() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cap.csv");
    std::fs::write(&path, "Frame #,X,Y,Z,Velocity,Intensity\n1,1,1,1,1,1\n1,2,2,2,2,2\n2,0,0,0,0,0\n3,1,1,1,1,1\n")
        .unwrap();
    let source = kind("ti-csv-source");
    let config = serde_json::json!({ "path": path, "columns": { "v": "velocity" }, "frame_id": "iwr6843" });
    let h = create(source, &config.to_string()).unwrap();
    let clouds: Vec<PointCloud> = drain_source(source, h).iter().map(|(_, b)| schemas::decode(b).unwrap()).collect();
    let shape: Vec<(u64, usize, &str)> =
        clouds.iter().map(|c| (c.header.seq, c.points.len(), c.header.frame_id.as_str())).collect();
    assert_eq!(shape, vec![(0, 2, "iwr6843"), (1, 0, "iwr6843"), (2, 1, "iwr6843")]);
}
