//! The node driven through its exported C declaration, as the runtime drives it.

use runtime_sdk::abi::{STATUS_ERROR, STATUS_OK};
use runtime_sdk::schemas::{
    self, Class, Detection, Detections, GroundTruth, Header, Message, Metrics, TruthObject,
};
use runtime_sdk::testing::{Instance, Kind, Plugin, PortInfo};

fn kind() -> Kind {
    Plugin::new(crate::runtime_plugin_declaration).only_kind("detection-eval")
}

/// `Some(msg)` delivers `msg` on input `port`; `None` calls `finish`. Returns (status,
/// error text, outputs).
fn call<T: Message>(
    node: &mut Instance,
    port: u32,
    msg: Option<&T>,
) -> (i32, String, Vec<(u32, Vec<u8>)>) {
    match msg {
        Some(m) => node.deliver(port, m),
        None => node.finish(),
    }
    .parts()
}

#[test]
fn ports_config_errors_a_wrong_schema_and_metrics_at_finish() {
    let k = kind();
    assert_eq!(k.name(), "detection-eval");
    let names = |ports: Vec<PortInfo>| -> Vec<(&str, &str)> {
        ports
            .into_iter()
            .map(|(name, schema, _)| (name, schema))
            .collect()
    };
    assert_eq!(
        names(k.inputs()),
        [("detections", "Detections"), ("truth", "GroundTruth")]
    );
    assert_eq!(names(k.outputs()), [("metrics", "Metrics")]);

    let err = k.create(r#"{"gate": -1}"#).expect_err("refused");
    assert!(
        err.contains("config.gate: must be a distance > 0 m, got -1"),
        "{err}"
    );
    let err = k.create(r#"{"class": "Pole"}"#).expect_err("refused");
    assert!(err.contains("unknown variant `Pole`"), "{err}");

    let mut node = k.create(r#"{"print": false}"#).expect("a valid config");
    // Truth on the detections port: refused, naming the port and both schemas.
    let (status, err, _) = call(&mut node, 0, Some(&GroundTruth::default()));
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
    assert_eq!(call(&mut node, 1, Some(&truth)).0, STATUS_OK);
    let det = Detection {
        class: Class::Human,
        position: [0.1, 0.0, 0.0],
        ..Default::default()
    };
    let (status, _, out) = call(
        &mut node,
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
    let (status, err, out) = call::<Metrics>(&mut node, 0, None);
    assert_eq!(
        (status, err.as_str(), out.len(), out[0].0),
        (STATUS_OK, "", 1, 0)
    );
    let m: Metrics = schemas::decode(&out[0].1).unwrap();
    assert_eq!(
        (m.get("tp"), m.get("recall/s"), m.get("f1")),
        (Some(1.0), Some(1.0), Some(1.0))
    );
    drop(node);

    // A report path that cannot be written fails `finish`, naming the key and the path.
    let blocker = std::env::temp_dir().join(format!("detection-eval-abi-{}", std::process::id()));
    std::fs::write(&blocker, "a file, not a folder").unwrap();
    let path = blocker.join("report.json");
    let mut node = k
        .create(&format!(
            r#"{{"print": false, "report": "{}"}}"#,
            path.display()
        ))
        .expect("a valid config");
    let (status, err, _) = call::<Metrics>(&mut node, 0, None);
    assert_eq!(status, STATUS_ERROR);
    assert!(
        err.starts_with(&format!("config.report: cannot write {}", path.display())),
        "{err}"
    );
    drop(node);
    std::fs::remove_file(&blocker).unwrap();
}
