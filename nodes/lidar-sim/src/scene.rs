//! The static world around the sensor: a rough, optionally tilted floor, the walls of a
//! room and its furniture. Coordinates: origin on the floor directly below the sensor,
//! x forward, y left, z up; the room spans x ∈ [−BACK_WALL, length − BACK_WALL],
//! y ∈ [−width/2, width/2].

use crate::body::Part;
use crate::geometry::{Hit, Shape, Vec3};

/// The sensor stands this far in front of the room's back wall (m).
pub const BACK_WALL: f32 = 3.0;

pub const FLOOR_REFLECTIVITY: f32 = 0.25;
pub const WALL_REFLECTIVITY: f32 = 0.55;
pub const FURNITURE_REFLECTIVITY: f32 = 0.4;

/// The floor: the plane z = tan(tilt) · x plus a smooth bump field of standard deviation
/// `roughness` (three crossing sine waves, 0.7–3 m wavelength, phases from the seed), so
/// a RANSAC plane fit has residuals and a tilt to find.
#[derive(Clone, Debug, PartialEq)]
pub struct Ground {
    pub tilt_rad: f32,
    pub roughness: f32,
    /// (kx, ky, phase) of each wave.
    pub waves: [(f32, f32, f32); 3],
}

impl Ground {
    /// Height of the floor's bumps at (x, y), mean 0.
    pub fn bump(&self, x: f32, y: f32) -> f32 {
        // Three unit sines have a standard deviation of sqrt(3/2).
        let sum: f32 = self
            .waves
            .iter()
            .map(|(kx, ky, p)| (kx * x + ky * y + p).sin())
            .sum();
        self.roughness * sum / 1.5f32.sqrt()
    }

    /// Floor height at (x, y), relative to the point below the sensor.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        self.tilt_rad.tan() * x + self.bump(x, y)
    }

    pub fn intersect(&self, o: &Vec3, d: &Vec3) -> Option<Hit> {
        let (s, c) = self.tilt_rad.sin_cos();
        let normal = Vec3::new(-s, 0.0, c);
        let nd = normal.dot(d);
        if nd >= -1e-6 {
            return None; // parallel or going up: it never reaches the floor
        }
        let flat = -normal.dot(o) / nd;
        // The bumps shift the plane along its normal; the bump at the flat hit is close
        // enough (the waves are metres long, the bumps centimetres high).
        let p = o + d * flat;
        let t = (self.bump(p.x, p.y) * c - normal.dot(o)) / nd;
        (t > 0.0).then_some(Hit { t, normal })
    }
}

/// The walls: an open-topped box (rays above the walls leave the room, as in a high hall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Room {
    pub x_min: f32,
    pub x_max: f32,
    pub y_min: f32,
    pub y_max: f32,
    pub height: f32,
}

impl Room {
    pub fn new(length: f32, width: f32, height: f32) -> Room {
        Room {
            x_min: -BACK_WALL,
            x_max: length - BACK_WALL,
            y_min: -width / 2.0,
            y_max: width / 2.0,
            height,
        }
    }

    /// Where a ray from inside the room leaves it through a wall, if below the wall top.
    pub fn intersect(&self, o: &Vec3, d: &Vec3) -> Option<Hit> {
        let exit = |p: f32, dp: f32, lo: f32, hi: f32| match dp {
            dp if dp > 1e-9 => ((hi - p) / dp, -1.0),
            dp if dp < -1e-9 => ((lo - p) / dp, 1.0),
            _ => (f32::INFINITY, 0.0),
        };
        let (tx, sx) = exit(o.x, d.x, self.x_min, self.x_max);
        let (ty, sy) = exit(o.y, d.y, self.y_min, self.y_max);
        let (t, normal) = if tx <= ty {
            (tx, Vec3::new(sx, 0.0, 0.0))
        } else {
            (ty, Vec3::new(0.0, sy, 0.0))
        };
        let z = o.z + t * d.z;
        (t.is_finite() && z <= self.height).then_some(Hit { t, normal })
    }

    pub fn contains(&self, x: f32, y: f32, margin: f32) -> bool {
        x >= self.x_min + margin
            && x <= self.x_max - margin
            && y >= self.y_min + margin
            && y <= self.y_max - margin
    }
}

/// Furniture every scenario's room has (labelled −1, like the walls): low tables and
/// benches, a tall cabinet against a side wall, a structural column.
pub fn standard_furniture() -> Vec<Part> {
    let boxed = |x: f32, y: f32, hx: f32, hy: f32, height: f32| Part {
        shape: Shape::Box {
            centre: Vec3::new(x, y, height / 2.0),
            half: Vec3::new(hx, hy, height / 2.0),
            yaw: 0.0,
        },
        reflectivity: FURNITURE_REFLECTIVITY,
    };
    vec![
        boxed(-2.2, 4.5, 0.4, 0.8, 0.75),  // desk behind the robot
        boxed(9.0, -5.65, 0.6, 0.3, 1.9),  // cabinet against the right wall
        boxed(5.0, 5.65, 1.0, 0.25, 0.45), // bench along the left wall
        boxed(15.0, 3.5, 0.8, 0.5, 0.75),  // table at the far end
        Part {
            shape: Shape::Cylinder {
                x: 11.5,
                y: -4.0,
                r: 0.2,
                z0: 0.0,
                z1: 3.0,
            },
            reflectivity: WALL_REFLECTIVITY,
        },
    ]
}
