//! `runtime compare` and `runtime sweep`: any nodes side by side, figures from the
//! evaluators downstream of each.

use e2e_tests::*;
use std::path::Path;

/// One short simulated scene, fanned out to three clusterers (two of the same kind), each
/// scored by its own evaluator; `loose` has a second evaluator, `dyn` none.
fn fan_out(dir: &Path) -> std::path::PathBuf {
    let yaml = format!(
        r#"
name: cmp
nodes:
  source:
    plugin: radar-sim
    config: {{ scenario: front-p2-diagonal-up-slow, frames: 60 }}
  tight: {{ plugin: dbscan, config: {{ eps: 0.05 }}, inputs: {{ cloud: source/cloud }} }}
  loose: {{ plugin: dbscan, config: {{ eps: 0.3 }}, inputs: {{ cloud: source/cloud }} }}
  dyn: {{ plugin: dynamic-dbscan, inputs: {{ cloud: source/cloud }} }}
  eval-tight:
    plugin: cluster-eval
    config: {{ print: false, json: "{dir}/eval-tight.json" }}
    inputs: {{ clusters: tight/clusters, truth: source/truth }}
  eval-loose: {{ plugin: cluster-eval, config: {{ print: false }}, inputs: {{ clusters: loose/clusters, truth: source/truth }} }}
  eval-loose2: {{ plugin: cluster-eval, config: {{ print: false, min_recall: 0.5 }}, inputs: {{ clusters: loose/clusters, truth: source/truth }} }}
"#,
        dir = dir.display()
    );
    graph(dir, "cmp.yaml", &yaml)
}

#[test]
fn compare_tabulates_any_candidates_with_figures_from_their_own_evaluators() {
    let dir = tempfile::tempdir().unwrap();
    let g = fan_out(dir.path());
    let (json, png) = (dir.path().join("cmp.json"), dir.path().join("cmp.png"));
    let mut cmd = runtime();
    cmd.arg("compare")
        .arg(&g)
        .args(["--candidates", "tight,loose,dyn", "--json"])
        .arg(&json)
        .arg("--chart")
        .arg(&png);
    let o = run_with_timeout(&mut cmd, 60);
    assert!(o.status.success(), "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("comparison ("), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    let nodes: Vec<&str> = rows.iter().map(|r| r["node"].as_str().unwrap()).collect();
    assert_eq!(nodes, ["tight", "loose", "dyn"]);
    assert_eq!(rows[0]["evaluators"], serde_json::json!(["eval-tight"]));
    let mut loose: Vec<&str> = rows[1]["evaluators"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap())
        .collect();
    loose.sort();
    assert_eq!(loose, ["eval-loose", "eval-loose2"]);
    // The figures are the evaluator's own: compare with eval-tight's JSON report.
    let eval: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("eval-tight.json")).unwrap())
            .unwrap();
    let all_row = eval["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["scenario"] == "all")
        .unwrap();
    let figure = |row: &serde_json::Value, name: &str| {
        row["figures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f[0] == name)
            .map(|f| f[1].as_f64().unwrap())
    };
    assert_eq!(
        figure(&rows[0], "accuracy"),
        all_row["frame_accuracy_pct"].as_f64()
    );
    assert_eq!(figure(&rows[0], "frames"), Some(60.0));
    // eps 0.05 finds (almost) nothing, eps 0.3 finds clusters: the rows differ.
    assert!(
        figure(&rows[0], "clusters_per_frame").unwrap()
            < figure(&rows[1], "clusters_per_frame").unwrap()
    );
    for r in rows {
        assert_eq!(r["messages"], 60);
        assert!(r["p50_us"].as_f64().unwrap() > 0.0, "{r}");
    }
    // Two evaluators of one candidate: the clash is named, not hidden.
    assert!(
        out.contains("`loose`: figure `accuracy` sent again by"),
        "{out}"
    );
    assert!(
        out.contains("no node downstream of `dyn` sent figures"),
        "{out}"
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");

    // An evaluator downstream of two candidates measures neither alone: not attributed.
    let o = runtime_on("compare", &g, &["--candidates", "source,tight"], 60);
    assert!(o.status.success(), "{}", all(&o));
    assert!(
        stdout(&o).contains(
            "figures of `eval-tight` depend on several candidates (source, tight); not shown"
        ),
        "{}",
        stdout(&o)
    );
}

#[test]
fn compare_needs_candidates_and_names_unknown_ones() {
    let dir = tempfile::tempdir().unwrap();
    let g = fan_out(dir.path());
    let o = runtime_on("compare", &g, &[], 30);
    assert_fails_with(&o, &["nothing to compare: give --candidates"]);
    let o = runtime_on("compare", &g, &["--candidates", "tight,lose"], 30);
    assert_fails_with(
        &o,
        &[
            "compare.candidates[1]: there is no node `lose`",
            "did you mean `loose`?",
        ],
    );
}

#[test]
fn sweep_runs_every_point_and_tabulates_the_figure() {
    let (dir, [json]) = scratch(["sweep.json"]);
    let yaml = format!(
        r#"
name: sw
nodes:
  source: {{ plugin: radar-sim, config: {{ scenario: front-p2-diagonal-up-slow, frames: 40 }} }}
  a: {{ plugin: dbscan, inputs: {{ cloud: source/cloud }} }}
  eval: {{ plugin: cluster-eval, config: {{ print: false }}, inputs: {{ clusters: a/clusters, truth: source/truth }} }}
compare: {{ candidates: [a] }}
sweep:
  metric: clusters_per_frame
  json: "{}"
  points:
    - {{ label: tight, set: {{ nodes.a.config.eps: 0.05 }} }}
    - {{ label: loose, set: {{ nodes.a.config.eps: 0.3 }} }}
"#,
        json.display()
    );
    let g = graph(dir.path(), "sweep.yaml", &yaml);
    let o = runtime_on("sweep", &g, &[], 60);
    assert!(o.status.success(), "{}", all(&o));
    assert!(
        stdout(&o).contains("a: clusters_per_frame"),
        "{}",
        stdout(&o)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    assert_eq!(points[0]["label"], "tight");
    let value = |p: &serde_json::Value| {
        p["comparison"]["rows"][0]["figures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f[0] == "clusters_per_frame")
            .unwrap()[1]
            .as_f64()
            .unwrap()
    };
    assert!(value(&points[0]) < value(&points[1]), "{v}");

    // A bad point is caught before anything runs, naming the point.
    let bad = std::fs::read_to_string(&g)
        .unwrap()
        .replace("nodes.a.config.eps: 0.3", "nodes.a.config.epz: 0.3");
    std::fs::write(&g, bad).unwrap();
    let o = runtime_on("sweep", &g, &[], 60);
    assert_fails_with(&o, &["sweep.points[1] (`loose`)", "epz"]);
    assert!(!all(&o).contains("sweep ["), "no point ran: {}", all(&o));
}
