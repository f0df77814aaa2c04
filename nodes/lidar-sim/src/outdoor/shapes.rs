//! The negatives' shapes: poles, posts, trees, bushes, cars, bicycles, fences, benches
//! and buildings, each standing on height `base`.

use super::{BARK, FACADE, GLASS, LEAVES, METAL, RUBBER, SIGN, WOOD};
use crate::body::Part;
use crate::geometry::{Shape, Vec3};
use rand::Rng;
use std::f32::consts::PI;

pub(super) fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

pub(super) fn part(shape: Shape, reflectivity: f32) -> Part {
    Part {
        shape,
        reflectivity,
    }
}

pub(super) fn cylinder(x: f32, y: f32, r: f32, z0: f32, z1: f32, reflectivity: f32) -> Part {
    part(Shape::Cylinder { x, y, r, z0, z1 }, reflectivity)
}

pub(super) fn capsule(a: Vec3, b: Vec3, r: f32, reflectivity: f32) -> Part {
    part(Shape::Capsule { a, b, r }, reflectivity)
}

pub(super) fn cuboid(centre: Vec3, half: Vec3, yaw: f32, reflectivity: f32) -> Part {
    part(Shape::Box { centre, half, yaw }, reflectivity)
}

/// Local (forward, left, up) of an object at (x, y, base) turned by `yaw` to world.
pub(super) fn frame(x: f32, y: f32, base: f32, yaw: f32) -> impl Fn(f32, f32, f32) -> Vec3 {
    let (s, c) = yaw.sin_cos();
    move |f, l, z| v(x + f * c - l * s, y + f * s + l * c, base + z)
}

/// A bare pole (a bollard, a post): 2.5–6 m, 4–10 cm radius.
pub fn pole(x: f32, y: f32, base: f32, height: f32, r: f32) -> Vec<Part> {
    vec![cylinder(x, y, r, base, base + height, METAL)]
}

/// A street lamp: a 4–6 m pole, an arm reaching out towards `yaw`, a lamp head.
pub fn lamp_post(x: f32, y: f32, base: f32, yaw: f32, rng: &mut impl Rng) -> Vec<Part> {
    let height = rng.random_range(4.0..6.0);
    let r = rng.random_range(0.06..0.1);
    let reach = rng.random_range(0.5..1.5);
    let at = frame(x, y, base, yaw);
    vec![
        cylinder(x, y, r, base, base + height, METAL),
        capsule(
            at(0.0, 0.0, height - 0.1),
            at(reach, 0.0, height + 0.1),
            0.04,
            METAL,
        ),
        cuboid(
            at(reach + 0.2, 0.0, height + 0.02),
            v(0.3, 0.14, 0.08),
            yaw,
            METAL,
        ),
    ]
}

/// A sign post: a 2–3 m pole with a flat plate (square box or round disc) near the top,
/// its face towards `yaw`.
pub fn sign_post(x: f32, y: f32, base: f32, yaw: f32, rng: &mut impl Rng) -> Vec<Part> {
    let height = rng.random_range(2.0..3.0);
    let half = rng.random_range(0.25..0.4);
    let at = frame(x, y, base, yaw);
    let centre_z = height - half;
    let plate = if rng.random_bool(0.5) {
        cuboid(at(0.05, 0.0, centre_z), v(0.01, half, half), yaw, SIGN)
    } else {
        part(
            Shape::Rod {
                a: at(0.04, 0.0, centre_z),
                b: at(0.06, 0.0, centre_z),
                r: half,
            },
            SIGN,
        )
    };
    vec![
        cylinder(x, y, 0.03, base, base + height - 0.05, METAL),
        plate,
    ]
}

/// A tree: a trunk (7.5–25 cm radius) up to the crown at 2–4 m, a crown of one to three
/// ellipsoids.
pub fn tree(x: f32, y: f32, base: f32, rng: &mut impl Rng) -> Vec<Part> {
    let r = rng.random_range(0.075..0.25);
    let crown_at = rng.random_range(2.0..4.0);
    let (rx, ry, rz) = (
        rng.random_range(1.2..2.8),
        rng.random_range(1.2..2.8),
        rng.random_range(1.0..2.2),
    );
    let yaw = rng.random_range(0.0..PI);
    let mut parts = vec![
        cylinder(x, y, r, base, base + crown_at + 0.5 * rz, BARK),
        part(
            Shape::Ellipsoid {
                centre: v(x, y, base + crown_at + rz),
                radii: v(rx, ry, rz),
                yaw,
            },
            LEAVES,
        ),
    ];
    for _ in 0..rng.random_range(0..=2) {
        let a = rng.random_range(0.0..2.0 * PI);
        let d = 0.5 * rx.min(ry);
        let s = rng.random_range(0.5..0.8);
        parts.push(part(
            Shape::Ellipsoid {
                centre: v(
                    x + d * a.cos(),
                    y + d * a.sin(),
                    base + crown_at + rz * (1.0 + s * 0.2),
                ),
                radii: v(rx * s, ry * s, rz * s),
                yaw: a,
            },
            LEAVES,
        ));
    }
    parts
}

/// A bush: one to three ellipsoids, 0.5–1.5 m tall.
pub fn bush(x: f32, y: f32, base: f32, rng: &mut impl Rng) -> Vec<Part> {
    let height = rng.random_range(0.5..1.5);
    let n = rng.random_range(1..=3);
    (0..n)
        .map(|k| {
            let (dx, dy, h) = if k == 0 {
                (0.0, 0.0, height)
            } else {
                (
                    rng.random_range(-0.5..0.5),
                    rng.random_range(-0.5..0.5),
                    height * rng.random_range(0.6..0.9),
                )
            };
            part(
                Shape::Ellipsoid {
                    centre: v(x + dx, y + dy, base + h / 2.0 - 0.05),
                    radii: v(
                        rng.random_range(0.35..0.8),
                        rng.random_range(0.35..0.8),
                        h / 2.0 + 0.05,
                    ),
                    yaw: rng.random_range(0.0..PI),
                },
                LEAVES,
            )
        })
        .collect()
}

/// A parked car facing `yaw`: a body box, a narrower cabin (glass), four wheels; about
/// 4.2 × 1.8 × 1.5 m. Returns the parts and the length.
pub fn car(x: f32, y: f32, yaw: f32, rng: &mut impl Rng) -> (Vec<Part>, f32) {
    let length = rng.random_range(3.8..4.8);
    let width = rng.random_range(1.7..1.9);
    let height = rng.random_range(1.4..1.65);
    let paint = rng.random_range(0.1..0.8);
    let at = frame(x, y, 0.0, yaw);
    let (floor, belt) = (0.25, 0.25 + 0.5 * (height - 0.25));
    let cabin = length * rng.random_range(0.5..0.6);
    let wheel_r = rng.random_range(0.3..0.34);
    let mut parts = vec![
        cuboid(
            at(0.0, 0.0, (floor + belt) / 2.0),
            v(length / 2.0, width / 2.0, (belt - floor) / 2.0),
            yaw,
            paint,
        ),
        cuboid(
            at(-0.05 * length, 0.0, (belt + height) / 2.0),
            v(cabin / 2.0, width / 2.0 - 0.08, (height - belt) / 2.0),
            yaw,
            GLASS,
        ),
    ];
    let axle = length / 2.0 - 0.8;
    for (f, l) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        parts.push(part(
            Shape::Rod {
                a: at(f * axle, l * (width / 2.0 - 0.24), wheel_r),
                b: at(f * axle, l * (width / 2.0 - 0.02), wheel_r),
                r: wheel_r,
            },
            RUBBER,
        ));
    }
    (parts, length)
}

/// A bicycle facing `yaw`, leaning `roll` (rad) to its left: wheels as rings of thin
/// capsules (a torus approximated by 10 segments), a diamond frame, fork, handlebar and
/// saddle; 1.76 m long, about 1 m tall.
pub fn bicycle(x: f32, y: f32, base: f32, yaw: f32, roll: f32) -> Vec<Part> {
    let at = frame(x, y, base, yaw);
    let (sr, cr) = roll.sin_cos();
    // Local (forward, left, up) before leaning, leaned about the forward axis.
    let p = |f: f32, l: f32, z: f32| at(f, l * cr - z * sr, l * sr + z * cr);
    let (wheel, tyre) = (0.33, 0.02);
    let hub_z = wheel + tyre;
    let mut parts = Vec::new();
    for hub in [-0.53f32, 0.53] {
        let ring: Vec<Vec3> = (0..10)
            .map(|k| {
                let a = k as f32 * 2.0 * PI / 10.0;
                p(hub + wheel * a.cos(), 0.0, hub_z + wheel * a.sin())
            })
            .collect();
        for k in 0..10 {
            parts.push(capsule(ring[k], ring[(k + 1) % 10], tyre, RUBBER));
        }
    }
    let rear = p(-0.53, 0.0, hub_z);
    let front = p(0.53, 0.0, hub_z);
    let bb = p(0.0, 0.0, 0.3);
    let seat = p(-0.12, 0.0, 0.85);
    let head_top = p(0.38, 0.0, 0.88);
    let head_bottom = p(0.43, 0.0, 0.7);
    let stem = p(0.33, 0.0, 1.0);
    let r = 0.018;
    for (a, b) in [
        (bb, seat),
        (seat, head_top),
        (bb, head_bottom),
        (bb, rear),
        (seat, rear),
        (head_bottom, front),
        (head_top, head_bottom),
        (head_top, stem),
        (p(0.33, 0.28, 1.0), p(0.33, -0.28, 1.0)),
    ] {
        parts.push(capsule(a, b, r, METAL));
    }
    parts.push(part(
        Shape::Ellipsoid {
            centre: p(-0.14, 0.0, 0.92),
            radii: v(0.13, 0.07, 0.03),
            yaw,
        },
        0.15,
    ));
    parts
}

/// A fence from `a` to `b`: posts every 2–2.5 m and two rails, 1–1.6 m tall.
pub fn fence(a: [f32; 2], b: [f32; 2], base: f32, rng: &mut impl Rng) -> Vec<Part> {
    let height = rng.random_range(1.0..1.6);
    let spacing = rng.random_range(2.0..2.5);
    let length = (b[0] - a[0]).hypot(b[1] - a[1]);
    let n = (length / spacing).ceil().max(1.0) as usize;
    let mut parts: Vec<Part> = (0..=n)
        .map(|k| {
            let f = k as f32 / n as f32;
            let (x, y) = (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]));
            cylinder(x, y, 0.04, base, base + height, METAL)
        })
        .collect();
    for z in [0.3, height - 0.08] {
        parts.push(capsule(
            v(a[0], a[1], base + z),
            v(b[0], b[1], base + z),
            0.025,
            METAL,
        ));
    }
    parts
}

/// A park bench facing `yaw`: seat, backrest and two end frames; 1.5–2 m long.
pub fn bench(x: f32, y: f32, base: f32, yaw: f32, rng: &mut impl Rng) -> Vec<Part> {
    let length = rng.random_range(1.5..2.0);
    let at = frame(x, y, base, yaw);
    let mut parts = vec![
        cuboid(at(0.0, 0.0, 0.45), v(0.2, length / 2.0, 0.025), yaw, WOOD),
        cuboid(
            at(-0.22, 0.0, 0.68),
            v(0.025, length / 2.0, 0.17),
            yaw - 0.0,
            WOOD,
        ),
    ];
    for side in [-1.0f32, 1.0] {
        parts.push(cuboid(
            at(-0.02, side * (length / 2.0 - 0.1), 0.21),
            v(0.22, 0.03, 0.21),
            yaw,
            METAL,
        ));
    }
    parts
}

/// A building: a box from the ground (background, −1).
pub(super) fn building(x: [f32; 2], y: [f32; 2], height: f32) -> Part {
    cuboid(
        v((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0, height / 2.0),
        v((x[1] - x[0]) / 2.0, (y[1] - y[0]) / 2.0, height / 2.0),
        0.0,
        FACADE,
    )
}
