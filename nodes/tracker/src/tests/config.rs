use crate::config::{Association, Emit, Model, TrackerConfig};
use crate::node::TrackerNode;
use crate::{Tracker, csv::TrackCsvConfig};
use runtime_sdk::Node;

fn parse(json: &str) -> TrackerConfig {
    serde_json::from_str(json).unwrap_or_else(|e| panic!("{json}: {e}"))
}

fn error_of(json: &str) -> String {
    parse(json).check().expect_err(json).to_string()
}

#[test]
fn empty_config_is_the_documented_default() {
    let c = parse("{}");
    assert_eq!(c, TrackerConfig::default());
    assert!(c.check().is_ok());
    assert_eq!(
        (c.model, c.association, c.emit),
        (Model::Cv2d, Association::Hungarian, Emit::Confirmed)
    );
    assert_eq!(
        (c.q, c.sigma, c.gate, c.max_dz),
        (0.01, 0.1, 9.21, Some(0.8))
    );
    assert_eq!((c.confirm_hits, c.confirm_window, c.max_misses), (3, 5, 5));
    assert_eq!(c.area, [-3.0, 3.0, 0.0, 7.5]);
}

#[test]
fn every_key_is_documented_in_order() {
    let value = serde_json::to_value(TrackerConfig::default()).unwrap();
    let mut keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    let mut documented: Vec<&str> = TrackerNode::config_docs().iter().map(|d| d.0).collect();
    keys.sort_unstable();
    documented.sort_unstable();
    assert_eq!(keys, documented);
}

#[test]
fn enum_values_and_null_parse() {
    let c = parse(r#"{"model": "cv3d", "association": "greedy", "emit": "all", "max_dz": null}"#);
    assert_eq!(
        (c.model, c.association, c.emit, c.max_dz),
        (Model::Cv3d, Association::Greedy, Emit::All, None)
    );
    assert!(c.check().is_ok());
    assert!(serde_json::from_str::<TrackerConfig>(r#"{"model": "cv4d"}"#).is_err());
    assert!(serde_json::from_str::<TrackerConfig>(r#"{"association": "auction"}"#).is_err());
}

#[test]
fn unknown_key_is_an_error_naming_it() {
    let err = runtime_sdk::testing::parse_error::<TrackerConfig>(r#"{"sigmaa": 0.1}"#);
    assert!(err.contains("sigmaa"), "{err}");
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        (r#"{"sigma": -0.1}"#, "config.sigma"),
        (r#"{"sigma": 0}"#, "config.sigma"),
        (r#"{"q": -1}"#, "config.q"),
        (r#"{"dt": 0}"#, "config.dt"),
        (r#"{"gate": -9.21}"#, "config.gate"),
        (r#"{"init_velocity_std": 0}"#, "config.init_velocity_std"),
        (r#"{"max_dz": 0}"#, "config.max_dz"),
        (
            r#"{"confirm_hits": 4, "confirm_window": 3}"#,
            "config.confirm_hits",
        ),
        (r#"{"confirm_hits": 0}"#, "config.confirm_hits"),
        (
            r#"{"confirm_window": 65, "confirm_hits": 3}"#,
            "config.confirm_window",
        ),
        (r#"{"max_misses": 0}"#, "config.max_misses"),
        (r#"{"max_coast_s": 0}"#, "config.max_coast_s"),
        (r#"{"max_coast_s": -1.5}"#, "config.max_coast_s"),
        (r#"{"coast_ratio": 0}"#, "config.coast_ratio"),
        (r#"{"static_confirm_s": 0}"#, "config.static_confirm_s"),
        (r#"{"static_confirm_s": -1}"#, "config.static_confirm_s"),
        (r#"{"static_radius": 0}"#, "config.static_radius"),
        (r#"{"coast_ratio": -1}"#, "config.coast_ratio"),
        (r#"{"area": [3, -3, 0, 7.5]}"#, "config.area"),
        (r#"{"area": [-3, 3, 5, 5]}"#, "config.area"),
        (r#"{"class_confidence": 1.5}"#, "config.class_confidence"),
        (r#"{"min_score": -0.1}"#, "config.min_score"),
        (r#"{"class_decay": 0}"#, "config.class_decay"),
        (r#"{"class_hysteresis": 0.5}"#, "config.class_hysteresis"),
        (r#"{"z_alpha": 1.5}"#, "config.z_alpha"),
    ];
    runtime_sdk::testing::assert_errors_start_with(&cases, |json| parse(json).check());
    assert!(error_of(r#"{"confirm_hits": 4, "confirm_window": 3}"#).contains("4 > 3"));
    // An area of the wrong length does not parse.
    assert!(serde_json::from_str::<TrackerConfig>(r#"{"area": [0, 1, 2]}"#).is_err());
    // Boundaries that are fine.
    for json in [
        r#"{"q": 0}"#,
        r#"{"confirm_hits": 5, "confirm_window": 5}"#,
        r#"{"confirm_hits": 1, "confirm_window": 64}"#,
    ] {
        assert!(parse(json).check().is_ok(), "{json}");
    }
}

#[test]
fn constructors_refuse_a_bad_config() {
    let bad = TrackerConfig {
        sigma: -1.0,
        ..Default::default()
    };
    assert!(Tracker::new(bad.clone()).is_err());
    assert!(TrackerNode::validate(&bad).is_err());
    assert!(TrackerNode::new(bad).is_err());
    let err = TrackCsvConfig::default().check().unwrap_err().to_string();
    assert!(err.starts_with("config.path"), "{err}");
    assert!(
        serde_json::from_str::<TrackCsvConfig>(r#"{"path": "a.csv", "append": true}"#).is_err()
    );
}

#[test]
fn a_scene_gives_the_area() {
    let c = parse(r#"{"scene": {"x": [-5, 5], "y": [0.3, 9], "z": [0, 2.5]}}"#);
    assert!(c.check().is_ok());
    assert_eq!(c.effective_area(), [-5.0, 5.0, 0.30000001192092896, 9.0]);
    assert!(c.in_area(4.5, 8.0) && !TrackerConfig::default().in_area(4.5, 8.0));
    assert_eq!(
        error_of(r#"{"scene": {"y": [3, 3]}}"#),
        "config.scene.y: must be [min, max] with finite min < max, got [3, 3]"
    );
}

#[test]
fn recover_keys_are_checked() {
    assert!(error_of(r#"{"recover_time": -1}"#).contains("config.recover_time"));
    assert!(error_of(r#"{"recover_distance": 0}"#).contains("config.recover_distance"));
    let c = parse(r#"{"recover_time": 1.5}"#);
    assert_eq!((c.recover_time, c.recover_distance), (1.5, 1.0));
}
