//! Cluster geometry every point-cloud node needs: the centroid and bounds of a set of
//! points, the major axis of its horizontal footprint, and where an object's centre lies
//! behind the surface a sensor sees ([`RadialOffset`]).

use crate::schemas::{Class, Detection};
use serde::{Deserialize, Serialize};

/// Centroid (f64 sums) and axis-aligned bounds of some points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub mean: [f64; 3],
    pub lo: [f32; 3],
    pub hi: [f32; 3],
}

impl Bounds {
    /// None for no points.
    pub fn of(points: &[[f32; 3]]) -> Option<Bounds> {
        if points.is_empty() {
            return None;
        }
        let mut sum = [0f64; 3];
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in points {
            for k in 0..3 {
                sum[k] += p[k] as f64;
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let n = points.len() as f64;
        Some(Bounds {
            mean: sum.map(|s| s / n),
            lo,
            hi,
        })
    }

    /// Size along x, y, z.
    pub fn extent(&self) -> [f32; 3] {
        [0, 1, 2].map(|k| self.hi[k] - self.lo[k])
    }
}

/// Unit vector of the major axis of the points' XY covariance about `mean` (closed form
/// for a 2 × 2 symmetric matrix). Its sign is arbitrary; a round footprint gives +x.
pub fn principal_axis_xy(points: &[[f32; 3]], mean: [f64; 3]) -> [f64; 2] {
    let (mut sxx, mut syy, mut sxy) = (0f64, 0f64, 0f64);
    for p in points {
        let (dx, dy) = (p[0] as f64 - mean[0], p[1] as f64 - mean[1]);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    [angle.cos(), angle.sin()]
}

/// How far behind its detected centre (along the ray from the sensor, in x-y) an object's
/// centre lies, per detected class: a radar sees a walker's near surface, so its points'
/// centroid sits in front of the body centre by about half the body depth. Metres; the
/// config block `{ human, drone, other }` of `classify` and `tracker`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadialOffset {
    pub human: f64,
    pub drone: f64,
    pub other: f64,
}

impl RadialOffset {
    pub fn of(&self, class: Class) -> f64 {
        match class {
            Class::Human => self.human,
            Class::Drone => self.drone,
            _ => self.other,
        }
    }

    /// Err names the key under `key` (e.g. `config.radial_offset.human`).
    pub fn check(&self, key: &str) -> Result<(), String> {
        for (class, v) in [
            ("human", self.human),
            ("drone", self.drone),
            ("other", self.other),
        ] {
            if !(v.is_finite() && v.abs() <= 2.0) {
                return Err(format!(
                    "{key}.{class}: must be a finite number within ±2 m, got {v}"
                ));
            }
        }
        Ok(())
    }

    /// The detection moved by its class's offset, away from the sensor along its x-y ray
    /// (a detection at the sensor stays).
    pub fn apply(&self, d: &mut Detection) {
        let off = self.of(d.class) as f32;
        let [x, y, _] = d.position;
        let r = x.hypot(y);
        if off != 0.0 && r > 1e-6 {
            d.position[0] = x + off * x / r;
            d.position[1] = y + off * y / r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_the_major_axis_of_a_diagonal_line() {
        let line: Vec<[f32; 3]> = (0..11)
            .map(|i| [i as f32, i as f32, 0.5 * i as f32])
            .collect();
        let b = Bounds::of(&line).unwrap();
        assert_eq!((b.mean, b.extent()), ([5.0, 5.0, 2.5], [10.0, 10.0, 5.0]));
        let u = principal_axis_xy(&line, b.mean);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!(
            (u[0].abs() - s).abs() < 1e-9 && (u[1].abs() - s).abs() < 1e-9 && u[0] * u[1] > 0.0
        );
        assert_eq!(Bounds::of(&[]), None);
        assert_eq!(
            principal_axis_xy(&[[1.0, 1.0, 0.0]], [1.0, 1.0, 0.0]),
            [1.0, 0.0]
        );
    }

    #[test]
    fn a_radial_offset_moves_a_detection_away_from_the_sensor_by_its_class() {
        let det = |class, x, y| Detection {
            cluster_id: 0,
            class,
            score: 1.0,
            position: [x, y, 1.0],
            extent: [0.5; 3],
        };
        let off = RadialOffset {
            human: 0.1,
            ..RadialOffset::default()
        };
        let mut h = det(Class::Human, 3.0, 4.0);
        off.apply(&mut h);
        assert!((h.position[0] - 3.06).abs() < 1e-6 && (h.position[1] - 4.08).abs() < 1e-6);
        assert_eq!(h.position[2], 1.0);
        let mut d = det(Class::Drone, 3.0, 4.0);
        off.apply(&mut d);
        assert_eq!(d.position, [3.0, 4.0, 1.0]);
        // At the sensor there is no ray: it stays.
        let mut at = det(Class::Human, 0.0, 0.0);
        off.apply(&mut at);
        assert_eq!(at.position, [0.0, 0.0, 1.0]);
        assert_eq!(off.check("config.radial_offset"), Ok(()));
        let bad = RadialOffset {
            drone: f64::NAN,
            ..off
        };
        assert_eq!(
            bad.check("config.radial_offset").unwrap_err(),
            "config.radial_offset.drone: must be a finite number within ±2 m, got NaN"
        );
    }
}
