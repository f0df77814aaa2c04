//! An ONNX classifier and its metadata contract (see README.md, "Model metadata").

use ort::environment::Environment;
use ort::session::Session;
use ort::session::builder::GraphOptimizationLevel;
use ort::value::{TensorElementType, TensorRef, ValueType};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{Class, FEATURE_NAMES, FeatureSet, N_FEATURES, ROBUST_FEATURE_NAMES};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Metadata keys every model must carry.
pub const REQUIRED_KEYS: [&str; 2] = ["features", "classes"];

/// The input a model is loaded for: the ten radar cluster features (`classify`), or
/// variable-width cluster vectors (`classify-vectors`), whose width and layout name the
/// model's metadata must state (`width`, `vector`; `features` = `v0..v<width-1>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contract {
    Features,
    Vectors,
}

/// What the model's output rows are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// Rows already sum to 1 (metadata `output` absent or `probabilities`).
    Probabilities,
    /// The node applies a softmax (metadata `output` = `logits`).
    Logits,
}

/// The class a model's class name stands for: `drone`, `human`, `noise`, `non-human`
/// (any case), else `Unknown`.
pub fn class_of(name: &str) -> Class {
    match name.trim().to_ascii_lowercase().as_str() {
        "drone" => Class::Drone,
        "non-human" | "nonhuman" | "non_human" => Class::NonHuman,
        "human" => Class::Human,
        "noise" => Class::Noise,
        _ => Class::Unknown,
    }
}

pub struct Model {
    pub path: PathBuf,
    session: Session,
    /// Class names in output order, and what they map to.
    pub classes: Vec<(String, Class)>,
    /// `(mean, std)` from the metadata, applied as `(x - mean) / std`; `None` when the
    /// model normalises inside its graph (no `mean`/`std`, or `normalised_in_graph` = `true`).
    pub normalisation: Option<(Vec<f32>, Vec<f32>)>,
    /// `T` of a sequence model (input `[batch, T, width]`); `None`: input `[batch, width]`.
    pub sequence_length: Option<usize>,
    /// Values per input vector: 10 for features, metadata `width` for vectors.
    pub width: usize,
    /// Vector models: the layout name (metadata `vector`) the vectors' `names` must equal.
    pub vector: Option<String>,
    pub output: OutputKind,
    /// Per input value, the (min, max) seen in training (metadata `feature_min` and
    /// `feature_max`); `None` for models written without them.
    pub ranges: Option<Vec<(f32, f32)>>,
    /// Input names in order (the metadata `features`), for messages.
    pub names: Vec<String>,
    /// Feature models: the set the metadata `features` names (checked against each
    /// message's `feature_set`); `None` for vector models.
    pub feature_set: Option<FeatureSet>,
    /// Warnings found while loading (unknown class names), for the caller to show.
    pub warnings: Vec<String>,
    runs: u64,
    input: Vec<f32>,
    scores: Vec<f32>,
}

fn err(path: &Path, msg: impl std::fmt::Display) -> NodeError {
    NodeError::new(format!("model {}: {msg}", path.display()))
}

fn list(items: &[impl AsRef<str>]) -> String {
    items
        .iter()
        .map(|s| s.as_ref())
        .collect::<Vec<_>>()
        .join(",")
}

fn floats(path: &Path, key: &str, text: &str, names: &[String]) -> Result<Vec<f32>, NodeError> {
    let values: Vec<f32> = text
        .split(',')
        .map(|v| v.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| {
            err(
                path,
                format!("metadata `{key}` = `{text}`: not comma-separated numbers ({e})"),
            )
        })?;
    if values.len() != names.len() {
        return Err(err(
            path,
            format!(
                "metadata `{key}` has {} values; the node sends {} features",
                values.len(),
                names.len()
            ),
        ));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(err(
            path,
            format!(
                "metadata `{key}`: value {} ({}) is not finite",
                i + 1,
                names[i]
            ),
        ));
    }
    Ok(values)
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

impl Model {
    /// Load and validate a feature model (`classify`). `threads`: ONNX Runtime intra-op threads.
    pub fn load(
        path: &Path,
        environment: &Environment,
        threads: usize,
    ) -> Result<Model, NodeError> {
        Model::load_for(path, environment, threads, Contract::Features)
    }

    /// Load and validate `path` for the given input contract.
    pub fn load_for(
        path: &Path,
        environment: &Environment,
        threads: usize,
        contract: Contract,
    ) -> Result<Model, NodeError> {
        let bytes = std::fs::read(path).map_err(|e| err(path, format!("cannot read it: {e}")))?;
        let built = catch_unwind(AssertUnwindSafe(|| -> Result<Session, String> {
            Session::builder(environment)
                .map_err(|e| e.to_string())?
                .with_optimization_level(GraphOptimizationLevel::Level3)
                .map_err(|e| e.to_string())?
                .with_intra_threads(threads)
                .map_err(|e| e.to_string())?
                .with_inter_threads(1)
                .map_err(|e| e.to_string())?
                .with_intra_op_spinning(false)
                .map_err(|e| e.to_string())?
                .commit_from_memory(&bytes)
                .map_err(|e| e.to_string())
        }));
        let session = match built {
            Ok(Ok(s)) => s,
            Ok(Err(why)) => return Err(err(path, format!("not a loadable ONNX model: {why}"))),
            Err(_) => return Err(err(path, "ONNX Runtime panicked while loading it")),
        };

        // Metadata.
        let metadata = session
            .metadata()
            .map_err(|e| err(path, format!("cannot read its metadata: {e}")))?;
        let keys = metadata.custom_keys().unwrap_or_default();
        let get = |key: &str| metadata.custom(key);
        for key in REQUIRED_KEYS {
            if get(key).is_none() {
                let mut present = keys.clone();
                present.sort();
                return Err(err(
                    path,
                    format!(
                        "metadata_props lacks `{key}` (required: {}; present: {}); see nodes/classify/README.md, \"Model metadata\"",
                        REQUIRED_KEYS.join(", "),
                        if present.is_empty() {
                            "none".to_string()
                        } else {
                            present.join(", ")
                        }
                    ),
                ));
            }
        }
        let features_text = get("features").unwrap_or_default();
        let features: Vec<&str> = features_text
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect();
        let (names, vector, feature_set) = match contract {
            Contract::Features => match FeatureSet::from_names(&features) {
                Some(set) => (set.names().map(String::from).to_vec(), None, Some(set)),
                None => {
                    return Err(err(
                        path,
                        format!(
                            "metadata `features` lists {} features ({}), but the node sends {N_FEATURES}: either the paper's set ({}) or the robust set ({}); retrain on one of schemas::FeatureSet",
                            features.len(),
                            list(&features),
                            list(&FEATURE_NAMES),
                            list(&ROBUST_FEATURE_NAMES)
                        ),
                    ));
                }
            },
            Contract::Vectors => {
                let (names, vector) =
                    vector_contract(path, &get("width"), &get("vector"), &features)?;
                (names, vector, None)
            }
        };
        let n_features = names.len();
        let classes_text = get("classes").unwrap_or_default();
        let class_names: Vec<String> = classes_text
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect();
        if class_names.is_empty() {
            return Err(err(path, "metadata `classes` is empty"));
        }
        let mut warnings = Vec::new();
        let classes: Vec<(String, Class)> = class_names
            .into_iter()
            .map(|name| {
                let class = class_of(&name);
                if class == Class::Unknown {
                    warnings.push(format!(
                        "model {}: class `{name}` is none of drone, human, noise, non-human; its detections get class Unknown",
                        path.display()
                    ));
                }
                (name, class)
            })
            .collect();
        let in_graph = match get("normalised_in_graph").as_deref().map(str::trim) {
            None | Some("false") | Some("0") => false,
            Some("true") | Some("1") => true,
            Some(other) => {
                return Err(err(
                    path,
                    format!("metadata `normalised_in_graph` = `{other}`: expected true or false"),
                ));
            }
        };
        let normalisation = match (get("mean"), get("std")) {
            // The graph normalises; `mean`/`std` are then only a record of its constants.
            _ if in_graph => None,
            (None, None) => None,
            (Some(_), None) => {
                return Err(err(
                    path,
                    "metadata has `mean` but lacks `std` (give both, or neither when the graph normalises)",
                ));
            }
            (None, Some(_)) => {
                return Err(err(
                    path,
                    "metadata has `std` but lacks `mean` (give both, or neither when the graph normalises)",
                ));
            }
            (Some(mean), Some(std)) => {
                let mean = floats(path, "mean", &mean, &names)?;
                let std = floats(path, "std", &std, &names)?;
                if let Some(i) = std.iter().position(|s| *s == 0.0) {
                    return Err(err(
                        path,
                        format!("metadata `std`: value {} ({}) is 0", i + 1, names[i]),
                    ));
                }
                Some((mean, std))
            }
        };
        let sequence_length = match get("sequence_length") {
            None => None,
            Some(t) => match t.trim().parse::<usize>() {
                Ok(t) if t >= 1 => Some(t),
                _ => {
                    return Err(err(
                        path,
                        format!("metadata `sequence_length` = `{t}`: not a positive integer"),
                    ));
                }
            },
        };
        let output = match get("output").as_deref().map(str::trim) {
            None | Some("probabilities") | Some("probs") => OutputKind::Probabilities,
            Some("logits") => OutputKind::Logits,
            Some(other) => {
                return Err(err(
                    path,
                    format!("metadata `output` = `{other}`: expected `probabilities` or `logits`"),
                ));
            }
        };
        let ranges = match (get("feature_min"), get("feature_max")) {
            (None, None) => None,
            (Some(lo), Some(hi)) => {
                let (lo, hi) = (
                    floats(path, "feature_min", &lo, &names)?,
                    floats(path, "feature_max", &hi, &names)?,
                );
                if let Some(i) = (0..lo.len()).find(|&i| lo[i] > hi[i]) {
                    return Err(err(
                        path,
                        format!(
                            "metadata `feature_min` > `feature_max` for {} ({} > {})",
                            names[i], lo[i], hi[i]
                        ),
                    ));
                }
                Some(lo.into_iter().zip(hi).collect())
            }
            _ => {
                return Err(err(
                    path,
                    "metadata has one of `feature_min` / `feature_max` but not the other (give both)",
                ));
            }
        };
        drop(metadata);

        // Input: one float tensor [batch, width] or [batch, T, width].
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
                Contract::Features => list(&names),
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

        // Output: the first output, float [batch, classes].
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
            if shape.len() != 2 || (shape[1] >= 0 && shape[1] != classes.len() as i64) {
                return Err(err(
                    path,
                    format!(
                        "output `{}` has shape {}; expected [batch, {}] for the classes {}",
                        out.name(),
                        shape_text(&shape),
                        classes.len(),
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

        Ok(Model {
            path: path.to_path_buf(),
            session,
            classes,
            normalisation,
            sequence_length,
            width: n_features,
            vector,
            output,
            ranges,
            names,
            feature_set,
            warnings,
            runs: 0,
            input: Vec::new(),
            scores: Vec::new(),
        })
    }

    /// Times `session.run` was called.
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Values per batch row the model takes: `T * width` or `width`.
    pub fn row_len(&self) -> usize {
        self.sequence_length.unwrap_or(1) * self.width
    }

    /// Score `batch` rows of raw (not normalised) features, `row_len()` values each, in one
    /// `session.run`. Returns `batch * classes` probabilities, row by row.
    pub fn scores(&mut self, batch: usize, raw: &[f32]) -> Result<&[f32], NodeError> {
        let row = self.row_len();
        if raw.len() != batch * row {
            return Err(NodeError::new(format!(
                "{} values for {batch} rows of {row}",
                raw.len()
            )));
        }
        let n_classes = self.classes.len();
        self.scores.clear();
        if batch == 0 {
            return Ok(&self.scores);
        }
        self.input.clear();
        match &self.normalisation {
            Some((mean, std)) => {
                for vector in raw.chunks_exact(self.width) {
                    self.input.extend(
                        vector
                            .iter()
                            .zip(mean)
                            .zip(std)
                            .map(|((x, m), s)| (x - m) / s),
                    );
                }
            }
            None => self.input.extend_from_slice(raw),
        }
        let shape: Vec<usize> = match self.sequence_length {
            Some(t) => vec![batch, t, self.width],
            None => vec![batch, self.width],
        };
        let path = &self.path;
        let tensor = TensorRef::from_array_view((shape, self.input.as_slice()))
            .map_err(|e| err(path, format!("input tensor: {e}")))?;
        self.runs += 1;
        let outputs = self
            .session
            .run(ort::inputs![tensor])
            .map_err(|e| err(path, format!("inference failed: {e}")))?;
        let (shape, data) = outputs[0]
            .try_extract_tensor::<f32>()
            .map_err(|e| err(path, format!("output: {e}")))?;
        if shape.len() != 2 || shape[0] != batch as i64 || shape[1] != n_classes as i64 {
            return Err(err(
                path,
                format!(
                    "output has shape {:?} for a batch of {batch}; expected [{batch}, {n_classes}]",
                    &shape[..]
                ),
            ));
        }
        self.scores.extend_from_slice(data);
        drop(outputs);
        if self.output == OutputKind::Logits {
            for row in self.scores.chunks_exact_mut(n_classes) {
                softmax(row);
            }
        }
        Ok(&self.scores)
    }
}

/// A vector model's names and layout: metadata `width` (a positive integer), `vector`
/// (the layout name) and `features` = `v0..v<width-1>` must agree.
fn vector_contract(
    path: &Path,
    width: &Option<String>,
    vector: &Option<String>,
    features: &[&str],
) -> Result<(Vec<String>, Option<String>), NodeError> {
    let Some(width_text) = width else {
        return Err(err(
            path,
            "metadata lacks `width` (a vector model states its input width; see nodes/classify/README.md)",
        ));
    };
    let width: usize = match width_text.trim().parse() {
        Ok(w) if w >= 1 => w,
        _ => {
            return Err(err(
                path,
                format!("metadata `width` = `{width_text}`: not a positive integer"),
            ));
        }
    };
    let Some(layout) = vector
        .as_ref()
        .map(|v| v.trim().to_string())
        .filter(|v| !v.is_empty())
    else {
        return Err(err(
            path,
            "metadata lacks `vector` (the layout name, e.g. xz52x30, that the vectors' `names` must equal)",
        ));
    };
    let names: Vec<String> = (0..width).map(|i| format!("v{i}")).collect();
    if features.len() != width || features.iter().zip(&names).any(|(a, b)| a != b) {
        return Err(err(
            path,
            format!(
                "metadata `features` lists {} names; a vector model of width {width} lists v0..v{}",
                features.len(),
                width - 1
            ),
        ));
    }
    Ok((names, Some(layout)))
}

/// In-place softmax (max-subtracted).
pub fn softmax(row: &mut [f32]) {
    let max = row.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0.0;
    for v in row.iter_mut() {
        *v = (*v - max).exp();
        sum += *v;
    }
    for v in row.iter_mut() {
        *v /= sum;
    }
}

/// Index and value of the highest finite score; `None` when no score is finite.
pub fn argmax(row: &[f32]) -> Option<(usize, f32)> {
    row.iter()
        .copied()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .fold(None, |best: Option<(usize, f32)>, (i, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((i, v)),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_matches_by_hand() {
        let mut row = [0.0, 2f32.ln(), 3f32.ln()];
        softmax(&mut row);
        for (got, want) in row.iter().zip([1.0 / 6.0, 2.0 / 6.0, 3.0 / 6.0]) {
            assert!((got - want).abs() < 1e-6, "{row:?}");
        }
        let mut big = [1000.0, 1000.0];
        softmax(&mut big);
        assert_eq!(big, [0.5, 0.5]);
    }

    #[test]
    fn argmax_skips_nan_and_keeps_the_first_of_ties() {
        assert_eq!(argmax(&[0.2, 0.5, 0.3]), Some((1, 0.5)));
        assert_eq!(argmax(&[f32::NAN, 0.1, 0.1]), Some((1, 0.1)));
        assert_eq!(argmax(&[f32::NAN, f32::NAN]), None);
        assert_eq!(argmax(&[]), None);
    }

    #[test]
    fn class_names_map_to_classes() {
        assert_eq!(class_of("drone"), Class::Drone);
        assert_eq!(class_of(" Human "), Class::Human);
        assert_eq!(class_of("NOISE"), Class::Noise);
        assert_eq!(class_of("cat"), Class::Unknown);
    }
}
