//! Outdoor scenes: streets, a campus, a car park, a fenced corner and a far field, with
//! the static things street LiDAR sees that a person classifier must not call people —
//! poles, lamp posts, sign posts, tree trunks under crowns, bushes, parked cars,
//! bicycles, fences, benches — as labelled objects (`NonHuman`, velocity 0), and
//! buildings and raised sidewalks as background (−1). No room: a ray that hits nothing
//! returns nothing. Every layout (positions, sizes, counts, yaws, which parking bays are
//! taken) is drawn from (seed, scenario), so another seed is another street.
//!
//! Coordinates as indoors: the sensor above the origin, x forward (along the street),
//! y left, z up, the road at z = 0; sidewalks are `height` (0.12–0.15 m) higher.

use crate::body::Part;
use crate::geometry::{Shape, Vec3};
use crate::path::Path;
use crate::scenario::{Kerb, Scenario, Thing};
use crate::sim::mix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f32::consts::{FRAC_PI_2, PI};

/// The outdoor scenarios in catalogue order (after the room ones; `scenario: outdoor`).
pub const NAMES: &[&str] = &[
    "street-walkers",
    "street-crossing",
    "campus",
    "car-park",
    "fence-and-corner",
    "far-people",
];

const SUMMARIES: &[&str] = &[
    "people walking along both sidewalks past poles, lamp and sign posts, trees and parked cars, buildings behind",
    "people crossing the street between parked cars, partly hidden by them",
    "groups of 2–3 walking 0.6–0.9 m apart, people standing, trees, bushes, benches, parked bicycles",
    "rows of parked cars and lamp posts; people walking in the aisle and between the cars",
    "a fence, a building corner and bushes; one person standing beside a pole, others walking",
    "people at 13–40 m among poles, lamp posts and tree trunks of the same few points",
];

/// Stream tag of the layout draws under (seed, scenario index), apart from the
/// simulator's (frames < 2^32, people 2^40, floor 2^41).
const LAYOUT: u64 = 1 << 42;

pub const METAL: f32 = 0.6;
pub const BARK: f32 = 0.2;
pub const LEAVES: f32 = 0.15;
pub const GLASS: f32 = 0.1;
pub const RUBBER: f32 = 0.08;
pub const WOOD: f32 = 0.35;
pub const FACADE: f32 = 0.45;
/// Retro-reflective sign face.
pub const SIGN: f32 = 0.9;

/// The outdoor scenarios laid out for `seed`; `first` is the catalogue index of the
/// first (so each layout's draws depend on its own index).
pub fn all(seed: u64, first: usize) -> Vec<Scenario> {
    (0..NAMES.len())
        .map(|i| {
            let rng = ChaCha8Rng::seed_from_u64(mix(mix(seed, (first + i) as u64), LAYOUT));
            let mut l = Layout {
                rng,
                things: Vec::new(),
                furniture: Vec::new(),
                kerbs: Vec::new(),
                taken: Vec::new(),
                paths: Vec::new(),
            };
            match i {
                0 => street_walkers(&mut l),
                1 => street_crossing(&mut l),
                2 => campus(&mut l),
                3 => car_park(&mut l),
                4 => fence_and_corner(&mut l),
                _ => far_people(&mut l),
            }
            Scenario {
                name: NAMES[i],
                summary: SUMMARIES[i],
                things: l.things,
                furniture: l.furniture,
                outdoor: true,
                kerbs: l.kerbs,
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Shapes of the negatives. Each builder places its object standing on height `base`.

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn part(shape: Shape, reflectivity: f32) -> Part {
    Part {
        shape,
        reflectivity,
    }
}

fn cylinder(x: f32, y: f32, r: f32, z0: f32, z1: f32, reflectivity: f32) -> Part {
    part(Shape::Cylinder { x, y, r, z0, z1 }, reflectivity)
}

fn capsule(a: Vec3, b: Vec3, r: f32, reflectivity: f32) -> Part {
    part(Shape::Capsule { a, b, r }, reflectivity)
}

fn cuboid(centre: Vec3, half: Vec3, yaw: f32, reflectivity: f32) -> Part {
    part(Shape::Box { centre, half, yaw }, reflectivity)
}

/// Local (forward, left, up) of an object at (x, y, base) turned by `yaw` to world.
fn frame(x: f32, y: f32, base: f32, yaw: f32) -> impl Fn(f32, f32, f32) -> Vec3 {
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
fn building(x: [f32; 2], y: [f32; 2], height: f32) -> Part {
    cuboid(
        v((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0, height / 2.0),
        v((x[1] - x[0]) / 2.0, (y[1] - y[0]) / 2.0, height / 2.0),
        0.0,
        FACADE,
    )
}

// ---------------------------------------------------------------------------------------
// Layouts.

struct Layout {
    rng: ChaCha8Rng,
    things: Vec<Thing>,
    furniture: Vec<Part>,
    kerbs: Vec<Kerb>,
    /// Footprints of placed props (x, y, r), so props do not overlap.
    taken: Vec<(f32, f32, f32)>,
    /// People's path segments, kept clear of props.
    paths: Vec<([f32; 2], [f32; 2])>,
}

fn segment_distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

impl Layout {
    fn u(&mut self, lo: f32, hi: f32) -> f32 {
        self.rng.random_range(lo..hi)
    }

    /// Whether a prop of footprint radius `r` at (x, y) keeps clear of the others, of
    /// people's paths (0.6 m) and of the sensor (1.5 m).
    fn free(&self, x: f32, y: f32, r: f32) -> bool {
        x.hypot(y) > r + 1.5
            && self
                .taken
                .iter()
                .all(|&(tx, ty, tr)| (x - tx).hypot(y - ty) > r + tr + 0.1)
            && self
                .paths
                .iter()
                .all(|&(a, b)| segment_distance([x, y], a, b) > r + 0.6)
    }

    fn prop(&mut self, kind: &'static str, x: f32, y: f32, r: f32, parts: Vec<Part>) {
        self.taken.push((x, y, r));
        self.things.push(Thing::Prop(kind, parts));
    }

    /// A person walking back and forth along `points` (speed 0.9–1.5 m/s).
    fn walker(&mut self, points: &[[f32; 2]]) {
        let speed = self.u(0.9, 1.5);
        let start = self.u(0.0, 10.0);
        self.walker_at(points, speed, start);
    }

    fn walker_at(&mut self, points: &[[f32; 2]], speed: f32, start: f32) {
        for w in points.windows(2) {
            self.paths.push((w[0], w[1]));
        }
        self.things
            .push(Thing::Person(Path::ping_pong(points, speed, start)));
    }

    fn standing(&mut self, at: [f32; 2], facing: [f32; 2]) {
        self.paths.push((at, at));
        self.things
            .push(Thing::Person(Path::ping_pong(&[at, facing], 0.0, 0.0)));
    }

    /// One of the street's vertical negatives at (x, y) on height `base`, the lamp arm
    /// and sign face towards `yaw`; tries nearby spots if taken.
    fn street_prop(&mut self, x: f32, y: f32, base: f32, yaw: f32) {
        let kind = self.rng.random_range(0..100);
        let (name, r) = match kind {
            0..35 => ("tree", 0.3),
            35..60 => ("lamp-post", 0.12),
            60..75 => ("pole", 0.12),
            75..92 => ("sign-post", 0.4),
            _ => ("bush", 0.9),
        };
        if !self.free(x, y, r) {
            return;
        }
        let parts = match name {
            "tree" => tree(x, y, base, &mut self.rng),
            "lamp-post" => lamp_post(x, y, base, yaw, &mut self.rng),
            "pole" => {
                let (h, pr) = (self.u(2.5, 6.0), self.u(0.04, 0.1));
                pole(x, y, base, h, pr)
            }
            "sign-post" => sign_post(x, y, base, yaw, &mut self.rng),
            _ => bush(x, y, base, &mut self.rng),
        };
        self.prop(name, x, y, r, parts);
    }

    fn car_at(&mut self, x: f32, y: f32, yaw: f32) {
        // Props keep clear of a car's sides (half its width); cars are laid in rows.
        let (parts, _length) = car(x, y, yaw, &mut self.rng);
        self.prop("car", x, y, 0.9, parts);
    }

    /// Some prop among `kinds` somewhere in the box (x0..x1, y0..y1), if a free spot turns
    /// up in a few tries.
    fn scatter(&mut self, kind: &'static str, x: [f32; 2], y: [f32; 2]) {
        for _ in 0..20 {
            let (px, py) = (self.u(x[0], x[1]), self.u(y[0], y[1]));
            let r = match kind {
                "tree" => 0.35,
                "bush" => 1.0,
                "bench" => 1.1,
                "bicycle" => 0.95,
                "sign-post" => 0.4,
                _ => 0.15,
            };
            if !self.free(px, py, r) {
                continue;
            }
            let yaw = self.u(-PI, PI);
            let parts = match kind {
                "tree" => tree(px, py, 0.0, &mut self.rng),
                "bush" => bush(px, py, 0.0, &mut self.rng),
                "bench" => bench(px, py, 0.0, yaw, &mut self.rng),
                "bicycle" => {
                    let roll = self.u(-0.25, 0.25);
                    bicycle(px, py, 0.0, yaw, roll)
                }
                "lamp-post" => lamp_post(px, py, 0.0, yaw, &mut self.rng),
                "sign-post" => sign_post(px, py, 0.0, yaw, &mut self.rng),
                _ => {
                    let (h, pr) = (self.u(2.5, 6.0), self.u(0.04, 0.1));
                    pole(px, py, 0.0, h, pr)
                }
            };
            self.prop(kind, px, py, r, parts);
            return;
        }
    }
}

/// A street along x: the sensor in the road, raised sidewalks on both sides with
/// buildings behind, parked cars along both kerbs (none where `gaps` are), street
/// furniture near the kerbs; `parked` is the chance that a car stands in a space.
/// `people` gets (left kerb y, left sidewalk width, right kerb y, right sidewalk width,
/// kerb height) and lays the people's paths first (props keep clear of them).
fn street(l: &mut Layout, gaps: &[f32], parked: f64, people: impl FnOnce(&mut Layout, [f32; 5])) {
    let (x0, x1) = (-45.0, 70.0);
    let left = l.u(3.0, 4.5);
    let left_w = l.u(3.0, 5.0);
    let right = -l.u(3.5, 6.0);
    let right_w = l.u(3.0, 4.5);
    let height = l.u(0.12, 0.15);
    l.kerbs.push(Kerb {
        x: [x0, x1],
        y: [left, left + left_w],
        height,
    });
    l.kerbs.push(Kerb {
        x: [x0, x1],
        y: [right - right_w, right],
        height,
    });
    people(l, [left, left_w, right, right_w, height]);
    // Buildings: a row of boxes of 8–25 m frontage, 6–18 m tall, with the odd alley.
    for (face, dir) in [(left + left_w, 1.0f32), (right - right_w, -1.0)] {
        let mut x = x0;
        while x < x1 {
            let frontage = l.u(8.0, 25.0);
            if l.rng.random_bool(0.85) {
                let setback = l.u(0.0, 0.6);
                let (ya, yb) = (face + dir * setback, face + dir * (setback + 10.0));
                let h = l.u(6.0, 18.0);
                l.furniture
                    .push(building([x, x + frontage], [ya.min(yb), ya.max(yb)], h));
            }
            x += frontage + l.u(0.0, 3.0);
        }
    }
    // Parked cars along both kerbs, in the road, nose either way; none across the gaps.
    for (kerb, dir) in [(left, 1.0f32), (right, -1.0)] {
        let mut x = x0 + 3.0;
        while x < x1 - 3.0 {
            let length_guess = 4.8;
            let clear = gaps
                .iter()
                .all(|g| (x - g).abs() > length_guess / 2.0 + 0.9);
            if clear && l.rng.random_bool(parked) {
                let y = kerb - dir * l.u(0.95, 1.15);
                let yaw = if l.rng.random_bool(0.5) { 0.0 } else { PI } + l.u(-0.06, 0.06);
                l.car_at(x, y, yaw);
            }
            x += length_guess + l.u(0.8, 3.0);
        }
    }
    // Street furniture in a strip near each kerb, every 5–11 m.
    for (kerb, dir) in [(left, 1.0f32), (right, -1.0)] {
        let mut x = x0 + l.u(0.0, 5.0);
        while x < x1 {
            if gaps.iter().all(|g| (x - g).abs() > 1.5) {
                let y = kerb + dir * l.u(0.4, 0.7);
                l.street_prop(x, y, height, if dir > 0.0 { -FRAC_PI_2 } else { FRAC_PI_2 });
            }
            x += l.u(5.0, 11.0);
        }
    }
}

fn street_walkers(l: &mut Layout) {
    // Fewer parked cars than in `street-crossing`, and none within 8 m of the sensor
    // (a bus stop): from a low sensor every walker is in view while passing it.
    street(
        l,
        &[-5.0, 0.0, 5.0],
        0.35,
        |l, [left, left_w, right, right_w, _]| {
            // Two or three walking along the left sidewalk, one or two along the right, a
            // pair side by side, one standing at a shop window.
            for _ in 0..l.rng.random_range(2..=3) {
                let y = left + left_w * l.u(0.45, 0.75);
                // Every walker passes the sensor's side of the street at some point.
                let a = l.u(-15.0, 0.0);
                let len = l.u(15.0, 30.0);
                l.walker(&[[a, y], [a + len, y]]);
            }
            for _ in 0..l.rng.random_range(1..=2) {
                let y = right - right_w * l.u(0.45, 0.7);
                let a = l.u(-15.0, 0.0);
                let len = l.u(15.0, 30.0);
                l.walker(&[[a + len, y], [a, y]]);
            }
            let gap = l.u(0.6, 0.9);
            let y = left + left_w * 0.6;
            let (a, len, speed) = (l.u(0.0, 15.0), l.u(20.0, 35.0), l.u(1.0, 1.4));
            for side in [-0.5f32, 0.5] {
                let yy = y + side * gap;
                l.walker_at(&[[a, yy], [a + len, yy]], speed, 0.0);
            }
            let x = l.u(6.0, 25.0);
            let y = left + left_w - 0.6;
            l.standing([x, y], [x, y + 1.0]);
        },
    );
}

fn street_crossing(l: &mut Layout) {
    let n = l.rng.random_range(2..=3);
    let mut gaps: Vec<f32> = Vec::new();
    while gaps.len() < n {
        let g = l.u(5.0, 32.0);
        if gaps.iter().all(|o| (o - g).abs() > 7.0) {
            gaps.push(g);
        }
    }
    let crossing = gaps.clone();
    street(
        l,
        &gaps,
        0.75,
        move |l, [left, left_w, right, right_w, _]| {
            for g in &crossing {
                let (ya, yb) = (left + left_w * 0.5, right - right_w * 0.4);
                let (xa, xb) = (g + l.u(-0.3, 0.3), g + l.u(-0.3, 0.3));
                let (speed, start) = (l.u(1.0, 1.5), l.u(0.0, 8.0));
                if l.rng.random_bool(0.5) {
                    l.walker_at(&[[xa, ya], [xb, yb]], speed, start);
                } else {
                    l.walker_at(&[[xb, yb], [xa, ya]], speed, start);
                }
            }
            // Someone walking along the left sidewalk behind the parked cars.
            let y = left + left_w * l.u(0.45, 0.75);
            let a = l.u(-5.0, 10.0);
            l.walker(&[[a, y], [a + 30.0, y]]);
        },
    );
}

fn campus(l: &mut Layout) {
    // A main path along x and a cross path along y at x = xc.
    let xc = l.u(10.0, 20.0);
    let d = l.u(0.6, 0.9);
    let (a, len, speed, start) = (
        l.u(3.0, 8.0),
        l.u(18.0, 28.0),
        l.u(0.9, 1.3),
        l.u(0.0, 10.0),
    );
    let y0 = l.u(-0.5, 0.5);
    for k in -1..=1 {
        let y = y0 + k as f32 * d;
        l.walker_at(&[[a, y], [a + len, y]], speed, start);
    }
    let d2 = l.u(0.6, 0.9);
    let (speed2, start2) = (l.u(0.9, 1.3), l.u(0.0, 10.0));
    let (ya, yb) = (l.u(-14.0, -8.0), l.u(8.0, 14.0));
    for k in [-0.5f32, 0.5] {
        let x = xc + k * d2;
        l.walker_at(&[[x, yb], [x, ya]], speed2, start2);
    }
    // Two people standing and talking, 0.8 m apart, off the path.
    let (sx, sy) = (l.u(6.0, 14.0), -l.u(3.5, 6.0));
    l.standing([sx, sy], [sx + 0.8, sy]);
    l.standing([sx + 0.8, sy], [sx, sy]);
    // A lone walker on a diagonal.
    let (wx, wy) = (l.u(-15.0, -5.0), l.u(4.0, 8.0));
    let (dx, dy) = (l.u(10.0, 20.0), l.u(4.0, 10.0));
    l.walker(&[[wx, wy], [wx + dx, wy + dy]]);
    // A bicycle rack: 3–6 bikes side by side, 0.7–0.9 m apart, across the main path.
    let (rx, ry) = (l.u(5.0, 15.0), l.u(3.0, 5.0));
    let spacing = l.u(0.7, 0.9);
    for k in 0..l.rng.random_range(3..=6) {
        let x = rx + k as f32 * spacing;
        let yaw = FRAC_PI_2 + l.u(-0.1, 0.1);
        if l.free(x, ry, 0.4) {
            let roll = l.u(-0.05, 0.05);
            let parts = bicycle(x, ry, 0.0, yaw, roll);
            l.prop("bicycle", x, ry, 0.4, parts);
        }
    }
    for (kind, n) in [
        ("tree", l.rng.random_range(6..=10)),
        ("bush", l.rng.random_range(4..=8)),
        ("bench", l.rng.random_range(2..=3)),
        ("bicycle", l.rng.random_range(1..=2)),
        ("lamp-post", l.rng.random_range(2..=4)),
    ] {
        for _ in 0..n {
            l.scatter(kind, [-30.0, 40.0], [-25.0, 25.0]);
        }
    }
    // A building at the far side of the campus.
    let bx = l.u(35.0, 45.0);
    let h = l.u(8.0, 20.0);
    l.furniture
        .push(building([bx, bx + 30.0], [-20.0, 20.0], h));
}

fn car_park(l: &mut Layout) {
    let aisle = l.u(3.0, 3.5); // half the aisle's width
    let length = 4.8;
    let pitch = l.u(2.5, 2.8);
    let (x0, x1) = (-20.0, 45.0);
    let bays = ((x1 - x0) / pitch) as usize;
    // Rows: two back to back on the left of the aisle, two on the right.
    let rows = [
        (aisle + length / 2.0, -FRAC_PI_2),
        (aisle + 1.5 * length + 0.4, FRAC_PI_2),
        (-(aisle + length / 2.0), FRAC_PI_2),
        (-(aisle + 1.5 * length + 0.4), -FRAC_PI_2),
    ];
    // People: two walking along the aisle, one walking into an empty bay to its car,
    // one standing at the aisle end of an empty bay.
    for _ in 0..2 {
        // Clear of the sensor standing in the aisle.
        let y = l.u(1.0, 1.5) * if l.rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let a = l.u(-10.0, 15.0);
        let len = l.u(15.0, 25.0);
        l.walker(&[[a, y], [a + len, y]]);
    }
    let free_bay = l.rng.random_range(4..bays - 4);
    let xb = x0 + free_bay as f32 * pitch;
    l.walker(&[[xb - 4.0, 0.5], [xb, 0.5], [xb, aisle + length - 0.5]]);
    let stand_bay = l.rng.random_range(4..bays - 4);
    let xs = x0 + stand_bay as f32 * pitch;
    l.standing([xs, -(aisle + 0.5)], [xs, 0.0]);
    // Lamp posts in the middle of the back-to-back rows' island every few bays.
    let lamp_every = l.rng.random_range(5..8);
    for (row, &(y, yaw)) in rows.iter().enumerate() {
        for bay in 0..bays {
            let x = x0 + bay as f32 * pitch;
            if (row == 0 && bay == free_bay) || (row == 2 && bay == stand_bay) {
                continue;
            }
            if bay % lamp_every == 2 && (row == 0 || row == 3) {
                let island = if row == 0 {
                    aisle + length + 0.2
                } else {
                    -(aisle + length + 0.2)
                };
                let parts = lamp_post(x, island, 0.0, yaw, &mut l.rng);
                l.prop("lamp-post", x, island, 0.12, parts);
                continue;
            }
            if bay % lamp_every == 2 {
                continue;
            }
            if l.rng.random_bool(0.7) {
                let flip = if l.rng.random_bool(0.8) { 0.0 } else { PI };
                let yaw = yaw + flip + l.u(-0.08, 0.08);
                let y = y + l.u(-0.2, 0.2);
                l.car_at(x, y, yaw);
            }
        }
    }
    // A few trees and bushes round the edge, a building behind.
    for _ in 0..l.rng.random_range(2..=5) {
        l.scatter("tree", [x0, x1], [-20.0, -17.0]);
    }
    for _ in 0..l.rng.random_range(2..=4) {
        l.scatter("bush", [x0, x1], [17.0, 20.0]);
    }
    let bx = l.u(48.0, 55.0);
    let h = l.u(6.0, 15.0);
    l.furniture
        .push(building([bx, bx + 20.0], [-25.0, 25.0], h));
}

fn fence_and_corner(l: &mut Layout) {
    // A building whose corner faces the sensor.
    let (cx, cy) = (l.u(10.0, 18.0), l.u(4.0, 8.0));
    let (w, d, h) = (l.u(15.0, 30.0), l.u(10.0, 20.0), l.u(6.0, 15.0));
    l.furniture.push(building([cx, cx + w], [cy, cy + d], h));
    // A fence along the right.
    let yf = -l.u(3.0, 5.0);
    let fence_end = l.u(25.0, 40.0);
    // A pole (or sign post) next to the path, with someone standing right beside it.
    let (px, py) = (l.u(5.0, 9.0), yf + l.u(2.0, 2.8));
    let beside = l.u(0.3, 0.5);
    l.standing([px + beside, py + 0.1], [px + beside, py + 3.0]);
    // One walking along the fence, one round the building's corner.
    let wy = yf + l.u(0.8, 1.2);
    l.walker(&[[-5.0, wy], [fence_end - 3.0, wy]]);
    let (back, on) = (l.u(6.0, 9.0), l.u(8.0, 14.0));
    l.walker(&[
        [cx - 1.5, cy + back],
        [cx - 1.5, cy - 1.5],
        [cx + on, cy - 1.5],
    ]);
    // Now the props, which keep clear of the paths (but the pole stands right there).
    if l.rng.random_bool(0.5) {
        let (h, r) = (l.u(2.5, 4.0), l.u(0.04, 0.08));
        l.prop("pole", px, py, 0.1, pole(px, py, 0.0, h, r));
    } else {
        let parts = sign_post(px, py, 0.0, FRAC_PI_2, &mut l.rng);
        l.prop("sign-post", px, py, 0.1, parts);
    }
    let parts = fence([-15.0, yf], [fence_end, yf], 0.0, &mut l.rng);
    l.things.push(Thing::Prop("fence", parts));
    // A second fence closing the yard at its far end.
    if l.rng.random_bool(0.5) {
        let parts = fence([fence_end, yf], [fence_end, yf - 12.0], 0.0, &mut l.rng);
        l.things.push(Thing::Prop("fence", parts));
    }
    for _ in 0..l.rng.random_range(3..=5) {
        let (x0, y0) = (cx, cy);
        l.scatter("bush", [x0 - 1.5, x0 + 15.0], [y0 - 1.4, y0 - 0.8]);
    }
    for _ in 0..l.rng.random_range(2..=3) {
        l.scatter("bush", [-10.0, fence_end], [yf + 0.5, yf + 0.9]);
    }
    for _ in 0..l.rng.random_range(1..=3) {
        l.scatter("tree", [-20.0, 5.0], [3.0, 15.0]);
    }
    l.scatter("bench", [-10.0, 5.0], [-1.0, 3.0]);
    l.scatter("bicycle", [0.0, cx - 2.0], [cy - 3.5, cy - 2.0]);
}

fn far_people(l: &mut Layout) {
    // Four or five people, each on a segment whose every point is 13–40 m away.
    let n = l.rng.random_range(4..=5);
    let mut placed = 0;
    while placed < n {
        let bearing = l.u(-PI, PI);
        let range = l.u(15.0, 37.0);
        let (c, s) = (bearing.cos(), bearing.sin());
        let (mid, along) = ([range * c, range * s], l.u(-PI, PI));
        let half = l.u(2.0, 5.0);
        let a = [mid[0] + half * along.cos(), mid[1] + half * along.sin()];
        let b = [mid[0] - half * along.cos(), mid[1] - half * along.sin()];
        let ok = |p: [f32; 2]| (13.0..=40.0).contains(&p[0].hypot(p[1]));
        if !(ok(a) && ok(b) && segment_distance([0.0, 0.0], a, b) >= 13.0) {
            continue;
        }
        if placed == 0 {
            l.standing(mid, [0.0, 0.0]);
        } else {
            l.walker(&[a, b]);
        }
        placed += 1;
    }
    // Poles, lamp posts, sign posts and trees at the same ranges.
    let ring = |l: &mut Layout| {
        let (bearing, range) = (l.u(-PI, PI), l.u(10.0, 40.0));
        (range * bearing.cos(), range * bearing.sin())
    };
    for (kind, n) in [
        ("pole", l.rng.random_range(4..=6)),
        ("tree", l.rng.random_range(4..=6)),
        ("lamp-post", l.rng.random_range(2..=3)),
        ("sign-post", l.rng.random_range(2..=3)),
        ("bush", l.rng.random_range(1..=3)),
    ] {
        for _ in 0..n {
            let (x, y) = ring(l);
            l.scatter(kind, [x - 0.5, x + 0.5], [y - 0.5, y + 0.5]);
        }
    }
}
