//! Helpers for the end-to-end tests. They drive the real `runtime` binary and the real
//! plugin libraries, which `cargo build --release --workspace` must have built first
//! (the README's test command does).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub use runtime_sdk::testing::{assert_mentions, python_or_skip};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// `../shared/data/<rel>` beside the workspace (real recordings, not in the repository),
/// if it is there. Missing: a skip said on stderr, or a failure when
/// `RUNTIME_REQUIRE_SHARED_DATA` is set (CI sets it when `../shared/data` exists, so a
/// wrong path cannot pass as a skip).
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    runtime_sdk::testing::shared_data::present_or_skip(
        root().join("../shared/data").join(rel),
        Path::exists,
        "is missing",
    )
}

/// The folder of this test build's binaries (`target/release` or `target/debug`).
pub fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

pub fn runtime_bin() -> PathBuf {
    let bin = bin_dir().join(format!("runtime{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is missing: build the workspace first (cargo build --release --workspace)",
        bin.display()
    );
    bin
}

/// A `runtime` command that never builds node crates (cargo's build lock is held while tests run).
pub fn runtime() -> Command {
    let mut cmd = Command::new(runtime_bin());
    cmd.env("RUNTIME_NO_BUILD", "1")
        .env_remove("RUNTIME_PLUGIN_PATH")
        .current_dir(root());
    for (k, _) in std::env::vars() {
        if k.starts_with("RUNTIME_GRAPH__") {
            cmd.env_remove(k);
        }
    }
    cmd
}

/// The `--set`s of a test run of a graph with a viewer: no listening port (tests run
/// side by side) and the viewer on any free port instead of its own.
pub const OFFLINE: [&str; 2] = ["zenoh.listen=[]", "nodes.viewer.config.port=0"];

/// `runtime run GRAPH --speed max`, with `--set` for each of `sets`.
pub fn run_at_max<S: AsRef<str>>(graph: &str, sets: &[S]) -> Command {
    let mut cmd = runtime();
    cmd.args(["run", graph, "--speed", "max"]);
    for kv in sets {
        cmd.args(["--set", kv.as_ref()]);
    }
    cmd
}

/// `--set KEY=VALUE` on a command.
pub fn set(cmd: &mut Command, kv: impl AsRef<str>) {
    cmd.arg("--set").arg(kv.as_ref());
}

/// Hosts of a distributed test run: (name, its loopback port, the hosts it connects to).
pub type Hosts = [(&'static str, u16, &'static [&'static str]); 3];

/// graphs/indoor-distributed.yaml's three hosts, on free ports: compute connects to edge,
/// viewer to both.
pub fn three_hosts() -> Hosts {
    [
        ("edge", free_port(), &[]),
        ("compute", free_port(), &["edge"]),
        ("viewer", free_port(), &["edge", "compute"]),
    ]
}

/// A distributed run's folder, its `tracks.jsonl` (the viewer host's log) and
/// [`three_hosts`].
pub fn hosts_run() -> (tempfile::TempDir, PathBuf, Hosts) {
    let (dir, [out]) = scratch(["tracks.jsonl"]);
    (dir, out, three_hosts())
}

/// A fresh folder and the paths of `names` in it: the files a test has written and reads
/// back. Keep the folder (bind it, e.g. to `_dir`) as long as the files are used: it is
/// deleted when dropped.
pub fn scratch<const N: usize>(names: [&str; N]) -> (tempfile::TempDir, [PathBuf; N]) {
    let dir = tempfile::tempdir().unwrap();
    let paths = names.map(|name| dir.path().join(name));
    (dir, paths)
}

/// `hosts.H.listen` / `hosts.H.connect` of every host in `ports`, on loopback.
pub fn set_hosts(cmd: &mut Command, ports: &[(&str, u16, &[&str])]) {
    let port_of = |h: &str| ports.iter().find(|p| p.0 == h).unwrap().1;
    for (h, port, connect) in ports {
        set(cmd, format!("hosts.{h}.listen=[tcp/127.0.0.1:{port}]"));
        let eps: Vec<String> = connect
            .iter()
            .map(|c| format!("tcp/127.0.0.1:{}", port_of(c)))
            .collect();
        set(cmd, format!("hosts.{h}.connect=[{}]", eps.join(", ")));
    }
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout and stderr together, for assertions on messages.
pub fn all(o: &Output) -> String {
    format!("{}{}", stdout(o), stderr(o))
}

/// Write a graph file into `dir`.
pub fn graph(dir: &Path, name: &str, yaml: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, yaml).unwrap();
    path
}

/// Parse a JSON Lines file written by `jsonl-sink`, failing on any incomplete line.
pub fn read_jsonl(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.is_empty() || text.ends_with('\n'),
        "{}: last line is incomplete",
        path.display()
    );
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l)
                .unwrap_or_else(|e| panic!("{}:{}: {e}: {l}", path.display(), i + 1))
        })
        .collect()
}

pub fn seqs(lines: &[serde_json::Value]) -> Vec<u64> {
    lines
        .iter()
        .map(|l| l["seq"].as_u64().expect("seq"))
        .collect()
}

/// A TCP port that was free a moment ago and that no other test of this binary was given:
/// tests run in parallel threads, and the OS may hand a just-released port out again, so
/// two graphs could otherwise be told to listen on the same one.
pub fn free_port() -> u16 {
    static GIVEN: std::sync::Mutex<Vec<u16>> = std::sync::Mutex::new(Vec::new());
    let mut given = GIVEN.lock().unwrap_or_else(|e| e.into_inner());
    loop {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        if !given.contains(&port) {
            given.push(port);
            return port;
        }
    }
}

/// Run with a timeout so a hung graph fails the test instead of the CI job.
pub fn run_with_timeout(cmd: &mut Command, secs: u64) -> Output {
    let child = spawn(cmd);
    wait_with_timeout(child, secs)
}

pub fn spawn(cmd: &mut Command) -> std::process::Child {
    use std::process::Stdio;
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn runtime")
}

/// The child's exit status, or `None` after killing it when it runs longer than `secs`.
pub fn wait_for_exit(
    child: &mut std::process::Child,
    secs: u64,
) -> Option<std::process::ExitStatus> {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        if std::time::Instant::now() > deadline {
            child.kill().ok();
            child.wait().ok();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Wait for a child, reading its pipes on threads so a chatty child never blocks.
pub fn wait_with_timeout(mut child: std::process::Child, secs: u64) -> Output {
    use std::io::Read;
    let mut out_pipe = child.stdout.take().unwrap();
    let mut err_pipe = child.stderr.take().unwrap();
    let out_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        out_pipe.read_to_end(&mut v).ok();
        v
    });
    let err_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        err_pipe.read_to_end(&mut v).ok();
        v
    });
    let status = wait_for_exit(&mut child, secs);
    let output = Output {
        status: status.unwrap_or_else(|| child.wait().unwrap()),
        stdout: out_reader.join().unwrap(),
        stderr: err_reader.join().unwrap(),
    };
    assert!(
        status.is_some(),
        "runtime did not finish within {secs} s:\n{}",
        all(&output)
    );
    output
}

/// `runtime <verb> <graph> <args…>`, failed when it runs longer than `secs`.
pub fn runtime_on(verb: &str, graph: &Path, args: &[&str], secs: u64) -> Output {
    run_with_timeout(runtime().arg(verb).arg(graph).args(args), secs)
}

/// Asserts that the run failed and that its output holds every one of `wants`.
pub fn assert_fails_with(o: &Output, wants: &[&str]) {
    let text = all(o);
    assert!(!o.status.success(), "expected a failure:\n{text}");
    for want in wants {
        assert!(text.contains(want), "no `{want}` in:\n{text}");
    }
}

/// Sends `signal` (`-INT`, `-KILL`, …) to a child process.
pub fn signal(child: &std::process::Child, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success(), "kill {signal} {}", child.id());
}

/// Ctrl-C for a running graph: waits `after`, sends SIGINT, and collects its output
/// (at most 30 s more).
pub fn interrupt_after(child: std::process::Child, after: std::time::Duration) -> Output {
    std::thread::sleep(after);
    signal(&child, "-INT");
    wait_with_timeout(child, 30)
}

/// Asserts that the run's stderr holds `want` (showing all its output when not).
pub fn assert_stderr_has(o: &Output, want: &str) {
    assert!(stderr(o).contains(want), "{}", all(o));
}

/// Asserts that the run's stdout holds `want` (showing all its output when not).
pub fn assert_stdout_has(o: &Output, want: &str) {
    assert!(stdout(o).contains(want), "{}", all(o));
}

/// Asserts that the run's stdout or stderr holds `want` (showing both when not).
pub fn assert_all_has(o: &Output, want: &str) {
    assert!(all(o).contains(want), "{}", all(o));
}

/// A `runtime` command with `cmd`'s arguments except each one equal to one of `drop`.
pub fn without_args(cmd: &Command, drop: &[&str]) -> Command {
    let mut c = runtime();
    c.args(cmd.get_args().filter(|a| !drop.iter().any(|d| a == d)));
    c
}

/// `runtime run graph --speed max` with [`OFFLINE`], its `log` node writing to `out`.
pub fn logged_at_max(graph: &str, out: &Path) -> Command {
    let log = format!("nodes.log.config.path={}", out.display());
    run_at_max(graph, &[&OFFLINE[..], &[log.as_str()]].concat())
}

/// [`logged_at_max`] with `extra` arguments, waiting up to `secs`.
pub fn run_logged(graph: &str, out: &Path, extra: &[&str], secs: u64) -> Output {
    run_with_timeout(logged_at_max(graph, out).args(extra), secs)
}

/// The cells of the run's stats row (or any table row) whose first cell is `id`.
pub fn stats_row(text: &str, id: &str) -> Vec<String> {
    let line = text
        .lines()
        .find(|l| l.split_whitespace().next() == Some(id))
        .unwrap_or_else(|| panic!("no row {id}:\n{text}"));
    line.split_whitespace().map(String::from).collect()
}

/// Asserts that for each of `starts`, a line of `text` starts with it.
pub fn assert_lines_start_with(text: &str, starts: &[&str]) {
    for s in starts {
        assert!(
            text.lines().any(|l| l.starts_with(s)),
            "no line starts with {s}:\n{text}"
        );
    }
}

/// Asserts that at least `min_share` of the frames from `skip` on of a `graphs/indoor.yaml`
/// Tracks log (its jsonl-sink lines) hold a Human track within 0.5 m (x-y) of the
/// simulator's walker, re-simulated from the graph's own scenario and seed. Tests that
/// compare one run with another also hold the runs to the truth with it, so that a
/// pipeline emitting no tracks at all cannot pass them.
pub fn assert_tracking_the_indoor_walker(lines: &[serde_json::Value], skip: usize, min_share: f64) {
    let share = share_tracking_the_indoor_walker(lines, skip);
    assert!(
        share >= min_share,
        "a Human track within 0.5 m of the walker in {:.1} % of frames {skip}..{} (want >= {:.0} %)",
        100.0 * share,
        lines.len(),
        100.0 * min_share
    );
}

fn share_tracking_the_indoor_walker(lines: &[serde_json::Value], skip: usize) -> f64 {
    use node_radar_sim::{SimConfig, Simulator};
    let text = std::fs::read_to_string(root().join("graphs/indoor.yaml")).unwrap();
    let graph: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    let source = &graph["nodes"]["source"]["config"];
    let sim = Simulator::new(SimConfig {
        scenario: source["scenario"]
            .as_str()
            .expect("indoor.yaml: source scenario")
            .into(),
        frames: source["frames"]
            .as_u64()
            .expect("indoor.yaml: source frames"),
        seed: source["seed"].as_u64().expect("indoor.yaml: source seed"),
        ..SimConfig::default()
    })
    .unwrap();
    let checked = &lines[skip.min(lines.len())..];
    let near = checked
        .iter()
        .filter(|line| {
            let seq = line["seq"].as_u64().expect("seq");
            let truth = sim.frame(seq).unwrap().truth;
            let walker = truth
                .objects
                .iter()
                .find(|o| o.class == schemas::Class::Human)
                .expect("a walker in every frame");
            line["msg"]["tracks"]
                .as_array()
                .expect("tracks")
                .iter()
                .any(|t| {
                    let p = &t["position"];
                    let dx = p[0].as_f64().unwrap() - f64::from(walker.position[0]);
                    let dy = p[1].as_f64().unwrap() - f64::from(walker.position[1]);
                    t["class"] == "Human" && dx.hypot(dy) <= 0.5
                })
        })
        .count();
    near as f64 / checked.len().max(1) as f64
}
