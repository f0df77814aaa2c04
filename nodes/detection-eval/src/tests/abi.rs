//! The node driven through its exported C declaration, as the runtime drives it.

use runtime_sdk::abi::*;
use runtime_sdk::schemas::{
    self, Class, Detection, Detections, GroundTruth, Header, Message, Metrics, TruthObject,
};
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

fn create(config: &str) -> (Handle, String) {
    let mut err = String::new();
    let sink = ErrorSink {
        ctx: &mut err as *mut String as *mut c_void,
        write: collect_error,
    };
    (unsafe { (kind().create)(RtStr::new(config), &sink) }, err)
}

/// `Some(msg)` delivers `msg` on input `port`; `None` calls `finish`. Returns (status,
/// error text, outputs).
fn call<T: Message>(h: Handle, port: u32, msg: Option<&T>) -> (i32, String, Vec<(u32, Vec<u8>)>) {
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
    let status = match msg {
        Some(m) => {
            let bytes = schemas::encode(m).expect("encodable");
            let schema = RtStr::new(T::SCHEMA.name);
            unsafe {
                (kind().on_input)(
                    h,
                    port,
                    schema,
                    bytes.as_ptr(),
                    bytes.len(),
                    &out_sink,
                    &err_sink,
                )
            }
        }
        None => unsafe { (kind().finish)(h, &out_sink, &err_sink) },
    };
    (status, err, outputs)
}

#[test]
fn ports_config_errors_a_wrong_schema_and_metrics_at_finish() {
    let k = kind();
    assert_eq!(unsafe { k.name.as_str() }, "detection-eval");
    let names = |p: *const PortDecl, n: usize| -> Vec<(String, String)> {
        let decls = unsafe { std::slice::from_raw_parts(p, n) };
        decls
            .iter()
            .map(|d| unsafe { (d.name.as_str().to_string(), d.schema.as_str().to_string()) })
            .collect()
    };
    let owned = |v: &[(&str, &str)]| -> Vec<(String, String)> {
        v.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    };
    assert_eq!(
        names(k.inputs, k.n_inputs),
        owned(&[("detections", "Detections"), ("truth", "GroundTruth")])
    );
    assert_eq!(
        names(k.outputs, k.n_outputs),
        owned(&[("metrics", "Metrics")])
    );

    let (h, err) = create(r#"{"gate": -1}"#);
    assert!(
        h.is_null() && err.contains("config.gate: must be a distance > 0 m, got -1"),
        "{err}"
    );
    let (h, err) = create(r#"{"class": "Pole"}"#);
    assert!(
        h.is_null() && err.contains("unknown variant `Pole`"),
        "{err}"
    );

    let (h, err) = create(r#"{"print": false}"#);
    assert!(!h.is_null(), "{err}");
    // Truth on the detections port: refused, naming the port and both schemas.
    let (status, err, _) = call(h, 0, Some(&GroundTruth::default()));
    assert_eq!(
        (status, err.as_str()),
        (
            STATUS_ERROR,
            "input `detections` carries `GroundTruth`, not `Detections`"
        )
    );
    let header = Header {
        seq: 3,
        ..Header::default()
    };
    let human = TruthObject {
        id: 1,
        class: Class::Human,
        ..Default::default()
    };
    let truth = GroundTruth {
        header: header.clone(),
        scenario: "s".into(),
        objects: vec![human],
        point_labels: vec![],
    };
    assert_eq!(call(h, 1, Some(&truth)).0, STATUS_OK);
    let det = Detection {
        class: Class::Human,
        position: [0.1, 0.0, 0.0],
        ..Default::default()
    };
    let (status, _, out) = call(
        h,
        0,
        Some(&Detections {
            header,
            detections: vec![det],
        }),
    );
    assert_eq!(
        (status, out.len()),
        (STATUS_OK, 0),
        "metrics only at finish"
    );
    let (status, err, out) = call::<Metrics>(h, 0, None);
    assert_eq!(
        (status, err.as_str(), out.len(), out[0].0),
        (STATUS_OK, "", 1, 0)
    );
    let m: Metrics = schemas::decode(&out[0].1).unwrap();
    assert_eq!(
        (m.get("tp"), m.get("recall/s"), m.get("f1")),
        (Some(1.0), Some(1.0), Some(1.0))
    );
    unsafe { (k.destroy)(h) };

    // A report path that cannot be written fails `finish`, naming the key and the path.
    let blocker = std::env::temp_dir().join(format!("detection-eval-abi-{}", std::process::id()));
    std::fs::write(&blocker, "a file, not a folder").unwrap();
    let path = blocker.join("report.json");
    let (h, err) = create(&format!(
        r#"{{"print": false, "report": "{}"}}"#,
        path.display()
    ));
    assert!(!h.is_null(), "{err}");
    let (status, err, _) = call::<Metrics>(h, 0, None);
    assert_eq!(status, STATUS_ERROR);
    assert!(
        err.starts_with(&format!("config.report: cannot write {}", path.display())),
        "{err}"
    );
    unsafe { (k.destroy)(h) };
    std::fs::remove_file(&blocker).unwrap();
}
