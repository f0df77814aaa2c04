//! Bad `randomize:` ranges are refused naming the key; the randomised dataset graph.

use super::{config, fixed, ranges};
use crate::randomize::RandomizeConfig;
use crate::sim::{SimConfig, Simulator};

#[test]
fn bad_randomize_ranges_are_refused_naming_the_key() {
    let bad = |r: RandomizeConfig| Simulator::new(config("0", 1, Some(r))).err().unwrap();
    let none = RandomizeConfig::default;
    for (json, message) in [
        (
            r#"{"pitch_deg": [20, 10]}"#,
            "config.randomize.pitch_deg: [20, 10] — min must be ≤ max",
        ),
        (
            r#"{"height": [0, 2]}"#,
            "config.randomize.height: [0, 2] — a mounting height must lie in (0, 5] m",
        ),
        (
            r#"{"height": [1, 6]}"#,
            "config.randomize.height: [1, 6] — a mounting height must lie in (0, 5] m",
        ),
        (
            r#"{"pitch_deg": [-50, 0]}"#,
            "config.randomize.pitch_deg: [-50, 0] — the pitch must lie within ±45°",
        ),
        (
            r#"{"density": [0, 2]}"#,
            "config.randomize.density: [0, 2] — a multiplier must lie in (0, 10]",
        ),
        (
            r#"{"clutter": [-1, 2]}"#,
            "config.randomize.clutter: [-1, 2] — a multiplier must lie in (0, 10]",
        ),
        (
            r#"{"multipath": [1, 40]}"#,
            "config.randomize.multipath: [1, 40] — a multiplier must lie in (0, 10]",
        ),
        (
            r#"{"power_scale": [0, 1]}"#,
            "config.randomize.power_scale: [0, 1] — a multiplier must lie in (0, 10]",
        ),
        (
            r#"{"power_offset": [-50, 8]}"#,
            "config.randomize.power_offset: [-50, 8] — a power offset must lie within ±40 dB",
        ),
        (
            r#"{"height_error": [0.3, -0.3]}"#,
            "config.randomize.height_error: [0.3, -0.3] — min must be ≤ max",
        ),
        (
            r#"{"height_error": [-3, 0.3]}"#,
            "config.randomize.height_error: [-3, 0.3] — a height error must lie within ±2 m",
        ),
    ] {
        let r: RandomizeConfig = runtime_sdk::export::parse_config(json).unwrap();
        assert_eq!(bad(r), message, "{json}");
    }
    // JSON has no NaN or infinity.
    for (r, message) in [
        (
            RandomizeConfig {
                angle_noise: Some([f32::NAN, 1.0]),
                ..none()
            },
            "config.randomize.angle_noise: [NaN, 1] — must be two finite numbers",
        ),
        (
            RandomizeConfig {
                power_offset: Some([-8.0, f32::INFINITY]),
                ..none()
            },
            "config.randomize.power_offset: [-8, inf] — must be two finite numbers",
        ),
    ] {
        assert_eq!(bad(r), message);
    }
    let mut c = config("0", 1, None);
    c.radar.pitch_deg = 60.0;
    assert_eq!(
        Simulator::new(c).err().unwrap(),
        "config.radar.pitch_deg: must lie within ±45°, got 60"
    );
    // Unknown keys and malformed ranges, as the runtime parses a graph's config.
    let parse = |json: &str| {
        runtime_sdk::export::parse_config::<SimConfig>(json)
            .err()
            .unwrap()
            .to_string()
    };
    let typo = parse(r#"{"randomize": {"hieght": [1, 2]}}"#);
    assert!(
        typo.starts_with(
            "config.randomize.hieght: unknown field `hieght`, expected one of `height`, `pitch_deg`"
        ),
        "{typo}"
    );
    let three = parse(r#"{"randomize": {"height": [1, 2, 3]}}"#);
    assert!(three.starts_with("config.randomize.height: "), "{three}");
    let scalar = parse(r#"{"randomize": {"density": 2}}"#);
    assert!(scalar.starts_with("config.randomize.density: "), "{scalar}");
    // min == max is allowed: a fixed value.
    assert!(
        Simulator::new(config(
            "0",
            1,
            Some(RandomizeConfig {
                pitch_deg: fixed(-10.0),
                ..none()
            })
        ))
        .is_ok()
    );
}

#[test]
fn the_randomized_dataset_graph_is_dataset_features_with_a_randomized_source() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../graphs");
    let read = |name: &str| -> serde_yaml::Value {
        serde_yaml::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
    };
    let (plain, rand) = (
        read("dataset-features.yaml"),
        read("dataset-features-randomized.yaml"),
    );
    let nodes = |g: &serde_yaml::Value| g["nodes"].as_mapping().unwrap().clone();
    let (a, b) = (nodes(&plain), nodes(&rand));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same nodes in the same order"
    );
    for (id, node) in &a {
        assert_eq!(node["plugin"], b[id]["plugin"], "{id:?}");
        assert_eq!(node["inputs"], b[id]["inputs"], "{id:?}");
    }
    assert_eq!(b["dataset"]["config"]["path"], "out/features-rand.csv");
    assert_eq!(
        b["dataset-raw"]["config"]["path"],
        "out/features-rand-raw.csv"
    );
    let source: SimConfig = serde_yaml::from_value(b["source"]["config"].clone()).unwrap();
    assert_eq!(
        (source.scenario.as_str(), source.seed, source.frames),
        ("paper", 3, 360)
    );
    assert_eq!(source.randomize, Some(ranges()));
    source.check().unwrap();
    // The commented block in dataset-features.yaml is the same source config.
    let text = std::fs::read_to_string(dir.join("dataset-features.yaml")).unwrap();
    let block: String = text
        .lines()
        .map(str::trim_start)
        .skip_while(|l| *l != "#   config:")
        .take_while(|l| l.starts_with("#   "))
        .map(|l| format!("{}\n", &l[4..]))
        .collect();
    let commented: serde_yaml::Value = serde_yaml::from_str(&block).unwrap();
    let commented: SimConfig = serde_yaml::from_value(commented["config"].clone()).unwrap();
    assert_eq!(commented, source);
}
