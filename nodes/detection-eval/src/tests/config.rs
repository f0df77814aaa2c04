//! The config: defaults, errors naming the key, every key documented; the new keys
//! default off and leave the report as before.

use super::*;

#[test]
fn config_defaults_and_errors_name_the_key() {
    let c = runtime_sdk::testing::empty_config::<DetectionEvalConfig>();
    assert_eq!(
        (c.class, c.gate, c.max_pending, c.report.as_str()),
        (Human, 0.5, 1000, "")
    );
    assert!(c.validate().is_ok());
    let c: DetectionEvalConfig =
        serde_json::from_str(r#"{"class": "NonHuman", "gate": 1.0}"#).unwrap();
    assert!(c.validate().is_ok());
    let err = runtime_sdk::testing::parse_error::<DetectionEvalConfig>(r#"{"gat": 0.5}"#);
    assert!(err.contains("unknown field `gat`"), "{err}");
    let err = runtime_sdk::testing::parse_error::<DetectionEvalConfig>(r#"{"class": "Person"}"#);
    assert!(err.contains("unknown variant `Person`"), "{err}");
    runtime_sdk::testing::eval::assert_config_errors::<Evaluator>(&[
        (r#"{"gate": 0}"#, "config.gate"),
        (r#"{"gate": -1}"#, "config.gate"),
        (r#"{"class": "Unknown"}"#, "config.class"),
        (r#"{"class": "Noise"}"#, "config.class"),
        (r#"{"max_pending": 0}"#, "config.max_pending"),
    ]);
    let nan = DetectionEvalConfig {
        gate: f64::NAN,
        ..Default::default()
    };
    assert!(
        nan.validate()
            .unwrap_err()
            .to_string()
            .starts_with("config.gate")
    );
    let documented: Vec<&str> = CONFIG_DOCS.iter().map(|d| d.0).collect();
    let keys = serde_json::to_value(DetectionEvalConfig::default()).unwrap();
    let keys: Vec<&str> = keys
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    let mut sorted = documented.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, keys, "every key documented, nothing else");
}

#[test]
fn the_default_report_is_as_before_without_the_new_keys() {
    let mut e = Evaluator::new(DetectionEvalConfig::default());
    e.push_truth(truth(0, "a", vec![obj(1, Class::Unknown, 0.0, 0.0)]));
    e.push_detections(detections(0, vec![det(Human, 0.0, 0.0)]));
    let r = e.report("x");
    // Unknown is just another class by default: FP and a confusion.
    assert_eq!((r.all().counts.fp, r.all().counts.confusions), (1, 1));
    let v = serde_json::to_value(&r).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "class",
            "evicted",
            "gate_m",
            "label",
            "rows",
            "unmatched_at_end"
        ]
    );
    let row = v["rows"][0].as_object().unwrap();
    for key in ["dont_care", "outside_truth", "outside_detections"] {
        assert!(!row.contains_key(key), "{key}");
    }
    assert!(
        r.metrics()
            .values
            .iter()
            .all(|m| !m.name.contains("range:"))
    );
    let table = r.table();
    assert!(
        !table.contains("range m") && !table.contains("field of view"),
        "{table}"
    );
}

#[test]
fn new_config_keys_default_off_and_errors_name_them() {
    let c: DetectionEvalConfig = serde_json::from_str(
        r#"{"fov_deg": [-40, 40], "max_range": 25, "range_bands": [0, 10, 20, 25], "dont_care": true}"#,
    )
    .unwrap();
    assert!(c.validate().is_ok());
    assert_eq!(
        (c.fov_deg, c.max_range, c.range_bands.len(), c.dont_care),
        (Some([-40.0, 40.0]), Some(25.0), 4, true)
    );
    let d = DetectionEvalConfig::default();
    assert_eq!(
        (d.fov_deg, d.max_range, d.range_bands.len(), d.dont_care),
        (None, None, 0, false)
    );
    for (bad, message) in [
        (
            r#"{"fov_deg": [40, -40]}"#,
            "config.fov_deg: must be [min, max]",
        ),
        (
            r#"{"fov_deg": [-200, 200]}"#,
            "config.fov_deg: must be [min, max]",
        ),
        (
            r#"{"max_range": 0}"#,
            "config.max_range: must be a distance > 0 m, got 0",
        ),
        (
            r#"{"range_bands": [10]}"#,
            "config.range_bands: needs at least two edges",
        ),
        (
            r#"{"range_bands": [-1, 10]}"#,
            "config.range_bands: edge 0 must be a distance >= 0 m, got -1",
        ),
        (
            r#"{"range_bands": [0, 10, 10]}"#,
            "config.range_bands: edges must increase, but edge 2 (10) is not above edge 1 (10)",
        ),
    ] {
        let c: DetectionEvalConfig = serde_json::from_str(bad).unwrap();
        let err = c.validate().unwrap_err().to_string();
        assert!(err.starts_with(message), "{bad}: {err}");
    }
    // Not a pair: refused by serde.
    assert!(serde_json::from_str::<DetectionEvalConfig>(r#"{"fov_deg": [1, 2, 3]}"#).is_err());
    assert!(serde_json::from_str::<DetectionEvalConfig>(r#"{"fov_deg": 40}"#).is_err());
}
