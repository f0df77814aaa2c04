//! The seeded benchmark frame (feature `scenes`): a 40 m × 40 m ground plane sampled
//! densest near the sensor (density ∝ 1/range, as a spinning LiDAR's rings), three walls,
//! ten person-sized cylinders and uniform clutter — 120,000 points.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use runtime_sdk::schemas::Point;

/// What generated each point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Ground,
    Wall,
    /// Person 0..10.
    Person(u8),
    Clutter,
}

pub struct Frame {
    pub points: Vec<Point>,
    pub parts: Vec<Part>,
}

pub const GROUND_POINTS: usize = 84_000;
pub const WALL_POINTS: usize = 8_000; // per wall, 3 walls
pub const PEOPLE: usize = 10;
pub const PERSON_POINTS: usize = 800;
pub const CLUTTER_POINTS: usize = 4_000;
/// 120,000.
pub const FRAME_POINTS: usize =
    GROUND_POINTS + 3 * WALL_POINTS + PEOPLE * PERSON_POINTS + CLUTTER_POINTS;

/// Walls as (start x, y), (end x, y): 3 m tall, vertical.
const WALLS: [([f32; 2], [f32; 2]); 3] = [
    ([15.0, -15.0], [15.0, 5.0]),
    ([-10.0, -18.0], [10.0, -18.0]),
    ([-18.0, 5.0], [-8.0, 15.0]),
];
const WALL_HEIGHT: f32 = 3.0;
const PERSON_RADIUS: f32 = 0.25;
const PERSON_HEIGHT: f32 = 1.75;

struct Builder {
    rng: ChaCha8Rng,
    noise: Normal<f32>,
    frame: Frame,
}

impl Builder {
    fn push(&mut self, x: f32, y: f32, z: f32, part: Part) {
        let [dx, dy, dz] = [0; 3].map(|_| self.noise.sample(&mut self.rng));
        let power = self.rng.random::<f32>();
        self.frame.points.push(Point {
            x: x + dx,
            y: y + dy,
            z: z + dz,
            v: 0.0,
            power,
        });
        self.frame.parts.push(part);
    }
}

pub fn bench_frame(seed: u64) -> Frame {
    let frame = Frame {
        points: Vec::with_capacity(FRAME_POINTS),
        parts: Vec::with_capacity(FRAME_POINTS),
    };
    let noise = Normal::new(0.0, 0.02).expect("a valid standard deviation");
    let mut b = Builder {
        rng: ChaCha8Rng::seed_from_u64(seed),
        noise,
        frame,
    };
    while b.frame.points.len() < GROUND_POINTS {
        let range = 1.0 + 27.0 * b.rng.random::<f32>();
        let angle = std::f32::consts::TAU * b.rng.random::<f32>();
        let (x, y) = (range * angle.cos(), range * angle.sin());
        if x.abs() <= 20.0 && y.abs() <= 20.0 {
            b.push(x, y, 0.0, Part::Ground);
        }
    }
    for (start, end) in WALLS {
        for _ in 0..WALL_POINTS {
            let (t, z) = (b.rng.random::<f32>(), WALL_HEIGHT * b.rng.random::<f32>());
            b.push(
                start[0] + t * (end[0] - start[0]),
                start[1] + t * (end[1] - start[1]),
                z,
                Part::Wall,
            );
        }
    }
    for person in 0..PEOPLE {
        // On a 5 × 2 grid 4 m apart, jittered: apart from each other and from the walls.
        let cx = -8.0 + 4.0 * (person % 5) as f32 + b.rng.random_range(-1.0..1.0);
        let cy = -4.0 + 6.0 * (person / 5) as f32 + b.rng.random_range(-1.0..1.0);
        for _ in 0..PERSON_POINTS {
            let angle = std::f32::consts::TAU * b.rng.random::<f32>();
            let z = 0.2 + (PERSON_HEIGHT - 0.2) * b.rng.random::<f32>();
            b.push(
                cx + PERSON_RADIUS * angle.cos(),
                cy + PERSON_RADIUS * angle.sin(),
                z,
                Part::Person(person as u8),
            );
        }
    }
    for _ in 0..CLUTTER_POINTS {
        let [x, y] = [0; 2].map(|_| b.rng.random_range(-20.0..20.0));
        let z = b.rng.random_range(0.3..4.0);
        b.push(x, y, z, Part::Clutter);
    }
    b.frame
}

/// KITTI's velodyne `.bin` layout: little-endian f32 x, y, z, intensity per point.
pub fn to_kitti_bin(points: &[Point]) -> Vec<u8> {
    points
        .iter()
        .flat_map(|p| [p.x, p.y, p.z, p.power])
        .flat_map(f32::to_le_bytes)
        .collect()
}
