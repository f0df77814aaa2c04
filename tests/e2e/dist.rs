//! `runtime dist`: one folder that runs without the build tree. The folder's runtime runs
//! `graphs/indoor.yaml` (ONNX classifier included) and `runtime nodes` in a private mount
//! namespace where the workspace and the target folder are hidden under empty tmpfs
//! mounts, so a path baked in at build time cannot be what makes it work.

use e2e_tests::*;
use std::path::Path;
use std::process::Command;

/// `cmd` run with `hide` (folders) covered by empty mounts, or why that is not possible here.
fn hidden(hide: &[&Path], cmd: &[&str], cwd: &Path) -> Result<std::process::Output, String> {
    // `mount` each folder, then exec the command; only this process tree sees the mounts.
    let script = r#"n=$1; shift; i=0; while [ $i -lt $n ]; do mount -t tmpfs tmpfs "$1" || exit 97; shift; i=$((i+1)); done; exec "$@""#;
    let mut c = Command::new("unshare");
    c.args([
        "--mount",
        "--propagation",
        "private",
        "sh",
        "-c",
        script,
        "sh",
    ])
    .arg(hide.len().to_string())
    .args(hide)
    .args(cmd)
    .current_dir(cwd);
    for var in [
        "RUNTIME_PLUGIN_PATH",
        "RUNTIME_ORT_DYLIB",
        "ORT_DYLIB_PATH",
        "RUNTIME_MODELS_DIR",
        "RUNTIME_MODEL_PATH",
        "LD_LIBRARY_PATH",
    ] {
        c.env_remove(var);
    }
    let o = run_with_timeout(&mut c, 120);
    match o.status.code() {
        Some(97) => Err(format!("mount failed: {}", stderr(&o).trim())),
        Some(1) if stderr(&o).starts_with("unshare:") => Err(stderr(&o).trim().to_string()),
        _ => Ok(o),
    }
}

#[test]
fn a_dist_folder_runs_the_indoor_graph_with_the_build_tree_hidden() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("dist");
    let o = runtime_on("dist", &out, &[], 120);
    assert!(o.status.success(), "{}", all(&o));
    assert_stdout_has(&o, "ONNX Runtime included");
    for file in [
        "runtime",
        "libnode_classify.so",
        "libnode_radar_sim.so",
        "models/resnet.onnx",
        "graphs/indoor.yaml",
        "README.txt",
    ] {
        assert!(out.join(file).is_file(), "{file} is missing:\n{}", all(&o));
    }
    let capi = out.join("onnxruntime/onnxruntime/capi");
    assert!(
        std::fs::read_dir(&capi).unwrap().flatten().any(|e| e
            .file_name()
            .to_string_lossy()
            .starts_with("libonnxruntime.so")),
        "no ONNX Runtime in {}",
        capi.display()
    );

    // A second dist into the same folder is refused, and nothing is overwritten.
    let again = runtime_on("dist", &out, &[], 60);
    assert!(!again.status.success());
    assert!(
        stderr(&again).contains("exists and is not empty"),
        "{}",
        all(&again)
    );

    let target = bin_dir().parent().unwrap().to_path_buf();
    let workspace = root();
    let hide = [target.as_path(), workspace.as_path()];
    let bin = out.join("runtime");
    let bin = bin.to_str().unwrap();
    let run = [
        bin,
        "run",
        "graphs/indoor.yaml",
        "--speed",
        "max",
        "--set",
        "zenoh.listen=[]",
        "--set",
        "nodes.viewer.config.port=0",
    ];
    let o = match hidden(&hide, &run, &out) {
        Ok(o) => o,
        Err(why) => {
            assert!(
                std::env::var_os("RUNTIME_REQUIRE_UNSHARE").is_none(),
                "RUNTIME_REQUIRE_UNSHARE is set but the build tree cannot be hidden: {why}"
            );
            eprintln!(
                "skipped: the build tree cannot be hidden here ({why}); the dist folder was checked, not run"
            );
            return;
        }
    };
    assert!(o.status.success(), "the dist runtime:\n{}", all(&o));
    let lines = read_jsonl(&out.join("out/indoor.jsonl"));
    assert_eq!(lines.len(), 200, "one Tracks message per frame");
    // Human tracks where the walker is came through the ONNX classifier loaded from the
    // folder.
    assert_tracking_the_indoor_walker(&lines, 20, 0.95);

    let o = hidden(&hide, &[bin, "nodes"], &out).expect("the namespace worked above");
    assert!(o.status.success(), "{}", all(&o));
    for kind in ["classify", "dynamic-dbscan", "tracker", "radar-sim"] {
        assert!(stdout(&o).contains(kind), "`{kind}` missing:\n{}", all(&o));
    }
}

#[test]
fn dist_into_a_file_is_an_error_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    let o = runtime_on("dist", &file, &[], 60);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("taken") && stderr(&o).contains("not a folder"),
        "{}",
        all(&o)
    );
}
