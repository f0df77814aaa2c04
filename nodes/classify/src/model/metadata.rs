//! The model's metadata contract: required keys, the features or vector layout, classes,
//! normalisation, sequence length, output kind and training ranges.

use super::{Contract, Model, OutputKind, REQUIRED_KEYS, class_of, err, list};
use ort::session::Session;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{Class, FEATURE_NAMES, FeatureSet, N_FEATURES, ROBUST_FEATURE_NAMES};
use std::path::Path;

/// The model of `session` (loaded from `path`) with what its metadata says, checked for
/// `contract`; and the metadata `classes` as written, for the output check's messages.
pub(super) fn read(
    path: &Path,
    session: Session,
    contract: Contract,
) -> Result<(Model, String), NodeError> {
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
            let (names, vector) = vector_contract(path, &get("width"), &get("vector"), &features)?;
            (names, vector, None)
        }
    };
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
    Ok((
        Model {
            path: path.to_path_buf(),
            session,
            classes,
            normalisation,
            sequence_length,
            width: names.len(),
            vector,
            output,
            ranges,
            names,
            feature_set,
            warnings,
            runs: 0,
            input: Vec::new(),
            scores: Vec::new(),
        },
        classes_text,
    ))
}

pub(super) fn floats(
    path: &Path,
    key: &str,
    text: &str,
    names: &[String],
) -> Result<Vec<f32>, NodeError> {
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
