//! The exporter against candle: a small random model of each kind, eval-mode candle
//! probabilities on fixed inputs, and the exported graph (a) parsed back and (b) run through
//! onnxruntime when `RUNTIME_PYTHON` names a Python that has it (required when
//! `RUNTIME_REQUIRE_ONNXRUNTIME=1`, skipped with a message otherwise).

use std::process::{Command, Stdio};

use candle_core::{Device, Tensor};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use schemas::{FEATURE_NAMES, N_FEATURES};

use crate::data::SEQ_LEN;
use crate::models::{Kind, Model};
use crate::onnx;

const BATCH: usize = 5;

/// Runs the model in onnxruntime (and onnx.checker when `onnx` is importable); stdin is the
/// flat input, stdout the flat output, both JSON.
const RUN_ORT: &str = r#"
import sys, json, numpy as np, onnxruntime as ort
path, shape = sys.argv[1], json.loads(sys.argv[2])
try:
    import onnx
    onnx.checker.check_model(onnx.load(path), full_check=True)
except ImportError:
    pass
x = np.array(json.loads(sys.stdin.read()), dtype=np.float32).reshape(shape)
s = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
print(json.dumps(s.run(None, {"features": x})[0].ravel().tolist()))
"#;

/// A freshly initialised model whose BatchNorm layers are not the identity, so the exported
/// running statistics and affine parameters are actually exercised.
fn random_model(kind: Kind, rng: &mut ChaCha8Rng) -> Model {
    let mean: [f32; N_FEATURES] = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
    let std: [f32; N_FEATURES] = std::array::from_fn(|_| rng.random_range(0.2..4.0));
    let m = Model::new(kind, mean, std, rng).unwrap();
    for (name, var) in m.named_vars() {
        let range = match name.rsplit('.').next().unwrap() {
            _ if !name.contains("bn") => continue,
            "weight" => 0.5..1.5,
            "bias" | "running_mean" => -0.5..0.5,
            _ => 0.5..2.0, // running_var
        };
        let v: Vec<f32> = (0..var.elem_count())
            .map(|_| rng.random_range(range.clone()))
            .collect();
        var.set(&Tensor::from_vec(v, var.shape(), &Device::Cpu).unwrap())
            .unwrap();
    }
    m
}

fn check(kind: Kind) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut m = random_model(kind, &mut rng);
    m.ranges = Some((m.mean.map(|v| v - 3.0), m.mean.map(|v| v + 3.0)));
    let shape: Vec<usize> = if kind.is_sequence() {
        vec![BATCH, SEQ_LEN, N_FEATURES]
    } else {
        vec![BATCH, N_FEATURES]
    };
    let n: usize = shape.iter().product();
    // Raw features around the model's mean, a few std away.
    let x: Vec<f32> = (0..n)
        .map(|i| m.mean[i % N_FEATURES] + m.std[i % N_FEATURES] * rng.random_range(-2.0..2.0))
        .collect();
    let expected: Vec<f32> = m
        .probabilities(&Tensor::from_vec(x.clone(), shape.as_slice(), &Device::Cpu).unwrap())
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1()
        .unwrap();

    let bytes = onnx::export(
        &m,
        &[
            ("train_seed", "7".into()),
            ("dataset_rows", "0".into()),
            ("split", "test".into()),
        ],
    );
    assert!(bytes.len() < 1 << 20, "{} bytes", bytes.len());

    // (a) it parses back with the expected contract.
    let parsed = onnx_rs::parse(&bytes).expect("exported model parses");
    assert_eq!(
        (parsed.ir_version, parsed.opset_import[0].version),
        (onnx::IR_VERSION, onnx::OPSET)
    );
    let meta = |k: &str| {
        parsed
            .metadata_props
            .iter()
            .find(|e| e.key == k)
            .map(|e| e.value.to_string())
    };
    assert_eq!(meta("features").unwrap(), FEATURE_NAMES.join(","));
    assert_eq!(meta("feature_set").unwrap(), "paper");
    assert_eq!(meta("classes").unwrap(), "drone,human,noise");
    assert_eq!(meta("normalised_in_graph").unwrap(), "true");
    assert_eq!(meta("output").unwrap(), "probabilities");
    assert_eq!(
        meta("sequence_length"),
        kind.is_sequence().then(|| SEQ_LEN.to_string())
    );
    let mean: Vec<f32> = meta("mean")
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(mean, m.mean.to_vec());
    let floats = |k: &str| -> Vec<f32> {
        meta(k)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let (lo, hi) = m.ranges.unwrap();
    assert_eq!(
        (floats("feature_min"), floats("feature_max")),
        (lo.to_vec(), hi.to_vec()),
        "training ranges kept for classify's Unknown"
    );
    let g = parsed.graph.as_ref().unwrap();
    assert_eq!(g.input[0].tensor_shape().unwrap().rank(), shape.len());
    assert_eq!(g.output[0].name, onnx::OUTPUT);
    assert_eq!(g.node.last().unwrap().op_type.as_str(), "Softmax");

    // (b) onnxruntime computes what candle computes.
    let Some(python) = std::env::var_os("RUNTIME_PYTHON") else {
        assert_ne!(
            std::env::var("RUNTIME_REQUIRE_ONNXRUNTIME").as_deref(),
            Ok("1"),
            "RUNTIME_PYTHON is not set"
        );
        eprintln!(
            "skipping the onnxruntime comparison for {}: set RUNTIME_PYTHON to a python with onnxruntime",
            kind.name()
        );
        return;
    };
    let dir = std::env::temp_dir().join(format!(
        "train-onnx-test-{}-{}",
        std::process::id(),
        kind.name()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}.onnx", kind.name()));
    std::fs::write(&path, &bytes).unwrap();
    let mut child = Command::new(python)
        .args([
            "-c",
            RUN_ORT,
            path.to_str().unwrap(),
            &serde_json::to_string(&shape).unwrap(),
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("RUNTIME_PYTHON runs");
    std::io::Write::write_all(
        &mut child.stdin.take().unwrap(),
        serde_json::to_string(&x).unwrap().as_bytes(),
    )
    .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "onnxruntime failed for {}",
        kind.name()
    );
    let got: Vec<f32> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got.len(), expected.len());
    let worst = got
        .iter()
        .zip(&expected)
        .map(|(a, b)| (a - b).abs())
        .fold(0f32, f32::max);
    eprintln!(
        "{}: onnxruntime vs candle max |diff| = {worst:e} ({} bytes)",
        kind.name(),
        bytes.len()
    );
    assert!(
        worst <= 1e-5,
        "{}: onnxruntime differs from candle by {worst}",
        kind.name()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dnn_exports_exactly() {
    check(Kind::Dnn);
}

#[test]
fn resnet_exports_exactly() {
    check(Kind::Resnet);
}

#[test]
fn lstm_exports_exactly() {
    check(Kind::Lstm);
}
