//! Configs of `xz-projection` and `vector-dataset`, with their docs and checks.

use runtime_sdk::checks::positive;
use serde::{Deserialize, Serialize};

/// Which horizontal direction becomes the image's columns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Axis {
    /// The principal axis of the cluster's XY footprint: people walk in any direction, so
    /// a fixed axis would show the same person edge-on or face-on by chance.
    #[default]
    Principal,
    /// The sensor's x axis (the paper's plain XZ plane).
    X,
}

/// What a pixel holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// 1 where at least one point falls, else 0.
    #[default]
    Occupancy,
    /// Points in the pixel divided by the fullest pixel's count (so the maximum is 1).
    Density,
}

/// Values `geometry: true` appends after the image.
pub const GEOMETRY_VALUES: usize = 5;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct XzConfig {
    pub rows: usize,
    pub cols: usize,
    pub window_width: f32,
    pub window_height: f32,
    pub axis: Axis,
    pub mode: Mode,
    pub min_points: usize,
    pub min_footprint: f32,
    pub max_footprint: f32,
    pub min_height: f32,
    pub max_height: f32,
    pub geometry: bool,
}

impl Default for XzConfig {
    fn default() -> Self {
        XzConfig {
            rows: 52,
            cols: 30,
            window_width: 1.0,
            window_height: 2.0,
            axis: Axis::Principal,
            mode: Mode::Occupancy,
            min_points: 10,
            min_footprint: 0.2,
            max_footprint: 1.2,
            min_height: 0.3,
            max_height: 2.3,
            geometry: false,
        }
    }
}

pub const XZ_CONFIG_DOCS: &[(&str, &str)] = &[
    (
        "rows",
        "image rows (height direction), row 0 at the top of the window; 1-1024",
    ),
    ("cols", "image columns (horizontal direction); 1-1024"),
    (
        "window_width",
        "metres across the image, centred on the cluster's horizontal midpoint; > 0",
    ),
    (
        "window_height",
        "metres up the image, from the cluster's lowest point; > 0",
    ),
    (
        "axis",
        "principal (the XY footprint's principal axis, rotation-invariant) | x (the sensor's XZ plane)",
    ),
    (
        "mode",
        "occupancy (0/1 per pixel) | density (points per pixel / fullest pixel)",
    ),
    (
        "min_points",
        "clusters with fewer finite points are skipped; >= 1",
    ),
    (
        "min_footprint",
        "the larger horizontal extent (m, along the image axis and across it) must be at least this; >= 0",
    ),
    (
        "max_footprint",
        "both horizontal extents (m) must be at most this; >= min_footprint",
    ),
    (
        "min_height",
        "the cluster's z extent (m) must be at least this; >= 0",
    ),
    (
        "max_height",
        "the cluster's z extent (m) must be at most this; >= min_height",
    ),
    (
        "geometry",
        "append 5 values after the image: z extent / 2 m, footprint along and across the image axis / 1.2 m, horizontal range / 40 m, ln(1 + points) / 8 (layout name + `g5`)",
    ),
];

fn range(lo_key: &str, lo: f32, hi_key: &str, hi: f32) -> Result<(), String> {
    if !(lo.is_finite() && lo >= 0.0) {
        return Err(format!(
            "config.{lo_key}: must be a finite number >= 0 (got {lo})"
        ));
    }
    if !(hi.is_finite() && hi >= lo) {
        return Err(format!(
            "config.{hi_key}: must be a finite number >= {lo_key} ({lo}) (got {hi})"
        ));
    }
    Ok(())
}

impl XzConfig {
    pub fn validate(&self) -> Result<(), String> {
        for (key, n) in [("rows", self.rows), ("cols", self.cols)] {
            if !(1..=1024).contains(&n) {
                return Err(format!("config.{key}: must be within 1..=1024 (got {n})"));
            }
        }
        positive("window_width", self.window_width)?;
        positive("window_height", self.window_height)?;
        if self.min_points == 0 {
            return Err("config.min_points: must be at least 1".into());
        }
        range(
            "min_footprint",
            self.min_footprint,
            "max_footprint",
            self.max_footprint,
        )?;
        range("min_height", self.min_height, "max_height", self.max_height)
    }

    /// Values per cluster.
    pub fn width(&self) -> usize {
        self.rows * self.cols + if self.geometry { GEOMETRY_VALUES } else { 0 }
    }

    /// The layout name carried in `ClusterVectors::names`, e.g. `xz52x30`: a model trained
    /// on one layout must not be fed another of the same width.
    pub fn names(&self) -> String {
        let mode = match self.mode {
            Mode::Occupancy => "",
            Mode::Density => "d",
        };
        let axis = match self.axis {
            Axis::Principal => "",
            Axis::X => "x",
        };
        let geometry = if self.geometry { "g5" } else { "" };
        format!("xz{}x{}{mode}{axis}{geometry}", self.rows, self.cols)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VectorDatasetConfig {
    pub path: String,
    pub width: usize,
    pub max_pending: usize,
}

impl Default for VectorDatasetConfig {
    fn default() -> Self {
        // `path` has no sensible default: an empty one is refused by `validate`.
        VectorDatasetConfig {
            path: String::new(),
            width: 1560,
            max_pending: 1000,
        }
    }
}

pub const DATASET_CONFIG_DOCS: &[(&str, &str)] = &[
    (
        "path",
        "CSV file to write (required; parent dirs are created, an existing file is replaced)",
    ),
    (
        "width",
        "values per vector (the header names v0..v<width-1>); vectors of another width are an error; >= 1",
    ),
    (
        "max_pending",
        "messages buffered per input while waiting for the other two of the same seq (oldest evicted); >= 1",
    ),
];

impl VectorDatasetConfig {
    /// No side effects: `runtime check` calls this; the file is created by the node.
    pub fn validate(&self) -> Result<(), String> {
        if self.path.trim().is_empty() {
            return Err("config.path: required (the CSV file to write)".into());
        }
        if self.width == 0 {
            return Err("config.width: must be at least 1".into());
        }
        if self.max_pending == 0 {
            return Err("config.max_pending: must be at least 1".into());
        }
        Ok(())
    }
}
