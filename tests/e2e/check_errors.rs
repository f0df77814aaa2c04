//! `runtime check`: one test per class of bad input, asserting the message names the
//! file, the key path and the fix.

use e2e_tests::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn check(dir: &Path, yaml: &str) -> String {
    let file = graph(dir, "g.yaml", yaml);
    let o = runtime_on("check", &file, &[], 60);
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

/// `runtime check` of `yaml` in a fresh folder: its output, which must hold each of `says`.
fn check_says(yaml: &str, says: &[&str]) -> String {
    let d = tmp();
    let text = check(d.path(), yaml);
    for s in says {
        assert!(text.contains(s), "missing {s:?} in:\n{text}");
    }
    text
}

/// A graph of one node `a` of kind `plugin` loaded from the fixture library `name`.
fn fixture_graph(plugin: &str, name: &str) -> String {
    format!(
        "name: x\nnodes:\n  a:\n    plugin: {plugin}\n    path: {}\n",
        fixture(name)
    )
}

/// A graph of `SOURCE` and a summary sink with `inputs`.
fn sink_graph(inputs: &str) -> String {
    format!(
        "name: x\nnodes:\n{SOURCE}  sink:\n    plugin: summary-sink\n    inputs: {{ {inputs} }}\n"
    )
}

const SOURCE: &str = "  src:\n    plugin: cloud-source\n";

#[test]
fn yaml_syntax_error_names_the_line() {
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: cloud-source\n   inputs: [\n",
        &["g.yaml:5:4: YAML syntax error"],
    );
}

#[test]
fn unknown_key_names_its_path_and_the_valid_keys() {
    check_says(
        &format!("name: x\nnodes:\n{SOURCE}    rate: 3\n"),
        &["nodes.src.rate: unknown key `rate`; expected one of: plugin, path"],
    );
    check_says(
        &format!("name: x\nnodez: {{}}\nnodes:\n{SOURCE}"),
        &["nodez: unknown key `nodez`"],
    );
}

#[test]
fn missing_required_key() {
    check_says(
        "name: x\nnodes:\n  a:\n    config: {}\n",
        &["nodes.a.plugin: missing; add `plugin:`"],
    );
}

#[test]
fn unknown_node_kind_suggests_the_closest() {
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: cloud-sorce\n",
        &[
            "nodes.a.plugin: unknown node kind `cloud-sorce`",
            "fix: did you mean `cloud-source`?",
        ],
    );
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: quantum-teleporter\n",
        &[
            "fix: known kinds: ",
            "cloud-source, cloud-stats",
            "searched ",
            "RUNTIME_PLUGIN_PATH",
        ],
    );
}

#[test]
fn plugin_file_missing() {
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: x\n    path: nope/libx.so\n",
        &[
            "nodes.a.path: plugin file",
            "nope/libx.so does not exist",
            "fix: build the plugin",
        ],
    );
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
    check_says(
        &fixture_graph("x", "no_entry"),
        &[
            "is a library but not a node plugin: it exports none of the entry symbols `runtime_plugin_declaration_fixture_no_entry`, `runtime_plugin_declaration`",
        ],
    );
}

#[test]
fn abi_version_mismatch_prints_both_versions() {
    check_says(
        &fixture_graph("x", "bad_abi"),
        &["was built for node ABI version 999, but this runtime loads ABI versions 1–3"],
    );
}

#[test]
fn schema_version_mismatch_prints_both_versions() {
    check_says(
        &fixture_graph("old-cloud-source", "bad_schema"),
        &["port `cloud` uses schema PointCloud@v99, but this runtime has PointCloud@v1"],
    );
}

#[test]
fn input_wired_to_a_missing_node_or_port() {
    check_says(
        &sink_graph("in: scr/cloud"),
        &[
            "nodes.sink.inputs.in: wired to `scr/cloud`, but there is no node `scr`",
            "fix: did you mean `src/cloud`?",
        ],
    );
    check_says(
        &sink_graph("in: src/points"),
        &[
            "node `src` (cloud-source) has no output port `points`",
            "fix: its outputs: cloud",
        ],
    );
    check_says(
        &sink_graph("input: src/cloud"),
        &["nodes.sink.inputs.input: node kind `summary-sink` has no input port `input`"],
    );
    check_says(&sink_graph("in: src"), &["`src` is not `node/port`"]);
}

#[test]
fn port_schema_mismatch_prints_both_schema_ids() {
    check_says(
        "name: x\nnodes:\n  det:\n    plugin: detections-source\n  stats:\n    plugin: cloud-stats\n    inputs: { cloud: det/detections }\n",
        &[
            "nodes.stats.inputs.cloud: schema mismatch: `det/detections` sends Detections@v1, but input `cloud` of `stats` takes PointCloud@v1",
        ],
    );
}

#[test]
fn duplicate_node_ids() {
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: cloud-source\n  a:\n    plugin: summary-sink\n",
        &["YAML syntax error: nodes: duplicate entry with key \"a\""],
    );
}

#[test]
fn cycles_are_named() {
    let text = check_says(
        &format!(
            "name: x\nnodes:\n{SOURCE}  a:\n    plugin: cloud-stats\n    inputs: {{ cloud: b/cloud }}\n  b:\n    plugin: cloud-stats\n    inputs: {{ cloud: a/cloud }}\n"
        ),
        &[],
    );
    assert!(
        text.contains("nodes: the graph has a cycle: a → b → a")
            || text.contains("cycle: b → a → b"),
        "{text}"
    );
}

#[test]
fn unconnected_required_input() {
    check_says(
        &format!("name: x\nnodes:\n{SOURCE}  stats:\n    plugin: cloud-stats\n"),
        &["nodes.stats.inputs: required input `cloud` (PointCloud@v1) is not connected"],
    );
}

#[test]
fn node_config_rejected_by_the_node_itself() {
    let source = |config: &str| {
        format!("name: x\nnodes:\n  src:\n    plugin: cloud-source\n    config: {{ {config} }}\n")
    };
    check_says(
        &source("frams: 3"),
        &[
            "nodes.src.config: rejected by node kind `cloud-source`: config.frams: unknown field `frams`",
        ],
    );
    check_says(
        &source("frames: lots"),
        &["config.frames: invalid type: string \"lots\", expected u64"],
    );
    check_says(
        &source("period_ms: 0"),
        &["config.period_ms: must be a positive number"],
    );
}

#[test]
fn every_problem_is_reported_not_just_the_first() {
    check_says(
        "name: x\nnodes:\n  a:\n    plugin: nope\n  b:\n    plugin: summary-sink\n    inputs: { in: c/d }\n",
        &["2 problem(s) found"],
    );
}

#[test]
fn other_graph_level_mistakes() {
    check_says(
        "name: x\nnodes:\n  s:\n    plugin: summary-sink\n    inputs: {}\n",
        &["required input `in`"],
    );
    check_says(
        &format!("name: a/b\nnodes:\n{SOURCE}"),
        &["name: `a/b` cannot be a Zenoh key segment"],
    );
    check_says(
        "name: x\nnodes:\n  st:\n    plugin: cloud-stats\n    rate_hz: 5\n    inputs: { cloud: src/cloud }\n  src:\n    plugin: cloud-source\n    rate_hz: -1\n",
        &[
            "nodes.st.rate_hz: only sources are paced",
            "nodes.src.rate_hz: must be a positive rate",
        ],
    );
    check_says("", &["the file is empty"]);
    let o = run_with_timeout(runtime().args(["check", "no/such/graph.yaml"]), 30);
    assert_stderr_has(&o, "no/such/graph.yaml: no such graph file");
}

#[test]
fn a_good_graph_passes() {
    let o = run_with_timeout(runtime().args(["check", "graphs/indoor.yaml"]), 30);
    assert!(o.status.success(), "{}", all(&o));
    assert_stdout_has(
        &o,
        "graphs/indoor.yaml: ok — 11 nodes (1 sources), 15 links",
    );
}

#[test]
fn bad_set_arguments() {
    let o = run_with_timeout(
        runtime().args(["check", "graphs/indoor.yaml", "--set", "nodes.source"]),
        30,
    );
    assert_eq!(o.status.code(), Some(2));
    assert_stderr_has(&o, "--set nodes.source: expected KEY=VALUE");
    let o = run_with_timeout(
        runtime().args([
            "check",
            "graphs/indoor.yaml",
            "--set",
            "nodes.source.queue.policy=sometimes",
        ]),
        30,
    );
    assert_stderr_has(
        &o,
        "(from --set): nodes.source.queue.policy: unknown value `sometimes`; expected one of: block, drop-oldest",
    );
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
