//! TLS with mutual authentication and access control at a Zenoh router, with the test
//! certificates and configs of `deploy/tls/make-certs.sh` (made here, in a temp folder).

use e2e_tests::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Certificates and Zenoh configs, made once per test binary.
fn certs() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap().keep();
        let o = Command::new("bash")
            .arg(root().join("deploy/tls/make-certs.sh"))
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "make-certs.sh failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        dir
    })
}

fn config(name: &str) -> String {
    certs().join(format!("{name}.json5")).display().to_string()
}

/// A TLS router with mTLS and the graph's access control, listening on a free port.
struct Router {
    child: Child,
    endpoint: String,
    /// One router (and its clients) at a time: three TLS routers with their hosts at once
    /// on a 2-core CI machine stalled a TLS link in one CI run (a host's liveliness token
    /// lapsed before its end of stream; deploy/README.md, "Known problems").
    _serial: std::sync::MutexGuard<'static, ()>,
}

static ONE_ROUTER: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl Router {
    fn start() -> Router {
        // A test that failed while holding it must not fail the others too.
        let serial = ONE_ROUTER
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let port = free_port();
        let endpoint = format!("tls/localhost:{port}");
        let child = spawn(runtime().args([
            "router",
            "--listen",
            &endpoint,
            "--zenoh-config",
            &config("router"),
        ]));
        let deadline = Instant::now() + Duration::from_secs(20);
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                Instant::now() < deadline,
                "the router does not listen on {endpoint}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        Router {
            child,
            endpoint,
            _serial: serial,
        }
    }

    /// `runtime <verb> KEY` as `who` (a config of make-certs.sh) through this router.
    fn tap(&self, verb: &str, key: &str, who: &str) -> Command {
        let mut cmd = runtime();
        cmd.args([
            verb,
            key,
            "--connect",
            &self.endpoint,
            "--zenoh-config",
            &config(who),
        ]);
        cmd
    }
}

impl Drop for Router {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

/// Messages a `runtime hz … --duration` saw (its last line).
fn heard(o: &std::process::Output) -> u64 {
    let out = stdout(o);
    let last = out
        .lines()
        .last()
        .unwrap_or_else(|| panic!("no hz output:\n{}", all(o)));
    last.split(": ")
        .nth(1)
        .and_then(|r| r.split(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("{last}"))
}

/// Listen on `key` as `who` for a few seconds while `during` runs.
fn listen_while(router: &Router, key: &str, who: &str, during: impl FnOnce()) -> u64 {
    let listener = spawn(router.tap("hz", key, who).args(["--duration", "5"]));
    std::thread::sleep(Duration::from_millis(1200));
    during();
    let o = wait_with_timeout(listener, 30);
    assert!(o.status.success(), "{}", all(&o));
    heard(&o)
}

fn put(router: &Router, key: &str, who: &str) -> std::process::Output {
    run_with_timeout(
        router
            .tap("put", key, who)
            .args(["--raw", "x", "--count", "3", "--wait", "2"]),
        30,
    )
}

#[test]
fn without_a_certificate_of_the_graph_ca_a_client_can_neither_subscribe_nor_inject() {
    let router = Router::start();
    const KEY: &str = "indoor/main/source/cloud";
    for who in ["rogue", "nocert"] {
        // rogue: CN = edge, but from another CA; nocert: TLS without a client certificate.
        let o = run_with_timeout(router.tap("hz", KEY, who).args(["--duration", "2"]), 30);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{who} must not get a session:\n{}",
            all(&o)
        );
        assert_stderr_has(&o, "cannot open the Zenoh session");
    }
    // While a valid host listens, the strangers' puts never arrive; the real edge's do.
    let n = listen_while(&router, KEY, "edge", || {
        for who in ["rogue", "nocert"] {
            assert_eq!(put(&router, KEY, who).status.code(), Some(2), "{who}");
        }
    });
    assert_eq!(n, 0);
    let n = listen_while(&router, KEY, "edge", || {
        assert!(put(&router, KEY, "edge").status.success())
    });
    assert_eq!(n, 3, "a host with a valid certificate is served");
    // Plain TCP to the TLS port gets nothing either.
    let plain = router.endpoint.replace("tls/localhost", "tcp/127.0.0.1");
    let o = run_with_timeout(
        runtime().args(["hz", KEY, "--connect", &plain, "--duration", "2"]),
        30,
    );
    assert!(!o.status.success() || heard(&o) == 0, "{}", all(&o));
}

#[test]
fn access_control_stops_the_sink_host_publishing_into_the_source_keys() {
    let router = Router::start();
    const SOURCE: &str = "indoor/main/source/cloud";
    let n = listen_while(&router, SOURCE, "compute", || {
        assert!(put(&router, SOURCE, "viewer").status.success())
    });
    assert_eq!(
        n, 0,
        "the router drops the viewer host's puts on the source's key"
    );
    let n = listen_while(&router, SOURCE, "compute", || {
        assert!(put(&router, SOURCE, "edge").status.success())
    });
    assert_eq!(n, 3, "the edge host publishes there");
    // The viewer host may publish on its own nodes' keys.
    const OWN: &str = "indoor/main/eval/metrics";
    let n = listen_while(&router, OWN, "compute", || {
        assert!(put(&router, OWN, "viewer").status.success())
    });
    assert_eq!(n, 3);
}

#[test]
fn the_distributed_indoor_graph_runs_through_the_tls_router_with_access_control() {
    let router = Router::start();
    let (_dir, [out, reference]) = scratch(["tracks.jsonl", "ref.jsonl"]);
    let common = |cmd: &mut Command, out: &Path| {
        for kv in [
            "nodes.viewer.config.port=0".to_string(),
            "nodes.source.config.frames=60".into(),
            format!("nodes.log.config.path={}", out.display()),
        ] {
            cmd.arg("--set").arg(kv);
        }
    };
    let mut single = run_at_max("graphs/indoor.yaml", &["zenoh.listen=[]"]);
    common(&mut single, &reference);
    let o = run_with_timeout(&mut single, 60);
    assert!(o.status.success(), "{}", all(&o));
    assert_tracking_the_indoor_walker(&read_jsonl(&reference), 20, 0.9);
    let hosts: Vec<(&str, Child)> = ["viewer", "compute", "edge"]
        .iter()
        .map(|h| {
            let mut cmd = runtime();
            // Paced at 3× real time: flat-out bursts through the TLS router stalled Zenoh's
            // TLS link here in 2 of 3 runs, and 5× once on a loaded CI machine
            // (deploy/README.md, "Known problems").
            cmd.args([
                "run",
                "graphs/indoor-distributed.yaml",
                "--speed",
                "3",
                "--host",
                h,
                "--wait-timeout",
                "30",
            ]);
            for kv in [
                format!("hosts.{h}.listen=[]"),
                format!("hosts.{h}.connect=[{}]", router.endpoint),
                format!("hosts.{h}.config={}", config(h)),
            ] {
                cmd.arg("--set").arg(kv);
            }
            common(&mut cmd, &out);
            (*h, spawn(&mut cmd))
        })
        .collect();
    // Every host's output on a failure: the one that failed is often not the one at fault.
    let outputs: Vec<(&str, Output)> = hosts
        .into_iter()
        .map(|(h, child)| (h, wait_with_timeout(child, 90)))
        .collect();
    if outputs.iter().any(|(_, o)| !o.status.success()) {
        let text: Vec<String> = outputs
            .iter()
            .map(|(h, o)| format!("host {h} ({}):\n{}", o.status, all(o)))
            .collect();
        panic!("a host failed\n{}", text.join("\n"));
    }
    assert_eq!(
        read_jsonl(&out),
        read_jsonl(&reference),
        "tracks through TLS + ACL differ from the single-process run"
    );
}
