//! A node written in C (tests/fixtures/c-node/pass.c) against the generated header
//! (runtime/sdk/include/runtime_node.h), built with the system C compiler and run in a
//! graph: the runtime loads it like any plugin and the messages pass through unchanged.

use e2e_tests::*;
use std::process::Command;

/// Builds pass.c into `dir/lib`; None (skipped) without a C compiler outside CI.
fn build_c_node(dir: &std::path::Path, lib: &str, defines: &[&str]) -> Option<std::path::PathBuf> {
    let lib = dir.join(lib);
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args([
            "-std=c11", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC", "-I",
        ])
        .arg(root().join("runtime/sdk/include"))
        .args(defines)
        .arg(root().join("tests/fixtures/c-node/pass.c"))
        .arg("-o")
        .arg(&lib)
        .output();
    let built = match built {
        Ok(o) => o,
        Err(e) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "no C compiler `{cc}` in CI: {e}"
            );
            eprintln!("skipped: no C compiler `{cc}` ({e})");
            return None;
        }
    };
    assert!(built.status.success(), "{cc}:\n{}", all(&built));
    Some(lib)
}

fn pass_graph(
    dir: &std::path::Path,
    lib: &std::path::Path,
) -> (std::path::PathBuf, std::path::PathBuf, std::path::PathBuf) {
    let (sent, got) = (dir.join("sent.bin"), dir.join("got.bin"));
    let g = graph(
        dir,
        "c.yaml",
        &format!(
            "name: c-node\n\
             nodes:\n  source:\n    plugin: pattern-source\n    config: {{ messages: 30, sizes: [100, 5000, 70000], dump: {} }}\n\
             \x20 pass:\n    plugin: c-pass\n    path: {}\n    inputs: {{ in: source/cloud }}\n\
             \x20 sink:\n    plugin: dump-sink\n    inputs: {{ in: pass/out }}\n    config: {{ path: {} }}\n",
            sent.display(),
            lib.display(),
            got.display()
        ),
    );
    (g, sent, got)
}

/// Runs the pass graph; it must succeed.
fn run_pass(g: &std::path::Path) -> std::process::Output {
    let o = run_with_timeout(
        runtime()
            .arg("run")
            .arg(g)
            .args(["--speed", "max", "--set", "zenoh.listen=[]"]),
        60,
    );
    assert!(o.status.success(), "{}", all(&o));
    o
}

#[test]
fn a_node_written_in_c_runs_in_a_graph_and_passes_messages_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let Some(lib) = build_c_node(dir.path(), "libc_pass.so", &[]) else {
        return;
    };
    let (g, sent, got) = pass_graph(dir.path(), &lib);
    let o = run_pass(&g);
    // Logged through the host's `log`: in the node's span like a Rust node's line.
    assert_stderr_has(&o, "INFO node{id=pass}: c-pass: forwarded 30 clouds");
    let (s, r) = (std::fs::read(&sent).unwrap(), std::fs::read(&got).unwrap());
    assert!(!s.is_empty() && s == r, "the C node changed the bytes");

    // Its config check is its own, reported like any node's.
    let o = runtime_on("check", &g, &["--set", "nodes.pass.config.gain=2"], 30);
    assert_fails_with(&o, &["c-pass takes no config keys"]);
}

#[test]
fn a_library_of_abi_version_1_still_loads_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let Some(lib) = build_c_node(dir.path(), "libc_pass.so", &["-DPASS_ABI_V1"]) else {
        return;
    };
    let (g, sent, got) = pass_graph(dir.path(), &lib);
    let o = run_pass(&g);
    // No host services in ABI 1: the library printed its line itself.
    let err = stderr(&o);
    assert!(
        err.lines().any(|l| l == "c-pass: forwarded 30 clouds"),
        "{}",
        all(&o)
    );
    let (s, r) = (std::fs::read(&sent).unwrap(), std::fs::read(&got).unwrap());
    assert!(
        !s.is_empty() && s == r,
        "the ABI-1 C node changed the bytes"
    );
}
