//! The core message types. Field order is the wire layout: bump `VERSION` on any change.

use crate::{Message, SchemaId};
use serde::{Deserialize, Serialize};

/// Carried by every message.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Frame sequence number, assigned by the source; downstream nodes keep it so that
    /// streams can be joined by seq.
    pub seq: u64,
    /// Sensor timestamp, nanoseconds since the Unix epoch (or since the start of a recording).
    pub stamp_ns: u64,
    /// Sensor / coordinate frame the positions are in.
    pub frame_id: String,
}

/// One detection of a radar or LiDAR: position in metres, radial (doppler) velocity in m/s,
/// and power (radar SNR in dB) or intensity (LiDAR reflectance).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub v: f32,
    pub power: f32,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PointCloud {
    pub header: Header,
    pub points: Vec<Point>,
}

/// Object classes used by truth, detections and tracks (the paper's labels).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Class {
    #[default]
    Unknown,
    Noise,
    Human,
    Drone,
    /// LiDAR: anything that is not a person.
    NonHuman,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TruthObject {
    pub id: u32,
    pub class: Class,
    pub position: [f32; 3],
    pub velocity: [f32; 3],
    /// Bounding-box size (x, y, z) in metres.
    pub extent: [f32; 3],
}

/// What is really in a frame: the objects and, per point of the matching `PointCloud`
/// (same seq), the id of the object it came from or −1 for clutter / ghosts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    pub header: Header,
    /// Name of the scenario that produced the frame, for per-scenario metrics.
    pub scenario: String,
    pub objects: Vec<TruthObject>,
    pub point_labels: Vec<i32>,
}

/// A cloud with a cluster label per point (−1 = noise) and the eps the clusterer used.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClusteredCloud {
    pub header: Header,
    pub points: Vec<Point>,
    pub labels: Vec<i32>,
    pub n_clusters: u32,
    pub eps: f32,
}

/// Number of features per cluster; their order is [`FEATURE_NAMES`].
pub const N_FEATURES: usize = 10;

/// The model input contract: the order of [`ClusterFeature::values`].
pub const FEATURE_NAMES: [&str; N_FEATURES] = [
    "center_x",
    "center_y",
    "center_z",
    "extent_x",
    "extent_y",
    "extent_z",
    "mean_power",
    "mean_velocity",
    "n_points",
    "velocity_spread",
];

/// The unit- and mount-free alternative to [`FEATURE_NAMES`] (see nodes/features/README.md):
/// no absolute position, height, power or doppler sign, so a board with other power
/// units, mounting or axes gives the same values for the same object.
pub const ROBUST_FEATURE_NAMES: [&str; N_FEATURES] = [
    "range_xy",
    "height_above_lowest",
    "extent_z",
    "spread_major",
    "spread_minor",
    "spread_z",
    "power_rank",
    "mean_speed",
    "n_points",
    "velocity_spread",
];

/// Where both sets keep the cluster's point count (`n_points`), tied to the names by a test.
pub const N_POINTS_INDEX: usize = 8;

/// Which formulas filled [`ClusterFeature::values`]. A model names the features it was
/// trained on (ONNX metadata `features`); `classify` compares them with the message's set
/// and refuses a mismatch instead of answering from the wrong inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureSet {
    /// The paper's ten features ([`FEATURE_NAMES`]): the faithful reproduction.
    #[default]
    Paper,
    /// [`ROBUST_FEATURE_NAMES`]: for sensors the models were not trained on.
    Robust,
}

impl FeatureSet {
    pub const ALL: [FeatureSet; 2] = [FeatureSet::Paper, FeatureSet::Robust];

    pub fn names(self) -> &'static [&'static str; N_FEATURES] {
        match self {
            FeatureSet::Paper => &FEATURE_NAMES,
            FeatureSet::Robust => &ROBUST_FEATURE_NAMES,
        }
    }

    /// The config / metadata name: `paper` or `robust`.
    pub fn name(self) -> &'static str {
        match self {
            FeatureSet::Paper => "paper",
            FeatureSet::Robust => "robust",
        }
    }

    /// The set whose names are exactly `names`, in order.
    pub fn from_names<S: AsRef<str>>(names: &[S]) -> Option<FeatureSet> {
        FeatureSet::ALL.into_iter().find(|set| {
            set.names().len() == names.len()
                && set.names().iter().zip(names).all(|(a, b)| *a == b.as_ref())
        })
    }
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClusterFeature {
    pub cluster_id: i32,
    pub values: [f32; N_FEATURES],
    /// Mean x, y, z of the cluster (m), whatever the set: what a detection is placed at.
    /// Absent in recordings made before the robust set existed (zeros then, and the
    /// paper set's values hold the same numbers: see [`ClusterFeature::placement`]).
    #[serde(default)]
    pub centre: [f32; 3],
    /// Max − min of x, y, z (m).
    #[serde(default)]
    pub extent: [f32; 3],
}

impl ClusterFeature {
    /// Where the cluster is and how large: from `values` for the paper's set (its first
    /// six features are exactly these, and old recordings lack the fields), from
    /// `centre` / `extent` otherwise.
    pub fn placement(&self, set: FeatureSet) -> ([f32; 3], [f32; 3]) {
        match set {
            FeatureSet::Paper => {
                let v = &self.values;
                ([v[0], v[1], v[2]], [v[3], v[4], v[5]])
            }
            FeatureSet::Robust => (self.centre, self.extent),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClusterFeatures {
    pub header: Header,
    pub clusters: Vec<ClusterFeature>,
    /// Absent in recordings made before the robust set existed: those are `paper`.
    #[serde(default)]
    pub feature_set: FeatureSet,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub cluster_id: i32,
    pub class: Class,
    pub score: f32,
    pub position: [f32; 3],
    pub extent: [f32; 3],
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detections {
    pub header: Header,
    pub detections: Vec<Detection>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TrackState {
    #[default]
    Tentative,
    Confirmed,
    Coasting,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Track {
    pub id: u32,
    pub class: Class,
    pub state: TrackState,
    pub position: [f32; 3],
    pub velocity: [f32; 3],
    /// Position standard deviation (x, y, z) from the filter covariance.
    pub position_std: [f32; 3],
    pub age: u32,
    pub hits: u32,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tracks {
    pub header: Header,
    pub tracks: Vec<Track>,
}

/// One named figure of a report, e.g. `accuracy` = 0.93 or `accuracy/human` = 0.97.
/// Names with a `/` are breakdowns of the name before it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metric {
    pub name: String,
    pub value: f64,
}

/// A node's summary figures, typically sent once at end of stream by an evaluation sink.
/// The runtime collects every `Metrics` a node sends, so `runtime compare` and
/// `runtime sweep` can put the figures of several pipelines side by side.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub header: Header,
    /// What was measured (e.g. the evaluator's label).
    pub label: String,
    pub values: Vec<Metric>,
}

impl Metrics {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.values.iter().find(|m| m.name == name).map(|m| m.value)
    }

    /// An evaluator's figures from its table rows: the `all` row's figures as `<name>`,
    /// every other row's as `<name>/<row>`, the overall figures first (what a comparison
    /// shows by default), rows and figures otherwise in the given order.
    pub fn from_rows<'a, F>(label: &str, rows: impl IntoIterator<Item = (&'a str, F)>) -> Metrics
    where
        F: IntoIterator<Item = (&'static str, f64)>,
    {
        let mut values = Vec::new();
        for (row, figures) in rows {
            let suffix = if row == "all" {
                String::new()
            } else {
                format!("/{row}")
            };
            values.extend(figures.into_iter().map(|(name, value)| Metric {
                name: format!("{name}{suffix}"),
                value,
            }));
        }
        values.sort_by_key(|m| m.name.contains('/'));
        Metrics {
            label: label.to_string(),
            values,
            ..Metrics::default()
        }
    }
}

/// One cluster's variable-width feature vector (e.g. a rasterised side-view image), with
/// the cluster's geometry so that detections can be placed without the cloud.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClusterVector {
    pub cluster_id: i32,
    /// Centroid (x, y, z) of the cluster's finite points (m).
    pub position: [f32; 3],
    /// Axis-aligned bounding-box size (x, y, z) of those points (m).
    pub extent: [f32; 3],
    /// Exactly `width` values, in the layout `names` describes.
    pub values: Vec<f32>,
}

/// Per-cluster vectors of one frame, all of the same `width`. `names` is a short
/// description of the layout (e.g. `xz52x30`: a 52-row × 30-column image, row-major) so
/// that a consumer can refuse vectors it was not trained on.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClusterVectors {
    pub header: Header,
    pub names: String,
    pub width: u32,
    pub clusters: Vec<ClusterVector>,
}

macro_rules! message {
    ($ty:ty, $name:literal, $version:literal) => {
        impl Message for $ty {
            const SCHEMA: SchemaId = SchemaId {
                name: $name,
                version: $version,
            };
            fn header(&self) -> &Header {
                &self.header
            }
        }
    };
}

message!(PointCloud, "PointCloud", 1);
message!(GroundTruth, "GroundTruth", 1);
message!(ClusteredCloud, "ClusteredCloud", 1);
message!(ClusterFeatures, "ClusterFeatures", 1);
message!(Detections, "Detections", 1);
message!(Tracks, "Tracks", 1);
message!(Metrics, "Metrics", 1);
message!(ClusterVectors, "ClusterVectors", 1);
