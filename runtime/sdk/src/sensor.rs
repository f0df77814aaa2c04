//! The `sensor:` block of every radar source: where the sensor is mounted, which axes its
//! numbers use and what unit its power is in. Sources convert once, here, into the
//! pipeline frame, so no node downstream knows which sensor a cloud came from.
//!
//! The pipeline frame (README "Real sensors"): metres; x to the right and y forward as
//! seen from behind a sensor with zero yaw, z up **from the floor**; doppler in m/s,
//! positive moving away from the sensor; power in dB.
//!
//! A point `p` in the sensor's own axes (after the `axes` convention is turned into TI's
//! x right / y boresight / z up) lands at `position + Rz(yaw) · Rx(pitch) · Ry(roll) · p`:
//! yaw turns the boresight to the left (counter-clockwise seen from above), positive pitch
//! tilts it up, positive roll turns the sensor clockwise as seen from behind it.

use crate::NodeError;
use schemas::Point;
use serde::{Deserialize, Serialize};

/// Axis convention of the numbers in a recording or on a live sensor's wire.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axes {
    /// TI mmWave demo and SDK: x right, y boresight, z up.
    #[default]
    Ti,
    /// ROS REP 103 (ti_mmwave_rospkg): x boresight, y left, z up.
    Ros,
}

/// What a recording's power number is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PowerUnits {
    /// Already dB.
    #[default]
    Db,
    /// TI's SNR / noise side info: 0.1 dB steps.
    DbTenths,
    /// A linear power (the TI demo visualizer's `Intensity`): dB = 10·log10(value).
    Linear,
}

/// Power values in dB beyond these are not dB any sensor reports (TI SNRs are 0–60 dB,
/// the simulator's 10–25 dB): the declared units are probably wrong.
pub const PLAUSIBLE_DB: (f32, f32) = (-30.0, 90.0);

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorConfig {
    /// Sensor position in the pipeline frame, metres.
    pub x: f64,
    pub y: f64,
    /// Height of the sensor above the floor, metres.
    pub height: f64,
    /// Degrees; see the module docs for their sense.
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
    pub axes: Axes,
    pub power_units: PowerUnits,
    /// Applied after `power_units`: dB = units(value) · power_scale + power_offset.
    pub power_scale: f64,
    pub power_offset: f64,
    /// The recording's doppler is positive for approaching targets: flip it.
    pub invert_doppler: bool,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            x: 0.0,
            y: 0.0,
            height: 0.0,
            yaw: 0.0,
            pitch: 0.0,
            roll: 0.0,
            axes: Axes::Ti,
            power_units: PowerUnits::Db,
            power_scale: 1.0,
            power_offset: 0.0,
            invert_doppler: false,
        }
    }
}

impl SensorConfig {
    pub const DOCS: (&'static str, &'static str) = (
        "sensor",
        "mounting and units: {x, y, height (m above the floor), yaw, pitch, roll (deg), axes: ti|ros, \
         power_units: db|db_tenths|linear, power_scale, power_offset, invert_doppler}",
    );

    /// Config errors name the key under `prefix` (e.g. `config.sensor`).
    pub fn check(&self, prefix: &str) -> Result<(), NodeError> {
        let finite = crate::keyed![self;
            x, y, height, yaw, pitch, roll, power_scale, power_offset
        ];
        for (key, value) in finite {
            if !value.is_finite() {
                return Err(NodeError::new(format!(
                    "{prefix}.{key}: must be a finite number, got {value}"
                )));
            }
        }
        if self.height.abs() > 100.0 {
            return Err(NodeError::new(format!(
                "{prefix}.height: {} m above the floor is not a mounting height; give metres (e.g. 1.2)",
                self.height
            )));
        }
        for (key, value) in [("pitch", self.pitch), ("roll", self.roll)] {
            if value.abs() > 90.0 {
                return Err(NodeError::new(format!(
                    "{prefix}.{key}: must be within ±90 degrees, got {value} (angles are degrees, not radians)"
                )));
            }
        }
        if self.yaw.abs() > 360.0 {
            return Err(NodeError::new(format!(
                "{prefix}.yaw: must be within ±360 degrees, got {}",
                self.yaw
            )));
        }
        if self.power_scale == 0.0 {
            return Err(NodeError::new(format!(
                "{prefix}.power_scale: must not be 0 (every power would be equal)"
            )));
        }
        Ok(())
    }

    /// The conversion, computed once.
    pub fn transform(&self) -> SensorTransform {
        let (sy, cy) = self.yaw.to_radians().sin_cos();
        let (sp, cp) = self.pitch.to_radians().sin_cos();
        let (sr, cr) = self.roll.to_radians().sin_cos();
        let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
        let rx = [[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]];
        // Roll about the boresight (y): positive turns the sensor's top to its right.
        let ry = [[cr, 0.0, sr], [0.0, 1.0, 0.0], [-sr, 0.0, cr]];
        let r = mat_mul(&mat_mul(&rz, &rx), &ry);
        SensorTransform {
            rotation: r.map(|row| row.map(|v| v as f32)),
            translation: [self.x as f32, self.y as f32, self.height as f32],
            axes: self.axes,
            power_units: self.power_units,
            power_scale: self.power_scale as f32,
            power_offset: self.power_offset as f32,
            doppler_sign: if self.invert_doppler { -1.0 } else { 1.0 },
        }
    }
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// [`SensorConfig`] ready to apply to every point.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorTransform {
    rotation: [[f32; 3]; 3],
    translation: [f32; 3],
    axes: Axes,
    power_units: PowerUnits,
    power_scale: f32,
    power_offset: f32,
    doppler_sign: f32,
}

impl Default for SensorTransform {
    fn default() -> Self {
        SensorConfig::default().transform()
    }
}

impl SensorTransform {
    /// A position in the sensor's axes to the pipeline frame.
    pub fn position(&self, p: [f32; 3]) -> [f32; 3] {
        let ti = match self.axes {
            Axes::Ti => p,
            Axes::Ros => [-p[1], p[0], p[2]],
        };
        let r = &self.rotation;
        let t = &self.translation;
        [0, 1, 2].map(|i| r[i][0] * ti[0] + r[i][1] * ti[1] + r[i][2] * ti[2] + t[i])
    }

    /// A power number in the recording's units to dB.
    pub fn power_db(&self, raw: f32) -> f32 {
        let db = match self.power_units {
            PowerUnits::Db => raw,
            PowerUnits::DbTenths => raw * 0.1,
            // A zero or negative linear power has no dB: the floor of what a detection can be.
            PowerUnits::Linear => 10.0 * raw.max(1e-3).log10(),
        };
        db * self.power_scale + self.power_offset
    }

    /// A point as the source read it to the pipeline frame and units.
    pub fn apply(&self, p: Point) -> Point {
        let [x, y, z] = self.position([p.x, p.y, p.z]);
        Point {
            x,
            y,
            z,
            v: p.v * self.doppler_sign,
            power: self.power_db(p.power),
        }
    }

    pub fn power_units(&self) -> PowerUnits {
        self.power_units
    }
}

/// Watches the converted power of the first points a source reads and, once, says what to
/// set when it is not plausibly dB (a raw demo intensity of 150–290 declared as `db`).
#[derive(Debug, Default)]
pub struct PowerCheck {
    raw: Vec<f32>,
    db: Vec<f32>,
    done: bool,
}

/// Points looked at before the verdict.
const POWER_CHECK_POINTS: usize = 500;

impl PowerCheck {
    /// Feed a raw value and its conversion; returns the one warning when it is due.
    pub fn observe(&mut self, raw: f32, db: f32, sensor: &SensorTransform) -> Option<String> {
        if self.done || !raw.is_finite() {
            return None;
        }
        self.raw.push(raw);
        self.db.push(db);
        if self.raw.len() < POWER_CHECK_POINTS {
            return None;
        }
        self.verdict(sensor)
    }

    /// At end of stream (or when enough points came): the warning, if any, once.
    pub fn verdict(&mut self, sensor: &SensorTransform) -> Option<String> {
        if self.done || self.raw.is_empty() {
            return None;
        }
        self.done = true;
        let median_db = median(&mut self.db);
        if (PLAUSIBLE_DB.0..=PLAUSIBLE_DB.1).contains(&median_db) {
            return None;
        }
        let (lo, hi) = percentile_range(&mut self.raw);
        let units = match sensor.power_units {
            PowerUnits::Db => "db",
            PowerUnits::DbTenths => "db_tenths",
            PowerUnits::Linear => "linear",
        };
        let fix = if median_db > PLAUSIBLE_DB.1 {
            "set the source's `sensor.power_units: linear` (a raw intensity or magnitude) or `db_tenths` (TI SNR in 0.1 dB), or `sensor.power_scale` / `power_offset`"
        } else {
            "set the source's `sensor.power_units` (db, db_tenths, linear) or `sensor.power_scale` / `power_offset`"
        };
        Some(format!(
            "power values {lo:.0}–{hi:.0} (median {median_db:.0} dB after `power_units: {units}`) are not plausible dB \
             (expected {:.0} to {:.0}); {fix}",
            PLAUSIBLE_DB.0, PLAUSIBLE_DB.1
        ))
    }
}

fn median(values: &mut [f32]) -> f32 {
    values.sort_by(f32::total_cmp);
    values[values.len() / 2]
}

/// 5th and 95th percentiles: the range without a few outliers.
fn percentile_range(values: &mut [f32]) -> (f32, f32) {
    values.sort_by(f32::total_cmp);
    let at = |q: f64| values[((values.len() - 1) as f64 * q).round() as usize];
    (at(0.05), at(0.95))
}

#[cfg(test)]
mod tests;
