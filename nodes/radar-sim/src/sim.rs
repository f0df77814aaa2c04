//! The simulator: a scenario (or the whole catalogue) rendered frame by frame into a
//! `PointCloud` and its `GroundTruth`. A frame is a pure function of (config, scenario,
//! frame index): its random numbers come from a generator seeded by all three. With
//! `randomize` on, each scenario has its own radar (see [`crate::randomize`]), sampled
//! from (seed, scenario index) alone.

use crate::body::{DRONES, WALKERS};
use crate::randomize::{Randomization, RandomizeConfig};
use crate::scenario::{self, ObjectKind, Scenario};
use crate::sensor::{Labelled, Radar, RadarConfig, Reflector, hall_reflectors};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use runtime_sdk::schemas::{Class, GroundTruth, PointCloud, TruthObject};
use runtime_sdk::truth::simulated_frame;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// A scenario name (`above-p2-circle-slow`), an index (0–219), `paper` (all 210 in
    /// order) or `all` (the 210 and the 10 multi-object scenes).
    pub scenario: String,
    /// Frames per scenario.
    pub frames: u64,
    pub frame_rate_hz: f32,
    pub seed: u64,
    pub frame_id: String,
    /// Show a progress bar on the terminal (long dataset runs).
    pub progress: bool,
    pub radar: RadarConfig,
    /// Domain randomisation: per scenario a radar drawn from these ranges; `None` (the
    /// default, or `randomize: null`) renders every scenario with `radar` as it is.
    pub randomize: Option<RandomizeConfig>,
    /// Print each scenario's sampled radar to stderr when the scenario starts.
    pub log_randomization: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            scenario: "front-p2-diagonal-up-slow".into(),
            frames: 360,
            frame_rate_hz: 20.0,
            seed: 1,
            frame_id: "radar".into(),
            progress: false,
            radar: RadarConfig::default(),
            randomize: None,
            log_randomization: false,
        }
    }
}

impl SimConfig {
    /// The scenarios this config plays, in order.
    pub fn scenarios(&self) -> Result<Vec<Scenario>, String> {
        match self.scenario.as_str() {
            "paper" => Ok((0..scenario::N_PAPER)
                .filter_map(scenario::by_index)
                .collect()),
            "all" => Ok(scenario::all().collect()),
            one => scenario::find(one)
                .map(|s| vec![s])
                .map_err(|e| format!("config.scenario: {e}")),
        }
    }

    pub fn check(&self) -> Result<(), String> {
        self.scenarios()?;
        if self.frames == 0 {
            return Err("config.frames: must be at least 1 (frames per scenario)".into());
        }
        if !(self.frame_rate_hz.is_finite() && self.frame_rate_hz > 0.0) {
            return Err(format!(
                "config.frame_rate_hz: must be positive, got {}",
                self.frame_rate_hz
            ));
        }
        self.radar.check()?;
        if let Some(r) = &self.randomize {
            r.check()?;
        }
        Ok(())
    }
}

/// One simulated frame.
pub struct Frame {
    pub cloud: PointCloud,
    pub truth: GroundTruth,
}

pub struct Simulator {
    config: SimConfig,
    scenarios: Vec<Scenario>,
    /// Per scenario of `scenarios`: its radar (randomised or not), the values it was
    /// drawn with and the hall's static reflectors.
    radars: Vec<ScenarioRadar>,
}

struct ScenarioRadar {
    radar: Radar,
    randomization: Randomization,
    reflectors: Vec<Reflector>,
}

pub(crate) fn mix(a: u64, b: u64) -> u64 {
    // splitmix64 of a combination: decorrelates neighbouring seeds and frames.
    let mut z = a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_add(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Simulator {
    pub fn new(config: SimConfig) -> Result<Simulator, String> {
        config.check()?;
        let scenarios = config.scenarios()?;
        let radars = scenarios
            .iter()
            .map(|s| {
                let randomization = crate::randomize::sampled(&config, s.index);
                let radar = Radar::randomized(&config.radar, &randomization);
                // The hall is a pure function of (seed, scenario); with `clutter` randomised
                // it holds more or fewer reflectors.
                let mut rng =
                    ChaCha8Rng::seed_from_u64(mix(config.seed, 1_000_000 + s.index as u64));
                let reflectors = hall_reflectors(&radar.config, &mut rng);
                ScenarioRadar {
                    radar,
                    randomization,
                    reflectors,
                }
            })
            .collect();
        Ok(Simulator {
            config,
            scenarios,
            radars,
        })
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The radar values the `position`-th scenario of this run (not its catalogue index)
    /// is rendered with: see [`crate::randomize::sampled`].
    pub fn randomization(&self, position: usize) -> Option<&Randomization> {
        self.radars.get(position).map(|r| &r.randomization)
    }

    pub fn total_frames(&self) -> u64 {
        self.scenarios.len() as u64 * self.config.frames
    }

    pub fn scenarios(&self) -> &[Scenario] {
        &self.scenarios
    }

    /// Frame `seq` of the whole run (scenarios back to back); `None` past the end.
    pub fn frame(&self, seq: u64) -> Option<Frame> {
        let per = self.config.frames;
        let position = (seq / per) as usize;
        let scenario = self.scenarios.get(position)?;
        Some(self.render_with(scenario, &self.radars[position], seq % per, seq))
    }

    /// Frame `k` of `scenario`, numbered `seq` in the output.
    pub fn render(&self, scenario: &Scenario, k: u64, seq: u64) -> Frame {
        match self
            .scenarios
            .iter()
            .position(|s| s.index == scenario.index)
        {
            Some(position) => self.render_with(scenario, &self.radars[position], k, seq),
            None => {
                // A scenario outside this run: its radar as `frame` would build it.
                let randomization = crate::randomize::sampled(&self.config, scenario.index);
                let radar = Radar::randomized(&self.config.radar, &randomization);
                let mut rng = ChaCha8Rng::seed_from_u64(mix(
                    self.config.seed,
                    1_000_000 + scenario.index as u64,
                ));
                let reflectors = hall_reflectors(&radar.config, &mut rng);
                self.render_with(
                    scenario,
                    &ScenarioRadar {
                        radar,
                        randomization,
                        reflectors,
                    },
                    k,
                    seq,
                )
            }
        }
    }

    fn render_with(&self, scenario: &Scenario, sr: &ScenarioRadar, k: u64, seq: u64) -> Frame {
        let c = &self.config;
        let density = sr.randomization.density;
        let t = k as f32 / c.frame_rate_hz;
        let mut rng = ChaCha8Rng::seed_from_u64(mix(mix(c.seed, scenario.index as u64), k));
        let mut scatterers = Vec::new();
        let mut objects = Vec::new();
        for (i, obj) in scenario.objects.iter().enumerate() {
            let id = i as i32 + 1;
            let (ground, vel) = obj.path.at(t);
            let truth = match obj.kind {
                ObjectKind::Walker(w) => {
                    let walker = WALKERS[w];
                    let phase0 =
                        (scenario.index as f32 * 0.71 + i as f32 * 1.9) % std::f32::consts::TAU;
                    for s in walker.scatterers(t, ground, vel, phase0, density, &mut rng) {
                        scatterers.push(Labelled { s, label: id });
                    }
                    let build = walker.build;
                    TruthObject {
                        id: id as u32,
                        class: Class::Human,
                        position: [ground[0], ground[1], walker.height * 0.55],
                        velocity: [vel[0], vel[1], 0.0],
                        extent: [0.45 * build, 0.35 * build, walker.height],
                    }
                }
                ObjectKind::Drone(d, altitude) => {
                    let drone = DRONES[d];
                    let z = match obj.above_walker {
                        Some((w, gap)) => WALKERS[w].top() + gap + 0.03,
                        None => altitude,
                    };
                    let centre = [ground[0], ground[1], z];
                    let v3 = [vel[0], vel[1], 0.0];
                    for s in drone.scatterers(t, centre, v3, density, &mut rng) {
                        scatterers.push(Labelled { s, label: id });
                    }
                    TruthObject {
                        id: id as u32,
                        class: Class::Drone,
                        position: centre,
                        velocity: v3,
                        extent: [drone.span, drone.span, 0.06],
                    }
                }
            };
            objects.push(truth);
        }
        let (points, labels) = sr.radar.observe(&scatterers, &sr.reflectors, &mut rng);
        let (cloud, truth) = simulated_frame(
            seq,
            c.frame_rate_hz,
            &c.frame_id,
            scenario.name.clone(),
            points,
            objects,
            labels,
        );
        Frame { cloud, truth }
    }
}
