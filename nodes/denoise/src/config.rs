//! The `denoise` node's config: one flat struct, one group of keys per stage.

use runtime_sdk::checks::{count_in, finite, non_negative, ordered, positive};
use runtime_sdk::scene::Scene;
use serde::{Deserialize, Serialize};

/// How the last stage removes isolated points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OutlierMode {
    None,
    /// Mean distance to the `k` nearest neighbours above mean + std_ratio · std (PCL's
    /// StatisticalOutlierRemoval).
    Statistical,
    /// Fewer than `min_neighbours` other points within `radius` (PCL's RadiusOutlierRemoval).
    #[default]
    Radius,
}

/// Windows and neighbour counts above these are config mistakes, not wishes.
const MAX_WINDOW: usize = 10_000;
const MAX_K: usize = 1_000;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DenoiseConfig {
    pub gate: bool,
    pub x_min: f32,
    pub x_max: f32,
    pub y_min: f32,
    pub y_max: f32,
    pub z_min: f32,
    pub z_max: f32,
    /// The graph's scene; when set, its bounds are the gate box.
    pub scene: Option<Scene>,
    pub range_gate: bool,
    pub range_min: f32,
    pub range_max: f32,
    pub clutter: bool,
    pub clutter_speed: f32,
    pub clutter_cell: f32,
    pub clutter_window: usize,
    pub clutter_min_hits: usize,
    pub clutter_protect_frames: u64,
    pub clutter_background_frames: u64,
    pub voxel_leaf: f32,
    /// Voxel only within this horizontal range (m); 0 = everywhere.
    pub voxel_max_range: f32,
    pub outlier: OutlierMode,
    pub k: usize,
    pub std_ratio: f32,
    pub radius: f32,
    pub min_neighbours: usize,
    pub max_pending: usize,
}

impl Default for DenoiseConfig {
    /// Tuned on the radar-sim dataset (see the README's table).
    fn default() -> Self {
        DenoiseConfig {
            gate: true,
            x_min: -3.0,
            x_max: 3.0,
            y_min: 0.8,
            y_max: 7.6,
            z_min: -0.05,
            z_max: 3.5,
            scene: None,
            range_gate: false,
            range_min: 0.0,
            range_max: 10.0,
            clutter: true,
            clutter_speed: 0.15,
            clutter_cell: 0.3,
            clutter_window: 20,
            clutter_min_hits: 10,
            clutter_protect_frames: 0,
            clutter_background_frames: 0,
            voxel_leaf: 0.0,
            voxel_max_range: 0.0,
            outlier: OutlierMode::Radius,
            k: 4,
            std_ratio: 1.0,
            radius: 0.55,
            min_neighbours: 1,
            max_pending: 1000,
        }
    }
}

/// One line per key, for `runtime nodes` (and the README's table says the same).
pub const CONFIG_DOCS: &[(&str, &str)] = &[
    (
        "gate",
        "stage 1 on/off: keep points inside the box x/y/z_min..max (bounds inclusive)",
    ),
    ("x_min", "gate: smallest kept x (m); x_min <= x_max"),
    ("x_max", "gate: largest kept x (m)"),
    ("y_min", "gate: smallest kept y (m); y_min <= y_max"),
    ("y_max", "gate: largest kept y (m)"),
    ("z_min", "gate: smallest kept z (m); z_min <= z_max"),
    ("z_max", "gate: largest kept z (m)"),
    Scene::DOCS_OVERRIDING_AREA,
    (
        "range_gate",
        "gate: also keep only range sqrt(x²+y²+z²) within [range_min, range_max]",
    ),
    ("range_min", "gate: smallest kept range (m); >= 0"),
    ("range_max", "gate: largest kept range (m); >= range_min"),
    (
        "clutter",
        "stage 2 on/off: remove low-doppler points whose cell is persistently occupied",
    ),
    (
        "clutter_speed",
        "clutter: |v| below this (m/s) is low-doppler; >= 0",
    ),
    ("clutter_cell", "clutter: cubic cell size (m); > 0"),
    (
        "clutter_window",
        "clutter: frames remembered, the current one included; 1..=10000",
    ),
    (
        "clutter_min_hits",
        "clutter: frames of the window with low-doppler points in the cell that make it static; 1..=clutter_window",
    ),
    (
        "clutter_protect_frames",
        "clutter: a cell next to one that held a moving point in the last N frames is never static (a person who stops keeps their points); 0 = off",
    ),
    (
        "clutter_background_frames",
        "clutter: a cell found static while unprotected stays clutter for N frames, also while a walker is near and when its points return after a gap (fixed reflectors on real boards); 0 = off",
    ),
    (
        "voxel_leaf",
        "stage 3: voxel size (m) for centroid downsampling; 0 = off",
    ),
    (
        "voxel_max_range",
        "stage 3 only within this horizontal range of the sensor (m), points beyond pass one by one: a LiDAR's far points are already sparser than the grid, and merging them halves what a far person shows; 0 = everywhere",
    ),
    ("outlier", "stage 4: none, statistical or radius"),
    (
        "k",
        "statistical: neighbours whose mean distance is scored; 1..=1000",
    ),
    (
        "std_ratio",
        "statistical: removed when the mean distance > global mean + std_ratio · std; finite",
    ),
    ("radius", "radius: neighbourhood radius (m); > 0"),
    (
        "min_neighbours",
        "radius: other points within radius a kept point needs (0 keeps all)",
    ),
    (
        "max_pending",
        "clouds and truths waiting for their partner (each buffer); oldest evicted; >= 1",
    ),
];

impl DenoiseConfig {
    /// Every key is checked, also those of disabled stages, so that a typo'd value
    /// is found before someone turns the stage on. Errors name the key.
    pub fn validate(&self) -> Result<(), String> {
        ordered("x_min", self.x_min, "x_max", self.x_max)?;
        ordered("y_min", self.y_min, "y_max", self.y_max)?;
        ordered("z_min", self.z_min, "z_max", self.z_max)?;
        if let Some(scene) = &self.scene {
            scene.check("config.scene").map_err(|e| e.0)?;
        }
        non_negative("range_min", self.range_min)?;
        ordered("range_min", self.range_min, "range_max", self.range_max)?;
        non_negative("clutter_speed", self.clutter_speed)?;
        positive("clutter_cell", self.clutter_cell)?;
        count_in("clutter_window", self.clutter_window, 1, MAX_WINDOW)?;
        count_in(
            "clutter_min_hits",
            self.clutter_min_hits,
            1,
            self.clutter_window,
        )?;
        non_negative("voxel_leaf", self.voxel_leaf)?;
        non_negative("voxel_max_range", self.voxel_max_range)?;
        count_in("k", self.k, 1, MAX_K)?;
        finite("std_ratio", self.std_ratio)?;
        positive("radius", self.radius)?;
        count_in("max_pending", self.max_pending, 1, usize::MAX)
    }
}
