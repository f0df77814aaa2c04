//! The one place the sources turn what they read into the pipeline frame: the `sensor:`
//! block's transform on every point, and the power-plausibility check on every power.
//! The readers call it, the node adapters do not, so a point is converted exactly once.

use crate::warnings::Warnings;
use runtime_sdk::schemas::{Point, TruthObject};
use runtime_sdk::sensor::{PowerCheck, SensorConfig, SensorTransform};

#[derive(Debug)]
pub struct Converter {
    transform: SensorTransform,
    /// The identity leaves points bit for bit as read (a replayed recording recorded
    /// again is identical; even −0.0 would become +0.0 through the arithmetic).
    identity: bool,
    power: PowerCheck,
}

impl Converter {
    pub fn new(sensor: &SensorConfig) -> Self {
        let transform = sensor.transform();
        Converter { identity: transform == SensorTransform::default(), transform, power: PowerCheck::default() }
    }

    /// The point in the pipeline frame; `Err(field)` if a value is not a finite f32 after
    /// conversion (a huge coordinate rotated or shifted past f32::MAX).
    pub fn point(&mut self, raw: Point, warnings: &mut Warnings, name: &str) -> Result<Point, &'static str> {
        let p = if self.identity { raw } else { self.transform.apply(raw) };
        let fields = [("x", p.x), ("y", p.y), ("z", p.z), ("v", p.v), ("power", p.power)];
        if let Some((field, _)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Err(field);
        }
        if let Some(warning) = self.power.observe(raw.power, p.power, &self.transform) {
            warnings.warn(format!("{name}: {warning}"));
        }
        Ok(p)
    }

    /// At end of input: the power warning, if it is due and was not given yet.
    pub fn finish(&mut self, warnings: &mut Warnings, name: &str) {
        if let Some(warning) = self.power.verdict(&self.transform) {
            warnings.warn(format!("{name}: {warning}"));
        }
    }

    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// A truth object recorded in the same axes as its points: position moved like a
    /// point, velocity turned, extent the axis-aligned box around the turned box.
    pub fn truth_object(&self, o: &mut TruthObject) {
        if self.identity {
            return;
        }
        let t = &self.transform;
        let origin = t.position([0.0; 3]);
        let turn = |v: [f32; 3]| {
            let p = t.position(v);
            [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]]
        };
        let columns = [turn([1.0, 0.0, 0.0]), turn([0.0, 1.0, 0.0]), turn([0.0, 0.0, 1.0])];
        let e = o.extent;
        o.position = t.position(o.position);
        o.velocity = turn(o.velocity);
        o.extent = [0, 1, 2].map(|i| (0..3).map(|j| columns[j][i].abs() * e[j]).sum());
    }
}
