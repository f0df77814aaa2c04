use super::*;

fn write(yaml: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.yaml");
    std::fs::write(&path, yaml).unwrap();
    (dir, path)
}

const GRAPH: &str = "name: t\nnodes:\n  src:\n    plugin: cloud-source\n    config: { frames: 3 }\n  sink:\n    plugin: summary-sink\n    inputs:\n      in: src/cloud\n      other: { from: src/cloud, queue: { capacity: 2, policy: drop-oldest } }\n";

#[test]
fn set_values_keep_their_yaml_type() {
    assert_eq!(
        parse_set("a.b=3").unwrap(),
        ("a.b".into(), serde_yaml::Value::Number(3.into()))
    );
    assert_eq!(
        parse_set("a=true").unwrap().1,
        serde_yaml::Value::Bool(true)
    );
    assert_eq!(
        parse_set("a=dbscan").unwrap().1,
        serde_yaml::Value::String("dbscan".into())
    );
    assert!(parse_set("a=[x, y]").unwrap().1.is_sequence());
    assert!(
        parse_set("novalue")
            .unwrap_err()
            .contains("expected KEY=VALUE")
    );
    assert!(parse_set("a..b=1").unwrap_err().contains("not a key path"));
}

#[test]
fn short_and_long_inputs_and_overrides() {
    let (_d, path) = write(GRAPH);
    let sets = vec![
        parse_set("nodes.src.config.frames=9").unwrap(),
        parse_set("nodes.src.plugin=other").unwrap(),
    ];
    let g = load(&path, &sets).unwrap().graph;
    let src = &g.nodes["src"];
    assert_eq!(src.plugin, "other");
    assert_eq!(src.config["frames"], 9);
    let sink = &g.nodes["sink"];
    assert_eq!(sink.inputs["in"].from(), "src/cloud");
    let q = sink.inputs["other"].queue(&sink.queue);
    assert_eq!((q.capacity, q.policy), (2, QueuePolicy::DropOldest));
    assert_eq!(sink.inputs["in"].queue(&sink.queue), &QueueSpec::default());
    assert_eq!(sink.restart, RestartPolicy::Stop);
}

#[test]
fn errors_name_the_file_and_key() {
    let (_d, path) = write("name: t\nnodes:\n  a:\n    plugin: x\n    queue: { capacity: many }\n");
    let err = load(&path, &[]).unwrap_err();
    assert!(
        err.contains("g.yaml: nodes.a.queue.capacity: expected"),
        "{err}"
    );
    let (_d, path) = write("- just\n- a list\n");
    assert!(
        load(&path, &[])
            .unwrap_err()
            .contains("must be a YAML mapping")
    );
    let (_d, path) = write("name: t\n");
    assert!(
        load(&path, &[])
            .unwrap_err()
            .contains("nodes: missing; add `nodes:`")
    );
}

#[test]
fn placement_keys_have_defaults_and_take_overrides() {
    let (_d, path) = write(GRAPH);
    let g = load(&path, &[]).unwrap().graph;
    assert_eq!(
        (
            g.instance.as_str(),
            g.default_host.as_deref(),
            g.wait_timeout_s
        ),
        (DEFAULT_INSTANCE, None, 30.0)
    );
    let sets = vec![
        parse_set("instance=b").unwrap(),
        parse_set("hosts.edge.listen=[tcp/127.0.0.1:1]").unwrap(),
        parse_set("nodes.src.host=edge").unwrap(),
        parse_set("default_host=edge").unwrap(),
    ];
    let g = load(&path, &sets).unwrap().graph;
    assert_eq!(g.instance, "b");
    assert_eq!(g.hosts["edge"].listen, vec!["tcp/127.0.0.1:1".to_string()]);
    assert_eq!(g.nodes["src"].host.as_deref(), Some("edge"));
    assert_eq!(g.default_host.as_deref(), Some("edge"));
    let (_d, path) = write("name: t\nhosts: { edge: { listen: [], conect: [] } }\nnodes: {}\n");
    assert!(
        load(&path, &[])
            .unwrap_err()
            .contains("hosts.edge.conect: unknown key"),
        "{}",
        load(&path, &[]).unwrap_err()
    );
}

#[test]
fn swapping_a_plugin_starts_it_from_its_defaults() {
    let (_d, path) = write(GRAPH);
    let load_with = |sets: &[&str]| {
        let sets: Vec<_> = sets.iter().map(|s| parse_set(s).unwrap()).collect();
        load(&path, &sets).unwrap()
    };
    // Only the plugin: the file's `frames` was for cloud-source, not for `other`.
    let loaded = load_with(&["nodes.src.plugin=other"]);
    assert_eq!(loaded.graph.nodes["src"].config, serde_json::json!({}));
    assert_eq!(loaded.notes.len(), 1, "{:?}", loaded.notes);
    assert!(
        loaded.notes[0].starts_with("nodes.src: plugin `cloud-source` → `other`: the file's config for `cloud-source` (frames) is not used"),
        "{}",
        loaded.notes[0]
    );
    // With other keys set too: only those.
    let loaded = load_with(&["nodes.src.plugin=other", "nodes.src.config.path=f.csv"]);
    assert_eq!(
        loaded.graph.nodes["src"].config,
        serde_json::json!({ "path": "f.csv" })
    );
    // The same plugin named again, or another node's key: the file's config stays.
    let loaded = load_with(&["nodes.src.plugin=cloud-source", "nodes.sink.plugin=x"]);
    assert_eq!(
        loaded.graph.nodes["src"].config,
        serde_json::json!({ "frames": 3 })
    );
    assert!(
        loaded.notes.is_empty(),
        "sink had no config to drop: {:?}",
        loaded.notes
    );
}

#[test]
fn the_scene_block_is_kept_for_the_nodes() {
    let (_d, path) = write(&format!(
        "{GRAPH}scene: {{ x: [-4, 4], y: [0.2, 6], z: [0, 2.5] }}\n"
    ));
    let g = load(&path, &[parse_set("scene.y=[0.5, 9]").unwrap()])
        .unwrap()
        .graph;
    assert_eq!(
        g.scene,
        Some(serde_json::json!({ "x": [-4, 4], "y": [0.5, 9], "z": [0, 2.5] }))
    );
}

#[test]
fn shared_memory_is_off_by_default_a_bool_and_per_host() {
    let (_d, path) = write(GRAPH);
    let g = load(&path, &[]).unwrap().graph;
    assert!(!g.zenoh.shared_memory);
    let on = |kv: &str| vec![parse_set(kv).unwrap()];
    let g = load(&path, &on("zenoh.shared_memory=true")).unwrap().graph;
    assert!(g.zenoh.shared_memory);
    let g = load(&path, &on("hosts.edge.shared_memory=false"))
        .unwrap()
        .graph;
    assert_eq!(g.hosts["edge"].shared_memory, Some(false));
    assert_eq!(g.hosts["edge"].listen, Vec::<String>::new());
    for bad in ["zenoh.shared_memory=yes", "zenoh.shared_memory=1"] {
        let err = load(&path, &on(bad)).unwrap_err();
        assert!(
            err.contains("g.yaml (from --set): zenoh.shared_memory: expected true or false"),
            "{bad}: {err}"
        );
    }
    let (_d, path) = write(&format!(
        "{GRAPH}hosts:\n  edge: {{ shared_memory: sometimes }}\n"
    ));
    let err = load(&path, &[]).unwrap_err();
    assert!(
        err.contains(
            "g.yaml: hosts.edge.shared_memory: expected true or false, found string \"sometimes\""
        ),
        "{err}"
    );
}

#[test]
fn a_zenoh_mode_typo_is_refused_when_the_graph_loads() {
    let (_d, path) = write(GRAPH);
    let on = |kv: &str| vec![parse_set(kv).unwrap()];
    let err = load(&path, &on("zenoh.mode=pear")).unwrap_err();
    assert!(
        err.contains("g.yaml: zenoh.mode: `pear` is not one of peer, client, router"),
        "{err}"
    );
    for good in ["peer", "client", "router"] {
        let g = load(&path, &on(&format!("zenoh.mode={good}")))
            .unwrap()
            .graph;
        assert_eq!(g.zenoh.mode.as_deref(), Some(good));
    }
}
