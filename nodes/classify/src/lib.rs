//! `classify`: an ONNX classifier per cluster (and, in [`vectors`], `classify-vectors` for
//! variable-width cluster vectors). Input `features: ClusterFeatures`, output
//! `detections: Detections` (class, score, position = features 0..3, extent = features
//! 3..6). All clusters of a frame go through one `session.run`. Sequence models (metadata
//! `sequence_length` = T) see each object's last T feature vectors, followed across
//! frames by [`history::Histories`].
//!
//! ONNX Runtime is loaded at run time (`ort`'s `load-dynamic`): [`library`] finds it;
//! `build.rs` installs it into the target folder. See README.md.

pub mod history;
pub mod library;
pub mod merge;
pub mod model;
pub mod models_dir;
mod ort_files;
pub mod unknown;
pub mod vectors;

use history::Histories;
use model::{Model, argmax};
use runtime_sdk::geometry::RadialOffset;
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Names `model:` may take instead of a path: `<models_dir>/<name>.onnx`.
pub const NAMED_MODELS: [&str; 5] = ["dnn", "resnet", "lstm", "dnn-robust", "resnet-robust"];

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// `dnn`, `resnet`, `lstm`, `dnn-robust`, `resnet-robust` (the robust feature set) or a path to an `.onnx` file.
    pub model: String,
    /// Folder of the named models; `None`: the crate's `models/`.
    pub models_dir: Option<String>,
    /// Explicit path of `libonnxruntime.so`; `None`: RUNTIME_ORT_DYLIB, ORT_DYLIB_PATH,
    /// then the project-local install.
    pub ort_library: Option<String>,
    /// Sequence models: how far (m, in x/y) a cluster may be from an object's last
    /// centroid to continue its history.
    pub match_distance: f32,
    /// Sequence models: frames an object may go unmatched before it is forgotten.
    pub forget_frames: u32,
    /// ONNX Runtime intra-op threads.
    pub threads: usize,
    /// A cluster with a feature beyond the model's training range by more than this
    /// many range widths is classed Unknown; `None`: never.
    pub unknown_margin: Option<f32>,
    /// Per class, the x/y distance within which detections are one object (see [`merge`]).
    pub merge: merge::MergeDistance,
    /// Per class, how far behind the cluster's centre (along the sensor's ray) the
    /// object's centre lies: a detection reports the object, not the surface seen.
    pub radial_offset: RadialOffset,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            model: "resnet".into(),
            models_dir: None,
            ort_library: None,
            match_distance: 0.5,
            forget_frames: 5,
            threads: 1,
            unknown_margin: Some(0.5),
            merge: merge::MergeDistance::default(),
            radial_offset: RadialOffset::default(),
        }
    }
}

impl Config {
    /// The model file `model` names.
    pub fn model_path(&self) -> PathBuf {
        models_dir::model_path(&self.model, self.models_dir.as_deref(), &NAMED_MODELS)
    }
}

pub struct Classify {
    model: Model,
    histories: Option<Histories>,
    /// The model's classes in output order.
    classes: Vec<Class>,
    /// Reused between frames: the batch of raw feature rows.
    batch: Vec<f32>,
    /// Out-of-training-range clusters become Unknown (models with ranges only).
    gate: Option<unknown::RangeGate>,
    merge: merge::MergeDistance,
    /// Reused between frames: each detection's cluster point count, the merge's weights.
    weights: Vec<f32>,
    /// Detections absorbed into another of their class, over the run.
    merged: u64,
    radial_offset: RadialOffset,
}

impl Classify {
    /// Load a model with an explicit library lookup (tests use this; `new` uses the
    /// process's lookup), from a config that `validate` accepted.
    pub fn with_lookup(config: Config, lookup: &library::Lookup) -> Result<Self, NodeError> {
        let path = config.model_path();
        if !path.is_file() {
            let hint = if NAMED_MODELS.contains(&config.model.as_str()) {
                format!(
                    " (named model `{}` is {}.onnx in: config `models_dir`, else RUNTIME_MODELS_DIR, else models/ beside the classify plugin library, \
                     else the folders of RUNTIME_MODEL_PATH; `cargo build` copies nodes/classify/models there, `runtime dist` into its folder; \
                     the named models are written by tools/train, or give `model` a path to an .onnx file)",
                    config.model, config.model
                )
            } else {
                format!(
                    " (`model` is `dnn`, `resnet`, `lstm`, `dnn-robust`, `resnet-robust` or a path to an .onnx file; relative paths are resolved against the working directory {})",
                    std::env::current_dir()
                        .map(|d| d.display().to_string())
                        .unwrap_or_default()
                )
            };
            return Err(NodeError::new(format!(
                "model {}: no such file{hint}",
                path.display()
            )));
        }
        let (environment, _library) = library::environment(lookup)?;
        let model = Model::load(&path, &environment, config.threads)?;
        for warning in &model.warnings {
            runtime_sdk::tracing::warn!("classify: {warning}");
        }
        let histories = model
            .sequence_length
            .map(|t| Histories::new(t, config.match_distance, config.forget_frames));
        let classes = model.classes.iter().map(|(_, c)| *c).collect();
        let gate = match (config.unknown_margin, &model.ranges) {
            (Some(margin), Some(ranges)) => Some(unknown::RangeGate::new(
                margin,
                ranges.clone(),
                model.names.clone(),
            )),
            (Some(_), None) => {
                runtime_sdk::tracing::warn!(
                    "classify: model {} states no training ranges (metadata feature_min / feature_max), so clusters \
                     unlike anything it was trained on cannot be told apart; retrain it with tools/train",
                    path.display()
                );
                None
            }
            (None, _) => None,
        };
        Ok(Classify {
            model,
            histories,
            classes,
            batch: Vec::new(),
            gate,
            merge: config.merge,
            weights: Vec::new(),
            merged: 0,
            radial_offset: config.radial_offset,
        })
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Times the model was run (0 after frames without clusters).
    pub fn inference_calls(&self) -> u64 {
        self.model.runs()
    }

    /// Objects whose histories are kept (sequence models; 0 otherwise).
    pub fn followed_objects(&self) -> usize {
        self.histories.as_ref().map_or(0, Histories::len)
    }

    /// Detections absorbed by the `merge` rule so far.
    pub fn merged(&self) -> u64 {
        self.merged
    }

    /// One frame: a detection per cluster, in the clusters' order, then those of one class
    /// within its `merge` distance joined into one.
    pub fn classify(&mut self, features: &ClusterFeatures) -> Result<Detections, NodeError> {
        let clusters = &features.clusters;
        if let Some(trained) = self
            .model
            .feature_set
            .filter(|set| *set != features.feature_set)
        {
            // Every frame, not once: answers from the other set's inputs are wrong answers.
            return Err(NodeError::new(format!(
                "seq {}: the features are the `{}` set, but model {} was trained on the `{}` set; \
                 set the features node's `set: {}` or give classify a model trained on `{}` features",
                features.header.seq,
                features.feature_set.name(),
                self.model.path.display(),
                trained.name(),
                trained.name(),
                features.feature_set.name()
            )));
        }
        // Histories age on every frame, empty ones too.
        let objects = self
            .histories
            .as_mut()
            .map(|h| h.update_set(clusters, features.feature_set));
        if clusters.is_empty() {
            return Ok(Detections {
                header: features.header.clone(),
                detections: Vec::new(),
            });
        }
        self.batch.clear();
        match (&self.histories, &objects) {
            (Some(h), Some(objects)) => {
                for &o in objects {
                    h.window(o, &mut self.batch);
                }
            }
            _ => {
                for c in clusters {
                    self.batch.extend_from_slice(&c.values);
                }
            }
        }
        let scores = self.model.scores(clusters.len(), &self.batch)?;
        let n_classes = self.classes.len();
        let mut detections: Vec<Detection> = clusters
            .iter()
            .zip(scores.chunks_exact(n_classes))
            .map(|(c, row)| {
                let inside = match &mut self.gate {
                    Some(gate) => {
                        let (inside, message) = gate.check(&c.values);
                        if let Some(message) = message {
                            runtime_sdk::tracing::warn!("classify: {message}");
                        }
                        inside
                    }
                    None => true,
                };
                let (class, score) = match argmax(row) {
                    Some((i, p)) if inside => (self.classes[i], p),
                    _ => (Class::Unknown, 0.0),
                };
                let (position, extent) = c.placement(features.feature_set);
                Detection {
                    cluster_id: c.cluster_id,
                    class,
                    score,
                    position,
                    extent,
                }
            })
            .collect();
        self.weights.clear();
        // Both feature sets keep the cluster's point count at the same index.
        self.weights.extend(
            clusters
                .iter()
                .map(|c| c.values[runtime_sdk::schemas::N_POINTS_INDEX]),
        );
        self.merged += merge::merge_nearby(&mut detections, &mut self.weights, &self.merge) as u64;
        // After the merge: its distances are between the clusters as seen.
        for d in &mut detections {
            self.radial_offset.apply(d);
        }
        Ok(Detections {
            header: features.header.clone(),
            detections,
        })
    }
}

impl Node for Classify {
    node_spec!(config: Config, kind: "classify",
    description: "ONNX classifier (ONNX Runtime): a detection per cluster with the most probable class and its probability",
    inputs: [Port::of::<ClusterFeatures>("features")],
    outputs: [Port::of::<Detections>("detections")],
    docs: [
        ("model", "dnn | resnet | lstm (<models_dir>/<name>.onnx) or a path to an .onnx file"),
        ("models_dir",
            "folder of the named models; null: RUNTIME_MODELS_DIR, else models/ beside this plugin library, else the folders of RUNTIME_MODEL_PATH"),
        ("ort_library",
            "path of libonnxruntime.so (>= 1.31); null: RUNTIME_ORT_DYLIB, ORT_DYLIB_PATH, then <target>/onnxruntime (installed by cargo build)"),
        ("match_distance",
            "sequence models: max x/y distance (m) from an object's last centroid to continue its history; > 0"),
        ("forget_frames",
            "sequence models: frames an object may go unmatched before its history is dropped; >= 1"),
        ("threads", "ONNX Runtime intra-op threads; >= 1"),
        ("unknown_margin",
            "a cluster with a feature beyond the model's training range (metadata feature_min/max) by more than this many range widths is classed Unknown (counted, explained once); null = never; >= 0"),
        ("merge",
            "{ human, drone, other }: detections of one class whose centres lie within this x/y distance (m) are one object (a raised arm split off the body), placed at the point-weighted mean; 0 = off; default { human: 0.9, drone: 0, other: 0 }"),
        ("radial_offset",
            "{ human, drone, other } m within ±2 (default 0): each detection is moved this far away from the sensor (x-y, along its ray), after the merge: a radar sees a body's near side, so the cluster's centre lies in front of the object's; graphs/indoor-real.yaml sets human 0.1"),
    ]);

    fn validate(c: &Config) -> Result<(), NodeError> {
        if c.model.trim().is_empty() {
            return Err(NodeError::new(
                "config.model: empty; use dnn, resnet, lstm or a path to an .onnx file",
            ));
        }
        if !(c.match_distance.is_finite() && c.match_distance > 0.0) {
            return Err(NodeError::new(format!(
                "config.match_distance: {} must be a finite number > 0",
                c.match_distance
            )));
        }
        if c.forget_frames == 0 {
            return Err(NodeError::new("config.forget_frames: must be >= 1"));
        }
        if c.threads == 0 {
            return Err(NodeError::new("config.threads: must be >= 1"));
        }
        if let Some(m) = c.unknown_margin
            && !(m.is_finite() && m >= 0.0)
        {
            return Err(NodeError::new(format!(
                "config.unknown_margin: {m} must be a finite number >= 0, or null (off)"
            )));
        }
        c.radial_offset
            .check("config.radial_offset")
            .map_err(NodeError::new)?;
        c.merge.check().map_err(NodeError::new)
    }
    fn new(config: Config) -> Result<Self, NodeError> {
        let lookup = library::Lookup::from_process(config.ort_library.as_deref());
        Self::with_lookup(config, &lookup)
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let features: ClusterFeatures = input.decode()?;
        let detections = self.classify(&features)?;
        out.send("detections", &detections)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        if let Some(summary) = self.gate.as_ref().and_then(unknown::RangeGate::summary) {
            runtime_sdk::tracing::info!("classify: {summary}");
        }
        if self.merged > 0 {
            runtime_sdk::tracing::info!(
                "classify: {} detections joined another of their class within `merge` distance (one object split into clusters)",
                self.merged
            );
        }
        Ok(())
    }
}

export_nodes!(Classify, vectors::ClassifyVectors);
