//! Simulated data exported as a recording, replayed, and recorded again: nothing changes.

use e2e_tests::*;

#[test]
fn a_recording_replays_to_an_identical_recording() {
    let (dir, [first, second]) = scratch(["first.jsonl", "second.jsonl"]);
    let record = graph(
        dir.path(),
        "record.yaml",
        &format!(
            "name: rec\nnodes:\n  source:\n    plugin: radar-sim\n    config: {{ scenario: multi-02, frames: 60 }}\n  record:\n    plugin: recording-sink\n    inputs: {{ cloud: source/cloud, truth: source/truth }}\n    config: {{ path: {} }}\n",
            first.display()
        ),
    );
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&record), 60);
    assert!(o.status.success(), "{}", all(&o));
    let replay = graph(
        dir.path(),
        "replay.yaml",
        &format!(
            "name: rep\nnodes:\n  source:\n    plugin: jsonl-source\n    config: {{ path: {} }}\n  record:\n    plugin: recording-sink\n    inputs: {{ cloud: source/cloud, truth: source/truth }}\n    config: {{ path: {} }}\n",
            first.display(),
            second.display()
        ),
    );
    let o = run_with_timeout(runtime().args(["run", "--speed", "max"]).arg(&replay), 60);
    assert!(o.status.success(), "{}", all(&o));
    let a = std::fs::read_to_string(&first).unwrap();
    let b = std::fs::read_to_string(&second).unwrap();
    assert_eq!(a.lines().count(), 60);
    assert!(a == b, "the replayed recording differs from the original");
    let line: serde_json::Value = serde_json::from_str(a.lines().next().unwrap()).unwrap();
    assert_eq!(line["truth"]["scenario"], "multi-02");
    assert_eq!(
        line["truth"]["labels"].as_array().unwrap().len(),
        line["points"].as_array().unwrap().len()
    );
}
