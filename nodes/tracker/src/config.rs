//! The `tracker` config: every key, its default, its check. README.md has the same table.

use runtime_sdk::NodeError;
use runtime_sdk::geometry::RadialOffset;
use runtime_sdk::scene::Scene;
use runtime_sdk::schemas::Class;
use serde::{Deserialize, Serialize};

/// The motion model of the Kalman filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Constant velocity on (x, y, vx, vy); z is smoothed outside the filter.
    #[default]
    Cv2d,
    /// Constant velocity on (x, y, z, vx, vy, vz).
    Cv3d,
}

/// How tracks and detections are paired.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Association {
    /// Global nearest neighbour: minimum total cost (Kuhn–Munkres).
    #[default]
    Hungarian,
    /// Repeatedly take the globally nearest remaining pair (for comparison).
    Greedy,
}

/// Which tracks go out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Emit {
    /// Confirmed and coasting tracks.
    #[default]
    Confirmed,
    /// Tentative ones too.
    All,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerConfig {
    pub model: Model,
    pub dt: f64,
    pub q: f64,
    pub sigma: f64,
    pub init_velocity_std: f64,
    pub gate: f64,
    pub association: Association,
    pub max_dz: Option<f64>,
    pub class_gate: bool,
    pub class_confidence: f64,
    pub drop_noise: bool,
    /// An established track that got no detection takes a Noise one near it: on the
    /// `detections` output it carries the track's class (label only; `Tracker::take_noise`).
    pub take_noise: bool,
    /// Track only detections of these classes (empty = all).
    pub classes: Vec<Class>,
    pub min_score: f64,
    pub confirm_hits: u32,
    pub confirm_window: u32,
    pub max_misses: u32,
    /// Seconds without a detection after which a confirmed track is deleted; when set it
    /// replaces `max_misses` for confirmed tracks, so the lifetime does not depend on the
    /// frame rate (a 10 fps and a 30 fps radar lose a person for the same time).
    pub max_coast_s: Option<f64>,
    /// A confirmed track coasts at most this many times the seconds it was detected
    /// (`max_coast_s` / `max_misses` still cap it): a false track confirmed by three
    /// detections of a reflector does not coast as long as a person seen for minutes.
    pub coast_ratio: Option<f64>,
    /// A tentative track whose detections all stayed within `static_radius` of its birth
    /// is confirmed only after this many seconds of detections (sum of dt over its frames
    /// with one): a radar's clutter is static, so standing evidence must last longer than
    /// a walker's; a person who stands still is confirmed, just later.
    pub static_confirm_s: Option<f64>,
    pub static_radius: f64,
    pub area: [f64; 4],
    /// The graph's scene; when set, its x/y bounds are the area.
    pub scene: Option<Scene>,
    pub birth_distance: f64,
    /// Duplicate tracks: two established tracks this close (x-y, m) …
    pub merge_distance: f64,
    /// … moving alike (|v₁ − v₂| in x-y below this, m/s) …
    pub merge_speed: f64,
    /// … for this many frames in a row are one object: the one with fewer hits goes.
    pub merge_frames: u32,
    /// A track confirmed within this many seconds (s, 0 = off) of a confirmed track's
    /// loss …
    pub recover_time: f64,
    /// … and within this x-y distance (m) of where that track was last seen takes its id.
    pub recover_distance: f64,
    pub emit: Emit,
    pub class_decay: f64,
    pub class_hysteresis: f64,
    pub z_alpha: f64,
    pub radial_offset: RadialOffset,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            model: Model::Cv2d,
            // radar-sim's 20 Hz.
            dt: 0.05,
            q: 0.01,
            sigma: 0.1,
            // Walkers ≤ 1.7 m/s, drones ≤ 2.8 m/s in radar-sim: a new track's unknown
            // velocity is well inside ±1 std.
            init_velocity_std: 2.0,
            // χ² with 2 degrees of freedom, 99 %.
            gate: 9.21,
            association: Association::Hungarian,
            // Head-to-drone gaps are 0.3–1.2 m, and a walker's cluster centre sits at
            // about half its height, so a drone above is ≥ ~1 m higher than the walker.
            max_dz: Some(0.8),
            class_gate: true,
            class_confidence: 0.6,
            drop_noise: true,
            // Only the `detections` output changes; the tracks are the same either way.
            take_noise: true,
            classes: Vec::new(),
            min_score: 0.0,
            confirm_hits: 3,
            confirm_window: 5,
            max_misses: 5,
            max_coast_s: None,
            coast_ratio: None,
            static_confirm_s: None,
            // Beyond a standing person's lateral jitter on a real radar (±0.2 m at 2 m).
            static_radius: 0.3,
            // radar-sim's hall: radar at the origin looking along +y, objects inside
            // x ∈ [−2.5, 2.5], y ∈ [1.2, 7] (a 5 m × 7 m area), side walls at x = ±3.
            // 0.5 m margin in x and far y; the near edge is the radar itself.
            area: [-3.0, 3.0, 0.0, 7.5],
            scene: None,
            // Pieces of one walker's split cloud lie within ~0.5 m of each other in x-y.
            birth_distance: 0.5,
            // A real radar's person often gives two clusters that each grow a track; two
            // people 0.4 m apart walking in step are rarer than that.
            merge_distance: 0.4,
            merge_speed: 0.5,
            merge_frames: 3,
            // A real radar loses a person for a second or two (a walker seen edge-on, a
            // person who stops and fades into the static-clutter filter); the track that
            // starts again where they were is the same person.
            recover_time: 3.0,
            recover_distance: 1.0,
            emit: Emit::Confirmed,
            class_decay: 0.9,
            class_hysteresis: 1.5,
            z_alpha: 0.3,
            radial_offset: RadialOffset::default(),
        }
    }
}

/// Longest confirmation window: the hit history is a `u64` bit mask.
pub const MAX_WINDOW: u32 = 64;

/// Refuses the first `(key, value)` that `ok` does not accept: `config.<key>: must be
/// <what>, got <value>`.
fn all_must_be<T: Copy + std::fmt::Display>(
    values: &[(&str, T)],
    ok: impl Fn(T) -> bool,
    what: &str,
) -> Result<(), NodeError> {
    match values.iter().find(|&&(_, v)| !ok(v)) {
        Some((key, v)) => Err(NodeError::new(format!(
            "config.{key}: must be {what}, got {v}"
        ))),
        None => Ok(()),
    }
}

impl TrackerConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "model",
            "cv2d: constant velocity on (x, y, vx, vy), z smoothed aside; cv3d: on (x, y, z, vx, vy, vz)",
        ),
        (
            "dt",
            "s; frame interval used when header stamps are missing (0) or not increasing",
        ),
        (
            "q",
            "m²/s³; power spectral density of the white-noise acceleration per axis (Q = q·[dt³/3 dt²/2; dt²/2 dt]), ≥ 0",
        ),
        (
            "sigma",
            "m; measurement noise std per axis (R = sigma²·I), > 0",
        ),
        (
            "init_velocity_std",
            "m/s; velocity std of a new track (its velocity starts at 0), > 0",
        ),
        (
            "gate",
            "Mahalanobis² threshold on the innovation (χ²: 9.21 = 2 dof 99 %, 11.34 = 3 dof 99 %); also the cost of leaving a track unassigned",
        ),
        (
            "association",
            "hungarian: minimum total cost (pathfinding kuhn_munkres); greedy: nearest remaining pair first",
        ),
        (
            "max_dz",
            "m; a detection more than this above/below a track's z is never paired with it (null = off)",
        ),
        (
            "class_gate",
            "never pair a confirmed/coasting Human track with a Drone detection or the reverse when both are confident",
        ),
        (
            "class_confidence",
            "in [0, 1]: detection score and track class share from which class_gate applies",
        ),
        (
            "drop_noise",
            "drop detections classed Noise before association",
        ),
        (
            "take_noise",
            "an established Human/Drone track that no detection reached this frame takes the nearest Noise detection inside its gate, max_dz and birth_distance: on the `detections` output that detection carries the track's class (score = the track's class share); the track itself is not updated by it (default true)",
        ),
        (
            "classes",
            "track only detections of these classes, e.g. [Human] (empty = every class)",
        ),
        (
            "min_score",
            "in [0, 1]: drop detections with a lower classifier score",
        ),
        (
            "confirm_hits",
            "M: a tentative track is confirmed after M hits in its last N frames, ≥ 1",
        ),
        (
            "confirm_window",
            "N (M ≤ N ≤ 64); a tentative track that can no longer reach M hits in its first N frames is deleted",
        ),
        (
            "max_misses",
            "K: a confirmed track is deleted after K consecutive misses (it coasts before), ≥ 1",
        ),
        (
            "max_coast_s",
            "s, > 0, or null (default) = max_misses decides: a confirmed track is deleted after this long without a detection (header stamps; dt when missing), whatever the frame rate; replaces max_misses for confirmed tracks",
        ),
        (
            "coast_ratio",
            "> 0, or null (default) = off: a confirmed track is also deleted once its time without a detection reaches this many times the time it was detected (sum of dt over its frames with a detection); max_coast_s / max_misses still cap it",
        ),
        (
            "static_confirm_s",
            "s, > 0, or null (default) = off: a tentative track whose detections all stayed within static_radius (x-y) of its first one is confirmed only once it has this many seconds of detections (sum of dt over its frames with a detection), on top of confirm_hits: static clutter seen briefly is not confirmed, a person standing still is, later",
        ),
        (
            "static_radius",
            "m, > 0 (default 0.3): how far (x-y) a tentative track's detections must get from its first one to count as moving for static_confirm_s",
        ),
        (
            "area",
            "[xmin, xmax, ymin, ymax] m: detections outside are dropped, tracks leaving it are deleted",
        ),
        Scene::DOCS_OVERRIDING_AREA,
        (
            "birth_distance",
            "m; a leftover detection this close (x-y; x-y-z in cv3d) to a track that got a detection this frame, and not kept from it by max_dz or class_gate, starts no track (split clusters); 0 = off",
        ),
        (
            "merge_distance",
            "m; two confirmed/coasting tracks this close in x-y (and within max_dz, no class conflict) … 0 = never merge",
        ),
        (
            "merge_speed",
            "m/s; … whose x-y velocities differ by less than this …",
        ),
        (
            "merge_frames",
            "… for this many frames in a row cover one object: the track with fewer hits is deleted (its id is not reused); >= 1",
        ),
        (
            "recover_time",
            "s, >= 0 (0 = off; default 3): a new track confirmed within this time of a confirmed track's deletion, and within recover_distance of where that track was last seen (no class conflict), takes the lost track's id: one id per person through dropouts longer than max_misses",
        ),
        ("recover_distance", "m, > 0; see recover_time"),
        (
            "emit",
            "confirmed: confirmed and coasting tracks; all: tentative ones too",
        ),
        (
            "class_decay",
            "in (0, 1]: per-class score sums are multiplied by this at every hit before adding the new score",
        ),
        (
            "class_hysteresis",
            "≥ 1: a track changes class only when another class's sum exceeds its own by this factor",
        ),
        (
            "z_alpha",
            "in (0, 1]: cv2d only, exponential smoothing factor of the measured z",
        ),
        (
            "radial_offset",
            "{human, drone, other} m (default 0): each detection is moved this far away from the sensor (x-y, along its ray) before tracking; the indoor graph sets human 0.1 (radar points lie on the body's near side)",
        ),
    ];

    pub fn check(&self) -> Result<(), NodeError> {
        let err = |key: &str, msg: String| Err(NodeError::new(format!("config.{key}: {msg}")));
        let positive = runtime_sdk::keyed![self;
            dt, sigma, init_velocity_std, gate, recover_distance
        ];
        all_must_be(
            &positive,
            |v| v.is_finite() && v > 0.0,
            "a finite number > 0",
        )?;
        if self.merge_frames == 0 {
            return err("merge_frames", "must be at least 1".into());
        }
        let non_negative = runtime_sdk::keyed![self;
            q, birth_distance, merge_distance, merge_speed, recover_time
        ];
        all_must_be(
            &non_negative,
            |v| v.is_finite() && v >= 0.0,
            "a finite number ≥ 0",
        )?;
        if let Some(dz) = self.max_dz
            && !(dz.is_finite() && dz > 0.0)
        {
            return err(
                "max_dz",
                format!("must be a finite number > 0 or null (off), got {dz}"),
            );
        }
        let shares = [
            ("class_confidence", self.class_confidence),
            ("min_score", self.min_score),
        ];
        all_must_be(&shares, |v| (0.0..=1.0).contains(&v), "in [0, 1]")?;
        let factors = [("class_decay", self.class_decay), ("z_alpha", self.z_alpha)];
        all_must_be(&factors, |v| v > 0.0 && v <= 1.0, "in (0, 1]")?;
        if !(self.class_hysteresis.is_finite() && self.class_hysteresis >= 1.0) {
            return err(
                "class_hysteresis",
                format!("must be a finite number ≥ 1, got {}", self.class_hysteresis),
            );
        }
        if self.confirm_hits == 0 {
            return err("confirm_hits", "must be at least 1".into());
        }
        if self.confirm_window > MAX_WINDOW {
            return err(
                "confirm_window",
                format!("must be at most {MAX_WINDOW}, got {}", self.confirm_window),
            );
        }
        if self.confirm_hits > self.confirm_window {
            return err(
                "confirm_hits",
                format!(
                    "must be ≤ config.confirm_window ({} > {})",
                    self.confirm_hits, self.confirm_window
                ),
            );
        }
        if self.max_misses == 0 {
            return err("max_misses", "must be at least 1".into());
        }
        if let Some(s) = self.max_coast_s
            && !(s.is_finite() && s > 0.0)
        {
            return err(
                "max_coast_s",
                format!("must be a time > 0 s (or null: max_misses decides), got {s}"),
            );
        }
        if let Some(r) = self.coast_ratio
            && !(r.is_finite() && r > 0.0)
        {
            return err(
                "coast_ratio",
                format!("must be a number > 0 (or null: off), got {r}"),
            );
        }
        if let Some(v) = self.static_confirm_s
            && !(v.is_finite() && v > 0.0)
        {
            return err(
                "static_confirm_s",
                format!("must be a time > 0 s (or null: off), got {v}"),
            );
        }
        if !(self.static_radius.is_finite() && self.static_radius > 0.0) {
            return err(
                "static_radius",
                format!("must be a distance > 0 m, got {}", self.static_radius),
            );
        }
        self.radial_offset
            .check("config.radial_offset")
            .map_err(NodeError::new)?;
        let [x0, x1, y0, y1] = self.area;
        if !self.area.iter().all(|v| v.is_finite()) || x0 >= x1 || y0 >= y1 {
            return err(
                "area",
                format!(
                    "must be [xmin, xmax, ymin, ymax] with xmin < xmax and ymin < ymax, got {:?}",
                    self.area
                ),
            );
        }
        if let Some(scene) = &self.scene {
            scene.check("config.scene")?;
        }
        Ok(())
    }

    /// `area`, or the scene's x/y bounds when a scene is given.
    pub fn effective_area(&self) -> [f64; 4] {
        match &self.scene {
            Some(s) => [s.x[0], s.x[1], s.y[0], s.y[1]].map(f64::from),
            None => self.area,
        }
    }

    /// Whether (x, y) is inside the area (edges included).
    pub fn in_area(&self, x: f64, y: f64) -> bool {
        let [x0, x1, y0, y1] = self.effective_area();
        (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
    }
}
