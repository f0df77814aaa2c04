//! What the laser hits: people, carts and person-sized static things built from analytic
//! shapes, each shape with a diffuse reflectivity (0–1) that becomes the point intensity.

use crate::geometry::{Shape, Vec3};
use crate::path::Pose;
use std::f32::consts::PI;

/// One shape of an object and how well its surface reflects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    pub shape: Shape,
    pub reflectivity: f32,
}

const SKIN: f32 = 0.35;
const METAL: f32 = 0.7;
const PLASTIC: f32 = 0.5;
const RUBBER: f32 = 0.08;

/// A walking person: legs, arms (capsules), torso and head (ellipsoids), with proportions
/// scaled from the height (anthropometric ratios: hip at 0.52 H, shoulder at 0.81 H).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Person {
    /// Metres, 1.5–1.95.
    pub height: f32,
    /// Width factor around 1 (narrow to broad shoulders).
    pub build: f32,
    /// Reflectivity of the clothes (dark 0.1 … light 0.6).
    pub clothing: f32,
    /// Gait phase at distance 0 (rad), so two people do not step in unison.
    pub gait_phase: f32,
}

impl Person {
    pub fn parts(&self, pose: &Pose) -> Vec<Part> {
        let h = self.height;
        let ground = Vec3::new(pose.xy[0], pose.xy[1], 0.0);
        let (s, c) = pose.heading.sin_cos();
        let forward = Vec3::new(c, s, 0.0);
        let left = Vec3::new(-s, c, 0.0);
        let up = Vec3::z();
        let speed = pose.velocity[0].hypot(pose.velocity[1]);
        // One gait cycle (two steps) per ~0.8 body heights walked; the swing grows with speed.
        let phase = self.gait_phase + 2.0 * PI * pose.walked / (0.8 * h);
        let swing = (20f32).to_radians() * (speed / 1.2).min(1.3) * phase.sin();
        let mut parts = Vec::with_capacity(7);

        let hip_z = 0.52 * h;
        // With the legs apart the hips are lower (the stance foot stays on the floor): the
        // body bobs by a few centimetres twice per cycle, as in real gait.
        let leg_r = 0.036 * h;
        let ground = ground - up * ((hip_z - leg_r) * (1.0 - swing.cos()));
        for side in [-1.0f32, 1.0] {
            let hip = ground + left * (side * 0.055 * h) + up * hip_z;
            let angle = side * swing;
            let foot = hip + (forward * angle.sin() - up * angle.cos()) * (hip_z - leg_r);
            parts.push(Part {
                shape: Shape::Capsule {
                    a: hip,
                    b: foot,
                    r: leg_r,
                },
                reflectivity: self.clothing,
            });
        }
        let torso = Vec3::new(0.065 * h, 0.1 * h * self.build, 0.16 * h);
        parts.push(Part {
            shape: Shape::Ellipsoid {
                centre: ground + up * (0.67 * h),
                radii: torso,
                yaw: pose.heading,
            },
            reflectivity: self.clothing,
        });
        parts.push(Part {
            shape: Shape::Ellipsoid {
                centre: ground + up * (0.935 * h),
                radii: Vec3::new(0.055 * h, 0.047 * h, 0.065 * h),
                yaw: pose.heading,
            },
            reflectivity: SKIN,
        });
        let arm_r = 0.024 * h;
        for side in [-1.0f32, 1.0] {
            let shoulder = ground + left * (side * (torso.y + arm_r)) + up * (0.81 * h);
            let angle = -side * 0.6 * swing; // arms swing against the legs
            let hand = shoulder + (forward * angle.sin() - up * angle.cos()) * (0.34 * h);
            parts.push(Part {
                shape: Shape::Capsule {
                    a: shoulder,
                    b: hand,
                    r: arm_r,
                },
                reflectivity: self.clothing,
            });
        }
        parts
    }
}

/// Non-human movers, about 1 m tall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MoverKind {
    /// A trolley: open tub on casters with a push handle at the back.
    Cart,
    /// A closed box on wheels (a delivery robot / rolling container).
    Crate,
}

impl MoverKind {
    pub fn parts(self, pose: &Pose) -> Vec<Part> {
        let yaw = pose.heading;
        let (s, c) = yaw.sin_cos();
        let at = |fwd: f32, side: f32, z: f32| {
            Vec3::new(
                pose.xy[0] + fwd * c - side * s,
                pose.xy[1] + fwd * s + side * c,
                z,
            )
        };
        let (length, width, top) = match self {
            MoverKind::Cart => (0.9, 0.55, 0.85),
            MoverKind::Crate => (0.6, 0.5, 1.0),
        };
        let bottom = 0.14;
        let mut parts = vec![Part {
            shape: Shape::Box {
                centre: at(0.0, 0.0, (top + bottom) / 2.0),
                half: Vec3::new(length / 2.0, width / 2.0, (top - bottom) / 2.0),
                yaw,
            },
            reflectivity: PLASTIC,
        }];
        for (f, sd) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let p = at(f * (length / 2.0 - 0.07), sd * (width / 2.0 - 0.06), 0.0);
            parts.push(Part {
                shape: Shape::Cylinder {
                    x: p.x,
                    y: p.y,
                    r: 0.06,
                    z0: 0.0,
                    z1: bottom,
                },
                reflectivity: RUBBER,
            });
        }
        if self == MoverKind::Cart {
            // The handle the (unseen) pusher holds: two uprights and a bar at 1.0 m.
            let grips: Vec<Vec3> = [1.0f32, -1.0]
                .into_iter()
                .map(|side| {
                    let (base, grip) = (
                        at(-length / 2.0, side * (width / 2.0 - 0.03), top),
                        at(-length / 2.0 - 0.05, side * (width / 2.0 - 0.03), 1.0),
                    );
                    parts.push(Part {
                        shape: Shape::Capsule {
                            a: base,
                            b: grip,
                            r: 0.015,
                        },
                        reflectivity: METAL,
                    });
                    grip
                })
                .collect();
            parts.push(Part {
                shape: Shape::Capsule {
                    a: grips[0],
                    b: grips[1],
                    r: 0.018,
                },
                reflectivity: METAL,
            });
        }
        parts
    }
}

/// Static things about the size of a person: the hard negatives for a human classifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StaticKind {
    /// A thin metal pole of head height (a lamp, a barrier post).
    Pole,
    /// A coat stand with a coat hanging from it: a slim, person-high, uneven silhouette.
    CoatRack,
    /// A box of person size (a sign, a narrow cabinet, a vending machine's side).
    TallBox,
}

impl StaticKind {
    pub fn parts(self, xy: [f32; 2], yaw: f32) -> Vec<Part> {
        let (x, y) = (xy[0], xy[1]);
        match self {
            StaticKind::Pole => vec![Part {
                shape: Shape::Cylinder {
                    x,
                    y,
                    r: 0.045,
                    z0: 0.0,
                    z1: 1.85,
                },
                reflectivity: METAL,
            }],
            StaticKind::CoatRack => {
                let (s, c) = yaw.sin_cos();
                let top = Vec3::new(x, y, 1.75);
                let mut parts = vec![
                    Part {
                        shape: Shape::Cylinder {
                            x,
                            y,
                            r: 0.28,
                            z0: 0.0,
                            z1: 0.03,
                        },
                        reflectivity: METAL,
                    },
                    Part {
                        shape: Shape::Cylinder {
                            x,
                            y,
                            r: 0.025,
                            z0: 0.03,
                            z1: 1.75,
                        },
                        reflectivity: METAL,
                    },
                    // The coat: hangs from a hook, hides most of the pole from one side.
                    Part {
                        shape: Shape::Ellipsoid {
                            centre: Vec3::new(x + 0.12 * c, y + 0.12 * s, 1.2),
                            radii: Vec3::new(0.12, 0.24, 0.42),
                            yaw,
                        },
                        reflectivity: 0.2,
                    },
                ];
                for k in 0..4 {
                    let a = yaw + k as f32 * PI / 2.0 + PI / 4.0;
                    let hook = top + Vec3::new(0.2 * a.cos(), 0.2 * a.sin(), 0.08);
                    parts.push(Part {
                        shape: Shape::Capsule {
                            a: top,
                            b: hook,
                            r: 0.015,
                        },
                        reflectivity: METAL,
                    });
                }
                parts
            }
            StaticKind::TallBox => vec![Part {
                shape: Shape::Box {
                    centre: Vec3::new(x, y, 0.85),
                    half: Vec3::new(0.22, 0.3, 0.85),
                    yaw,
                },
                reflectivity: 0.45,
            }],
        }
    }
}
