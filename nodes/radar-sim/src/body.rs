//! Scattering models of the objects: a walking human as swinging body parts, a drone as a
//! body plus spinning rotors. Each frame an object yields scattering centres — position,
//! velocity (bulk motion plus micro-motion of limbs and blades) and radar cross-section.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f32::consts::PI;

/// One scattering centre of an object, in the hall frame (z = height above the floor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scatterer {
    pub pos: [f32; 3],
    pub vel: [f32; 3],
    /// Radar cross-section, m².
    pub rcs: f32,
}

/// The three walkers of the scene: height, build (torso/shoulder scale) and RCS scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walker {
    pub height: f32,
    pub build: f32,
}

pub const WALKERS: [Walker; 3] = [
    Walker {
        height: 1.62,
        build: 0.85,
    },
    Walker {
        height: 1.76,
        build: 1.0,
    },
    Walker {
        height: 1.90,
        build: 1.15,
    },
];

/// The three drones: rotor-to-rotor span, body RCS, rotor RCS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drone {
    pub span: f32,
    pub body_rcs: f32,
    pub rotor_rcs: f32,
}

pub const DRONES: [Drone; 3] = [
    Drone {
        span: 0.10,
        body_rcs: 0.004,
        rotor_rcs: 0.0008,
    },
    Drone {
        span: 0.30,
        body_rcs: 0.015,
        rotor_rcs: 0.003,
    },
    Drone {
        span: 0.50,
        body_rcs: 0.040,
        rotor_rcs: 0.008,
    },
];

/// How many of a group's `n` scattering centres a frame has at `density` (1 = the
/// nominal model): n · density, the fraction rounded at random. At density 1 this is `n`
/// and draws nothing, so the default frames do not change.
pub fn centres(n: usize, density: f32, rng: &mut ChaCha8Rng) -> usize {
    if density == 1.0 {
        return n;
    }
    let x = n as f32 * density;
    let whole = x.floor();
    whole as usize + (rng.random::<f32>() < x - whole) as usize
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Unit vector in the floor plane from `p` towards the radar at the origin.
fn towards_radar(p: [f32; 3]) -> [f32; 3] {
    let n = (p[0] * p[0] + p[1] * p[1]).sqrt().max(1e-3);
    [-p[0] / n, -p[1] / n, 0.0]
}

/// A body part: a segment from `joint` along `axis` (unit) of `length`, radius `radius`,
/// swinging about the joint with angular velocity `omega` (rad/s) in the sagittal plane.
struct Part {
    joint: [f32; 3],
    length: f32,
    radius: f32,
    /// Swing angle from straight down, towards the walking direction.
    angle: f32,
    omega: f32,
    centres: usize,
    rcs: f32,
}

impl Walker {
    /// Height of the top of the head.
    pub fn top(&self) -> f32 {
        self.height
    }

    /// Scattering centres at time `t` for a walker whose ground point is `ground`, moving
    /// with `vel`; `phase0` desynchronises the gait of different scenes. `density` times
    /// the scattering centres per body part (1 = nominal), each with the nominal RCS of one
    /// centre: more or fewer points, not a brighter body.
    pub fn scatterers(
        &self,
        t: f32,
        ground: [f32; 2],
        vel: [f32; 2],
        phase0: f32,
        density: f32,
        rng: &mut ChaCha8Rng,
    ) -> Vec<Scatterer> {
        let h = self.height;
        let speed = (vel[0] * vel[0] + vel[1] * vel[1]).sqrt();
        let fwd = if speed > 1e-3 {
            [vel[0] / speed, vel[1] / speed, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let lat = [-fwd[1], fwd[0], 0.0];
        let up = [0.0, 0.0, 1.0];
        // One gait cycle (two steps) per stride of about 0.8 body heights.
        let omega_gait = 2.0 * PI * speed / (0.8 * h);
        let phase = omega_gait * t + phase0;
        let (leg_amp, arm_amp) = (0.45, 0.35);
        let base = [ground[0], ground[1], 0.0];
        let hip = add(base, scale(up, 0.53 * h));
        let shoulder = add(base, scale(up, 0.82 * h));
        let hip_w = 0.09 * h * self.build;
        let sh_w = 0.13 * h * self.build;
        let b2 = self.build * self.build;
        let mut parts = vec![
            // Torso and head: rigid, move with the body.
            Part {
                joint: hip,
                length: 0.29 * h,
                radius: 0.12 * self.build,
                angle: PI,
                omega: 0.0,
                centres: 10,
                rcs: 0.30 * b2,
            },
            Part {
                joint: add(shoulder, scale(up, 0.05 * h)),
                length: 0.11 * h,
                radius: 0.08,
                angle: PI,
                omega: 0.0,
                centres: 3,
                rcs: 0.04,
            },
        ];
        for side in [-1.0f32, 1.0] {
            let leg_angle = side * leg_amp * phase.sin();
            let leg_omega = side * leg_amp * omega_gait * phase.cos();
            parts.push(Part {
                joint: add(hip, scale(lat, side * hip_w)),
                length: 0.50 * h,
                radius: 0.06,
                angle: leg_angle,
                omega: leg_omega,
                centres: 5,
                rcs: 0.05 * self.build,
            });
            // Arms swing opposite to the leg on the same side.
            parts.push(Part {
                joint: add(shoulder, scale(lat, side * sh_w)),
                length: 0.36 * h,
                radius: 0.04,
                angle: -leg_angle * arm_amp / leg_amp,
                omega: -leg_omega * arm_amp / leg_amp,
                centres: 3,
                rcs: 0.02 * self.build,
            });
        }
        let body_vel = [vel[0], vel[1], 0.0];
        let facing = towards_radar(add(base, scale(up, h * 0.5)));
        let mut out = Vec::new();
        for part in &parts {
            // Limb direction: down rotated by `angle` towards the walking direction.
            let dir = add(scale(fwd, part.angle.sin()), scale(up, -part.angle.cos()));
            let ddir = add(scale(fwd, part.angle.cos()), scale(up, part.angle.sin()));
            // The far-side limbs are partly hidden behind the body.
            let lateral =
                (part.joint[0] - base[0]) * facing[0] + (part.joint[1] - base[1]) * facing[1];
            let shadow = if lateral < -0.02 { 0.35 } else { 1.0 };
            for _ in 0..centres(part.centres, density, rng) {
                let s = rng.random_range(0.05..1.0f32);
                let on_axis = add(part.joint, scale(dir, s * part.length));
                // Scattering happens on the surface facing the radar, with some spread around it.
                let jitter = [
                    rng.random_range(-1.0..1.0f32),
                    rng.random_range(-1.0..1.0f32),
                    rng.random_range(-1.0..1.0f32),
                ];
                let surface = add(scale(facing, part.radius), scale(jitter, part.radius * 0.6));
                let pos = add(on_axis, surface);
                let vel = add(body_vel, scale(ddir, part.omega * s * part.length));
                out.push(Scatterer {
                    pos,
                    vel,
                    rcs: shadow * part.rcs / part.centres as f32,
                });
            }
        }
        out
    }
}

impl Drone {
    /// Scattering centres of a drone whose centre is at `centre`, moving with `vel`;
    /// `density` times the body centres and blade flashes per rotor (1 = nominal), each at
    /// its nominal RCS.
    pub fn scatterers(
        &self,
        t: f32,
        centre: [f32; 3],
        vel: [f32; 3],
        density: f32,
        rng: &mut ChaCha8Rng,
    ) -> Vec<Scatterer> {
        // A hovering drone wobbles a few centimetres.
        let wobble = 0.02 * (2.0 * PI * 1.3 * t).sin();
        let c = [centre[0], centre[1], centre[2] + wobble];
        let v = [
            vel[0],
            vel[1],
            vel[2] + 0.02 * 2.0 * PI * 1.3 * (2.0 * PI * 1.3 * t).cos(),
        ];
        let mut out = Vec::new();
        for _ in 0..centres(3, density, rng) {
            let j = self.span * 0.15;
            let pos = add(
                c,
                [
                    rng.random_range(-j..j),
                    rng.random_range(-j..j),
                    rng.random_range(-j / 2.0..j / 2.0),
                ],
            );
            out.push(Scatterer {
                pos,
                vel: v,
                rcs: self.body_rcs / 3.0,
            });
        }
        let arm = self.span * 0.5 * std::f32::consts::FRAC_1_SQRT_2;
        for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let pos = add(c, [sx * arm, sy * arm, 0.02]);
            for _ in 0..centres(1, density, rng) {
                // A blade at a random angle: tip speed tens of m/s, far beyond the radar's
                // unambiguous velocity, so its doppler lands anywhere after aliasing.
                let blade = rng.random_range(0.0..2.0 * PI);
                let tip = 40.0 + 120.0 * self.span;
                let micro = [tip * blade.cos(), tip * blade.sin(), 0.0];
                out.push(Scatterer {
                    pos,
                    vel: add(v, micro),
                    rcs: self.rotor_rcs,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_walker_spans_floor_to_head_and_limbs_move_faster_than_the_body() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let w = WALKERS[2];
        let mut zmax: f32 = 0.0;
        let mut zmin: f32 = 9.0;
        let mut vmax: f32 = 0.0;
        for k in 0..40 {
            for s in w.scatterers(k as f32 * 0.05, [0.0, 4.0], [1.5, 0.0], 0.0, 1.0, &mut rng) {
                zmax = zmax.max(s.pos[2]);
                zmin = zmin.min(s.pos[2]);
                vmax = vmax.max((s.vel[0].powi(2) + s.vel[1].powi(2) + s.vel[2].powi(2)).sqrt());
            }
        }
        assert!(zmax > 1.8 && zmax < 2.05, "head top {zmax}");
        assert!(zmin < 0.2, "feet {zmin}");
        assert!(
            vmax > 2.5,
            "swinging limbs reach {vmax} m/s at 1.5 m/s walking"
        );
    }

    #[test]
    fn a_drone_is_compact_and_its_rotors_are_fast() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let d = DRONES[1];
        let s = d.scatterers(0.0, [0.0, 3.0, 2.0], [1.0, 0.0, 0.0], 1.0, &mut rng);
        assert_eq!(s.len(), 7);
        for p in &s {
            assert!(
                (p.pos[0]).abs() < 0.3 && (p.pos[2] - 2.0).abs() < 0.1,
                "{p:?}"
            );
        }
        assert!(
            s.iter()
                .any(|p| p.vel[0].abs() > 20.0 || p.vel[1].abs() > 20.0)
        );
    }
}
