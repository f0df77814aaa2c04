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

use crate::scenario::Scenario;
use crate::sim::mix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod layout;
mod scenes;
mod shapes;

use layout::Layout;
use scenes::{campus, car_park, far_people, fence_and_corner, street_crossing, street_walkers};
pub use shapes::{bench, bicycle, bush, car, fence, lamp_post, pole, sign_post, tree};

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
