//! ONNX export of the MLP (IR 8, opset 17): input `features` `[batch, width]` → Gemm →
//! Sigmoid → Gemm → Softmax → output `probabilities` `[batch, 2]`. The values are already
//! in [0, 1], so there is no normalisation step (metadata `normalised_in_graph=true`, no
//! `mean`/`std`).

use onnx_rs::ast::*;

use super::data::CLASSES;
use super::mlp::{Mlp, N_CLASSES};
use crate::onnx::{INPUT, OUTPUT, encode_graph};

/// The metadata the `classify-vectors` node checks (`features`, `classes`, `width`,
/// `vector`) plus the caller's provenance.
pub fn metadata(width: usize, layout: &str, extra: &[(&str, String)]) -> Vec<(String, String)> {
    let names: Vec<String> = (0..width).map(|i| format!("v{i}")).collect();
    let mut meta = vec![
        ("features".to_string(), names.join(",")),
        ("classes".into(), CLASSES.join(",")),
        ("width".into(), width.to_string()),
        ("vector".into(), layout.to_string()),
        ("normalised_in_graph".into(), "true".into()),
        ("output".into(), OUTPUT.into()),
        ("model".into(), "mlp".into()),
    ];
    meta.extend(extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
    meta
}

pub fn export(m: &Mlp, layout: &str, extra: &[(&str, String)]) -> Vec<u8> {
    let (w1, b1, w2, b2) = (
        Mlp::values(&m.w1),
        Mlp::values(&m.b1),
        Mlp::values(&m.w2),
        Mlp::values(&m.b2),
    );
    let (hidden, width) = (b1.len(), w1.len() / b1.len());
    let meta = metadata(width, layout, extra);
    let initializer = vec![
        TensorProto::from_f32("fc1.weight", vec![hidden as i64, width as i64], w1),
        TensorProto::from_f32("fc1.bias", vec![hidden as i64], b1),
        TensorProto::from_f32("out.weight", vec![N_CLASSES as i64, hidden as i64], w2),
        TensorProto::from_f32("out.bias", vec![N_CLASSES as i64], b2),
    ];
    let int = |name, i| Attribute {
        name,
        r#type: AttributeType::Int,
        i,
        ..Default::default()
    };
    let node = |op_type, input, output, name, attribute| Node {
        op_type,
        input,
        output: vec![output],
        name,
        attribute,
        ..Default::default()
    };
    // A dense layer: Gemm with B = candle's `[out, in]` weight, transposed.
    let gemm =
        |input, output, name| node(OpType::Gemm, input, output, name, vec![int("transB", 1)]);
    let node = vec![
        gemm(vec![INPUT, "fc1.weight", "fc1.bias"], "h", "fc1"),
        node(OpType::Sigmoid, vec!["h"], "a", "sigmoid", vec![]),
        gemm(vec!["a", "out.weight", "out.bias"], "logits", "out"),
        node(
            OpType::Softmax,
            vec!["logits"],
            OUTPUT,
            "softmax",
            vec![int("axis", -1)],
        ),
    ];
    let batch = Dimension::Param("batch");
    let in_dims = [batch.clone(), Dimension::Value(width as i64)];
    let out_dims = [batch, Dimension::Value(N_CLASSES as i64)];
    encode_graph("mlp", node, initializer, &in_dims, &out_dims, &meta)
}
