//! `runtime echo` and `runtime hz` tapping the links of a running graph over Zenoh.

use e2e_tests::*;

fn start_graph(port: u16, out: &std::path::Path) -> std::process::Child {
    let mut cmd = runtime();
    cmd.args([
        "run",
        "graphs/indoor.yaml",
        "--set",
        "nodes.viewer.config.port=0",
        "--set",
        "nodes.source.config.frames=100",
        "--set",
    ])
    .arg(format!("zenoh.listen=[tcp/127.0.0.1:{port}]"))
    .arg("--set")
    .arg(format!("nodes.log.config.path={}", out.display()));
    spawn(&mut cmd)
}

/// `runtime echo|hz …`; it must succeed. Its stdout.
fn tap(args: &[&str]) -> String {
    let o = run_with_timeout(runtime().args(args), 30);
    assert!(o.status.success(), "{}", all(&o));
    stdout(&o)
}

#[test]
fn echo_prints_decoded_messages_and_hz_measures_the_rate() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let graph = start_graph(port, &dir.path().join("o.jsonl"));
    std::thread::sleep(std::time::Duration::from_millis(300));
    let connect = format!("tcp/127.0.0.1:{port}");

    let text = tap(&[
        "echo",
        "indoor/main/denoise/cloud",
        "--count",
        "3",
        "--connect",
        &connect,
    ]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    for l in &lines {
        assert!(
            l.starts_with("indoor/main/denoise/cloud PointCloud {\"header\":{"),
            "{l}"
        );
        assert!(l.contains("more\""), "long point arrays are elided: {l}");
    }

    let text = tap(&[
        "hz",
        "indoor/main/source/cloud",
        "--duration",
        "2.2",
        "--connect",
        &connect,
    ]);
    let rate: f64 = text
        .lines()
        .find(|l| l.contains("msg/s") && !l.contains("mean"))
        .and_then(|l| l.split(": ").nth(1)?.split(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("no rate line:\n{text}"));
    assert!(
        (15.0..=25.0).contains(&rate),
        "source is paced at 20 Hz, measured {rate}:\n{text}"
    );

    let o = wait_with_timeout(graph, 30);
    assert!(o.status.success(), "{}", all(&o));
}

#[test]
fn a_taken_listen_endpoint_is_a_clear_error() {
    let blocker = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = blocker.local_addr().unwrap().port();
    let dir = tempfile::tempdir().unwrap();
    let o = wait_with_timeout(start_graph(port, &dir.path().join("o.jsonl")), 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    assert_stderr_has(&o, "cannot open the Zenoh session");
    assert_stderr_has(&o, "change `zenoh.listen`");
}

#[test]
fn a_zenoh_config_file_is_found_relative_to_the_graph_and_bad_ones_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("z.json5"),
        "{ mode: \"peer\", scouting: { multicast: { enabled: false } } }",
    )
    .unwrap();
    let g = graph(
        dir.path(),
        "g.yaml",
        "name: z\nzenoh: { config: z.json5 }\nnodes:\n  s: { plugin: cloud-source, config: { frames: 3 } }\n  k: { plugin: summary-sink, inputs: { in: s/cloud } }\n",
    );
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 30);
    assert!(o.status.success(), "{}", all(&o));
    assert_stderr_has(&o, "summary: 3 messages");

    std::fs::write(dir.path().join("z.json5"), "{ this is not json5").unwrap();
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&g), 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    assert!(
        stderr(&o).contains("zenoh.config: cannot load") && stderr(&o).contains("z.json5"),
        "{}",
        all(&o)
    );
}
