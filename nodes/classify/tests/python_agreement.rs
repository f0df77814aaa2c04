//! The committed models (nodes/classify/models) give the same scores through this node's
//! `ort` as through Python onnxruntime, within 1e-5, on fixed inputs. Together with
//! tools/train's exporter test (candle's forward pass = Python onnxruntime), this ties the
//! training framework, the ONNX file and the runtime inference together.
//!
//! Runs when `RUNTIME_PYTHON` names a Python with onnxruntime (`.ci/run` sets it up);
//! otherwise skipped with a message, unless `RUNTIME_REQUIRE_ONNXRUNTIME=1`.

use node_classify::library::{Lookup, environment};
use node_classify::model::Model;
use node_classify::{Config, NAMED_MODELS};
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

const PYTHON_SCORES: &str = r#"
import sys, json, numpy as np, onnxruntime as ort
job = json.load(sys.stdin)
s = ort.InferenceSession(job["model"], providers=["CPUExecutionProvider"])
x = np.asarray(job["input"], dtype=np.float32).reshape(job["shape"])
print(json.dumps(s.run(None, {s.get_inputs()[0].name: x})[0].astype(float).ravel().tolist()))
"#;

fn python() -> Option<String> {
    let required = std::env::var("RUNTIME_REQUIRE_ONNXRUNTIME").is_ok_and(|v| v == "1");
    let python = std::env::var("RUNTIME_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&python)
        .args(["-c", "import onnxruntime, numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            !required,
            "RUNTIME_REQUIRE_ONNXRUNTIME=1 but `{python}` cannot import onnxruntime and numpy"
        );
        eprintln!("skipped: `{python}` cannot import onnxruntime (set RUNTIME_PYTHON)");
        return None;
    }
    Some(python)
}

/// Deterministic, plausible feature rows (position, extent, power, velocity, count, spread).
fn inputs(rows: usize, row_len: usize) -> Vec<f32> {
    let base = [0.5f32, 3.0, 1.2, 0.4, 0.3, 1.5, 18.0, 0.8, 12.0, 0.6];
    (0..rows * row_len)
        .map(|i| base[i % 10] * (1.0 + 0.37 * ((i * 7919 % 23) as f32 / 23.0 - 0.5)))
        .collect()
}

/// The scores Python onnxruntime gives `model` for `input` of `shape`.
fn python_scores(
    python: &str,
    model: &Path,
    input: &[f32],
    shape: &[usize],
    name: &str,
) -> Vec<f64> {
    let job = serde_json::json!({ "model": model, "input": input, "shape": shape });
    let mut child = Command::new(python)
        .args(["-c", PYTHON_SCORES])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(job.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{name}: python onnxruntime failed");
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Every score of `ours` (ort) within 1e-5 of `theirs` (Python).
fn assert_agree(ours: &[f32], theirs: &[f64], name: &str) {
    assert_eq!(ours.len(), theirs.len(), "{name}");
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (*a as f64 - b).abs() <= 1e-5,
            "{name}: score {i}: ort {a}, python {b}"
        );
    }
}

#[test]
fn committed_models_score_the_same_in_ort_and_python_onnxruntime() {
    let Some(python) = python() else { return };
    let (env, _) = environment(&Lookup::from_process(None))
        .expect("the ONNX Runtime library `cargo build` installs");
    for name in NAMED_MODELS {
        let path = Config {
            model: name.into(),
            ..Config::default()
        }
        .model_path();
        let mut model = Model::load(&path, &env, 1).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (rows, row_len) = (7, model.row_len());
        let raw = inputs(rows, row_len);
        let ours = model.scores(rows, &raw).unwrap().to_vec();
        let shape: Vec<usize> = if row_len == 10 {
            vec![rows, 10]
        } else {
            vec![rows, row_len / 10, 10]
        };
        let theirs = python_scores(&python, &path, &raw, &shape, name);
        assert_agree(&ours, &theirs, name);
        eprintln!("{name}: {} scores agree within 1e-5", ours.len());
    }
}

#[test]
fn the_committed_mlp_scores_the_same_in_ort_and_python_onnxruntime() {
    use node_classify::model::Contract;
    use node_classify::vectors::VectorsConfig;
    let Some(python) = python() else { return };
    let (env, _) = environment(&Lookup::from_process(None))
        .expect("the ONNX Runtime library `cargo build` installs");
    let path = VectorsConfig::default().model_path();
    let mut model =
        Model::load_for(&path, &env, 1, Contract::Vectors).unwrap_or_else(|e| panic!("mlp: {e}"));
    let (rows, width) = (5, model.width);
    // Occupancy-like 0/1 images with a pseudo-random pattern.
    let raw: Vec<f32> = (0..rows * width)
        .map(|i| ((i * 7919 % 13) < 4) as u8 as f32)
        .collect();
    let ours = model.scores(rows, &raw).unwrap().to_vec();
    let theirs = python_scores(&python, &path, &raw, &[rows, width], "mlp");
    assert_agree(&ours, &theirs, "mlp");
}
