//! Domain randomisation: per scenario, a different radar — mounting height and tilt, power
//! units, point density, angle noise, clutter, multipath, a wrongly declared height — so a
//! classifier trained on the simulator has seen more than one sensor.
//!
//! Each configured range `[min, max]` gives one value per scenario, drawn once (a real
//! recording has one pose and one board), deterministically from (seed, scenario index):
//! a frame stays a pure function of (config, scenario, frame index). Additive quantities
//! (height, pitch, power offset, height error) are uniform in their range; multiplicative
//! ones (power scale, density, angle noise, clutter, multipath) are log-uniform, so ×0.5
//! and ×2 are equally likely and the median of [0.3, 3] is ×0.95, not ×1.65. Every key has
//! its own random stream: adding or removing one key does not change the others' values.

use crate::sensor::RadarConfig;
use crate::sim::{SimConfig, mix};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The `randomize:` block: a `[min, max]` range per quantity; a missing key keeps the
/// `radar.*` value (or the neutral ×1 / +0).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomizeConfig {
    /// Mounting height above the floor, m (replaces `radar.height`).
    pub height: Option<[f32; 2]>,
    /// Tilt of the boresight, degrees, positive up (replaces `radar.pitch_deg`).
    pub pitch_deg: Option<[f32; 2]>,
    /// Power units of the board: dB_out = dB · power_scale + power_offset.
    pub power_scale: Option<[f32; 2]>,
    /// dB added to every power (after the scale).
    pub power_offset: Option<[f32; 2]>,
    /// Multiplier of the scattering centres per object (more or fewer points per object).
    pub density: Option<[f32; 2]>,
    /// Multiplier of the angle noise (both azimuth and elevation).
    pub angle_noise: Option<[f32; 2]>,
    /// Multiplier of `radar.clutter_per_frame` and `radar.static_reflectors`.
    pub clutter: Option<[f32; 2]>,
    /// Multiplier of `radar.floor_ghost_probability` and `radar.wall_ghost_probability`.
    pub multipath: Option<[f32; 2]>,
    /// Metres added to every z: the user declared the mounting height wrongly.
    pub height_error: Option<[f32; 2]>,
}

/// The nine quantities of `$s` (a [`Randomization`]'s values or a [`RandomizeConfig`]'s
/// ranges) in the order of [`KEYS`]: one list, so values and ranges cannot disagree.
macro_rules! in_key_order {
    ($s:expr) => {
        [
            $s.height,
            $s.pitch_deg,
            $s.power_scale,
            $s.power_offset,
            $s.density,
            $s.angle_noise,
            $s.clutter,
            $s.multipath,
            $s.height_error,
        ]
    };
}

/// How a range is sampled and what it may hold.
#[derive(Clone, Copy)]
enum Rule {
    /// Uniform in [min, max]; both ends within `lo..=hi` (`open_lo`: strictly above `lo`).
    Uniform {
        lo: f32,
        hi: f32,
        open_lo: bool,
        what: &'static str,
    },
    /// Log-uniform in [min, max]: a multiplier in (0, MAX_MULTIPLIER].
    LogUniform,
}

/// Multipliers above this are typos (×10 clutter is already 60 points per frame).
pub const MAX_MULTIPLIER: f32 = 10.0;

const KEYS: [(&str, Rule); 9] = [
    (
        "height",
        Rule::Uniform {
            lo: 0.0,
            hi: 5.0,
            open_lo: true,
            what: "a mounting height must lie in (0, 5] m",
        },
    ),
    (
        "pitch_deg",
        Rule::Uniform {
            lo: -45.0,
            hi: 45.0,
            open_lo: false,
            what: "the pitch must lie within ±45°",
        },
    ),
    ("power_scale", Rule::LogUniform),
    (
        "power_offset",
        Rule::Uniform {
            lo: -40.0,
            hi: 40.0,
            open_lo: false,
            what: "a power offset must lie within ±40 dB",
        },
    ),
    ("density", Rule::LogUniform),
    ("angle_noise", Rule::LogUniform),
    ("clutter", Rule::LogUniform),
    ("multipath", Rule::LogUniform),
    (
        "height_error",
        Rule::Uniform {
            lo: -2.0,
            hi: 2.0,
            open_lo: false,
            what: "a height error must lie within ±2 m",
        },
    ),
];

/// The radar one scenario is rendered with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Randomization {
    /// Mounting height, m.
    pub height: f32,
    /// Boresight tilt, degrees, positive up.
    pub pitch_deg: f32,
    pub power_scale: f32,
    /// dB.
    pub power_offset: f32,
    pub density: f32,
    pub angle_noise: f32,
    pub clutter: f32,
    pub multipath: f32,
    /// m added to every z of the output.
    pub height_error: f32,
}

impl Randomization {
    /// No randomisation: the radar as `radar.*` describes it.
    pub fn neutral(radar: &RadarConfig) -> Randomization {
        Randomization {
            height: radar.height,
            pitch_deg: radar.pitch_deg,
            power_scale: 1.0,
            power_offset: 0.0,
            density: 1.0,
            angle_noise: 1.0,
            clutter: 1.0,
            multipath: 1.0,
            height_error: 0.0,
        }
    }

    /// The radar config this randomisation gives (pose, clutter, multipath); the rest
    /// (power, density, angle noise, height error) is applied by the radar and the bodies.
    pub fn radar_config(&self, base: &RadarConfig) -> RadarConfig {
        let mut c = base.clone();
        c.height = self.height;
        c.pitch_deg = self.pitch_deg;
        if self.clutter != 1.0 {
            c.clutter_per_frame *= self.clutter;
            c.static_reflectors = (base.static_reflectors as f32 * self.clutter).round() as usize;
        }
        if self.multipath != 1.0 {
            c.floor_ghost_probability = (c.floor_ghost_probability * self.multipath).min(1.0);
            c.wall_ghost_probability = (c.wall_ghost_probability * self.multipath).min(1.0);
        }
        c
    }

    fn values(&self) -> [f32; 9] {
        in_key_order!(self)
    }

    /// The values by key, in the order of the config block.
    pub fn by_key(&self) -> [(&'static str, f32); 9] {
        let v = self.values();
        std::array::from_fn(|i| (KEYS[i].0, v[i]))
    }
}

impl fmt::Display for Randomization {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [
            height,
            pitch,
            scale,
            offset,
            density,
            noise,
            clutter,
            multipath,
            error,
        ] = self.values();
        write!(
            f,
            "height {height:.2} m, pitch {pitch:+.1}°, power ×{scale:.2} {offset:+.1} dB, density ×{density:.2}, angle noise ×{noise:.2}, clutter ×{clutter:.2}, multipath ×{multipath:.2}, height error {error:+.2} m",
        )
    }
}

impl RandomizeConfig {
    fn ranges(&self) -> [Option<[f32; 2]>; 9] {
        in_key_order!(self)
    }

    /// Config errors name the key: `config.randomize.pitch_deg: [20, 10] — min must be ≤ max`.
    pub fn check(&self) -> Result<(), String> {
        for ((key, rule), range) in KEYS.iter().zip(self.ranges()) {
            let Some([min, max]) = range else { continue };
            let fail = |why: &str| Err(format!("config.randomize.{key}: [{min}, {max}] — {why}"));
            if !(min.is_finite() && max.is_finite()) {
                return fail("must be two finite numbers");
            }
            if min > max {
                return fail("min must be ≤ max");
            }
            let ok = |v: f32| match *rule {
                Rule::Uniform {
                    lo, hi, open_lo, ..
                } => (if open_lo { v > lo } else { v >= lo }) && v <= hi,
                Rule::LogUniform => v > 0.0 && v <= MAX_MULTIPLIER,
            };
            if !(ok(min) && ok(max)) {
                return match *rule {
                    Rule::Uniform { what, .. } => fail(what),
                    Rule::LogUniform => {
                        fail(&format!("a multiplier must lie in (0, {MAX_MULTIPLIER}]"))
                    }
                };
            }
        }
        Ok(())
    }

    /// The values scenario `scenario_index` (its catalogue index, 0–219) is rendered with
    /// under `seed`; quantities without a range keep `base` / neutral values.
    pub fn sample(&self, base: &RadarConfig, seed: u64, scenario_index: usize) -> Randomization {
        let mut v = Randomization::neutral(base).values();
        let stream = mix(seed, 2_000_000 + scenario_index as u64);
        for (k, ((_, rule), range)) in KEYS.iter().zip(self.ranges()).enumerate() {
            let Some([min, max]) = range else { continue };
            if min == max {
                v[k] = min;
                continue;
            }
            let u: f64 = ChaCha8Rng::seed_from_u64(mix(stream, k as u64)).random();
            let (a, b) = (min as f64, max as f64);
            let x = match rule {
                Rule::Uniform { .. } => a + u * (b - a),
                Rule::LogUniform => (a.ln() + u * (b.ln() - a.ln())).exp(),
            };
            v[k] = (x as f32).clamp(min, max);
        }
        Randomization {
            height: v[0],
            pitch_deg: v[1],
            power_scale: v[2],
            power_offset: v[3],
            density: v[4],
            angle_noise: v[5],
            clutter: v[6],
            multipath: v[7],
            height_error: v[8],
        }
    }
}

/// What scenario `scenario_index` (catalogue index 0–219, as in `scenario::by_index`) is
/// rendered with under `config` — the sampled values when `config.randomize` is on, the
/// `radar.*` values (and ×1 / +0) when it is off. The same call the simulator makes, so
/// a dataset's rows can be traced back to the radar that produced them.
///
/// ```
/// use node_radar_sim::{RandomizeConfig, SimConfig, sampled};
///
/// let config = SimConfig {
///     scenario: "paper".into(),
///     seed: 3,
///     randomize: Some(RandomizeConfig { pitch_deg: Some([-15.0, 15.0]), density: Some([0.3, 3.0]), ..Default::default() }),
///     ..SimConfig::default()
/// };
/// let r = sampled(&config, 47); // catalogue index; `Simulator::randomization(position)` too
/// println!("{r}"); // height 1.20 m, pitch … (height not randomised: radar.height)
/// assert!((-15.0..=15.0).contains(&r.pitch_deg) && (0.3..=3.0).contains(&r.density));
/// assert_eq!((r.height, r.power_scale), (1.2, 1.0));
/// assert_eq!(sampled(&config, 47), r, "a pure function of (config, scenario index)");
/// ```
pub fn sampled(config: &SimConfig, scenario_index: usize) -> Randomization {
    match &config.randomize {
        Some(r) => r.sample(&config.radar, config.seed, scenario_index),
        None => Randomization::neutral(&config.radar),
    }
}
