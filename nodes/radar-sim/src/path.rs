//! Where an object is at time t: the paper's straight, diagonal and circular paths through
//! the tracking area, walked back and forth (or round) at a constant speed.

use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathKind {
    /// Parallel to x (across the radar's view) at a fixed range.
    StraightX,
    /// Parallel to y (towards and away from the radar).
    StraightY,
    /// Front-left to back-right.
    DiagonalUp,
    /// Front-right to back-left.
    DiagonalDown,
    Circle,
}

impl PathKind {
    pub const ALL: [PathKind; 5] = [
        PathKind::StraightX,
        PathKind::StraightY,
        PathKind::DiagonalUp,
        PathKind::DiagonalDown,
        PathKind::Circle,
    ];

    pub fn name(self) -> &'static str {
        match self {
            PathKind::StraightX => "straight-x",
            PathKind::StraightY => "straight-y",
            PathKind::DiagonalUp => "diagonal-up",
            PathKind::DiagonalDown => "diagonal-down",
            PathKind::Circle => "circle",
        }
    }
}

/// A ground track: position and velocity in the floor plane (x, y) at time t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    pub kind: PathKind,
    /// Metres per second along the path.
    pub speed: f32,
    /// Where along the path the object starts, as a fraction of one lap (0..1).
    pub phase: f32,
    /// Shift of the whole path (used to place a second object beside the first).
    pub offset: [f32; 2],
}

/// Kept inside x ∈ [−2.2, 2.2], y ∈ [1.5, 6.5]: the tracking area less a margin, and inside
/// the radar's ±45° field of view everywhere except the nearest corners.
fn segment(kind: PathKind) -> ([f32; 2], [f32; 2]) {
    match kind {
        PathKind::StraightX => ([-2.2, 4.0], [2.2, 4.0]),
        PathKind::StraightY => ([0.0, 1.8], [0.0, 6.5]),
        PathKind::DiagonalUp => ([-1.8, 2.2], [1.8, 6.2]),
        PathKind::DiagonalDown => ([1.8, 2.2], [-1.8, 6.2]),
        PathKind::Circle => ([0.0, 4.0], [1.6, 0.0]), // centre, (radius, unused)
    }
}

impl Path {
    /// Position and velocity at time `t` seconds.
    pub fn at(&self, t: f32) -> ([f32; 2], [f32; 2]) {
        let (a, b) = segment(self.kind);
        let (p, v) = if self.kind == PathKind::Circle {
            let r = b[0];
            let lap = 2.0 * PI * r;
            let angle = 2.0 * PI * (self.phase + self.speed * t / lap);
            let p = [a[0] + r * angle.cos(), a[1] + r * angle.sin()];
            let v = [-self.speed * angle.sin(), self.speed * angle.cos()];
            (p, v)
        } else {
            let d = [b[0] - a[0], b[1] - a[1]];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            // Back and forth: a lap is there and back again.
            let s = (self.phase * 2.0 * len + self.speed * t).rem_euclid(2.0 * len);
            let (along, dir) = if s <= len {
                (s, 1.0)
            } else {
                (2.0 * len - s, -1.0)
            };
            let u = [d[0] / len, d[1] / len];
            (
                [a[0] + u[0] * along, a[1] + u[1] * along],
                [dir * self.speed * u[0], dir * self.speed * u[1]],
            )
        };
        ([p[0] + self.offset[0], p[1] + self.offset[1]], v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_in_the_area_and_move_at_their_speed() {
        for kind in PathKind::ALL {
            let path = Path {
                kind,
                speed: 1.5,
                phase: 0.3,
                offset: [0.0, 0.0],
            };
            for k in 0..400 {
                let t = k as f32 * 0.05;
                let (p, v) = path.at(t);
                assert!(
                    p[0].abs() <= 2.5 && (1.0..=7.0).contains(&p[1]),
                    "{kind:?} at {t}: {p:?}"
                );
                let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
                assert!((speed - 1.5).abs() < 1e-3, "{kind:?}: {speed}");
                // The velocity is the derivative of the position (away from turning points).
                let (p2, _) = path.at(t + 1e-3);
                let num = [(p2[0] - p[0]) / 1e-3, (p2[1] - p[1]) / 1e-3];
                let err = ((num[0] - v[0]).powi(2) + (num[1] - v[1]).powi(2)).sqrt();
                assert!(
                    !(0.05..=2.5).contains(&err),
                    "{kind:?} at {t}: {num:?} vs {v:?}"
                );
            }
        }
    }
}
