use crate::config::*;

fn parsed<C: serde::de::DeserializeOwned>(json: &str) -> Result<C, String> {
    serde_json::from_str(json).map_err(|e| e.to_string())
}
/// Every key of `C`'s serialised defaults is documented in `docs`, and nothing more.
#[track_caller]
fn assert_documented<C: Default + serde::Serialize>(docs: &[(&str, &str)]) {
    let defaults = serde_json::to_value(C::default()).unwrap();
    let keys: Vec<String> = defaults.as_object().unwrap().keys().cloned().collect();
    let mut documented: Vec<String> = docs.iter().map(|(k, _)| k.to_string()).collect();
    documented.sort();
    assert_eq!(keys, documented, "{}", std::any::type_name::<C>());
}
fn ground(json: &str) -> Result<(), String> {
    parsed::<GroundConfig>(json)?.validate()
}
fn background(json: &str) -> Result<(), String> {
    parsed::<BackgroundConfig>(json)?.validate()
}
fn euclidean(json: &str) -> Result<(), String> {
    parsed::<EuclideanConfig>(json)?.validate()
}
fn region(json: &str) -> Result<(), String> {
    parsed::<RegionConfig>(json)?.validate()
}

#[test]
fn defaults_are_valid_and_documented() {
    assert_eq!(
        (
            ground("{}"),
            background("{}"),
            euclidean("{}"),
            region("{}")
        ),
        (Ok(()), Ok(()), Ok(()), Ok(()))
    );
    assert_documented::<GroundConfig>(GROUND_DOCS);
    assert_documented::<BackgroundConfig>(BACKGROUND_DOCS);
    assert_documented::<EuclideanConfig>(EUCLIDEAN_DOCS);
    assert_documented::<RegionConfig>(REGION_DOCS);
}

#[test]
fn bad_values_are_errors_naming_the_key() {
    let cases: Vec<(Result<(), String>, &str)> = vec![
        (
            ground(r#"{"max_distance": -1}"#),
            "config.max_distance: must be finite and > 0 (got -1)",
        ),
        (
            ground(r#"{"max_distance": 0}"#),
            "config.max_distance: must be finite and > 0 (got 0)",
        ),
        (
            ground(r#"{"reference_normal": [0, 0, 0]}"#),
            "config.reference_normal: must be finite and not all 0 (got [0, 0, 0])",
        ),
        (
            ground(r#"{"max_angle_deg": 91}"#),
            "config.max_angle_deg: must be within 0..=90 (got 91)",
        ),
        (
            ground(r#"{"iterations": 0}"#),
            "config.iterations: must be within 1..=1000000 (got 0)",
        ),
        (
            ground(r#"{"max_pending": 0}"#),
            "config.max_pending: must be within 1..=18446744073709551615 (got 0)",
        ),
        (
            background(r#"{"learn_frames": 0}"#),
            "config.learn_frames: must be within 1..=100000 (got 0)",
        ),
        (
            background(r#"{"cell": 0}"#),
            "config.cell: must be finite and > 0 (got 0)",
        ),
        (
            background(r#"{"learn_frames": 5}"#),
            "config.min_hits: must be within 1..=5 (got 8)",
        ),
        (
            background(r#"{"min_hits": 0}"#),
            "config.min_hits: must be within 1..=10 (got 0)",
        ),
        (
            background(r#"{"dilate": 2}"#),
            "config.dilate: must be within 0..=1 (got 2)",
        ),
        (
            euclidean(r#"{"tolerance": -0.3}"#),
            "config.tolerance: must be finite and > 0 (got -0.3)",
        ),
        (
            euclidean(r#"{"range_factor": 1.5}"#),
            "config.range_factor: must be within 0..=1 (got 1.5)",
        ),
        (
            euclidean(r#"{"range_factor": -0.01}"#),
            "config.range_factor: must be within 0..=1 (got -0.01)",
        ),
        (
            euclidean(r#"{"min_size": 0}"#),
            "config.min_size: must be within 1..=18446744073709551615 (got 0)",
        ),
        (
            euclidean(r#"{"min_size": 30, "max_size": 20}"#),
            "config.max_size: must be >= min_size (got 20 < 30)",
        ),
        (
            region(r#"{"k": 2}"#),
            "config.k: must be within 3..=1000 (got 2)",
        ),
        (
            region(r#"{"smoothness_deg": 0}"#),
            "config.smoothness_deg: must be finite and > 0 (got 0)",
        ),
        (
            region(r#"{"smoothness_deg": 120}"#),
            "config.smoothness_deg: must be within 0..=90 (got 120)",
        ),
        (
            region(r#"{"curvature_threshold": -1}"#),
            "config.curvature_threshold: must be finite and >= 0 (got -1)",
        ),
    ];
    for (got, expected) in cases {
        assert_eq!(got, Err(expected.to_string()));
    }
}

#[test]
fn unknown_keys_and_wrong_types_are_errors() {
    let cases = [
        (ground(r#"{"max_dist": 0.1}"#), "unknown field `max_dist`"),
        (
            ground(r#"{"reference_normal": [0, 1]}"#),
            "expected an array of length 3",
        ),
        (background(r#"{"dilate": -1}"#), "invalid value"),
        (region(r#"{"k": "thirty"}"#), "invalid type"),
    ];
    for (got, expected) in cases {
        let err = got.unwrap_err();
        assert!(err.contains(expected), "{expected:?} not in {err:?}");
    }
}
