//! The graph's side of the contract: one float input of the width (and sequence length)
//! the metadata states, and a float output of one score per class.

use super::{Contract, err, list};
use ort::session::Session;
use ort::value::{TensorElementType, ValueType};
use runtime_sdk::NodeError;
use std::path::Path;

/// The input: one float tensor [batch, width] or [batch, T, width].
pub(super) fn check_input(
    path: &Path,
    session: &Session,
    contract: Contract,
    names: &[String],
    sequence_length: Option<usize>,
) -> Result<(), NodeError> {
    let n_features = names.len();
    let inputs = session.inputs();
    if inputs.len() != 1 {
        let names: Vec<&str> = inputs.iter().map(|i| i.name()).collect();
        return Err(err(
            path,
            format!(
                "has {} inputs ({}); the node feeds exactly one",
                inputs.len(),
                names.join(", ")
            ),
        ));
    }
    let input = &inputs[0];
    let (ty, shape) = match input.dtype() {
        ValueType::Tensor { ty, shape, .. } => (*ty, shape.to_vec()),
        other => {
            return Err(err(
                path,
                format!("input `{}` is {other:?}, not a tensor", input.name()),
            ));
        }
    };
    if ty != TensorElementType::Float32 {
        return Err(err(
            path,
            format!(
                "input `{}` has element type {ty:?}; the node feeds float32",
                input.name()
            ),
        ));
    }
    let rank = if sequence_length.is_some() { 3 } else { 2 };
    let expected = match sequence_length {
        Some(t) => format!("[batch, {t}, {n_features}] (metadata sequence_length = {t})"),
        None => format!("[batch, {n_features}]"),
    };
    if shape.len() != rank {
        return Err(err(
            path,
            format!(
                "input `{}` has shape {}; the node feeds {expected}",
                input.name(),
                shape_text(&shape)
            ),
        ));
    }
    let width = shape[rank - 1];
    if width >= 0 && width != n_features as i64 {
        let what = match contract {
            Contract::Features => list(names),
            Contract::Vectors => format!("metadata width = {n_features}"),
        };
        return Err(err(
            path,
            format!(
                "input `{}` has width {width} (shape {}), but the node sends {n_features} features ({what})",
                input.name(),
                shape_text(&shape),
            ),
        ));
    }
    if let Some(t) = sequence_length
        && shape[1] >= 0
        && shape[1] != t as i64
    {
        return Err(err(
            path,
            format!(
                "input `{}` has shape {}, but metadata sequence_length = {t}",
                input.name(),
                shape_text(&shape)
            ),
        ));
    }

    Ok(())
}

/// The output: the first output, float [batch, classes].
pub(super) fn check_output(
    path: &Path,
    session: &Session,
    n_classes: usize,
    classes_text: &str,
) -> Result<(), NodeError> {
    let Some(out) = session.outputs().first() else {
        return Err(err(path, "has no outputs"));
    };
    if let ValueType::Tensor { ty, shape, .. } = out.dtype() {
        if *ty != TensorElementType::Float32 {
            return Err(err(
                path,
                format!(
                    "output `{}` has element type {ty:?}; expected float32 scores",
                    out.name()
                ),
            ));
        }
        let shape = shape.to_vec();
        if shape.len() != 2 || (shape[1] >= 0 && shape[1] != n_classes as i64) {
            return Err(err(
                path,
                format!(
                    "output `{}` has shape {}; expected [batch, {}] for the classes {}",
                    out.name(),
                    shape_text(&shape),
                    n_classes,
                    classes_text
                ),
            ));
        }
    } else {
        return Err(err(
            path,
            format!("output `{}` is not a tensor", out.name()),
        ));
    }
    Ok(())
}

fn shape_text(shape: &[i64]) -> String {
    let dims: Vec<String> = shape
        .iter()
        .map(|d| {
            if *d < 0 {
                "?".to_string()
            } else {
                d.to_string()
            }
        })
        .collect();
    format!("[{}]", dims.join(", "))
}
