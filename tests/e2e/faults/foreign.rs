//! Foreign publishers on a graph key: rejected, counted, logged once each.

use super::*;

#[test]
fn foreign_publishers_on_a_graph_key_are_rejected_counted_and_logged_once_each() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let clean = dir.path().join("clean.jsonl");
    let dirty = dir.path().join("dirty.jsonl");
    let run = |out: &Path, speed: &str| {
        let mut cmd = runtime();
        cmd.args(["run", "graphs/indoor.yaml", "--speed", speed]);
        for kv in [
            format!("zenoh.listen=[tcp/127.0.0.1:{port}]"),
            "nodes.viewer.config.port=0".into(),
            "nodes.source.config.frames=120".into(),
        ] {
            set(&mut cmd, kv);
        }
        set(&mut cmd, format!("nodes.log.config.path={}", out.display()));
        cmd
    };
    let reference = run_with_timeout(&mut run(&clean, "max"), 60);
    assert!(reference.status.success(), "{}", all(&reference));
    // Paced (6 s), with three kinds of foreign messages on denoise's input meanwhile.
    let graph_run = spawn(&mut run(&dirty, "1"));
    let key = "indoor/main/source/cloud";
    let connect = format!("tcp/127.0.0.1:{port}");
    let put = |extra: &[&str]| {
        let mut cmd = runtime();
        cmd.args([
            "put",
            key,
            "--connect",
            &connect,
            "--count",
            "5",
            "--rate-hz",
            "50",
            "--wait",
            "10",
        ])
        .args(extra);
        let o = run_with_timeout(&mut cmd, 30);
        assert!(o.status.success(), "{}", all(&o));
    };
    put(&["--raw", "hello, not a runtime message"]);
    put(&[
        "--schema",
        "Tracks",
        "--json",
        r#"{"header":{"seq":3,"stamp_ns":0,"frame_id":"x"},"tracks":[]}"#,
    ]);
    put(&[
        "--schema",
        "PointCloud",
        "--payload",
        "\u{1}garbage that is not a point cloud",
    ]);
    let o = wait_with_timeout(graph_run, 60);
    let text = all(&o);
    assert!(o.status.success(), "the graph is unaffected:\n{text}");
    assert_eq!(
        read_jsonl(&dirty),
        read_jsonl(&clean),
        "the tracks equal the run without foreign messages"
    );
    // One warning per kind of foreign message, every message counted.
    assert_eq!(text.matches("not a runtime message").count(), 1, "{text}");
    assert_eq!(text.matches("it carries Tracks@v1").count(), 1, "{text}");
    assert_eq!(text.matches("payload does not decode").count(), 1, "{text}");
    let row = stats_row(&text, "denoise");
    assert_eq!(row[9], "15", "15 rejected: {row:?}");
}
