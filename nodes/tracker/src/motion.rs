//! The configured motion model behind one interface: a `Cv2` plus a smoothed z (cv2d), or
//! a `Cv3` (cv3d). Positions are always 3-D here.

use crate::config::Model;
use crate::kalman::{Cv2, Cv3};
use nalgebra::{Vector2, Vector3};

#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// `z`: exponential smoothing of the measured z (the filter has no z).
    Cv2 {
        filter: Cv2,
        z: f64,
    },
    Cv3 {
        filter: Cv3,
    },
}

impl Motion {
    pub fn new(model: Model, pos: [f64; 3], sigma: f64, vel_std: f64) -> Self {
        match model {
            Model::Cv2d => Motion::Cv2 {
                filter: Cv2::new([pos[0], pos[1]], sigma, vel_std),
                z: pos[2],
            },
            Model::Cv3d => Motion::Cv3 {
                filter: Cv3::new(pos, sigma, vel_std),
            },
        }
    }

    pub fn predict(&mut self, dt: f64, q: f64) {
        match self {
            Motion::Cv2 { filter, .. } => filter.predict(dt, q),
            Motion::Cv3 { filter } => filter.predict(dt, q),
        }
    }

    /// Squared Mahalanobis distance of a measured position (x, y for cv2d; x, y, z for
    /// cv3d); `None` when the innovation covariance is degenerate.
    pub fn mahalanobis2(&self, pos: [f64; 3], sigma: f64) -> Option<f64> {
        match self {
            Motion::Cv2 { filter, .. } => filter
                .innovation(&Vector2::new(pos[0], pos[1]), sigma)
                .mahalanobis2(),
            Motion::Cv3 { filter } => filter.innovation(&Vector3::from(pos), sigma).mahalanobis2(),
        }
    }

    /// `z_alpha`: weight of the new z in the cv2d smoothing.
    pub fn update(&mut self, pos: [f64; 3], sigma: f64, z_alpha: f64) {
        match self {
            Motion::Cv2 { filter, z } => {
                filter.update(&Vector2::new(pos[0], pos[1]), sigma);
                *z += z_alpha * (pos[2] - *z);
            }
            Motion::Cv3 { filter } => {
                filter.update(&Vector3::from(pos), sigma);
            }
        }
    }

    pub fn position(&self) -> [f64; 3] {
        match self {
            Motion::Cv2 { filter, z } => {
                let [x, y] = filter.position();
                [x, y, *z]
            }
            Motion::Cv3 { filter } => filter.position(),
        }
    }

    /// cv2d: vz = 0 (z is not filtered).
    pub fn velocity(&self) -> [f64; 3] {
        match self {
            Motion::Cv2 { filter, .. } => {
                let [vx, vy] = filter.velocity();
                [vx, vy, 0.0]
            }
            Motion::Cv3 { filter } => filter.velocity(),
        }
    }

    /// cv2d: the z std is that of an exponential average of measurements with std sigma,
    /// sigma·√(α / (2 − α)), not a filter estimate.
    pub fn position_std(&self, sigma: f64, z_alpha: f64) -> [f64; 3] {
        match self {
            Motion::Cv2 { filter, .. } => {
                let [sx, sy] = filter.position_std();
                [sx, sy, sigma * (z_alpha / (2.0 - z_alpha)).sqrt()]
            }
            Motion::Cv3 { filter } => filter.position_std(),
        }
    }
}
