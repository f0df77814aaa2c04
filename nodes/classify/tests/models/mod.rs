//! Tiny ONNX models for the tests and the bench, written with `onnx-rs` (no Python).
//!
//! Every model is linear: input `features` → (Flatten for sequences) → Gemm(W, b) →
//! (Softmax) → output `scores`, so any result can be worked out by hand. The committed
//! files in tests/data/ are `write_all`'s output:
//! `cargo run --release -p node-classify --example make_test_models` rewrites them, and a
//! test checks that they still match.
#![allow(dead_code)]

use onnx_rs::ast::*;
use std::path::{Path, PathBuf};

pub const FEATURE_NAMES_TEXT: &str = "center_x,center_y,center_z,extent_x,extent_y,extent_z,mean_power,mean_velocity,n_points,velocity_spread";
pub const CLASSES: [&str; 3] = ["drone", "human", "noise"];
pub const WIDTH: usize = 10;
/// T of the sequence model.
pub const SEQ: usize = 3;

/// The per-feature normalisation of the `dense` and `lstm` models.
pub fn mean() -> Vec<f32> {
    (0..WIDTH).map(|i| i as f32 * 0.25 - 1.0).collect()
}
pub fn std() -> Vec<f32> {
    (0..WIDTH).map(|i| 1.0 + i as f32 * 0.5).collect()
}

/// Deterministic weights, `inputs` × `classes`, row-major (Gemm's B).
pub fn weights(inputs: usize, classes: usize) -> Vec<f32> {
    (0..inputs * classes)
        .map(|k| ((k * 7 + 3) % 11) as f32 / 10.0 - 0.5)
        .collect()
}
pub fn bias(classes: usize) -> Vec<f32> {
    (0..classes).map(|c| 0.1 - c as f32 * 0.15).collect()
}

pub fn join(values: &[f32]) -> String {
    values
        .iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// `model` encoded into `dir/name`; the path.
pub fn write(dir: &Path, name: &str, model: &Linear<'_>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, model.encode()).unwrap();
    path
}

/// A linear classifier. `seq`: input [batch, T, width] flattened before the Gemm;
/// `softmax`: probabilities out (else logits). Metadata as given, in order.
pub struct Linear<'a> {
    pub width: usize,
    pub seq: Option<usize>,
    pub classes: usize,
    pub w: Vec<f32>,
    pub b: Vec<f32>,
    pub softmax: bool,
    pub metadata: Vec<(&'a str, String)>,
}

/// A one-input node `op` with attribute `axis = 1` (Flatten, Softmax).
fn on_axis_1(
    op: OpType<'static>,
    input: &'static str,
    output: &'static str,
    name: &'static str,
) -> Node<'static> {
    Node {
        op_type: op,
        input: vec![input],
        output: vec![output],
        name,
        attribute: vec![Attribute {
            name: "axis",
            r#type: AttributeType::Int,
            i: 1,
            ..Default::default()
        }],
        ..Default::default()
    }
}

impl Linear<'_> {
    pub fn encode(&self) -> Vec<u8> {
        let inputs = self.seq.unwrap_or(1) * self.width;
        assert_eq!(self.w.len(), inputs * self.classes);
        assert_eq!(self.b.len(), self.classes);
        let dim = |d: Dimension<'static>| TensorShapeDimension {
            value: d,
            denotation: "",
        };
        let tensor = |dims: Vec<TensorShapeDimension<'static>>| {
            Some(TypeProto {
                value: Some(TypeValue::Tensor(TensorTypeProto {
                    elem_type: DataType::Float,
                    shape: Some(TensorShape { dim: dims }),
                })),
                denotation: "",
            })
        };
        let mut input_dims = vec![dim(Dimension::Param("batch"))];
        if let Some(t) = self.seq {
            input_dims.push(dim(Dimension::Value(t as i64)));
        }
        input_dims.push(dim(Dimension::Value(self.width as i64)));
        let mut nodes = Vec::new();
        let gemm_in = if self.seq.is_some() {
            nodes.push(on_axis_1(OpType::Flatten, "features", "flat", "flatten"));
            "flat"
        } else {
            "features"
        };
        let gemm_out = if self.softmax { "logits" } else { "scores" };
        nodes.push(Node {
            op_type: OpType::Gemm,
            input: vec![gemm_in, "W", "b"],
            output: vec![gemm_out],
            name: "gemm",
            ..Default::default()
        });
        if self.softmax {
            nodes.push(on_axis_1(OpType::Softmax, "logits", "scores", "softmax"));
        }
        let model = Model {
            ir_version: 8,
            opset_import: vec![OperatorSetId {
                domain: "",
                version: 17,
            }],
            producer_name: "node-classify tests/models",
            graph: Some(Graph {
                name: "linear",
                node: nodes,
                initializer: vec![
                    TensorProto::from_f32(
                        "W",
                        vec![inputs as i64, self.classes as i64],
                        self.w.clone(),
                    ),
                    TensorProto::from_f32("b", vec![self.classes as i64], self.b.clone()),
                ],
                input: vec![ValueInfo {
                    name: "features",
                    r#type: tensor(input_dims),
                    ..Default::default()
                }],
                output: vec![ValueInfo {
                    name: "scores",
                    r#type: tensor(vec![
                        dim(Dimension::Param("batch")),
                        dim(Dimension::Value(self.classes as i64)),
                    ]),
                    ..Default::default()
                }],
                ..Default::default()
            }),
            metadata_props: self
                .metadata
                .iter()
                .map(|(k, v)| StringStringEntry { key: k, value: v })
                .collect(),
            ..Default::default()
        };
        onnx_rs::encode(&model)
    }
}

/// `dense.onnx`: [batch, 10] → probabilities; normalisation in the metadata.
pub fn dense<'a>() -> Linear<'a> {
    Linear {
        width: WIDTH,
        seq: None,
        classes: 3,
        w: weights(WIDTH, 3),
        b: bias(3),
        softmax: true,
        metadata: vec![
            ("features", FEATURE_NAMES_TEXT.into()),
            ("classes", CLASSES.join(",")),
            ("mean", join(&mean())),
            ("std", join(&std())),
        ],
    }
}

/// `dense` with these entries added to its metadata.
pub fn dense_with<'a>(entries: impl IntoIterator<Item = (&'a str, String)>) -> Linear<'a> {
    let mut model = dense();
    model.metadata.extend(entries);
    model
}

/// `logits.onnx`: [batch, 10] → logits (metadata `output` = `logits`); no normalisation.
pub fn logits<'a>() -> Linear<'a> {
    Linear {
        softmax: false,
        metadata: vec![
            ("features", FEATURE_NAMES_TEXT.into()),
            ("classes", CLASSES.join(",")),
            ("output", "logits".into()),
        ],
        ..dense()
    }
}

/// `lstm.onnx`: a stand-in for a sequence model, [batch, 3, 10] → probabilities.
pub fn sequence<'a>() -> Linear<'a> {
    Linear {
        seq: Some(SEQ),
        w: weights(SEQ * WIDTH, 3),
        metadata: vec![
            ("features", FEATURE_NAMES_TEXT.into()),
            ("classes", CLASSES.join(",")),
            ("mean", join(&mean())),
            ("std", join(&std())),
            ("sequence_length", SEQ.to_string()),
        ],
        ..dense()
    }
}

/// The committed models: (file name, bytes).
pub fn all() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("dense.onnx", dense().encode()),
        ("logits.onnx", logits().encode()),
        ("lstm.onnx", sequence().encode()),
    ]
}

/// What the linear model computes, in f64: scores of one row of raw features (`T*10`
/// values for sequences, oldest first), after the metadata normalisation if any.
pub fn reference(model: &Linear<'_>, raw: &[f32]) -> Vec<f64> {
    let meta = |k: &str| {
        model
            .metadata
            .iter()
            .find(|(key, _)| *key == k)
            .map(|(_, v)| v.clone())
    };
    let parse = |s: String| {
        s.split(',')
            .map(|v| v.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    let (mean, std) = match (meta("mean"), meta("std")) {
        (Some(m), Some(s)) => (parse(m), parse(s)),
        _ => (vec![0.0; model.width], vec![1.0; model.width]),
    };
    let x: Vec<f64> = raw
        .iter()
        .enumerate()
        .map(|(i, v)| (*v as f64 - mean[i % model.width]) / std[i % model.width])
        .collect();
    let mut z: Vec<f64> = (0..model.classes)
        .map(|c| {
            model.b[c] as f64
                + x.iter()
                    .enumerate()
                    .map(|(i, xi)| xi * model.w[i * model.classes + c] as f64)
                    .sum::<f64>()
        })
        .collect();
    // The node turns logits into probabilities as well.
    let max = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = z.iter().map(|v| (v - max).exp()).sum();
    for v in &mut z {
        *v = (*v - max).exp() / sum;
    }
    z
}
