//! `runtime check`: one test per class of bad input, asserting the message names the
//! file, the key path and the fix.

use e2e_tests::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn check(dir: &Path, yaml: &str) -> String {
    let file = graph(dir, "g.yaml", yaml);
    let o = run_with_timeout(runtime().arg("check").arg(&file), 60);
    let text = all(&o);
    assert_eq!(o.status.code(), Some(2), "check must fail:\n{text}");
    assert!(
        text.contains("g.yaml"),
        "the message must name the file:\n{text}"
    );
    text
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

const SOURCE: &str = "  src:\n    plugin: cloud-source\n";

#[test]
fn yaml_syntax_error_names_the_line() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: cloud-source\n   inputs: [\n",
    );
    assert!(text.contains("g.yaml:5:4: YAML syntax error"), "{text}");
}

#[test]
fn unknown_key_names_its_path_and_the_valid_keys() {
    let d = tmp();
    let text = check(d.path(), &format!("name: x\nnodes:\n{SOURCE}    rate: 3\n"));
    assert!(
        text.contains("nodes.src.rate: unknown key `rate`; expected one of: plugin, path"),
        "{text}"
    );
    let text = check(d.path(), &format!("name: x\nnodez: {{}}\nnodes:\n{SOURCE}"));
    assert!(text.contains("nodez: unknown key `nodez`"), "{text}");
}

#[test]
fn missing_required_key() {
    let d = tmp();
    let text = check(d.path(), "name: x\nnodes:\n  a:\n    config: {}\n");
    assert!(
        text.contains("nodes.a.plugin: missing; add `plugin:`"),
        "{text}"
    );
}

#[test]
fn unknown_node_kind_suggests_the_closest() {
    let d = tmp();
    let text = check(d.path(), "name: x\nnodes:\n  a:\n    plugin: cloud-sorce\n");
    assert!(
        text.contains("nodes.a.plugin: unknown node kind `cloud-sorce`"),
        "{text}"
    );
    assert!(text.contains("fix: did you mean `cloud-source`?"), "{text}");
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: quantum-teleporter\n",
    );
    assert!(
        text.contains("fix: known kinds: ") && text.contains("cloud-source, cloud-stats"),
        "{text}"
    );
    assert!(
        text.contains("searched ") && text.contains("RUNTIME_PLUGIN_PATH"),
        "{text}"
    );
}

#[test]
fn plugin_file_missing() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: x\n    path: nope/libx.so\n",
    );
    assert!(
        text.contains("nodes.a.path: plugin file") && text.contains("nope/libx.so does not exist"),
        "{text}"
    );
    assert!(text.contains("fix: build the plugin"), "{text}");
}

#[test]
fn plugin_file_that_is_not_a_library() {
    let d = tmp();
    std::fs::write(d.path().join("libfake.so"), "just text").unwrap();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: x\n    path: libfake.so\n",
    );
    assert!(
        text.contains("nodes.a.path:")
            && text.contains("libfake.so is not a loadable library (dlopen failed"),
        "{text}"
    );
}

/// The deliberately broken plugins, built once per test binary.
fn fixtures() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let target = root().join("target/fixtures");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args(["build", "--release", "--locked", "--manifest-path"])
            .arg(root().join("tests/fixtures/Cargo.toml"))
            .arg("--target-dir")
            .arg(&target)
            .status()
            .expect("run cargo");
        assert!(status.success(), "building tests/fixtures failed");
        target.join("release")
    })
}

fn fixture(name: &str) -> String {
    fixtures()
        .join(format!("libfixture_{name}.so"))
        .display()
        .to_string()
}

#[test]
fn library_without_the_entry_symbol() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n  a:\n    plugin: x\n    path: {}\n",
            fixture("no_entry")
        ),
    );
    assert!(
        text.contains("is a library but not a node plugin: it exports none of the entry symbols `runtime_plugin_declaration_fixture_no_entry`, `runtime_plugin_declaration`"),
        "{text}"
    );
}

#[test]
fn abi_version_mismatch_prints_both_versions() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n  a:\n    plugin: x\n    path: {}\n",
            fixture("bad_abi")
        ),
    );
    assert!(
        text.contains(
            "was built for node ABI version 999, but this runtime loads ABI versions 1–3"
        ),
        "{text}"
    );
}

#[test]
fn schema_version_mismatch_prints_both_versions() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n  a:\n    plugin: old-cloud-source\n    path: {}\n",
            fixture("bad_schema")
        ),
    );
    assert!(
        text.contains(
            "port `cloud` uses schema PointCloud@v99, but this runtime has PointCloud@v1"
        ),
        "{text}"
    );
}

#[test]
fn input_wired_to_a_missing_node_or_port() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n{SOURCE}  sink:\n    plugin: summary-sink\n    inputs: {{ in: scr/cloud }}\n"
        ),
    );
    assert!(
        text.contains("nodes.sink.inputs.in: wired to `scr/cloud`, but there is no node `scr`"),
        "{text}"
    );
    assert!(text.contains("fix: did you mean `src/cloud`?"), "{text}");
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n{SOURCE}  sink:\n    plugin: summary-sink\n    inputs: {{ in: src/points }}\n"
        ),
    );
    assert!(
        text.contains("node `src` (cloud-source) has no output port `points`")
            && text.contains("fix: its outputs: cloud"),
        "{text}"
    );
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n{SOURCE}  sink:\n    plugin: summary-sink\n    inputs: {{ input: src/cloud }}\n"
        ),
    );
    assert!(
        text.contains(
            "nodes.sink.inputs.input: node kind `summary-sink` has no input port `input`"
        ),
        "{text}"
    );
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n{SOURCE}  sink:\n    plugin: summary-sink\n    inputs: {{ in: src }}\n"
        ),
    );
    assert!(text.contains("`src` is not `node/port`"), "{text}");
}

#[test]
fn port_schema_mismatch_prints_both_schema_ids() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  det:\n    plugin: detections-source\n  stats:\n    plugin: cloud-stats\n    inputs: { cloud: det/detections }\n",
    );
    assert!(text.contains("nodes.stats.inputs.cloud: schema mismatch: `det/detections` sends Detections@v1, but input `cloud` of `stats` takes PointCloud@v1"), "{text}");
}

#[test]
fn duplicate_node_ids() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: cloud-source\n  a:\n    plugin: summary-sink\n",
    );
    assert!(
        text.contains("YAML syntax error: nodes: duplicate entry with key \"a\""),
        "{text}"
    );
}

#[test]
fn cycles_are_named() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!(
            "name: x\nnodes:\n{SOURCE}  a:\n    plugin: cloud-stats\n    inputs: {{ cloud: b/cloud }}\n  b:\n    plugin: cloud-stats\n    inputs: {{ cloud: a/cloud }}\n"
        ),
    );
    assert!(
        text.contains("nodes: the graph has a cycle: a → b → a")
            || text.contains("cycle: b → a → b"),
        "{text}"
    );
}

#[test]
fn unconnected_required_input() {
    let d = tmp();
    let text = check(
        d.path(),
        &format!("name: x\nnodes:\n{SOURCE}  stats:\n    plugin: cloud-stats\n"),
    );
    assert!(
        text.contains(
            "nodes.stats.inputs: required input `cloud` (PointCloud@v1) is not connected"
        ),
        "{text}"
    );
}

#[test]
fn node_config_rejected_by_the_node_itself() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  src:\n    plugin: cloud-source\n    config: { frams: 3 }\n",
    );
    assert!(text.contains("nodes.src.config: rejected by node kind `cloud-source`: config.frams: unknown field `frams`"), "{text}");
    let text = check(
        d.path(),
        "name: x\nnodes:\n  src:\n    plugin: cloud-source\n    config: { frames: lots }\n",
    );
    assert!(
        text.contains("config.frames: invalid type: string \"lots\", expected u64"),
        "{text}"
    );
    let text = check(
        d.path(),
        "name: x\nnodes:\n  src:\n    plugin: cloud-source\n    config: { period_ms: 0 }\n",
    );
    assert!(
        text.contains("config.period_ms: must be a positive number"),
        "{text}"
    );
}

#[test]
fn every_problem_is_reported_not_just_the_first() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  a:\n    plugin: nope\n  b:\n    plugin: summary-sink\n    inputs: { in: c/d }\n",
    );
    assert!(text.contains("2 problem(s) found"), "{text}");
}

#[test]
fn other_graph_level_mistakes() {
    let d = tmp();
    let text = check(
        d.path(),
        "name: x\nnodes:\n  s:\n    plugin: summary-sink\n    inputs: {}\n",
    );
    assert!(text.contains("required input `in`"), "{text}");
    let text = check(d.path(), &format!("name: a/b\nnodes:\n{SOURCE}"));
    assert!(
        text.contains("name: `a/b` cannot be a Zenoh key segment"),
        "{text}"
    );
    let text = check(
        d.path(),
        "name: x\nnodes:\n  st:\n    plugin: cloud-stats\n    rate_hz: 5\n    inputs: { cloud: src/cloud }\n  src:\n    plugin: cloud-source\n    rate_hz: -1\n",
    );
    assert!(
        text.contains("nodes.st.rate_hz: only sources are paced")
            && text.contains("nodes.src.rate_hz: must be a positive rate"),
        "{text}"
    );
    let text = check(d.path(), "");
    assert!(text.contains("the file is empty"), "{text}");
    let o = run_with_timeout(runtime().args(["check", "no/such/graph.yaml"]), 30);
    assert!(
        stderr(&o).contains("no/such/graph.yaml: no such graph file"),
        "{}",
        all(&o)
    );
}

#[test]
fn a_good_graph_passes() {
    let o = run_with_timeout(runtime().args(["check", "graphs/indoor.yaml"]), 30);
    assert!(o.status.success(), "{}", all(&o));
    assert!(
        stdout(&o).contains("graphs/indoor.yaml: ok — 11 nodes (1 sources), 15 links"),
        "{}",
        all(&o)
    );
}

#[test]
fn bad_set_arguments() {
    let o = run_with_timeout(
        runtime().args(["check", "graphs/indoor.yaml", "--set", "nodes.source"]),
        30,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--set nodes.source: expected KEY=VALUE"),
        "{}",
        all(&o)
    );
    let o = run_with_timeout(
        runtime().args([
            "check",
            "graphs/indoor.yaml",
            "--set",
            "nodes.source.queue.policy=sometimes",
        ]),
        30,
    );
    assert!(stderr(&o).contains("(from --set): nodes.source.queue.policy: unknown value `sometimes`; expected one of: block, drop-oldest"), "{}", all(&o));
}

/// Every graph the repository ships passes `runtime check` (plugins found, configs valid,
/// links typed), so a renamed key or port cannot leave a graph that only fails when a user
/// runs it.
#[test]
fn every_shipped_graph_passes_check() {
    let mut graphs: Vec<PathBuf> = std::fs::read_dir(root().join("graphs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    graphs.sort();
    assert!(graphs.len() >= 20, "graphs/ holds {} graphs", graphs.len());
    let mut failed = Vec::new();
    for g in &graphs {
        let o = run_with_timeout(runtime().arg("check").arg(g), 120);
        let text = all(&o);
        if o.status.code() != Some(0) || !text.contains(": ok —") {
            failed.push(format!("{}:\n{text}", g.display()));
        }
    }
    assert!(
        failed.is_empty(),
        "{} graph(s) fail `runtime check`:\n{}",
        failed.len(),
        failed.join("\n")
    );
}
