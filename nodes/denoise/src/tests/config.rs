use crate::Denoise;
use crate::config::{DenoiseConfig, OutlierMode};
use runtime_sdk::prelude::*;
use runtime_sdk::testing;

fn validate_json(json: &str) -> Result<(), NodeError> {
    testing::validate_json::<Denoise>(json)
}

fn error_of(json: &str) -> String {
    testing::config_error::<Denoise>(json)
}

#[test]
fn defaults_partial_configs_and_unknown_keys() {
    let config = testing::empty_config::<DenoiseConfig>();
    assert_eq!(
        (
            config.outlier,
            config.radius,
            config.voxel_leaf,
            config.max_pending
        ),
        (OutlierMode::Radius, 0.55, 0.0, 1000)
    );
    let partial: DenoiseConfig =
        serde_json::from_str(r#"{"outlier": "statistical", "k": 6}"#).expect("partial");
    assert_eq!(
        (partial.outlier, partial.k, partial.std_ratio),
        (OutlierMode::Statistical, 6, 1.0)
    );
    assert!(validate_json("{}").is_ok());
    assert!(error_of(r#"{"voxel_size": 0.1}"#).contains("voxel_size"));
    assert!(error_of(r#"{"outlier": "median"}"#).starts_with("config.outlier"));
}

#[test]
fn bad_values_name_their_key() {
    for (json, want) in [
        (
            r#"{"voxel_leaf": -1}"#,
            "config.voxel_leaf: must be finite and >= 0 (got -1)",
        ),
        (
            r#"{"x_min": 4}"#,
            "config.x_max: must be >= x_min (got 3 < 4)",
        ),
        (
            r#"{"clutter_min_hits": 30}"#,
            "config.clutter_min_hits: must be within 1..=20 (got 30)",
        ),
    ] {
        assert_eq!(error_of(json), want);
    }
    testing::assert_errors_start_with(
        &[
            (r#"{"z_max": -1}"#, "config.z_max"),
            (r#"{"y_min": 9}"#, "config.y_max"),
            (r#"{"range_min": -1}"#, "config.range_min"),
            (r#"{"range_max": -1}"#, "config.range_max"),
            (r#"{"clutter_speed": -0.1}"#, "config.clutter_speed"),
            (r#"{"clutter_cell": 0}"#, "config.clutter_cell"),
            (r#"{"clutter_window": 0}"#, "config.clutter_window"),
            (r#"{"k": 0}"#, "config.k"),
            (r#"{"radius": 0}"#, "config.radius"),
            (r#"{"max_pending": 0}"#, "config.max_pending"),
        ],
        validate_json,
    );
    // JSON has no NaN; a NaN from code is still caught.
    let nan = DenoiseConfig {
        std_ratio: f32::NAN,
        ..DenoiseConfig::default()
    };
    assert!(Denoise::checked(nan).is_err_and(|e| e.0.starts_with("config.std_ratio")));
}

#[test]
fn every_config_key_is_documented() {
    runtime_sdk::testing::assert_config_documented::<Denoise>();
}
