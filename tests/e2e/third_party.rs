//! A node crate outside the workspace, built by the graph's `build:` step and run in a graph.

use e2e_tests::*;

#[test]
fn third_party_node_is_built_by_its_build_step_and_runs_in_a_graph() {
    let (dir, [target]) = scratch(["target"]);
    let lib = target
        .join("release")
        .join(format!("libpower_gate{}", std::env::consts::DLL_SUFFIX));
    let manifest = root().join("examples/third-party-node/Cargo.toml");
    let out = dir.path().join("gated.jsonl");
    let g = graph(
        dir.path(),
        "third-party.yaml",
        &format!(
            "name: third-party\nnodes:\n  source:\n    plugin: cloud-source\n    config: {{ frames: 12 }}\n  gate:\n    plugin: power-gate\n    path: {}\n    build: cargo build --release --locked --quiet --manifest-path {} --target-dir {}\n    config: {{ min_power: 20.0 }}\n    inputs: {{ cloud: source/cloud }}\n  log:\n    plugin: jsonl-sink\n    config: {{ path: {} }}\n    inputs: {{ in: gate/cloud }}\n",
            lib.display(),
            manifest.display(),
            target.display(),
            out.display()
        ),
    );
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 600);
    let text = all(&o);
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains("node `gate`:") && text.contains("is missing; building it"),
        "{text}"
    );
    assert!(lib.exists());
    let lines = read_jsonl(&out);
    assert_eq!(seqs(&lines), (0..12).collect::<Vec<_>>());
    let mut kept = 0;
    for line in &lines {
        for p in line["msg"]["points"].as_array().unwrap() {
            assert!(
                p["power"].as_f64().unwrap() >= 20.0,
                "the gate let a weak point through: {p}"
            );
            kept += 1;
        }
    }
    assert!(kept > 0, "some points are above 20 dB");

    // Trust model: the run names the library of every node it loaded...
    assert!(
        text.lines()
            .any(|l| l.contains("power-gate") && l.contains(&*lib.display().to_string())),
        "{text}"
    );
    // ...and never loads one just because it lies next to the graph (or in the working
    // folder): only the search path and explicit `path:` entries count.
    std::fs::copy(&lib, dir.path().join(lib.file_name().unwrap())).unwrap();
    let g2 = graph(
        dir.path(),
        "no-path.yaml",
        "name: no-path\nnodes:\n  source:\n    plugin: cloud-source\n    config: { frames: 2 }\n  gate:\n    plugin: power-gate\n    inputs: { cloud: source/cloud }\n",
    );
    let o = run_with_timeout(
        runtime().current_dir(dir.path()).args(["check"]).arg(&g2),
        60,
    );
    assert!(
        !o.status.success(),
        "a library beside the graph must not be loaded:\n{}",
        all(&o)
    );
    assert_all_has(&o, "power-gate");

    // `runtime nodes` sees it through RUNTIME_PLUGIN_PATH, like any other plugin.
    let o = run_with_timeout(
        runtime()
            .env("RUNTIME_PLUGIN_PATH", target.join("release"))
            .args(["nodes", "power-gate"]),
        30,
    );
    assert!(
        stdout(&o).contains("min_power") && stdout(&o).contains("inputs:  cloud: PointCloud@v1"),
        "{}",
        all(&o)
    );
}
