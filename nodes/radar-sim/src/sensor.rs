//! The radar: which scattering centres are detected (radar equation, Swerling-I
//! fluctuation, CFAR threshold), where they appear (range, angle and doppler noise,
//! one detection per resolution cell), and what else shows up (clutter, static
//! reflectors, multipath ghosts, dropped frames).

use crate::body::Scatterer;
use crate::randomize::Randomization;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp1, Normal, Poisson};
use runtime_sdk::checks;
use runtime_sdk::schemas::Point;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The sensor and the hall. Defaults model the paper's 4-chip cascade (12 TX / 16 RX,
/// 192 virtual elements, 71–81 GHz, 3.8° azimuth and elevation resolution, 90° azimuth FOV).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadarConfig {
    /// Mounting height above the floor, m.
    pub height: f32,
    /// Tilt of the boresight, degrees, positive up (as the real sources' `sensor.pitch`).
    /// The field of view, the antenna pattern and the angle measurement live in the tilted
    /// sensor frame; the output stays in the pipeline frame (z from the floor), i.e. a
    /// correctly described sensor at this pose.
    pub pitch_deg: f32,
    pub fov_azimuth_deg: f32,
    pub fov_elevation_deg: f32,
    /// Angular resolution (azimuth and elevation), degrees.
    pub angle_resolution_deg: f32,
    /// Range resolution, m (c / 2B).
    pub range_resolution: f32,
    /// Doppler resolution, m/s.
    pub doppler_resolution: f32,
    /// Unambiguous radial velocity: faster scatterers alias into ±v_max.
    pub max_velocity: f32,
    /// SNR of a 1 m² target at 1 m, dB (sets the range at which objects fade).
    pub snr_1m_db: f32,
    /// CFAR false-alarm probability per cell (sets the detection threshold).
    pub false_alarm_probability: f32,
    /// Range noise (1 σ), m.
    pub range_sigma: f32,
    /// Angle noise floor as a fraction of the resolution (strong targets are not more exact).
    pub angle_noise_floor: f32,
    /// Mean uniformly scattered clutter points per frame.
    pub clutter_per_frame: f32,
    /// Static reflectors (furniture, pillars) of the hall.
    pub static_reflectors: usize,
    /// Probability that a detected object point has a floor-bounce ghost.
    pub floor_ghost_probability: f32,
    /// Probability that a detected object point has a side-wall ghost.
    pub wall_ghost_probability: f32,
    /// Side walls at x = ±wall_x, m.
    pub wall_x: f32,
    /// Probability of a dropped (empty) frame.
    pub empty_frame_probability: f32,
}

impl Default for RadarConfig {
    fn default() -> Self {
        RadarConfig {
            height: 1.2,
            pitch_deg: 0.0,
            fov_azimuth_deg: 90.0,
            fov_elevation_deg: 60.0,
            angle_resolution_deg: 3.8,
            range_resolution: 0.04,
            doppler_resolution: 0.1,
            max_velocity: 8.0,
            snr_1m_db: 57.0,
            false_alarm_probability: 1e-3,
            range_sigma: 0.02,
            angle_noise_floor: 0.15,
            clutter_per_frame: 6.0,
            static_reflectors: 4,
            floor_ghost_probability: 0.05,
            wall_ghost_probability: 0.04,
            wall_x: 3.0,
            empty_frame_probability: 0.01,
        }
    }
}

impl RadarConfig {
    pub fn check(&self) -> Result<(), String> {
        let positive = runtime_sdk::keyed![self, "radar.";
            height, fov_azimuth_deg, fov_elevation_deg, angle_resolution_deg, range_resolution,
            doppler_resolution, max_velocity, wall_x
        ];
        checks::each(&positive, checks::positive)?;
        let probabilities = runtime_sdk::keyed![self, "radar.";
            false_alarm_probability, floor_ghost_probability, wall_ghost_probability,
            empty_frame_probability
        ];
        for (key, p) in probabilities {
            checks::in_range(key, p, 0.0, 1.0)?;
        }
        if self.false_alarm_probability <= 0.0 {
            return Err("config.radar.false_alarm_probability: must be above 0".into());
        }
        if !(self.pitch_deg.is_finite() && self.pitch_deg.abs() <= 45.0) {
            return Err(format!(
                "config.radar.pitch_deg: must lie within ±45°, got {}",
                self.pitch_deg
            ));
        }
        if !(self.clutter_per_frame.is_finite()
            && self.clutter_per_frame >= 0.0
            && self.snr_1m_db.is_finite())
        {
            return Err("config.radar: clutter_per_frame must be ≥ 0 and snr_1m_db finite".into());
        }
        Ok(())
    }
}

/// A scatterer with the label of the object it belongs to (−1 = none).
pub struct Labelled {
    pub s: Scatterer,
    pub label: i32,
}

/// A static reflector of the hall: fixed position, small RCS fluctuation, zero doppler.
#[derive(Clone, Copy, Debug)]
pub struct Reflector {
    pub pos: [f32; 3],
    pub rcs: f32,
}

pub fn hall_reflectors(config: &RadarConfig, rng: &mut ChaCha8Rng) -> Vec<Reflector> {
    (0..config.static_reflectors)
        .map(|_| Reflector {
            pos: [
                rng.random_range(-2.8..2.8),
                rng.random_range(1.0..7.5),
                rng.random_range(0.2..1.2),
            ],
            rcs: rng.random_range(0.002..0.02),
        })
        .collect()
}

pub struct Radar {
    pub config: RadarConfig,
    threshold: f32,
    snr_1m: f32,
    /// sin and cos of the pitch; `tilted` is false at pitch 0 (no rotation at all).
    sin_pitch: f32,
    cos_pitch: f32,
    tilted: bool,
    /// Multiplier of the angle noise.
    angle_noise: f32,
    /// Applied to every output point when `readout` is set: power · scale + offset, z + error.
    power_scale: f32,
    power_offset: f32,
    height_error: f32,
    readout: bool,
}

/// One detection before it becomes a `Point`: kept per resolution cell, strongest wins.
struct Detection {
    point: Point,
    label: i32,
    strength: f32,
}

impl Radar {
    pub fn new(config: RadarConfig) -> Radar {
        let neutral = Randomization::neutral(&config);
        Radar::randomized(&config, &neutral)
    }

    /// The radar `base` becomes under a randomisation: its pose, clutter and multipath
    /// (see [`Randomization::radar_config`]), angle noise, power units and height error.
    pub fn randomized(base: &RadarConfig, r: &Randomization) -> Radar {
        let config = r.radar_config(base);
        let threshold = (1.0 / config.false_alarm_probability).ln();
        let snr_1m = 10f32.powf(config.snr_1m_db / 10.0);
        let (sin_pitch, cos_pitch) = config.pitch_deg.to_radians().sin_cos();
        Radar {
            tilted: config.pitch_deg != 0.0,
            config,
            threshold,
            snr_1m,
            sin_pitch,
            cos_pitch,
            angle_noise: r.angle_noise,
            power_scale: r.power_scale,
            power_offset: r.power_offset,
            height_error: r.height_error,
            readout: r.power_scale != 1.0 || r.power_offset != 0.0 || r.height_error != 0.0,
        }
    }

    /// Pipeline-frame offset from the radar to sensor-frame axes (x right, y boresight).
    fn to_sensor(&self, d: [f32; 3]) -> [f32; 3] {
        if !self.tilted {
            return d;
        }
        let (s, c) = (self.sin_pitch, self.cos_pitch);
        [d[0], d[1] * c + d[2] * s, d[2] * c - d[1] * s]
    }

    fn alias(&self, v: f32) -> f32 {
        let vm = self.config.max_velocity;
        (v + vm).rem_euclid(2.0 * vm) - vm
    }

    /// Detect what a frame's scatterers produce. Returns points and per-point labels.
    pub fn observe(
        &self,
        scatterers: &[Labelled],
        reflectors: &[Reflector],
        rng: &mut ChaCha8Rng,
    ) -> (Vec<Point>, Vec<i32>) {
        let c = &self.config;
        if rng.random::<f32>() < c.empty_frame_probability {
            return (Vec::new(), Vec::new());
        }
        let res = c.angle_resolution_deg.to_radians();
        let mut cells: HashMap<(i32, i32, i32, i32), Detection> = HashMap::new();
        let statics = reflectors.iter().map(|r| Labelled {
            s: Scatterer {
                pos: r.pos,
                vel: [0.0; 3],
                rcs: r.rcs,
            },
            label: -1,
        });
        let all: Vec<Labelled> = statics.collect();
        for l in scatterers.iter().chain(&all) {
            // `d` in the pipeline frame, `rel` in the (tilted) sensor frame.
            let d = [l.s.pos[0], l.s.pos[1], l.s.pos[2] - c.height];
            let rel = self.to_sensor(d);
            let range = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
            if range < 0.3 {
                continue;
            }
            let az = rel[0].atan2(rel[1]);
            let el = (rel[2] / range).asin();
            if az.abs() > c.fov_azimuth_deg.to_radians() / 2.0
                || el.abs() > c.fov_elevation_deg.to_radians() / 2.0
            {
                continue;
            }
            // Radar equation with a cos² antenna pattern; Swerling-I fluctuation: signal plus
            // noise power is exponential with mean 1 + SNR, detected above the CFAR threshold.
            let gain = az.cos().powi(2) * el.cos().powi(2);
            let snr = self.snr_1m * l.s.rcs * gain / range.powi(4);
            let e: f32 = Exp1.sample(rng);
            let y = e * (1.0 + snr);
            if y < self.threshold {
                continue;
            }
            let radial = (l.s.vel[0] * d[0] + l.s.vel[1] * d[1] + l.s.vel[2] * d[2]) / range;
            let v = self.alias(radial);
            let key = (
                (range / c.range_resolution).round() as i32,
                (az / res).round() as i32,
                (el / res).round() as i32,
                (v / c.doppler_resolution).round() as i32,
            );
            // Angle accuracy improves with SNR down to a floor (calibration, multipath).
            let snr_eff = (y - 1.0).max(1.0);
            let sigma_angle = res
                * c.angle_noise_floor
                    .max(1.0 / (1.6 * (2.0 * snr_eff).sqrt()))
                * self.angle_noise;
            let n_angle = Normal::new(0.0, sigma_angle).expect("finite sigma");
            let r_m = range
                + Normal::new(0.0, c.range_sigma)
                    .expect("finite sigma")
                    .sample(rng);
            let az_m = az + n_angle.sample(rng);
            let el_m = el + n_angle.sample(rng);
            // Measured in the sensor frame; back to the pipeline frame.
            let (xs, ys, zs) = (
                r_m * el_m.cos() * az_m.sin(),
                r_m * el_m.cos() * az_m.cos(),
                r_m * el_m.sin(),
            );
            let (y_p, z_p) = if self.tilted {
                let (sp, cp) = (self.sin_pitch, self.cos_pitch);
                (ys * cp - zs * sp, ys * sp + zs * cp)
            } else {
                (ys, zs)
            };
            let point = Point {
                x: xs,
                y: y_p,
                z: c.height + z_p,
                v: v + Normal::new(0.0, 0.3 * c.doppler_resolution)
                    .expect("finite sigma")
                    .sample(rng),
                power: 10.0 * y.log10(),
            };
            let entry = cells.entry(key).or_insert(Detection {
                point,
                label: l.label,
                strength: 0.0,
            });
            if y > entry.strength {
                *entry = Detection {
                    point,
                    label: l.label,
                    strength: y,
                };
            }
        }
        let mut detections: Vec<Detection> = cells.into_values().collect();
        // HashMap order is not deterministic: sort so the same seed gives the same frame.
        detections.sort_by(|a, b| {
            (a.point.y, a.point.x, a.point.z)
                .partial_cmp(&(b.point.y, b.point.x, b.point.z))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let mut points = Vec::with_capacity(detections.len() + 16);
        let mut labels = Vec::with_capacity(detections.len() + 16);
        for d in &detections {
            points.push(d.point);
            labels.push(d.label);
        }
        // A ghost is only seen when, after its reflection loss, it still clears the threshold.
        let threshold_db = 10.0 * self.threshold.log10();
        for d in detections.iter().filter(|d| d.label >= 0) {
            if rng.random::<f32>() < c.floor_ghost_probability {
                // Mirror image through the floor: below the floor, weaker.
                let p = Point {
                    z: -d.point.z,
                    power: d.point.power - rng.random_range(6.0..12.0),
                    ..d.point
                };
                if p.power >= threshold_db {
                    points.push(p);
                    labels.push(-1);
                }
            }
            if rng.random::<f32>() < c.wall_ghost_probability {
                // Mirror image through the nearer side wall.
                let wall = c.wall_x * d.point.x.signum();
                let p = Point {
                    x: 2.0 * wall - d.point.x,
                    power: d.point.power - rng.random_range(8.0..14.0),
                    ..d.point
                };
                if p.power >= threshold_db {
                    points.push(p);
                    labels.push(-1);
                }
            }
        }
        let n_clutter = Poisson::new(c.clutter_per_frame.max(1e-6))
            .map(|p| p.sample(rng) as usize)
            .unwrap_or(0);
        for _ in 0..n_clutter {
            let e: f32 = Exp1.sample(rng);
            let moving = rng.random::<f32>() < 0.2;
            points.push(Point {
                x: rng.random_range(-3.0..3.0),
                y: rng.random_range(0.5..8.0),
                z: rng.random_range(0.0..3.0),
                v: if moving {
                    rng.random_range(-c.max_velocity..c.max_velocity)
                } else {
                    Normal::new(0.0, 0.05).expect("finite").sample(rng)
                },
                power: 10.0 * (self.threshold + e).log10(),
            });
            labels.push(-1);
        }
        if self.readout {
            // The board's power units and a wrongly declared mounting height touch every
            // point alike (objects, ghosts, clutter).
            for p in &mut points {
                p.power = p.power * self.power_scale + self.power_offset;
                p.z += self.height_error;
            }
        }
        (points, labels)
    }
}
