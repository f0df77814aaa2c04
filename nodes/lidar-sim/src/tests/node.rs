//! The node driven through its exported C declaration, as the runtime drives it.

use runtime_sdk::abi::*;
use runtime_sdk::schemas::{self, GroundTruth, PointCloud};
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

#[test]
fn a_source_of_cloud_and_truth_that_ends() {
    let k = kind();
    assert_eq!(unsafe { k.name.as_str() }, "lidar-sim");
    assert_eq!(k.n_inputs, 0);
    let outputs = unsafe { std::slice::from_raw_parts(k.outputs, k.n_outputs) };
    let names: Vec<_> = outputs
        .iter()
        .map(|d| unsafe { (d.name.as_str(), d.schema.as_str()) })
        .collect();
    assert_eq!(names, [("cloud", "PointCloud"), ("truth", "GroundTruth")]);

    let mut err = String::new();
    let err_sink = ErrorSink {
        ctx: &mut err as *mut String as *mut c_void,
        write: collect_error,
    };
    let bad = unsafe { (k.create)(RtStr::new(r#"{"dropout": 2}"#), &err_sink) };
    assert!(bad.is_null() && err.contains("config.dropout"), "{err}");
    err.clear();
    let h = unsafe {
        (k.create)(
            RtStr::new(r#"{"frames": 2, "azimuth_resolution_deg": 2}"#),
            &err_sink,
        )
    };
    assert!(!h.is_null(), "{err}");
    let mut statuses = Vec::new();
    let mut outputs: Vec<(u32, Vec<u8>)> = Vec::new();
    for _ in 0..3 {
        let out_sink = OutputSink {
            ctx: &mut outputs as *mut _ as *mut c_void,
            emit: collect_output,
        };
        statuses.push(unsafe { (k.next)(h, &out_sink, &err_sink) });
    }
    assert_eq!(statuses, [STATUS_OK, STATUS_OK, STATUS_END]);
    assert_eq!(
        outputs.iter().map(|(p, _)| *p).collect::<Vec<_>>(),
        [0, 1, 0, 1]
    );
    let cloud: PointCloud = schemas::decode(&outputs[2].1).expect("a cloud");
    let truth: GroundTruth = schemas::decode(&outputs[3].1).expect("a truth");
    assert_eq!(
        (cloud.header.seq, truth.header.seq, truth.scenario.as_str()),
        (1, 1, "person-crossing")
    );
    assert_eq!(
        (cloud.header.stamp_ns, cloud.header.frame_id.as_str()),
        (100_000_000, "lidar")
    );
    assert_eq!(cloud.points.len(), truth.point_labels.len());
    unsafe { (k.destroy)(h) };
}
