//! The `lidar-sim` node's config: one flat struct; every key validated with an error
//! that names it.

use crate::scenario::{self, Scenario};
use crate::scene::{BACK_WALL, standard_furniture};
use runtime_sdk::checks::{in_range, positive};
use serde::{Deserialize, Serialize};

/// More rays than this per frame is a typo in `azimuth_resolution_deg` or `rings`, not a
/// sensor (a 128-ring sensor at 0.1° has 460,800).
pub const MAX_RAYS: usize = 4_000_000;
pub const MAX_RINGS: usize = 128;
/// 13 years of scans at 10 Hz; keeps frame indices apart from the seeding's stream tags.
pub const MAX_FRAMES: u64 = 1 << 32;
/// Keep this much floor between anything placed and a wall (half a person's width).
const WALL_MARGIN: f32 = 0.35;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LidarSimConfig {
    pub scenario: String,
    pub frames: u64,
    pub seed: u64,
    pub frame_id: String,
    pub frame_rate_hz: f32,
    pub progress: bool,
    pub sensor_height: f32,
    /// A sensor model that sets `rings` and the elevations (see [`PRESETS`]); `None` is
    /// the VLP-16 defaults or whatever those keys say.
    pub preset: Option<String>,
    pub rings: usize,
    pub elevation_min_deg: f32,
    pub elevation_max_deg: f32,
    pub azimuth_resolution_deg: f32,
    pub min_range: f32,
    pub max_range: f32,
    pub range_noise: f32,
    pub dropout: f32,
    pub spurious: f32,
    pub ground_tilt_deg: f32,
    pub ground_roughness: f32,
    pub room_length: f32,
    pub room_width: f32,
    pub wall_height: f32,
}

impl Default for LidarSimConfig {
    /// A Velodyne VLP-16 at 10 Hz on a small mobile robot, in a 20 m × 12 m room.
    fn default() -> Self {
        LidarSimConfig {
            scenario: "person-crossing".into(),
            frames: 200,
            seed: 1,
            frame_id: "lidar".into(),
            frame_rate_hz: 10.0,
            progress: false,
            sensor_height: 0.8,
            preset: None,
            rings: 16,
            elevation_min_deg: -15.0,
            elevation_max_deg: 15.0,
            azimuth_resolution_deg: 0.2,
            min_range: 0.4,
            max_range: 100.0,
            range_noise: 0.03,
            dropout: 0.01,
            spurious: 0.0005,
            ground_tilt_deg: 0.0,
            ground_roughness: 0.01,
            room_length: 20.0,
            room_width: 12.0,
            wall_height: 3.0,
        }
    }
}

/// One line per key, for `runtime nodes` (the README's table says the same).
pub const CONFIG_DOCS: &[(&str, &str)] = &[
    (
        "scenario",
        "a scenario name, its index, or `all` (every scenario in catalogue order)",
    ),
    ("frames", "frames per scenario; 1..=4294967296"),
    (
        "seed",
        "random seed: a frame is a pure function of (seed, scenario, frame index)",
    ),
    ("frame_id", "frame id of every header"),
    (
        "frame_rate_hz",
        "scan rate (timestamps and motion; pacing is the graph's rate_hz); > 0",
    ),
    ("progress", "show a progress bar on the terminal"),
    (
        "sensor_height",
        "laser centre above the floor (m); > 0, and < wall_height when a room scenario is played",
    ),
    (
        "preset",
        "sensor model setting rings and elevations: vlp16 (16, -15..15 deg), hdl32 (32, -30.67..10.67), hdl64 (64, -24.9..2), os1-64 (64, -22.5..22.5); an alternative to rings/elevation_min_deg/elevation_max_deg (an error if those differ from both the defaults and the preset)",
    ),
    (
        "rings",
        "lasers, evenly spaced from elevation_min_deg to elevation_max_deg; 1..=128",
    ),
    ("elevation_min_deg", "lowest laser's elevation (deg); > -90"),
    (
        "elevation_max_deg",
        "highest laser's elevation (deg); < 90, >= elevation_min_deg (> with 2+ rings)",
    ),
    (
        "azimuth_resolution_deg",
        "angle between firings (deg); 0.01..=10, at most 4,000,000 rays a frame",
    ),
    ("min_range", "returns nearer than this are lost (m); >= 0"),
    (
        "max_range",
        "returns farther than this are lost (m); > min_range",
    ),
    (
        "range_noise",
        "standard deviation of the range error (m); 0..=1",
    ),
    (
        "dropout",
        "probability that a ray returns nothing; 0..1 (1 excluded)",
    ),
    (
        "spurious",
        "probability that a return is at a random nearer range (dust, mixed pixels), labelled -1; 0..=1",
    ),
    ("ground_tilt_deg", "floor slope along x (deg); -10..=10"),
    (
        "ground_roughness",
        "standard deviation of the floor's bumps (m); 0..=0.2",
    ),
    (
        "room_length",
        "room size along x (m), the sensor 3 m from the back wall; every scenario object must fit",
    ),
    (
        "room_width",
        "room size along y (m), the sensor centred; every scenario object must fit",
    ),
    (
        "wall_height",
        "wall height (m); rays above it leave the room; > sensor_height",
    ),
];

/// Sensor presets: (name, lasers, lowest, highest elevation in degrees), lasers evenly
/// spaced. HDL-64E's real lasers come in two blocks of different spacing; evenly spaced
/// over its field of view is the approximation here.
pub const PRESETS: &[(&str, usize, f32, f32)] = &[
    ("vlp16", 16, -15.0, 15.0),
    ("hdl32", 32, -30.67, 10.67),
    ("hdl64", 64, -24.9, 2.0),
    ("os1-64", 64, -22.5, 22.5),
];

impl LidarSimConfig {
    /// The scenarios this config plays, with their catalogue index, in order.
    pub fn scenarios(&self) -> Result<Vec<(usize, Scenario)>, String> {
        match self.scenario.as_str() {
            "all" => Ok(scenario::all().into_iter().enumerate().collect()),
            "outdoor" => {
                let first = scenario::names().len();
                Ok((first..)
                    .zip(crate::outdoor::all(self.seed, first))
                    .collect())
            }
            one => scenario::find(one, self.seed)
                .map(|s| vec![s])
                .map_err(|e| format!("config.scenario: {e}")),
        }
    }

    /// The lasers this config scans with: (rings, lowest, highest elevation in degrees),
    /// from `preset` if one is given, else from the keys.
    pub fn lasers(&self) -> Result<(usize, f32, f32), String> {
        let keys = (self.rings, self.elevation_min_deg, self.elevation_max_deg);
        let Some(name) = &self.preset else {
            return Ok(keys);
        };
        let Some(&(_, rings, lo, hi)) = PRESETS.iter().find(|p| p.0 == name) else {
            return Err(format!(
                "config.preset: unknown preset `{name}`; expected one of: {}",
                PRESETS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
            ));
        };
        let d = LidarSimConfig::default();
        let defaults = (d.rings, d.elevation_min_deg, d.elevation_max_deg);
        if keys != defaults && keys != (rings, lo, hi) {
            return Err(format!(
                "config.preset: `{name}` sets rings {rings} and elevations {lo}..{hi}°, but rings / elevation_min_deg / elevation_max_deg say {} and {}..{}°; give the preset or those keys, not both",
                keys.0, keys.1, keys.2
            ));
        }
        Ok((rings, lo, hi))
    }

    pub fn rays_per_frame(&self) -> usize {
        let rings = self.lasers().map_or(self.rings, |l| l.0);
        rings * (360.0 / self.azimuth_resolution_deg as f64).round() as usize
    }

    pub fn validate(&self) -> Result<(), String> {
        let scenarios = self.scenarios()?;
        if !(1..=MAX_FRAMES).contains(&self.frames) {
            return Err(format!(
                "config.frames: must be within 1..={MAX_FRAMES} frames per scenario (got {})",
                self.frames
            ));
        }
        positive("frame_rate_hz", self.frame_rate_hz)?;
        positive("wall_height", self.wall_height)?;
        positive("sensor_height", self.sensor_height)?;
        let indoors = scenarios.iter().any(|(_, s)| !s.outdoor);
        if indoors && self.sensor_height >= self.wall_height {
            return Err(format!(
                "config.sensor_height: must be below wall_height {} (got {})",
                self.wall_height, self.sensor_height
            ));
        }
        self.lasers()?;
        if !(1..=MAX_RINGS).contains(&self.rings) {
            return Err(format!(
                "config.rings: must be within 1..={MAX_RINGS} (got {})",
                self.rings
            ));
        }
        in_range("elevation_min_deg", self.elevation_min_deg, -89.0, 89.0)?;
        in_range("elevation_max_deg", self.elevation_max_deg, -89.0, 89.0)?;
        let spread_ok = if self.rings > 1 {
            self.elevation_max_deg > self.elevation_min_deg
        } else {
            self.elevation_max_deg >= self.elevation_min_deg
        };
        if !spread_ok {
            return Err(format!(
                "config.elevation_max_deg: must be above elevation_min_deg with {} rings (got {} <= {})",
                self.rings, self.elevation_max_deg, self.elevation_min_deg
            ));
        }
        in_range(
            "azimuth_resolution_deg",
            self.azimuth_resolution_deg,
            0.01,
            10.0,
        )?;
        if self.rays_per_frame() > MAX_RAYS {
            return Err(format!(
                "config.azimuth_resolution_deg: {} rings at {}° make {} rays a frame (at most {MAX_RAYS})",
                self.rings,
                self.azimuth_resolution_deg,
                self.rays_per_frame()
            ));
        }
        in_range("min_range", self.min_range, 0.0, f32::MAX)?;
        positive("max_range", self.max_range)?;
        if self.max_range <= self.min_range {
            return Err(format!(
                "config.max_range: must be above min_range {} (got {})",
                self.min_range, self.max_range
            ));
        }
        in_range("range_noise", self.range_noise, 0.0, 1.0)?;
        if !(self.dropout.is_finite() && (0.0..1.0).contains(&self.dropout)) {
            return Err(format!(
                "config.dropout: must be within 0..1, 1 excluded (got {})",
                self.dropout
            ));
        }
        in_range("spurious", self.spurious, 0.0, 1.0)?;
        in_range("ground_tilt_deg", self.ground_tilt_deg, -10.0, 10.0)?;
        in_range("ground_roughness", self.ground_roughness, 0.0, 0.2)?;
        positive("room_length", self.room_length)?;
        positive("room_width", self.room_width)?;
        for (_, scenario) in scenarios.iter().filter(|(_, s)| !s.outdoor) {
            self.check_fits(scenario)?;
        }
        Ok(())
    }

    /// Every object, path and piece of furniture of `scenario` must stand inside the room.
    fn check_fits(&self, scenario: &Scenario) -> Result<(), String> {
        let (mut lo, mut hi) = ([0.0f32; 2], [0.0f32; 2]); // the sensor itself
        let mut grow = |p: [f32; 2], q: [f32; 2], margin: f32| {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i] - margin);
                hi[i] = hi[i].max(q[i] + margin);
            }
        };
        for thing in &scenario.things {
            match thing {
                scenario::Thing::Person(path) | scenario::Thing::Mover(_, path) => {
                    let (a, b) = path.bounds();
                    grow(a, b, WALL_MARGIN);
                }
                scenario::Thing::Static(_, at, _) => grow(*at, *at, WALL_MARGIN),
                scenario::Thing::Prop(_, parts) => {
                    for part in parts {
                        let b = part.shape.aabb();
                        grow([b.min.x, b.min.y], [b.max.x, b.max.y], 0.0);
                    }
                }
            }
        }
        for part in standard_furniture().iter().chain(&scenario.furniture) {
            let b = part.shape.aabb();
            grow([b.min.x, b.min.y], [b.max.x, b.max.y], 0.0);
        }
        let (x_min, x_max) = (-BACK_WALL, self.room_length - BACK_WALL);
        if lo[0] < x_min || hi[0] > x_max {
            return Err(format!(
                "config.room_length: scenario `{}` (and the standard furniture) needs x from {:.2} to {:.2} m (objects {WALL_MARGIN} m clear of the walls), but the room spans x {x_min}..{x_max}",
                scenario.name, lo[0], hi[0]
            ));
        }
        let half = self.room_width / 2.0;
        if lo[1] < -half || hi[1] > half {
            return Err(format!(
                "config.room_width: scenario `{}` (and the standard furniture) needs y from {:.2} to {:.2} m (objects {WALL_MARGIN} m clear of the walls), but the room spans y {}..{half}",
                scenario.name, lo[1], hi[1], -half
            ));
        }
        Ok(())
    }
}
