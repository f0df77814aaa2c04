//! The indoor graph spread over two and three `runtime` processes on loopback (free
//! ports), compared frame for frame with the single-process run; whole-graph validation in
//! every process; instances side by side.

use e2e_tests::*;
use std::path::Path;
use std::process::{Child, Command, Output};
use std::sync::OnceLock;

/// Frames per run: enough for tracks to form, short enough for a busy CI machine.
const FRAMES: &str = "nodes.source.config.frames=60";
const GRAPH: &str = "graphs/indoor-distributed.yaml";

/// The tracks of `graphs/indoor.yaml` in one process, once per test binary.
fn reference() -> &'static Vec<serde_json::Value> {
    static REF: OnceLock<Vec<serde_json::Value>> = OnceLock::new();
    REF.get_or_init(|| {
        let (_dir, [out]) = scratch(["ref.jsonl"]);
        let mut cmd = runtime();
        cmd.args(["run", "graphs/indoor.yaml", "--speed", "max"]);
        for kv in ["zenoh.listen=[]", "nodes.viewer.config.port=0", FRAMES] {
            set(&mut cmd, kv);
        }
        set(&mut cmd, format!("nodes.log.config.path={}", out.display()));
        let o = run_with_timeout(&mut cmd, 60);
        assert!(o.status.success(), "{}", all(&o));
        let lines = read_jsonl(&out);
        assert_eq!(lines.len(), 60, "one Tracks message per frame");
        // The runs below are compared with this one, and this one with the truth.
        assert_tracking_the_indoor_walker(&lines, 20, 0.9);
        lines
    })
}

/// One process of the distributed graph: `hosts` gives each host's listen port and the
/// hosts it connects to; `extra` are more `--set`s.
fn host(name: &str, ports: &[(&str, u16, &[&str])], out: &Path, extra: &[String]) -> Command {
    let mut cmd = runtime();
    cmd.args(["run", GRAPH, "--speed", "max", "--host", name]);
    set_hosts(&mut cmd, ports);
    for kv in ["nodes.viewer.config.port=0", FRAMES] {
        set(&mut cmd, kv);
    }
    set(&mut cmd, format!("nodes.log.config.path={}", out.display()));
    for kv in extra {
        set(&mut cmd, kv);
    }
    cmd
}

/// Waits for every host, then fails naming each host that failed with its output: a host
/// that waited in vain for another fails too, and the other's own error is the cause.
fn finish(children: Vec<(&str, Child)>) -> Vec<(String, Output)> {
    let outputs: Vec<(String, Output)> = children
        .into_iter()
        .map(|(name, c)| (name.to_string(), wait_with_timeout(c, 90)))
        .collect();
    let failed: Vec<String> = outputs
        .iter()
        .filter(|(_, o)| !o.status.success())
        .map(|(name, o)| format!("host {name} failed:\n{}", all(o)))
        .collect();
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    outputs
}

#[test]
fn three_hosts_give_the_single_process_tracks_frame_for_frame() {
    let (_dir, out, ports) = hosts_run();
    // The sink side first, the source last: each waits for the others, whatever the order.
    let children: Vec<(&str, Child)> = ["viewer", "compute", "edge"]
        .iter()
        .map(|h| (*h, spawn(&mut host(h, &ports, &out, &[]))))
        .collect();
    let outputs = finish(children);
    assert_eq!(
        &read_jsonl(&out),
        reference(),
        "distributed tracks differ from the single-process run"
    );
    let viewer = all(&outputs[0].1);
    assert!(viewer.contains("on host `viewer`"), "{viewer}");
    // Each process reports only its own nodes.
    let edge = all(&outputs[2].1);
    assert!(edge.contains("2 nodes on host `edge`"), "{edge}");
}

#[test]
fn two_hosts_give_the_single_process_tracks_and_the_source_may_start_first() {
    let (_dir, [out]) = scratch(["tracks.jsonl"]);
    let ports: [(&str, u16, &[&str]); 3] = [
        ("edge", free_port(), &[]),
        ("compute", free_port(), &["edge"]),
        ("viewer", free_port(), &[]),
    ];
    // Everything of `viewer` moves to `compute`: two processes.
    let moved: Vec<String> = ["eval", "track-eval", "viewer", "log", "summary"]
        .iter()
        .map(|n| format!("nodes.{n}.host=compute"))
        .collect();
    let edge = spawn(&mut host("edge", &ports, &out, &moved));
    std::thread::sleep(std::time::Duration::from_millis(700));
    let compute = spawn(&mut host("compute", &ports, &out, &moved));
    let outputs = finish(vec![("edge", edge), ("compute", compute)]);
    assert_eq!(
        &read_jsonl(&out),
        reference(),
        "distributed tracks differ from the single-process run"
    );
    let edge = all(&outputs[0].1);
    assert!(
        edge.contains("waiting for downstream `cluster` on host `compute`"),
        "the source waits for its consumers:\n{edge}"
    );
}

/// Starts `hosts` (in that order) by `command` and waits for every one; each must exit
/// with 2 (the graph refused). Their stderr, by host.
fn refused_by_all(hosts: [&str; 3], command: impl Fn(&str) -> Command) -> Vec<(&str, String)> {
    let children: Vec<(&str, Child)> = hosts.map(|h| (h, spawn(&mut command(h)))).into();
    children
        .into_iter()
        .map(|(name, child)| {
            let o = wait_with_timeout(child, 30);
            assert_eq!(o.status.code(), Some(2), "host {name}:\n{}", all(&o));
            (name, stderr(&o))
        })
        .collect()
}

#[test]
fn a_schema_mismatch_across_hosts_is_refused_by_every_process() {
    let (_dir, out, ports) = hosts_run();
    // classify (compute) takes features; wire it to denoise/cloud (edge): a PointCloud.
    let bad = vec!["nodes.classify.inputs.features=denoise/cloud".to_string()];
    let hosts = ["edge", "compute", "viewer"];
    for (name, err) in refused_by_all(hosts, |h| host(h, &ports, &out, &bad)) {
        assert!(
            err.contains("nodes.classify.inputs.features: schema mismatch"),
            "host {name}:\n{err}"
        );
        assert!(
            !err.contains("waiting for"),
            "host {name} refused before waiting:\n{err}"
        );
    }
    assert!(!out.exists(), "nothing ran");
}

#[test]
fn unknown_hosts_are_errors_with_a_suggestion() {
    let o = run_with_timeout(runtime().args(["run", GRAPH, "--host", "comptue"]), 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains("--host comptue: the graph has no host `comptue`")
            && err.contains("did you mean `--host compute`?"),
        "{err}"
    );

    let o = run_with_timeout(
        runtime().args(["check", GRAPH, "--set", "nodes.track.host=computer"]),
        30,
    );
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains("nodes.track.host: unknown host `computer`")
            && err.contains("did you mean `compute`?"),
        "{err}"
    );

    // Every node is placed: a process without --host has nothing to run, and says how to start.
    let o = run_with_timeout(runtime().args(["run", GRAPH]), 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    assert_stderr_has(&o, "no node is placed on the process without --host");
}

#[test]
fn a_missing_host_times_out_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let ports = three_hosts();
    let mut cmd = host("viewer", &ports, &dir.path().join("t.jsonl"), &[]);
    cmd.args(["--wait-timeout", "1.5"]);
    let o = run_with_timeout(&mut cmd, 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains("waiting for upstream `track` on host `compute`"),
        "{err}"
    );
    assert!(err.contains("gave up after 1.5 s waiting for"), "{err}");
}

#[test]
fn two_instances_side_by_side_do_not_mix() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    // Two copies of the single-process graph on one Zenoh network (the second connects to
    // the first), told apart only by their instance ids. Paced in real time (3 s) so that
    // they surely overlap; mixed streams would double the lines.
    let copy = |instance: &str, out: &Path, zenoh: String| {
        let mut cmd = runtime();
        cmd.args(["run", "graphs/indoor.yaml", "--instance", instance]);
        for kv in ["nodes.viewer.config.port=0", FRAMES] {
            set(&mut cmd, kv);
        }
        set(&mut cmd, zenoh);
        set(&mut cmd, format!("nodes.log.config.path={}", out.display()));
        spawn(&mut cmd)
    };
    let (a, b) = (dir.path().join("a.jsonl"), dir.path().join("b.jsonl"));
    let first = copy("a", &a, format!("zenoh.listen=[tcp/127.0.0.1:{port}]"));
    let second = copy("b", &b, format!("zenoh.connect=[tcp/127.0.0.1:{port}]"));
    let outputs = finish(vec![("a", first), ("b", second)]);
    assert!(
        all(&outputs[0].1).contains("(instance `a`)"),
        "{}",
        all(&outputs[0].1)
    );
    assert_eq!(&read_jsonl(&a), reference(), "instance a");
    assert_eq!(&read_jsonl(&b), reference(), "instance b");
}

#[test]
fn three_clients_through_the_runtime_router_give_the_same_tracks() {
    let (_dir, [out]) = scratch(["tracks.jsonl"]);
    let port = free_port();
    let router_ep = format!("tcp/127.0.0.1:{port}");
    let router = spawn(runtime().args(["router", "--listen", &router_ep]));
    // Zenoh clients give up when their router is not there yet.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            std::time::Instant::now() < deadline,
            "the router does not listen on {router_ep}"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let children: Vec<(&str, Child)> = ["viewer", "compute", "edge"]
        .iter()
        .map(|h| {
            // The hosts' own endpoints are replaced: no listener, one connection to the router.
            let extra = vec![
                "zenoh.mode=client".to_string(),
                format!("hosts.{h}.listen=[]"),
                format!("hosts.{h}.connect=[{router_ep}]"),
            ];
            let mut cmd = host(h, &[], &out, &extra);
            (*h, spawn(&mut cmd))
        })
        .collect();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || finish(children)));
    let mut router = router;
    router.kill().ok();
    router.wait().ok();
    outcome.unwrap();
    assert_eq!(
        &read_jsonl(&out),
        reference(),
        "tracks through the router differ from the single-process run"
    );
}

#[test]
fn unplaced_nodes_run_on_the_default_host() {
    let dir = tempfile::tempdir().unwrap();
    let (pa, pb) = (free_port(), free_port());
    let g = graph(
        dir.path(),
        "g.yaml",
        &format!(
            "name: d\nhosts:\n  a: {{ listen: [tcp/127.0.0.1:{pa}] }}\n  b: {{ listen: [tcp/127.0.0.1:{pb}], connect: [tcp/127.0.0.1:{pa}] }}\n\
             default_host: b\nnodes:\n  s: {{ plugin: cloud-source, host: a, config: {{ frames: 5 }} }}\n  k: {{ plugin: summary-sink, inputs: {{ in: s/cloud }} }}\n"
        ),
    );
    // Without --host, this process is `b` (the default host) and runs `k`.
    let sink = spawn(runtime().args(["run", "--speed", "max"]).arg(&g));
    let source = spawn(
        runtime()
            .args(["run", "--speed", "max", "--host", "a"])
            .arg(&g),
    );
    let outputs = finish(vec![("b", sink), ("a", source)]);
    let b = all(&outputs[0].1);
    assert!(
        b.contains("1 nodes on host `b`") && b.contains("summary: 5 messages"),
        "{b}"
    );
    let o = run_with_timeout(runtime().args(["graph"]).arg(&g), 30);
    let text = stdout(&o);
    assert!(
        text.contains("subgraph host_a[\"host a\"]") && text.contains("subgraph host_b"),
        "{text}"
    );
}

#[test]
fn ctrl_c_on_the_source_host_drains_every_host() {
    let (_dir, out, ports) = hosts_run();
    // Real-time pacing (20 Hz, 200 frames): still running when interrupted.
    let start = |h: &str| {
        let cmd = host(
            h,
            &ports,
            &out,
            &["nodes.source.config.frames=200".to_string()],
        );
        spawn(&mut without_args(&cmd, &["--speed", "max"]))
    };
    let viewer = start("viewer");
    let compute = start("compute");
    let edge = start("edge");
    let e = interrupt_after(edge, std::time::Duration::from_secs(3));
    assert_eq!(e.status.code(), Some(130), "{}", all(&e));
    for (name, child) in [("compute", compute), ("viewer", viewer)] {
        let o = wait_with_timeout(child, 30);
        assert!(
            o.status.success(),
            "host {name} ends normally after the source host's end of stream:\n{}",
            all(&o)
        );
    }
    let tracks = read_jsonl(&out);
    assert!(
        !tracks.is_empty() && tracks.len() < 200,
        "{} frames",
        tracks.len()
    );
    // The scene does not depend on `frames`: the first frames equal the 60-frame reference.
    let n = tracks.len().min(reference().len());
    assert_eq!(
        &tracks[..n],
        &reference()[..n],
        "the frames that were produced are the single-process ones"
    );
}

#[test]
fn a_host_records_its_own_links_and_names_the_host_of_others() {
    let (_dir, [out, mcap]) = scratch(["tracks.jsonl", "compute.mcap"]);
    let ports = three_hosts();
    let record = |h: &str, links: &str| {
        let cmd = host(h, &ports, &out, &[]);
        let mut args: Vec<std::ffi::OsString> = cmd.get_args().map(|a| a.to_owned()).collect();
        args[0] = "record".into();
        let mut rec = runtime();
        rec.args(args).args(["--links", links, "-o"]).arg(&mcap);
        rec
    };
    let o = run_with_timeout(&mut record("viewer", "track/tracks"), 30);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    assert!(
        stderr(&o)
            .contains("`track/tracks` is produced by node `track`, which runs in another process"),
        "{}",
        all(&o)
    );
    assert_stderr_has(&o, "--host compute");

    let children = vec![
        ("viewer", spawn(&mut host("viewer", &ports, &out, &[]))),
        ("compute", spawn(&mut record("compute", "track/tracks"))),
        ("edge", spawn(&mut host("edge", &ports, &out, &[]))),
    ];
    let outputs = finish(children);
    let table = stdout(&outputs[1].1);
    assert!(
        table.contains("track/tracks") && table.contains("60"),
        "{table}"
    );
    assert!(std::fs::metadata(&mcap).unwrap().len() > 0);
}

#[test]
fn a_host_with_a_differently_wired_copy_of_the_graph_is_refused() {
    let (_dir, out, ports) = hosts_run();
    // Valid on its own (jsonl-sink takes any schema), but not the graph the others run.
    let rewired = ["nodes.log.inputs.in=classify/detections".to_string()];
    let command = |h: &str| {
        let extra = if h == "viewer" { &rewired[..] } else { &[] };
        let mut cmd = host(h, &ports, &out, extra);
        cmd.args(["--wait-timeout", "8"]);
        cmd
    };
    let mut refused = 0;
    for (name, err) in refused_by_all(["viewer", "compute", "edge"], command) {
        // A process that saw the other wiring says so; one whose peer left first times out.
        if err.contains("runs a differently wired copy of the graph") {
            refused += 1;
        } else {
            assert!(err.contains("gave up after"), "host {name}:\n{err}");
        }
    }
    assert!(refused >= 1, "no process noticed the different wiring");
    assert!(!out.exists() || read_jsonl(&out).is_empty(), "nothing ran");
}
