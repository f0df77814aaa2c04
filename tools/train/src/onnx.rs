//! ONNX export with `onnx-rs` (its AST borrows strings, so the graph is first collected in
//! owned form and then encoded in one go). IR version 8, opset 17.
//!
//! Graph: input `features` (`[batch, 10]`, LSTM `[batch, 8, 10]`) → Sub(mean) → Div(std)
//! (the training-set normalisation, baked in) → the network in inference form (BatchNorm on
//! running statistics, no dropout) → Softmax → output `probabilities` `[batch, 3]`.

use onnx_rs::ast::*;
use schemas::N_FEATURES;

use crate::data::{CLASSES, N_CLASSES, SEQ_LEN};
use crate::models::{BN_EPS, Kind, LSTM_HIDDEN, Model};

pub const IR_VERSION: i64 = 8;
pub const OPSET: i64 = 17;
pub const INPUT: &str = "features";
pub const OUTPUT: &str = "probabilities";

enum Attr {
    F(&'static str, f32),
    I(&'static str, i64),
    Ints(&'static str, Vec<i64>),
}

struct Op {
    op: OpType<'static>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    attrs: Vec<Attr>,
}

/// An owned graph under construction; `encode` borrows it into the onnx-rs AST.
#[derive(Default)]
struct Graph {
    ops: Vec<Op>,
    floats: Vec<(String, Vec<i64>, Vec<f32>)>,
    ints: Vec<(String, Vec<i64>, Vec<i64>)>,
    n: usize,
}

impl Graph {
    fn f32(&mut self, name: &str, dims: &[usize], data: Vec<f32>) -> String {
        assert_eq!(dims.iter().product::<usize>(), data.len(), "{name}");
        self.floats
            .push((name.into(), dims.iter().map(|&d| d as i64).collect(), data));
        name.into()
    }

    fn i64(&mut self, name: &str, data: Vec<i64>) -> String {
        self.ints.push((name.into(), vec![data.len() as i64], data));
        name.into()
    }

    /// Adds a node with one fresh output and returns the output's name.
    fn op(&mut self, op: OpType<'static>, inputs: &[&str], attrs: Vec<Attr>) -> String {
        self.n += 1;
        let out = format!("{}_{}", op.as_str().to_lowercase(), self.n);
        self.op_to(op, inputs, &[&out], attrs);
        out
    }

    fn op_to(&mut self, op: OpType<'static>, inputs: &[&str], outputs: &[&str], attrs: Vec<Attr>) {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
        self.ops.push(Op {
            op,
            inputs: s(inputs),
            outputs: s(outputs),
            attrs,
        });
    }

    /// Inference-mode BatchNormalization from candle's running statistics.
    fn bn(&mut self, m: &Model, p: &str, x: &str) -> String {
        let n = m.values(&format!("{p}.weight")).len();
        let names: Vec<String> = ["weight", "bias", "running_mean", "running_var"]
            .iter()
            .map(|k| self.f32(&format!("{p}.{k}"), &[n], m.values(&format!("{p}.{k}"))))
            .collect();
        let ins: Vec<&str> = std::iter::once(x)
            .chain(names.iter().map(|s| s.as_str()))
            .collect();
        self.op(
            OpType::BatchNormalization,
            &ins,
            vec![Attr::F("epsilon", BN_EPS as f32)],
        )
    }

    /// Dense layer: Gemm with B = candle's `[out, in]` weight, transposed.
    fn gemm(&mut self, m: &Model, p: &str, x: &str) -> String {
        let w = m.values(&format!("{p}.weight"));
        let b = m.values(&format!("{p}.bias"));
        let (out, inp) = (b.len(), w.len() / b.len());
        let w = self.f32(&format!("{p}.weight"), &[out, inp], w);
        let b = self.f32(&format!("{p}.bias"), &[out], b);
        self.op(OpType::Gemm, &[x, &w, &b], vec![Attr::I("transB", 1)])
    }

    /// One ONNX LSTM layer over `[T, batch, in]`; returns (Y `[T, 1, batch, H]`, Y_h `[1, batch, H]`).
    fn lstm(&mut self, m: &Model, p: &str, x: &str) -> (String, String) {
        let h = LSTM_HIDDEN;
        let w_ih = reorder_gates(&m.values(&format!("{p}.weight_ih_l0")), h);
        let w_hh = reorder_gates(&m.values(&format!("{p}.weight_hh_l0")), h);
        let mut b = reorder_gates(&m.values(&format!("{p}.bias_ih_l0")), h);
        b.extend(reorder_gates(&m.values(&format!("{p}.bias_hh_l0")), h));
        let inp = w_ih.len() / (4 * h);
        let w = self.f32(&format!("{p}.W"), &[1, 4 * h, inp], w_ih);
        let r = self.f32(&format!("{p}.R"), &[1, 4 * h, h], w_hh);
        let b = self.f32(&format!("{p}.B"), &[1, 8 * h], b);
        let (y, yh) = (format!("{p}.Y"), format!("{p}.Y_h"));
        self.op_to(
            OpType::LSTM,
            &[x, &w, &r, &b],
            &[&y, &yh],
            vec![Attr::I("hidden_size", h as i64)],
        );
        (y, yh)
    }
}

/// candle (like PyTorch) stacks the gate blocks i, f, g(c), o; ONNX wants i, o, f, c.
/// Works on `[4H, k]` weights and `[4H]` biases alike (rows of `len / 4H` values).
pub fn reorder_gates(v: &[f32], hidden: usize) -> Vec<f32> {
    let block = v.len() / 4;
    assert_eq!(block % hidden, 0);
    let g = |k: usize| &v[k * block..(k + 1) * block];
    [g(0), g(3), g(1), g(2)].concat()
}

pub fn dims_type(dims: &[Dimension<'static>]) -> Option<TypeProto<'static>> {
    Some(TypeProto {
        value: Some(TypeValue::Tensor(TensorTypeProto {
            elem_type: DataType::Float,
            shape: Some(TensorShape {
                dim: dims
                    .iter()
                    .map(|d| TensorShapeDimension {
                        value: d.clone(),
                        ..Default::default()
                    })
                    .collect(),
            }),
        })),
        ..Default::default()
    })
}

/// The model's metadata: the input contract plus caller-provided provenance
/// (`train_seed`, `dataset_rows`, `split`).
pub fn metadata(m: &Model, extra: &[(&str, String)]) -> Vec<(String, String)> {
    let join = |v: &[f32]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut meta = vec![
        ("features".into(), m.features.names().join(",")),
        ("feature_set".into(), m.features.name().into()),
        ("classes".into(), CLASSES.join(",")),
        ("mean".into(), join(&m.mean)),
        ("std".into(), join(&m.std)),
        ("normalised_in_graph".into(), "true".into()),
        ("output".into(), OUTPUT.into()),
        ("model".into(), m.kind.name().into()),
    ];
    if m.kind.is_sequence() {
        meta.push(("sequence_length".into(), SEQ_LEN.to_string()));
    }
    if let Some((lo, hi)) = &m.ranges {
        meta.push(("feature_min".into(), join(lo)));
        meta.push(("feature_max".into(), join(hi)));
    }
    meta.extend(extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
    meta
}

/// Serialised ONNX model of `m` in inference mode.
pub fn export(m: &Model, extra: &[(&str, String)]) -> Vec<u8> {
    let mut g = Graph::default();
    let mean = g.f32("norm.mean", &[N_FEATURES], m.mean.to_vec());
    let std = g.f32("norm.std", &[N_FEATURES], m.std.to_vec());
    let x = g.op(OpType::Sub, &[INPUT, &mean], vec![]);
    let x = g.op(OpType::Div, &[&x, &std], vec![]);
    let logits = match m.kind {
        Kind::Dnn => {
            let h = g.bn(m, "bn_in", &x);
            let h = g.gemm(m, "fc1", &h);
            let h = g.op(OpType::Relu, &[&h], vec![]);
            let h = g.gemm(m, "fc2", &h);
            let h = g.op(OpType::Relu, &[&h], vec![]);
            g.gemm(m, "out", &h)
        }
        Kind::Resnet => {
            let h = g.bn(m, "bn_in", &x);
            let mut h = g.gemm(m, "fc_in", &h);
            for b in 0..2 {
                let r = g.bn(m, &format!("block{b}.bn1"), &h);
                let r = g.op(OpType::Relu, &[&r], vec![]);
                let r = g.gemm(m, &format!("block{b}.fc"), &r);
                let r = g.bn(m, &format!("block{b}.bn2"), &r);
                let s = g.op(OpType::Add, &[&r, &h], vec![]);
                h = g.op(OpType::Relu, &[&s], vec![]);
            }
            g.gemm(m, "out", &h)
        }
        Kind::Lstm => {
            // BatchNorm wants features on axis 1: fold time into the batch, as in training.
            let flat = g.i64("shape.flat", vec![-1, N_FEATURES as i64]);
            let h = g.op(OpType::Reshape, &[&x, &flat], vec![]);
            let h = g.bn(m, "bn_in", &h);
            let seq = g.i64("shape.seq", vec![-1, SEQ_LEN as i64, N_FEATURES as i64]);
            let h = g.op(OpType::Reshape, &[&h, &seq], vec![]);
            // ONNX LSTM (layout 0) reads [T, batch, in].
            let h = g.op(
                OpType::Transpose,
                &[&h],
                vec![Attr::Ints("perm", vec![1, 0, 2])],
            );
            let (y1, _) = g.lstm(m, "lstm1", &h);
            let ax1 = g.i64("axes.dir", vec![1]);
            let h = g.op(OpType::Squeeze, &[&y1, &ax1], vec![]);
            let (_, yh2) = g.lstm(m, "lstm2", &h);
            let ax0 = g.i64("axes.first", vec![0]);
            let h = g.op(OpType::Squeeze, &[&yh2, &ax0], vec![]);
            g.gemm(m, "out", &h)
        }
    };
    g.op_to(
        OpType::Softmax,
        &[&logits],
        &[OUTPUT],
        vec![Attr::I("axis", -1)],
    );
    encode(&g, m, &metadata(m, extra))
}

fn encode(g: &Graph, m: &Model, meta: &[(String, String)]) -> Vec<u8> {
    let batch = Dimension::Param("batch");
    let mut in_dims = vec![batch.clone()];
    if m.kind.is_sequence() {
        in_dims.push(Dimension::Value(SEQ_LEN as i64));
    }
    in_dims.push(Dimension::Value(N_FEATURES as i64));
    let mut initializer: Vec<TensorProto> = g
        .floats
        .iter()
        .map(|(n, d, v)| TensorProto::from_f32(n, d.clone(), v.clone()))
        .collect();
    initializer.extend(
        g.ints
            .iter()
            .map(|(n, d, v)| TensorProto::from_i64(n, d.clone(), v.clone())),
    );
    let node = g
        .ops
        .iter()
        .map(|o| Node {
            input: o.inputs.iter().map(|s| s.as_str()).collect(),
            output: o.outputs.iter().map(|s| s.as_str()).collect(),
            name: o.outputs[0].as_str(),
            op_type: o.op.clone(),
            attribute: o.attrs.iter().map(attribute).collect(),
            ..Default::default()
        })
        .collect();
    let out_dims = [batch, Dimension::Value(N_CLASSES as i64)];
    encode_graph(m.kind.name(), node, initializer, &in_dims, &out_dims, meta)
}

/// The model file of graph `name`: input [`INPUT`] of `in_dims`, output [`OUTPUT`] of
/// `out_dims` (floats), IR [`IR_VERSION`], opset [`OPSET`]; one writer for every model.
pub fn encode_graph<'a>(
    name: &'a str,
    node: Vec<Node<'a>>,
    initializer: Vec<TensorProto<'a>>,
    in_dims: &[Dimension<'static>],
    out_dims: &[Dimension<'static>],
    meta: &'a [(String, String)],
) -> Vec<u8> {
    let model = onnx_rs::Model {
        ir_version: IR_VERSION,
        opset_import: vec![OperatorSetId {
            domain: "",
            version: OPSET,
        }],
        producer_name: "runtime-train",
        producer_version: env!("CARGO_PKG_VERSION"),
        graph: Some(onnx_rs::ast::Graph {
            name,
            node,
            initializer,
            input: vec![ValueInfo {
                name: INPUT,
                r#type: dims_type(in_dims),
                ..Default::default()
            }],
            output: vec![ValueInfo {
                name: OUTPUT,
                r#type: dims_type(out_dims),
                ..Default::default()
            }],
            ..Default::default()
        }),
        metadata_props: meta
            .iter()
            .map(|(k, v)| StringStringEntry { key: k, value: v })
            .collect(),
        ..Default::default()
    };
    onnx_rs::encode(&model)
}

fn attribute(a: &Attr) -> Attribute<'static> {
    match a {
        Attr::F(name, f) => Attribute {
            name,
            r#type: AttributeType::Float,
            f: *f,
            ..Default::default()
        },
        Attr::I(name, i) => Attribute {
            name,
            r#type: AttributeType::Int,
            i: *i,
            ..Default::default()
        },
        Attr::Ints(name, v) => Attribute {
            name,
            r#type: AttributeType::Ints,
            ints: v.clone(),
            ..Default::default()
        },
    }
}
