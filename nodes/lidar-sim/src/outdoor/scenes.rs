//! The six outdoor layouts (`NAMES` order) and the street they share.

use super::layout::{Layout, segment_distance};
use super::shapes::{bicycle, building, fence, lamp_post, pole, sign_post};
use crate::scenario::{Kerb, Thing};
use rand::Rng;
use std::f32::consts::{FRAC_PI_2, PI};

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

pub(super) fn street_walkers(l: &mut Layout) {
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

pub(super) fn street_crossing(l: &mut Layout) {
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

pub(super) fn campus(l: &mut Layout) {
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

pub(super) fn car_park(l: &mut Layout) {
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

pub(super) fn fence_and_corner(l: &mut Layout) {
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

pub(super) fn far_people(l: &mut Layout) {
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
