//! The node through its exported C declaration (`runtime_sdk::testing`), as the
//! runtime drives it.

use super::*;
use runtime_sdk::abi::{STATUS_END, STATUS_OK};
use runtime_sdk::testing::{Instance, Kind, Plugin};
use std::time::{Duration, Instant};

fn kind() -> Kind {
    Plugin::new(crate::runtime_plugin_declaration).kind("mcap-source")
}

fn create(config: &str) -> Result<Instance, String> {
    kind().create(config)
}

/// Every output as (port index, payload, when its call returned), and the number of
/// `next` calls.
fn run(config: &str) -> (Vec<(u32, Vec<u8>, Instant)>, usize) {
    let mut node = create(config).unwrap();
    let (mut outputs, mut calls) = (Vec::new(), 0);
    loop {
        let call = node.next();
        let at = Instant::now();
        calls += 1;
        outputs.extend(
            call.outputs
                .into_iter()
                .map(|(port, bytes)| (port, bytes, at)),
        );
        match call.status {
            STATUS_OK => {}
            STATUS_END => break,
            _ => panic!("next failed: {}", call.error),
        }
    }
    (outputs, calls)
}

fn config(path: &Path, speed: &str) -> String {
    format!(
        "{{\"path\":{:?},\"speed\":\"{speed}\"}}",
        path.display().to_string()
    )
}

#[test]
fn keys_of_another_plugin_are_ignored_with_a_warning() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(2), None);
    let config = format!(
        "{{\"path\":{:?},\"speed\":\"max\",\"scenario\":\"walk\",\"frames\":200,\"seed\":7}}",
        path.display().to_string()
    );
    let parsed: crate::McapSourceConfig = runtime_sdk::export::parse_config(&config).unwrap();
    let w = parsed.ignored_warning().unwrap();
    assert!(
        w.starts_with(
            "config keys `frames`, `scenario`, `seed` (did you mean `speed`?) are not mcap-source's"
        ),
        "{w}"
    );
    let typo: crate::McapSourceConfig =
        runtime_sdk::export::parse_config(r#"{"path":"x","chanels":{}}"#).unwrap();
    assert!(
        typo.ignored_warning()
            .unwrap()
            .contains("`chanels` (did you mean `channels`?)")
    );
    assert_eq!(run(&config).0.len(), 4);
    let defaults = kind().config_defaults();
    assert_eq!(
        (
            &defaults["path"],
            &defaults["speed"],
            &defaults["progress_every"]
        ),
        (&"".into(), &"recorded".into(), &0.into())
    );
    assert!(defaults["channels"].as_object().unwrap().is_empty());
    assert_eq!(defaults.as_object().unwrap().len(), 4);
}

#[test]
fn declares_one_output_per_schema_with_radar_sim_names_first() {
    let k = kind();
    let names: Vec<&str> = k.outputs().iter().map(|p| p.0).collect();
    assert_eq!(
        names,
        [
            "cloud",
            "truth",
            "clusters",
            "features",
            "detections",
            "tracks"
        ]
    );
    assert!(k.inputs().is_empty());
}

#[test]
fn max_speed_sends_one_log_time_per_call_at_once() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(10), None);
    let t0 = Instant::now();
    let (outputs, calls) = run(&config(&path, "max"));
    assert!(
        t0.elapsed() < Duration::from_millis(500),
        "{:?}",
        t0.elapsed()
    );
    assert_eq!(outputs.len(), 20);
    assert_eq!(calls, 11, "one call per frame, then the end");
    assert_eq!(
        outputs.iter().map(|o| o.0).collect::<Vec<_>>(),
        [0, 1].repeat(10)
    );
    assert_eq!(
        outputs[4].1,
        schemas::encode(&cloud(2, 200_000_000)).unwrap()
    );
}

#[test]
fn recorded_speed_reproduces_the_gaps() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(4), None); // 100 ms apart: 300 ms in all
    let t0 = Instant::now();
    let (outputs, _) = run(&config(&path, "recorded"));
    let took = t0.elapsed();
    assert!(
        took >= Duration::from_millis(290) && took < Duration::from_millis(900),
        "{took:?}"
    );
    let gap = outputs[2].2 - outputs[0].2;
    assert!(
        gap >= Duration::from_millis(90) && gap < Duration::from_millis(250),
        "{gap:?}"
    );
    assert!(
        outputs[1].2 - outputs[0].2 < Duration::from_millis(20),
        "a cloud and its truth go out together"
    );
}

#[test]
fn bad_configs_are_refused_with_the_key() {
    let err = create("{}").unwrap_err();
    assert!(err.contains("config.path: missing"), "{err}");
    let err = create("{\"path\":\"x.mcap\",\"speed\":\"fast\"}").unwrap_err();
    assert!(err.contains("speed") && err.contains("recorded"), "{err}");
    let err = create("{\"path\":\"x.mcap\",\"channels\":{\"clouds\":\"a/b\"}}").unwrap_err();
    assert!(
        err.contains("`clouds` is not an output port of mcap-source (its ports: cloud, truth,"),
        "{err}"
    );
    let err = create("{\"path\":\"/nonexistent/x.mcap\"}").unwrap_err();
    assert!(err.contains("cannot open /nonexistent/x.mcap"), "{err}");
}
