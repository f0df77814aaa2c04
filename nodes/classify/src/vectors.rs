//! `classify-vectors`: an ONNX classifier of variable-width cluster vectors (e.g. the
//! `xz-projection` images). Input `vectors: ClusterVectors`, output `detections:
//! Detections` (class, score, and the vectors' position and extent). All clusters of a
//! frame go through one `session.run`; the ONNX Runtime loading and the model checks are
//! the `classify` node's ([`crate::library`], [`crate::model`]).

use crate::library;
use crate::model::{Contract, Model, argmax};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Names `model:` may take instead of a path: `<models_dir>/<name>.onnx`.
pub const NAMED_VECTOR_MODELS: [&str; 2] = ["mlp", "mlp-varied"];

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VectorsConfig {
    /// `mlp` (the paper's, trained on the simulated room), `mlp-varied` (rooms and outdoor
    /// scenes, four sensors: graphs/lidar-real.yaml's) or a path to an `.onnx` file.
    pub model: String,
    pub models_dir: Option<String>,
    pub ort_library: Option<String>,
    /// The vector width the graph sends; the model must take exactly this many values.
    pub width: usize,
    pub threads: usize,
    /// A cluster whose best class scores below this is `Unknown` (0 = off).
    pub min_score: f32,
}

impl Default for VectorsConfig {
    fn default() -> Self {
        VectorsConfig {
            model: "mlp".into(),
            models_dir: None,
            ort_library: None,
            width: 1560,
            threads: 1,
            min_score: 0.0,
        }
    }
}

impl VectorsConfig {
    pub fn model_path(&self) -> PathBuf {
        crate::models_dir::model_path(
            &self.model,
            self.models_dir.as_deref(),
            &NAMED_VECTOR_MODELS,
        )
    }
}

pub struct ClassifyVectors {
    model: Model,
    classes: Vec<Class>,
    batch: Vec<f32>,
    min_score: f32,
    /// Clusters classified, and those made `Unknown` by `min_score`.
    pub classified: u64,
    pub unsure: u64,
}

impl ClassifyVectors {
    /// Load a model with an explicit library lookup (tests use this), from a config that
    /// `validate` accepted.
    pub fn with_lookup(config: VectorsConfig, lookup: &library::Lookup) -> Result<Self, NodeError> {
        let path = config.model_path();
        if !path.is_file() {
            return Err(NodeError::new(format!(
                "model {}: no such file (`model` is `mlp` — <models_dir>/mlp.onnx, written by `train --vectors` — or a path to an .onnx file)",
                path.display()
            )));
        }
        let (environment, _library) = library::environment(lookup)?;
        let model = Model::load_for(&path, &environment, config.threads, Contract::Vectors)?;
        if model.sequence_length.is_some() {
            return Err(NodeError::new(format!(
                "model {}: a sequence model; classify-vectors feeds one vector per cluster",
                path.display()
            )));
        }
        if model.width != config.width {
            return Err(NodeError::new(format!(
                "model {}: takes vectors of width {}, but config.width is {} (the width xz-projection sends: rows x cols)",
                path.display(),
                model.width,
                config.width
            )));
        }
        for warning in &model.warnings {
            runtime_sdk::tracing::warn!("classify-vectors: {warning}");
        }
        let classes = model.classes.iter().map(|(_, c)| *c).collect();
        Ok(ClassifyVectors {
            model,
            classes,
            batch: Vec::new(),
            min_score: config.min_score,
            classified: 0,
            unsure: 0,
        })
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn inference_calls(&self) -> u64 {
        self.model.runs()
    }

    /// One frame: a detection per cluster, in the clusters' order.
    pub fn classify(&mut self, vectors: &ClusterVectors) -> Result<Detections, NodeError> {
        let seq = vectors.header.seq;
        let layout = self.model.vector.as_deref().unwrap_or_default();
        if vectors.width as usize != self.model.width || vectors.names != layout {
            return Err(NodeError::new(format!(
                "seq {seq}: vectors `{}` of width {}, but model {} takes `{layout}` of width {}",
                vectors.names,
                vectors.width,
                self.model.path.display(),
                self.model.width
            )));
        }
        self.batch.clear();
        for c in &vectors.clusters {
            if c.values.len() != self.model.width {
                return Err(NodeError::new(format!(
                    "seq {seq}: cluster {} has {} values, but the message says width {}",
                    c.cluster_id,
                    c.values.len(),
                    vectors.width
                )));
            }
            self.batch.extend_from_slice(&c.values);
        }
        let scores = self.model.scores(vectors.clusters.len(), &self.batch)?;
        let n_classes = self.classes.len();
        let (min_score, classes) = (self.min_score, &self.classes);
        let mut unsure = 0;
        let detections: Vec<Detection> = vectors
            .clusters
            .iter()
            .zip(scores.chunks_exact(n_classes))
            .map(|(c, row)| {
                let (class, score) = match argmax(row) {
                    // Not sure enough to say: an honest Unknown, not a coin-flip Human.
                    Some((_, p)) if p < min_score => {
                        unsure += 1;
                        (Class::Unknown, p)
                    }
                    Some((i, p)) => (classes[i], p),
                    None => (Class::Unknown, 0.0),
                };
                Detection {
                    cluster_id: c.cluster_id,
                    class,
                    score,
                    position: c.position,
                    extent: c.extent,
                }
            })
            .collect();
        self.classified += detections.len() as u64;
        self.unsure += unsure;
        Ok(Detections {
            header: vectors.header.clone(),
            detections,
        })
    }
}

impl Node for ClassifyVectors {
    node_spec!(config: VectorsConfig, kind: "classify-vectors",
    description: "ONNX classifier of cluster vectors (e.g. xz-projection images): a detection per cluster with the most probable class",
    inputs: [Port::of::<ClusterVectors>("vectors")],
    outputs: [Port::of::<Detections>("detections")],
    docs: [
        ("model",
            "mlp (<models_dir>/mlp.onnx: the paper's, trained on the simulated room), mlp-varied (rooms and outdoor scenes, four sensors) or a path to an .onnx file"),
        ("models_dir", "folder of the named models; null: nodes/classify/models"),
        ("ort_library", "path of libonnxruntime.so (>= 1.31); null: as for classify"),
        ("width",
            "values per vector the graph sends; the model's input width must equal it; >= 1"),
        ("threads", "ONNX Runtime intra-op threads; >= 1"),
        ("min_score",
            "a cluster whose best class scores below this is Unknown (counted at the end); 0 = off; 0-1"),
    ]);

    fn validate(c: &VectorsConfig) -> Result<(), NodeError> {
        if c.model.trim().is_empty() {
            return Err(NodeError::new(
                "config.model: empty; use mlp or a path to an .onnx file",
            ));
        }
        if c.width == 0 {
            return Err(NodeError::new("config.width: must be >= 1"));
        }
        if c.threads == 0 {
            return Err(NodeError::new("config.threads: must be >= 1"));
        }
        if !(0.0..=1.0).contains(&c.min_score) {
            return Err(NodeError::new(format!(
                "config.min_score: must be within 0..=1 (got {})",
                c.min_score
            )));
        }
        Ok(())
    }
    fn new(config: VectorsConfig) -> Result<Self, NodeError> {
        let lookup = library::Lookup::from_process(config.ort_library.as_deref());
        Self::with_lookup(config, &lookup)
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let vectors: ClusterVectors = input.decode()?;
        let detections = self.classify(&vectors)?;
        out.send("detections", &detections)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        if self.min_score > 0.0 {
            runtime_sdk::tracing::info!(
                "classify-vectors: {} clusters, {} Unknown (best score below min_score {})",
                self.classified,
                self.unsure,
                self.min_score
            );
        }
        Ok(())
    }
}
