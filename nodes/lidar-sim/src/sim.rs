//! The simulator: each frame builds the scene at its time (people mid-stride, carts on
//! their way), scans it and writes the truth. A frame is a pure function of (config,
//! scenario, frame index): its random numbers come from a generator seeded by all three,
//! and the scenario's fixed draws (people's sizes, floor bumps) by (seed, scenario).

use crate::body::{Part, Person};
use crate::config::LidarSimConfig;
use crate::geometry::Aabb;
use crate::scan::{Labelled, Lidar, World};
use crate::scenario::{Scenario, Thing};
use crate::scene::{Ground, Room, standard_furniture};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime_sdk::schemas::{Class, GroundTruth, PointCloud, TruthObject};
use runtime_sdk::truth::simulated_frame;
use std::f32::consts::PI;

/// One simulated frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub cloud: PointCloud,
    pub truth: GroundTruth,
}

pub struct Simulator {
    config: LidarSimConfig,
    scenarios: Vec<(usize, Scenario)>,
    lidar: Lidar,
    room: Room,
}

/// splitmix64 of a combination: decorrelates neighbouring seeds, scenarios and frames.
pub(crate) fn mix(a: u64, b: u64) -> u64 {
    let mut z = a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_add(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Stream numbers under one (seed, scenario), above any frame index (`frames` <= 2^32),
/// so the fixed draws and the frames never share a generator.
const PEOPLE: u64 = 1 << 40;
const FLOOR: u64 = 1 << 41;

impl Simulator {
    pub fn new(config: LidarSimConfig) -> Result<Simulator, String> {
        config.validate()?;
        let scenarios = config.scenarios()?;
        let lidar = Lidar::new(&config);
        let room = Room::new(config.room_length, config.room_width, config.wall_height);
        Ok(Simulator {
            config,
            scenarios,
            lidar,
            room,
        })
    }

    pub fn config(&self) -> &LidarSimConfig {
        &self.config
    }

    pub fn lidar(&self) -> &Lidar {
        &self.lidar
    }

    pub fn scenarios(&self) -> &[(usize, Scenario)] {
        &self.scenarios
    }

    pub fn total_frames(&self) -> u64 {
        self.scenarios.len() as u64 * self.config.frames
    }

    /// Frame `seq` of the whole run (scenarios back to back); `None` past the end.
    pub fn frame(&self, seq: u64) -> Option<Frame> {
        let (index, scenario) = self
            .scenarios
            .get(usize::try_from(seq / self.config.frames).ok()?)?;
        Some(self.render(*index, scenario, seq % self.config.frames, seq))
    }

    /// The floor of scenario `index`: tilt from the config, bumps drawn from the seed.
    pub fn ground(&self, index: usize) -> Ground {
        let mut rng = ChaCha8Rng::seed_from_u64(mix(mix(self.config.seed, index as u64), FLOOR));
        let mut wave = || {
            let wavelength = rng.random_range(0.7f32..3.0);
            let direction = rng.random_range(0.0..2.0 * PI);
            let k = 2.0 * PI / wavelength;
            (
                k * direction.cos(),
                k * direction.sin(),
                rng.random_range(0.0..2.0 * PI),
            )
        };
        Ground {
            tilt_rad: self.config.ground_tilt_deg.to_radians(),
            roughness: self.config.ground_roughness,
            waves: [wave(), wave(), wave()],
        }
    }

    /// The people of scenario `index`, one per thing (only the `Person` things use theirs):
    /// sizes and clothes vary with the seed.
    fn people(&self, index: usize, n: usize) -> Vec<Person> {
        let mut rng = ChaCha8Rng::seed_from_u64(mix(mix(self.config.seed, index as u64), PEOPLE));
        (0..n)
            .map(|_| Person {
                height: rng.random_range(1.5..=1.95),
                build: rng.random_range(0.9..=1.1),
                clothing: rng.random_range(0.1..=0.6),
                gait_phase: rng.random_range(0.0..2.0 * PI),
            })
            .collect()
    }

    /// Frame `k` of `scenario` (catalogue index `index`), numbered `seq` in the output.
    pub fn render(&self, index: usize, scenario: &Scenario, k: u64, seq: u64) -> Frame {
        let t = k as f32 / self.config.frame_rate_hz;
        let people = self.people(index, scenario.things.len());
        // Outdoors there is no room: no walls, no standard furniture; raised sidewalks
        // are background boxes, and whatever stands on one is lifted by its height.
        let room_furniture = if scenario.outdoor {
            Vec::new()
        } else {
            standard_furniture()
        };
        let mut parts: Vec<Labelled> = room_furniture
            .into_iter()
            .chain(scenario.furniture.iter().copied())
            .chain(scenario.kerbs.iter().map(|k| k.part()))
            .map(|part| Labelled { part, label: -1 })
            .collect();
        let mut objects = Vec::with_capacity(scenario.things.len());
        for (i, thing) in scenario.things.iter().enumerate() {
            let id = i as u32 + 1;
            let lift = |mut body: Vec<Part>, xy: [f32; 2]| {
                let dz = scenario.step_height(xy);
                if dz != 0.0 {
                    for p in &mut body {
                        p.shape = p.shape.lifted(dz);
                    }
                }
                body
            };
            let (class, body, velocity): (Class, Vec<Part>, [f32; 2]) = match thing {
                Thing::Person(path) => {
                    let pose = path.at(t);
                    let body = lift(people[i].parts(&pose), pose.xy);
                    (Class::Human, body, pose.velocity)
                }
                Thing::Mover(kind, path) => {
                    let pose = path.at(t);
                    (
                        Class::NonHuman,
                        lift(kind.parts(&pose), pose.xy),
                        pose.velocity,
                    )
                }
                Thing::Static(kind, at, yaw) => (
                    Class::NonHuman,
                    lift(kind.parts(*at, *yaw), *at),
                    [0.0, 0.0],
                ),
                // Built on their own base height (see `outdoor`).
                Thing::Prop(_, body) => (Class::NonHuman, body.clone(), [0.0, 0.0]),
            };
            // The truth box is the exact bounds of this frame's shapes (a stride widens it).
            let bounds = body
                .iter()
                .fold(Aabb::empty(), |acc, p| acc.union(&p.shape.aabb()));
            let (c, size) = (bounds.centre(), bounds.size());
            objects.push(TruthObject {
                id,
                class,
                position: [c.x, c.y, c.z],
                velocity: [velocity[0], velocity[1], 0.0],
                extent: [size.x, size.y, size.z],
            });
            parts.extend(body.into_iter().map(|part| Labelled {
                part,
                label: id as i32,
            }));
        }
        let ground = self.ground(index);
        let world = World {
            ground: &ground,
            room: (!scenario.outdoor).then_some(&self.room),
            parts: &parts,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(mix(mix(self.config.seed, index as u64), k));
        let (points, point_labels) = self.lidar.scan(&world, &mut rng);
        let (cloud, truth) = simulated_frame(
            seq,
            self.config.frame_rate_hz,
            &self.config.frame_id,
            scenario.name.to_string(),
            points,
            objects,
            point_labels,
        );
        Frame { cloud, truth }
    }
}
