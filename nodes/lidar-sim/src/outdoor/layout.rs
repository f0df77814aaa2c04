//! A scene being laid out: its things, kerbs and the footprints and paths placing keeps clear of.

use super::shapes::{bench, bicycle, bush, car, lamp_post, pole, sign_post, tree};
use crate::body::Part;
use crate::path::Path;
use crate::scenario::{Kerb, Thing};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f32::consts::PI;

pub(super) struct Layout {
    pub(super) rng: ChaCha8Rng,
    pub(super) things: Vec<Thing>,
    pub(super) furniture: Vec<Part>,
    pub(super) kerbs: Vec<Kerb>,
    /// Footprints of placed props (x, y, r), so props do not overlap.
    pub(super) taken: Vec<(f32, f32, f32)>,
    /// People's path segments, kept clear of props.
    pub(super) paths: Vec<([f32; 2], [f32; 2])>,
}

pub(super) fn segment_distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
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
    pub(super) fn u(&mut self, lo: f32, hi: f32) -> f32 {
        self.rng.random_range(lo..hi)
    }

    /// Whether a prop of footprint radius `r` at (x, y) keeps clear of the others, of
    /// people's paths (0.6 m) and of the sensor (1.5 m).
    pub(super) fn free(&self, x: f32, y: f32, r: f32) -> bool {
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

    pub(super) fn prop(&mut self, kind: &'static str, x: f32, y: f32, r: f32, parts: Vec<Part>) {
        self.taken.push((x, y, r));
        self.things.push(Thing::Prop(kind, parts));
    }

    /// A person walking back and forth along `points` (speed 0.9–1.5 m/s).
    pub(super) fn walker(&mut self, points: &[[f32; 2]]) {
        let speed = self.u(0.9, 1.5);
        let start = self.u(0.0, 10.0);
        self.walker_at(points, speed, start);
    }

    pub(super) fn walker_at(&mut self, points: &[[f32; 2]], speed: f32, start: f32) {
        for w in points.windows(2) {
            self.paths.push((w[0], w[1]));
        }
        self.things
            .push(Thing::Person(Path::ping_pong(points, speed, start)));
    }

    pub(super) fn standing(&mut self, at: [f32; 2], facing: [f32; 2]) {
        self.paths.push((at, at));
        self.things
            .push(Thing::Person(Path::ping_pong(&[at, facing], 0.0, 0.0)));
    }

    /// One of the street's vertical negatives at (x, y) on height `base`, the lamp arm
    /// and sign face towards `yaw`; tries nearby spots if taken.
    pub(super) fn street_prop(&mut self, x: f32, y: f32, base: f32, yaw: f32) {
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

    pub(super) fn car_at(&mut self, x: f32, y: f32, yaw: f32) {
        // Props keep clear of a car's sides (half its width); cars are laid in rows.
        let (parts, _length) = car(x, y, yaw, &mut self.rng);
        self.prop("car", x, y, 0.9, parts);
    }

    /// Some prop among `kinds` somewhere in the box (x0..x1, y0..y1), if a free spot turns
    /// up in a few tries.
    pub(super) fn scatter(&mut self, kind: &'static str, x: [f32; 2], y: [f32; 2]) {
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
