//! An ONNX classifier and its metadata contract (see README.md, "Model metadata").

use ort::environment::Environment;
use ort::session::Session;
use ort::session::builder::GraphOptimizationLevel;
use ort::value::TensorRef;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{Class, FeatureSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

mod metadata;
mod tensors;

use tensors::{check_input, check_output};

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

        let (model, classes_text) = metadata::read(path, session, contract)?;
        check_input(
            path,
            &model.session,
            contract,
            &model.names,
            model.sequence_length,
        )?;
        check_output(path, &model.session, model.classes.len(), &classes_text)?;
        Ok(model)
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
        for (name, class) in [
            ("drone", Class::Drone),
            (" Human ", Class::Human),
            ("NOISE", Class::Noise),
            ("cat", Class::Unknown),
        ] {
            assert_eq!(class_of(name), class, "{name:?}");
        }
    }
}
