//! The node driven through its exported C declaration, as the runtime drives it.

use super::at;
use runtime_sdk::abi::*;
use runtime_sdk::schemas::{self, ClusteredCloud, GroundTruth, Header, Message, PointCloud};
use std::ffi::c_void;

fn kind() -> &'static NodeKindDecl {
    let plugin = unsafe { &*crate::runtime_plugin_declaration() };
    let kinds = unsafe { std::slice::from_raw_parts(plugin.kinds, plugin.n_kinds) };
    assert_eq!(kinds.len(), 1);
    &kinds[0]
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
    let out = unsafe { &mut *(ctx as *mut Vec<(u32, Vec<u8>)>) };
    out.push((
        port,
        unsafe { std::slice::from_raw_parts(data, len) }.to_vec(),
    ));
    STATUS_OK
}

/// Deliver one message on input `port`: (status, error text, outputs as (port, bytes)).
fn deliver<T: Message>(h: Handle, port: u32, msg: &T) -> (i32, String, Vec<(u32, Vec<u8>)>) {
    let bytes = schemas::encode(msg).expect("encodable");
    let mut err = String::new();
    let mut outputs: Vec<(u32, Vec<u8>)> = Vec::new();
    let err_sink = ErrorSink {
        ctx: &mut err as *mut String as *mut c_void,
        write: collect_error,
    };
    let out_sink = OutputSink {
        ctx: &mut outputs as *mut _ as *mut c_void,
        emit: collect_output,
    };
    let schema = RtStr::new(T::SCHEMA.name);
    let status = unsafe {
        (kind().on_input)(
            h,
            port,
            schema,
            bytes.as_ptr(),
            bytes.len(),
            &out_sink,
            &err_sink,
        )
    };
    (status, err, outputs)
}

#[test]
fn ports_are_declared_with_truth_optional() {
    let k = kind();
    assert_eq!(unsafe { k.name.as_str() }, "denoise");
    let ports = |p: *const PortDecl, n: usize| -> Vec<(String, String, bool)> {
        let decls = unsafe { std::slice::from_raw_parts(p, n) };
        decls
            .iter()
            .map(|d| unsafe {
                (
                    d.name.as_str().to_string(),
                    d.schema.as_str().to_string(),
                    d.required,
                )
            })
            .collect()
    };
    let owned = |v: &[(&str, &str, bool)]| -> Vec<(String, String, bool)> {
        v.iter()
            .map(|(a, b, c)| (a.to_string(), b.to_string(), *c))
            .collect()
    };
    assert_eq!(
        ports(k.inputs, k.n_inputs),
        owned(&[
            ("cloud", "PointCloud", true),
            ("truth", "GroundTruth", false)
        ])
    );
    let outputs = [
        ("cloud", "PointCloud", true),
        ("labels", "ClusteredCloud", true),
        ("truth", "GroundTruth", true),
    ];
    assert_eq!(ports(k.outputs, k.n_outputs), owned(&outputs));
}

#[test]
fn cloud_then_truth_through_the_abi() {
    let mut err = String::new();
    let sink = ErrorSink {
        ctx: &mut err as *mut String as *mut c_void,
        write: collect_error,
    };
    let h = unsafe { (kind().create)(RtStr::new(r#"{"clutter": false}"#), &sink) };
    assert!(!h.is_null(), "{err}");
    let header = Header {
        seq: 2,
        stamp_ns: 100,
        frame_id: "radar".into(),
    };
    let points = vec![
        at(0.0, 3.0, 1.0, 1.0),
        at(0.2, 3.0, 1.0, 1.0),
        at(0.0, 3.0, -1.0, 1.0),
    ];
    let (status, err, out) = deliver(
        h,
        0,
        &PointCloud {
            header: header.clone(),
            points,
        },
    );
    assert_eq!((status, err.as_str(), out.len()), (STATUS_OK, "", 2));
    let cloud: PointCloud = schemas::decode(&out[0].1).expect("a cloud on port 0");
    let labels: ClusteredCloud = schemas::decode(&out[1].1).expect("labels on port 1");
    assert_eq!(
        (out[0].0, out[1].0, cloud.points.len(), labels.labels),
        (0, 1, 2, vec![0, 0, -1])
    );
    let truth = GroundTruth {
        header: header.clone(),
        point_labels: vec![1, 1, -1],
        ..GroundTruth::default()
    };
    let (status, _, out) = deliver(h, 1, &truth);
    assert_eq!((status, out.len(), out[0].0), (STATUS_OK, 1, 2));
    let aligned: GroundTruth = schemas::decode(&out[0].1).expect("truth on port 2");
    assert_eq!(aligned.point_labels, [1, 1]);
    // A mismatching truth is an error naming the seq, reported through the ABI.
    let (_, _, _) = deliver(
        h,
        0,
        &PointCloud {
            header: Header {
                seq: 3,
                ..header.clone()
            },
            points: Vec::new(),
        },
    );
    let (status, err, _) = deliver(
        h,
        1,
        &GroundTruth {
            header: Header { seq: 3, ..header },
            point_labels: vec![1],
            ..GroundTruth::default()
        },
    );
    assert_eq!(
        (status, err.as_str()),
        (
            STATUS_ERROR,
            "truth for seq 3 has 1 point_labels but its cloud has 0 points"
        )
    );
    unsafe { (kind().destroy)(h) };
}
