//! Person candidates as side-view images: each person-sized cluster is projected onto its
//! vertical plane and rasterised into `rows × cols` values, row-major, row 0 at the top.
//!
//! The plane: horizontal image axis `u` = the principal axis of the cluster's XY
//! footprint (or the sensor's x axis, `axis: x`), vertical axis = z. A single LiDAR sees
//! one side of a person, whose visible surface is wider than deep, so the principal axis
//! puts that side face-on whatever the walking direction. The sign of `u` is fixed so that
//! `u` turns counter-clockwise around the sensor (to the sensor's left): column 0 is the
//! side on the sensor's right, the image as the sensor would see it mirrored left–right.
//!
//! The window is metric, not the cluster's own box: `window_width` metres wide, centred
//! on the midpoint of the cluster's `u` range, `window_height` metres tall from the
//! cluster's lowest point. A bounding-box fit would stretch a 1 m cart to the height of
//! a 1.8 m person; the fixed window keeps height, the best single cue. Points outside the
//! window are left out of the image (they still count for the size checks).

use crate::config::{Axis, Mode, XzConfig};
use runtime_sdk::geometry::{Bounds, principal_axis_xy};
use runtime_sdk::schemas::{ClusterVector, ClusterVectors, ClusteredCloud};
use std::collections::BTreeMap;

/// Why clusters were not turned into images, and how many were.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub frames: u64,
    pub clusters: u64,
    pub projected: u64,
    pub too_few_points: u64,
    pub wrong_footprint: u64,
    pub wrong_height: u64,
    /// Points with a non-finite x, y or z (never in an image, never an error).
    pub non_finite_points: u64,
}

pub struct Projector {
    config: XzConfig,
    names: String,
    pub tally: Tally,
}

impl Projector {
    pub fn new(config: XzConfig) -> Result<Projector, String> {
        config.validate()?;
        Ok(Projector {
            names: config.names(),
            config,
            tally: Tally::default(),
        })
    }

    pub fn config(&self) -> &XzConfig {
        &self.config
    }

    /// One frame: an image per accepted cluster (label >= 0), in ascending cluster id.
    pub fn frame(&mut self, clusters: &ClusteredCloud) -> Result<ClusterVectors, String> {
        let (n_points, n_labels) = (clusters.points.len(), clusters.labels.len());
        if n_points != n_labels {
            return Err(format!(
                "seq {}: clusters message has {n_labels} labels for {n_points} points",
                clusters.header.seq
            ));
        }
        let mut groups: BTreeMap<i32, Vec<[f32; 3]>> = BTreeMap::new();
        for (p, &label) in clusters.points.iter().zip(&clusters.labels) {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                self.tally.non_finite_points += 1;
                continue;
            }
            if label >= 0 {
                groups.entry(label).or_default().push([p.x, p.y, p.z]);
            }
        }
        self.tally.frames += 1;
        let mut out = Vec::new();
        for (cluster_id, points) in groups {
            self.tally.clusters += 1;
            match project(&points, &self.config) {
                Ok(image) => {
                    self.tally.projected += 1;
                    out.push(ClusterVector {
                        cluster_id,
                        position: image.centroid,
                        extent: image.extent,
                        values: image.values,
                    });
                }
                Err(Skip::TooFewPoints) => self.tally.too_few_points += 1,
                Err(Skip::Footprint) => self.tally.wrong_footprint += 1,
                Err(Skip::Height) => self.tally.wrong_height += 1,
            }
        }
        Ok(ClusterVectors {
            header: clusters.header.clone(),
            names: self.names.clone(),
            width: self.config.width() as u32,
            clusters: out,
        })
    }
}

/// Why one cluster is not a person candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skip {
    TooFewPoints,
    Footprint,
    Height,
}

/// One cluster's image and geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub centroid: [f32; 3],
    /// Axis-aligned (x, y, z) size of the points.
    pub extent: [f32; 3],
    /// Size along the image axis `u` and across it (m).
    pub footprint: [f32; 2],
    /// `rows × cols`, row-major, row 0 at the top of the window.
    pub values: Vec<f32>,
}

/// The image of one cluster's finite points, or why it is not a candidate.
pub fn project(points: &[[f32; 3]], config: &XzConfig) -> Result<Image, Skip> {
    if points.len() < config.min_points || points.is_empty() {
        return Err(Skip::TooFewPoints);
    }
    let Some(Bounds { mean, lo, hi }) = Bounds::of(points) else {
        return Err(Skip::TooFewPoints);
    };
    let height = hi[2] - lo[2];
    if !(config.min_height..=config.max_height).contains(&height) {
        return Err(Skip::Height);
    }
    let u = image_axis(points, mean, config.axis);
    let along = |p: &[f32; 3]| p[0] as f64 * u[0] + p[1] as f64 * u[1];
    let across = |p: &[f32; 3]| -(p[0] as f64) * u[1] + p[1] as f64 * u[0];
    let (u_lo, u_hi) = min_max(points.iter().map(along));
    let (w_lo, w_hi) = min_max(points.iter().map(across));
    let footprint = [(u_hi - u_lo) as f32, (w_hi - w_lo) as f32];
    let larger = footprint[0].max(footprint[1]);
    if larger < config.min_footprint || footprint.iter().any(|&f| f > config.max_footprint) {
        return Err(Skip::Footprint);
    }

    let (rows, cols) = (config.rows, config.cols);
    let (width, tall) = (config.window_width as f64, config.window_height as f64);
    let left = (u_lo + u_hi) / 2.0 - width / 2.0;
    let mut counts = vec![0u32; rows * cols];
    for p in points {
        let col = ((along(p) - left) / width * cols as f64).floor();
        let up = ((p[2] - lo[2]) as f64 / tall * rows as f64).floor();
        // Outside the window (a negative or too-large cell): not in the image.
        if col < 0.0 || col >= cols as f64 || up < 0.0 || up >= rows as f64 {
            continue;
        }
        let row = rows - 1 - up as usize;
        counts[row * cols + col as usize] += 1;
    }
    let mut values: Vec<f32> = match config.mode {
        Mode::Occupancy => counts
            .iter()
            .map(|&c| if c > 0 { 1.0 } else { 0.0 })
            .collect(),
        Mode::Density => {
            let max = counts.iter().copied().max().unwrap_or(0).max(1) as f32;
            counts.iter().map(|&c| c as f32 / max).collect()
        }
    };
    if config.geometry {
        // What the image cannot show: depth across it, range (how sparse a cloud should
        // be), and sizes beyond the window. Scaled to about 0..1 like the pixels.
        let range = (mean[0].hypot(mean[1]) / 40.0) as f32;
        values.extend([
            height / 2.0,
            footprint[0] / 1.2,
            footprint[1] / 1.2,
            range,
            (points.len() as f32).ln_1p() / 8.0,
        ]);
    }
    Ok(Image {
        centroid: mean.map(|m| m as f32),
        extent: [hi[0] - lo[0], hi[1] - lo[1], height],
        footprint,
        values,
    })
}

/// Unit vector of the image's horizontal axis, turned to point counter-clockwise around
/// the sensor (origin) so the same side of an object lands on the same side of the image.
fn image_axis(points: &[[f32; 3]], mean: [f64; 3], axis: Axis) -> [f64; 2] {
    let u = match axis {
        Axis::X => return [1.0, 0.0],
        // A round footprint gives the x axis.
        Axis::Principal => principal_axis_xy(points, mean),
    };
    // z-component of (centroid × u): negative means u points clockwise around the sensor.
    if mean[0] * u[1] - mean[1] * u[0] < 0.0 {
        [-u[0], -u[1]]
    } else {
        u
    }
}

fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}
