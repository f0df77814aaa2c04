//! The scenario catalogue, in order of difficulty: one person in the open first, then
//! crossings, carts, person-sized static things beside people, standing people, groups,
//! occluders and crowds. Positions are in the room frame of [`crate::scene`] (the
//! sensor at the origin, the default room x ∈ [−3, 17], y ∈ [−6, 6]).

use crate::body::{MoverKind, Part, StaticKind};
use crate::geometry::{Shape, Vec3};
use crate::path::Path;
use crate::scene::FURNITURE_REFLECTIVITY;

/// One object of a scene; each gets a truth id (1, 2, … in this order).
#[derive(Clone, Debug, PartialEq)]
pub enum Thing {
    Person(Path),
    Mover(MoverKind, Path),
    /// Position on the floor and yaw (rad).
    Static(StaticKind, [f32; 2], f32),
    /// A static outdoor thing (its kind, e.g. `tree`, and its shapes, already placed and
    /// standing on its own base): see [`crate::outdoor`].
    Prop(&'static str, Vec<Part>),
}

/// A raised sidewalk: a slab from the ground up to `height` (m) over x0..x1, y0..y1,
/// labelled −1; people, movers and room statics on it stand `height` higher.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kerb {
    pub x: [f32; 2],
    pub y: [f32; 2],
    pub height: f32,
}

pub const KERB_REFLECTIVITY: f32 = 0.3;

impl Kerb {
    pub fn contains(&self, xy: [f32; 2]) -> bool {
        (self.x[0]..=self.x[1]).contains(&xy[0]) && (self.y[0]..=self.y[1]).contains(&xy[1])
    }

    pub fn part(&self) -> Part {
        Part {
            shape: Shape::Box {
                centre: Vec3::new(
                    (self.x[0] + self.x[1]) / 2.0,
                    (self.y[0] + self.y[1]) / 2.0,
                    self.height / 2.0,
                ),
                half: Vec3::new(
                    (self.x[1] - self.x[0]) / 2.0,
                    (self.y[1] - self.y[0]) / 2.0,
                    self.height / 2.0,
                ),
                yaw: 0.0,
            },
            reflectivity: KERB_REFLECTIVITY,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub summary: &'static str,
    pub things: Vec<Thing>,
    /// Furniture of this scene on top of the standard room's (labelled −1); outdoors the
    /// buildings.
    pub furniture: Vec<Part>,
    /// Outdoors: no room walls and no standard furniture.
    pub outdoor: bool,
    /// Raised sidewalks (outdoors).
    pub kerbs: Vec<Kerb>,
}

impl Scenario {
    /// Height of the walking surface at `xy`: a kerb's height on a sidewalk, else 0.
    pub fn step_height(&self, xy: [f32; 2]) -> f32 {
        self.kerbs
            .iter()
            .filter(|k| k.contains(xy))
            .map(|k| k.height)
            .fold(0.0, f32::max)
    }
}

fn person(points: &[[f32; 2]], speed: f32, start: f32) -> Thing {
    Thing::Person(Path::ping_pong(points, speed, start))
}

fn person_loop(points: &[[f32; 2]], speed: f32, start: f32) -> Thing {
    Thing::Person(Path::looped(points, speed, start))
}

fn standing(at: [f32; 2], facing: [f32; 2]) -> Thing {
    // A zero-speed path: stands at its first point, facing its second.
    Thing::Person(Path::ping_pong(&[at, facing], 0.0, 0.0))
}

fn shelf(x: f32, y: f32, hx: f32, hy: f32, height: f32) -> Part {
    Part {
        shape: Shape::Box {
            centre: Vec3::new(x, y, height / 2.0),
            half: Vec3::new(hx, hy, height / 2.0),
            yaw: 0.0,
        },
        reflectivity: FURNITURE_REFLECTIVITY,
    }
}

use StaticKind::{CoatRack, Pole, TallBox};

/// Every scenario, easiest first.
pub fn all() -> Vec<Scenario> {
    let s = |name, summary, things, furniture| Scenario {
        name,
        summary,
        things,
        furniture,
        outdoor: false,
        kerbs: vec![],
    };
    vec![
        s(
            "person-crossing",
            "one person walks across the view at 6 m",
            vec![person(&[[6.0, -4.5], [6.0, 4.5]], 1.2, 0.0)],
            vec![],
        ),
        s(
            "person-approach",
            "one person walks towards the robot and away (2–14 m)",
            vec![person(&[[14.0, 0.8], [2.0, 0.8]], 1.0, 0.0)],
            vec![],
        ),
        s(
            "person-loop",
            "one person walks a 7 m × 6 m rectangle: four turns per lap",
            vec![person_loop(
                &[[3.0, -3.0], [10.0, -3.0], [10.0, 3.0], [3.0, 3.0]],
                1.3,
                0.0,
            )],
            vec![],
        ),
        s(
            "person-far",
            "one person at 13–16 m: few rings reach them",
            vec![person(&[[12.5, -4.5], [15.5, 2.0]], 1.1, 0.0)],
            vec![],
        ),
        s(
            "person-close",
            "one person passing 1.2 m from the sensor: the head is above the top laser",
            vec![person(&[[1.2, -2.5], [1.2, 2.5]], 0.9, 0.0)],
            vec![],
        ),
        s(
            "two-crossing",
            "two people on crossing paths, one occluding the other as they pass",
            vec![
                person(&[[7.0, -4.5], [7.0, 4.5]], 1.3, 0.0),
                person(&[[3.0, -0.5], [13.0, -0.5]], 1.0, 2.0),
            ],
            vec![],
        ),
        s(
            "person-and-cart",
            "a person and a pushed cart on separate paths",
            vec![
                person(&[[4.0, -4.0], [4.0, 4.0]], 1.2, 0.0),
                Thing::Mover(
                    MoverKind::Cart,
                    Path::ping_pong(&[[12.0, 3.0], [6.0, -3.0]], 1.0, 0.0),
                ),
            ],
            vec![],
        ),
        s(
            "person-near-pole",
            "a person walks past a pole and a coat rack within half a metre",
            vec![
                Thing::Static(Pole, [6.0, 1.0], 0.0),
                Thing::Static(CoatRack, [8.0, -1.0], 0.6),
                person(&[[4.5, 0.55], [10.5, -0.5]], 1.0, 0.0),
            ],
            vec![],
        ),
        s(
            "hard-negatives",
            "poles, coat racks and tall boxes around one walking person",
            vec![
                Thing::Static(Pole, [5.0, -2.0], 0.0),
                Thing::Static(CoatRack, [7.0, 2.5], 1.2),
                Thing::Static(TallBox, [9.0, -1.2], 0.3),
                Thing::Static(Pole, [12.0, 1.5], 0.0),
                Thing::Static(CoatRack, [3.5, 3.5], 0.2),
                Thing::Static(TallBox, [13.5, -3.0], -0.4),
                person(&[[3.0, 0.5], [13.0, 0.5]], 1.1, 0.0),
            ],
            vec![],
        ),
        s(
            "person-standing",
            "a person standing still between a tall box and a pole",
            vec![
                standing([6.0, 1.5], [0.0, 1.5]),
                Thing::Static(TallBox, [6.0, -0.3], 0.0),
                Thing::Static(Pole, [7.5, 0.4], 0.0),
            ],
            vec![],
        ),
        s(
            "group-of-three",
            "three people walking side by side 0.7 m apart: their clouds touch",
            vec![
                person(&[[3.0, -0.7], [13.0, -0.7]], 1.1, 0.0),
                person(&[[3.0, 0.0], [13.0, 0.0]], 1.1, 0.3),
                person(&[[3.0, 0.7], [13.0, 0.7]], 1.1, 0.1),
            ],
            vec![],
        ),
        s(
            "person-behind-shelf",
            "a person walks behind a 1.8 m shelf and disappears for a while",
            vec![person(&[[9.0, -4.0], [9.0, 4.0]], 1.2, 0.0)],
            vec![shelf(7.0, 0.0, 0.2, 1.0, 1.8)],
        ),
        s(
            "carts-and-crates",
            "a cart on a loop round a rolling crate, a person walking past both",
            vec![
                Thing::Mover(
                    MoverKind::Cart,
                    Path::looped(
                        &[[4.0, -3.0], [12.0, -3.0], [12.0, 3.0], [4.0, 3.0]],
                        1.2,
                        0.0,
                    ),
                ),
                Thing::Mover(
                    MoverKind::Crate,
                    Path::ping_pong(&[[8.0, -2.2], [8.0, 2.2]], 0.9, 0.0),
                ),
                person(&[[3.0, -4.6], [14.0, -4.6]], 1.4, 0.0),
            ],
            vec![],
        ),
        s(
            "standing-beside-negatives",
            "two people standing next to a coat rack and a tall box, a third walking between",
            vec![
                standing([5.0, -1.0], [0.0, -1.0]),
                Thing::Static(CoatRack, [5.0, -1.65], 0.0),
                standing([9.0, 2.0], [9.0, 0.0]),
                Thing::Static(TallBox, [9.0, 2.75], 0.0),
                person(&[[3.0, 0.6], [12.0, 0.6]], 1.5, 0.0),
            ],
            vec![],
        ),
        s(
            "crowd",
            "five people in both directions, a cart, poles and a coat rack in a busy room",
            vec![
                person(&[[3.0, -2.0], [14.0, -2.0]], 1.2, 0.0),
                person(&[[14.0, -1.2], [3.0, -1.2]], 1.0, 1.0),
                person_loop(
                    &[[4.0, 1.0], [11.0, 1.0], [11.0, 4.0], [4.0, 4.0]],
                    1.4,
                    0.0,
                ),
                person(&[[7.5, -4.5], [7.5, 4.5]], 1.6, 3.0),
                person(&[[2.5, 3.0], [12.0, -4.0]], 0.8, 0.0),
                Thing::Mover(
                    MoverKind::Cart,
                    Path::ping_pong(&[[15.0, -4.5], [15.0, 2.0]], 0.9, 0.0),
                ),
                Thing::Static(Pole, [6.0, 0.0], 0.0),
                Thing::Static(Pole, [10.0, -3.0], 0.0),
                Thing::Static(CoatRack, [9.0, 2.5], 0.4),
            ],
            vec![],
        ),
    ]
}

/// The room scenarios (`all`) and then the outdoor ones (`outdoor`), laid out for `seed`.
pub fn catalogue(seed: u64) -> Vec<Scenario> {
    let mut scenarios = all();
    let first = scenarios.len();
    scenarios.extend(crate::outdoor::all(seed, first));
    scenarios
}

/// Names of the room scenarios (`all`) in catalogue order; the outdoor ones follow them
/// in the catalogue ([`crate::outdoor::NAMES`]).
pub fn names() -> Vec<&'static str> {
    all().iter().map(|s| s.name).collect()
}

/// Every name in catalogue order: rooms, then outdoor.
pub fn catalogue_names() -> Vec<&'static str> {
    names()
        .into_iter()
        .chain(crate::outdoor::NAMES.iter().copied())
        .collect()
}

/// A scenario by name or catalogue index, outdoor ones laid out for `seed`.
pub fn find(key: &str, seed: u64) -> Result<(usize, Scenario), String> {
    let scenarios = catalogue(seed);
    let found = match key.parse::<usize>() {
        Ok(i) => scenarios.into_iter().enumerate().nth(i),
        Err(_) => scenarios
            .into_iter()
            .enumerate()
            .find(|(_, s)| s.name == key),
    };
    found.ok_or_else(|| {
        format!(
            "unknown scenario `{key}`; expected `all`, `outdoor`, an index 0–{} or one of: {}",
            catalogue_names().len() - 1,
            catalogue_names().join(", ")
        )
    })
}
