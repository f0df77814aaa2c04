//! `zenoh.shared_memory`: a link between two `runtime` processes on one machine goes
//! through Zenoh shared memory, delivers exactly the bytes sent (and so does the network
//! path a host with it off falls back to), says which path it takes, and leaves no
//! segment in /dev/shm after the run, even when a process is killed mid-run.

use e2e_tests::*;
use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The tests look at /dev/shm: one at a time.
static SHM: Mutex<()> = Mutex::new(());

fn segments() -> BTreeSet<String> {
    std::fs::read_dir("/dev/shm")
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".zenoh"))
                .collect()
        })
        .unwrap_or_default()
}

/// The processes (pid, command line) that map any of `names`: who keeps a segment alive.
fn holders(names: &[String]) -> Vec<(String, String)> {
    let Ok(procs) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    procs
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let pid = e.file_name().to_string_lossy().into_owned();
            let maps = std::fs::read_to_string(format!("/proc/{pid}/maps")).ok()?;
            names.iter().any(|n| maps.contains(n.as_str())).then(|| {
                let cmd = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
                (pid, String::from_utf8_lossy(&cmd).replace('\0', " "))
            })
        })
        .collect()
}

/// Wait (bounded) until no segment other than those of `before` is left: each process's
/// cleanup runs just after it exits.
fn assert_no_new_segments(before: &BTreeSet<String>, what: &str) {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let left: Vec<String> = segments().difference(before).cloned().collect();
        if left.is_empty() {
            return;
        }
        assert!(
            Instant::now() < deadline,
            "{what}: shared-memory segments left in /dev/shm: {left:?}; processes mapping them: {:?}",
            holders(&left)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn two_hosts(
    dir: &Path,
    port: u16,
    source_config: &str,
    sent: &Path,
    got: &Path,
) -> std::path::PathBuf {
    graph(
        dir,
        "shm.yaml",
        &format!(
            "name: shm-test\n\
             zenoh: {{ shared_memory: true }}\n\
             hosts:\n  a: {{ listen: [tcp/127.0.0.1:{port}] }}\n  b: {{ connect: [tcp/127.0.0.1:{port}] }}\n\
             nodes:\n  source:\n    plugin: pattern-source\n    host: a\n    config: {{ {source_config}, dump: {} }}\n\
             \x20 sink:\n    plugin: dump-sink\n    host: b\n    inputs: {{ in: source/cloud }}\n    config: {{ path: {} }}\n",
            sent.display(),
            got.display()
        ),
    )
}

/// Runs host `b` then host `a` to the end; returns their stderr.
fn run_pair(g: &Path, extra: &[&str]) -> (String, String) {
    let cmd = |host: &str| {
        let mut c = runtime();
        c.arg("run").arg(g).args(["--speed", "max", "--host", host]);
        for kv in extra {
            c.args(["--set", kv]);
        }
        c
    };
    let b = spawn(&mut cmd("b"));
    let a = spawn(&mut cmd("a"));
    let a = wait_with_timeout(a, 90);
    let b = wait_with_timeout(b, 90);
    assert!(a.status.success(), "host a:\n{}", all(&a));
    assert!(b.status.success(), "host b:\n{}", all(&b));
    (stderr(&a), stderr(&b))
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The dump files: (u32 length, bytes) per message.
fn messages(bytes: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut rest = bytes;
    while !rest.is_empty() {
        let n = u32::from_le_bytes(rest[..4].try_into().unwrap()) as usize;
        out.push(&rest[4..4 + n]);
        rest = &rest[4 + n..];
    }
    out
}

#[test]
fn a_shared_memory_link_delivers_byte_identical_messages_and_falls_back_to_the_network() {
    let _one = SHM.lock().unwrap_or_else(|e| e.into_inner());
    let before = segments();
    let (dir, [sent, got]) = scratch(["sent.bin", "got.bin"]);
    // Below the shared-memory threshold (inline) and above it, up to a 2.4 MB cloud.
    let config = "messages: 24, sizes: [100, 5000, 20000, 2400000, 3000, 1000000]";
    let g = two_hosts(dir.path(), free_port(), config, &sent, &got);

    let (a, b) = run_pair(&g, &[]);
    assert!(
        a.contains("link to `sink` on host `b`: shared memory"),
        "host a:\n{a}"
    );
    assert!(
        b.contains("link from `source` on host `a`: shared memory"),
        "host b:\n{b}"
    );
    // The 2.4 MB, 1 MB, 20 kB and 5 kB messages (4 of every 6) went zero-copy: the node
    // wrote them into the buffer the sink maps; the 100 B and 3 kB ones inline.
    assert!(
        a.contains("node `source`: 16 messages written in place in shared memory (zero-copy)"),
        "host a:\n{a}"
    );
    let (s, r) = (read(&sent), read(&got));
    let sizes: Vec<usize> = messages(&s).iter().map(|m| m.len()).collect();
    assert_eq!(sizes.len(), 24, "{sizes:?}");
    let (small, large) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
    assert!(*small < 4096 && *large >= 2_400_000, "{sizes:?}");
    assert!(s == r, "the sink received other bytes than the source sent");
    assert_no_new_segments(&before, "after a shared-memory run");

    // Host b with it off: the network path, the same bytes.
    std::fs::remove_file(&got).unwrap();
    let port = free_port();
    let g = two_hosts(dir.path(), port, config, &sent, &got);
    let (a, b) = run_pair(&g, &["hosts.b.shared_memory=false"]);
    assert!(
        a.contains("link to `sink` on host `b`: network (no shared memory with that process"),
        "host a:\n{a}"
    );
    assert!(
        b.contains("link from `source` on host `a`: network (zenoh.shared_memory is off here)"),
        "host b:\n{b}"
    );
    assert!(
        read(&got) == read(&sent),
        "the network fallback changed bytes"
    );
    assert_no_new_segments(&before, "after a run with one host off");
}

#[test]
fn a_process_killed_mid_run_leaves_no_shared_memory_segments() {
    let _one = SHM.lock().unwrap_or_else(|e| e.into_inner());
    let before = segments();
    let (dir, [sent, got]) = scratch(["sent.bin", "got.bin"]);
    // Far more than the test waits for: host a is killed while it sends.
    let g = two_hosts(
        dir.path(),
        free_port(),
        "messages: 1000000, sizes: [1000000]",
        &sent,
        &got,
    );
    let mut b = runtime();
    b.arg("run")
        .arg(&g)
        .args(["--host", "b", "--wait-timeout", "2"]);
    let b = spawn(&mut b);
    let mut a = runtime();
    a.arg("run")
        .arg(&g)
        .args(["--host", "a", "--set", "nodes.source.rate_hz=100"]);
    let mut a = spawn(&mut a);
    // Wait until messages flow through shared memory.
    let deadline = Instant::now() + Duration::from_secs(30);
    while std::fs::metadata(&got).map_or(0, |m| m.len()) < 10_000_000 {
        assert!(Instant::now() < deadline, "no messages reached host b");
        std::thread::sleep(Duration::from_millis(20));
    }
    let during: Vec<String> = segments().difference(&before).cloned().collect();
    assert!(!during.is_empty(), "the run made no shared-memory segment");
    a.kill().unwrap();
    a.wait().unwrap();
    let b = wait_with_timeout(b, 60);
    let err = stderr(&b);
    assert!(
        err.contains("link from `source` on host `a`: shared memory"),
        "{err}"
    );
    assert!(
        !b.status.success() && err.contains("did not come back within 2.0 s"),
        "host b ends its input when its upstream stays away:\n{}",
        all(&b)
    );
    assert_no_new_segments(&before, "after host a was killed");
}
