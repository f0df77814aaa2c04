//! The sensor: a spinning multi-laser LiDAR (VLP-16 by default) that casts one ray per
//! laser and firing angle against the world, keeps the nearest hit, and measures it with
//! range noise, dropouts and spurious returns. Range noise moves a point along its own
//! ray, so every point keeps its laser's exact elevation, as with a real sensor.

use crate::body::Part;
use crate::config::LidarSimConfig;
use crate::geometry::{Aabb, Hit, Vec3};
use crate::scene::{FLOOR_REFLECTIVITY, Ground, Room, WALL_REFLECTIVITY};
use rand::Rng;
use rand_distr::StandardNormal;
use runtime_sdk::schemas::Point;
use std::f32::consts::PI;
use std::ops::Range;

/// A shape with the truth label its points get (object id, or −1 for the background).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Labelled {
    pub part: Part,
    pub label: i32,
}

/// Everything a ray can hit.
pub struct World<'a> {
    pub ground: &'a Ground,
    /// The room's walls; `None` outdoors (a ray that hits nothing returns nothing).
    pub room: Option<&'a Room>,
    pub parts: &'a [Labelled],
}

#[derive(Clone, Debug)]
pub struct Lidar {
    origin: Vec3,
    /// (sin, cos) of each laser's elevation, lowest first.
    rings: Vec<(f32, f32)>,
    elevations_deg: Vec<f32>,
    /// (azimuth rad, sin, cos) of each firing, counter-clockwise from +x.
    columns: Vec<(f32, f32, f32)>,
    step_rad: f32,
    min_range: f32,
    max_range: f32,
    range_noise: f32,
    dropout: f32,
    spurious: f32,
}

/// A shape's bounding sphere and the azimuth sector it covers, for skipping it on rays
/// that cannot reach it.
struct Bound {
    centre: Vec3,
    radius: f32,
    azimuth: f32,
    /// Half the sector's angle; π when the sensor is inside the shape's footprint.
    half_sector: f32,
}

/// What one column's rays may hit: groups in order, each with its run of `parts`.
struct Candidates<'a> {
    groups: Vec<(&'a Bound, Range<usize>)>,
    parts: Vec<(usize, &'a Bound)>,
}

fn wrap_angle(a: f32) -> f32 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

impl Lidar {
    pub fn new(config: &LidarSimConfig) -> Lidar {
        // A validated config has valid lasers; the keys are the fallback otherwise.
        let (n, lo, hi) = config.lasers().unwrap_or((
            config.rings,
            config.elevation_min_deg,
            config.elevation_max_deg,
        ));
        let elevations_deg: Vec<f32> = (0..n)
            .map(|i| {
                if n == 1 {
                    lo
                } else {
                    let f = i as f32 / (n - 1) as f32;
                    lo + f * (hi - lo)
                }
            })
            .collect();
        let rings = elevations_deg
            .iter()
            .map(|e| e.to_radians().sin_cos())
            .collect();
        let n_columns = config.rays_per_frame() / n;
        let step_rad = 2.0 * PI / n_columns as f32;
        let columns = (0..n_columns)
            .map(|j| {
                let az = wrap_angle(j as f32 * step_rad);
                let (s, c) = az.sin_cos();
                (az, s, c)
            })
            .collect();
        Lidar {
            origin: Vec3::new(0.0, 0.0, config.sensor_height),
            rings,
            elevations_deg,
            columns,
            step_rad,
            min_range: config.min_range,
            max_range: config.max_range,
            range_noise: config.range_noise,
            dropout: config.dropout,
            spurious: config.spurious,
        }
    }

    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    pub fn elevations_deg(&self) -> &[f32] {
        &self.elevations_deg
    }

    pub fn rays(&self) -> usize {
        self.rings.len() * self.columns.len()
    }

    fn bound(&self, part: &Part) -> Bound {
        self.bound_of(&part.shape.aabb())
    }

    fn bound_of(&self, b: &Aabb) -> Bound {
        let centre = b.centre();
        let half = b.size() * 0.5;
        let footprint = half.x.hypot(half.y);
        let rel = centre - self.origin;
        let dist = rel.x.hypot(rel.y);
        let half_sector = if dist <= footprint + 1e-3 {
            PI
        } else {
            (footprint / dist).asin()
        };
        Bound {
            centre,
            radius: half.norm(),
            azimuth: rel.y.atan2(rel.x),
            half_sector,
        }
    }

    /// The nearest surface along direction `d`: hit, reflectivity, label.
    fn cast(
        &self,
        world: &World<'_>,
        d: &Vec3,
        candidates: &Candidates<'_>,
    ) -> Option<(Hit, f32, i32)> {
        let o = &self.origin;
        let mut best = world
            .ground
            .intersect(o, d)
            .map(|h| (h, FLOOR_REFLECTIVITY, -1));
        if let Some(wall) = world.room.and_then(|room| room.intersect(o, d))
            && best.is_none_or(|(b, _, _)| wall.t < b.t)
        {
            best = Some((wall, WALL_REFLECTIVITY, -1));
        }
        // Bounding-sphere rejection (cheaper than any exact test): the ray misses the
        // sphere, or the sphere lies beyond the nearest hit so far.
        let skip = |bound: &Bound, best: &Option<(Hit, f32, i32)>| {
            let oc = bound.centre - o;
            let along = oc.dot(d);
            along + bound.radius < 0.0
                || oc.norm_squared() - along * along > bound.radius * bound.radius
                || best.is_some_and(|(b, _, _)| along - bound.radius > b.t)
        };
        for &(g, ref members) in candidates.groups.iter() {
            if skip(g, &best) {
                continue;
            }
            for &(i, bound) in &candidates.parts[members.clone()] {
                if skip(bound, &best) {
                    continue;
                }
                let labelled = &world.parts[i];
                if let Some(hit) = labelled.part.shape.intersect(o, d)
                    && best.is_none_or(|(b, _, _)| hit.t < b.t)
                {
                    best = Some((hit, labelled.part.reflectivity, labelled.label));
                }
            }
        }
        best
    }

    /// One full revolution: points in firing order (azimuth, then laser from the lowest)
    /// and the truth label of each.
    pub fn scan(&self, world: &World<'_>, rng: &mut impl Rng) -> (Vec<Point>, Vec<i32>) {
        let bounds: Vec<Bound> = world.parts.iter().map(|p| self.bound(&p.part)).collect();
        // Two-level culling: an object's parts (a run of one label ≥ 0) share a bound, so
        // a column or ray that misses it skips all of them; background parts (−1) stand
        // alone. The order of the parts, and so every tie, is the same as without it.
        let mut groups: Vec<(Bound, Range<usize>)> = Vec::new();
        let mut start = 0;
        while start < world.parts.len() {
            let label = world.parts[start].label;
            let mut end = start + 1;
            while label >= 0 && end < world.parts.len() && world.parts[end].label == label {
                end += 1;
            }
            let aabb = world.parts[start..end]
                .iter()
                .fold(Aabb::empty(), |acc, p| acc.union(&p.part.shape.aabb()));
            groups.push((self.bound_of(&aabb), start..end));
            start = end;
        }
        let mut points = Vec::with_capacity(self.rays());
        let mut labels = Vec::with_capacity(self.rays());
        let mut candidates = Candidates {
            groups: Vec::with_capacity(groups.len()),
            parts: Vec::with_capacity(bounds.len()),
        };
        let in_sector =
            |az: f32, b: &Bound| wrap_angle(az - b.azimuth).abs() <= b.half_sector + self.step_rad;
        for &(az, s_az, c_az) in &self.columns {
            candidates.groups.clear();
            candidates.parts.clear();
            for (bound, range) in &groups {
                if !in_sector(az, bound) {
                    continue;
                }
                let first = candidates.parts.len();
                candidates.parts.extend(
                    range
                        .clone()
                        .map(|i| (i, &bounds[i]))
                        .filter(|(_, b)| in_sector(az, b)),
                );
                if candidates.parts.len() > first {
                    candidates
                        .groups
                        .push((bound, first..candidates.parts.len()));
                }
            }
            for &(s_el, c_el) in &self.rings {
                let d = Vec3::new(c_el * c_az, c_el * s_az, s_el);
                let Some((hit, reflectivity, label)) = self.cast(world, &d, &candidates) else {
                    continue;
                };
                if hit.t < self.min_range
                    || hit.t > self.max_range
                    || rng.random::<f32>() < self.dropout
                {
                    continue;
                }
                let (range, label) = if rng.random::<f32>() < self.spurious {
                    (rng.random_range(self.min_range..=hit.t), -1)
                } else {
                    let noise: f32 = rng.sample(StandardNormal);
                    (
                        (hit.t + noise * self.range_noise).max(self.min_range),
                        label,
                    )
                };
                let p = self.origin + d * range;
                points.push(Point {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                    v: 0.0,
                    power: intensity(reflectivity, &hit, &d, rng),
                });
                labels.push(label);
            }
        }
        (points, labels)
    }
}

/// Calibrated reflectivity 0–255 as a VLP-16 reports it: range-compensated, so it depends
/// on the surface and the angle of incidence, plus a few percent of noise.
fn intensity(reflectivity: f32, hit: &Hit, d: &Vec3, rng: &mut impl Rng) -> f32 {
    let incidence = hit.normal.dot(d).abs();
    let noise: f32 = rng.sample(StandardNormal);
    (255.0 * reflectivity * (0.3 + 0.7 * incidence) * (1.0 + 0.05 * noise))
        .round()
        .clamp(0.0, 255.0)
}
