//! The four stages in order — gate → static clutter → voxel → outlier — and the
//! bookkeeping that says, for every input point, which output point it became.

use crate::clutter::StaticClutter;
use crate::config::{DenoiseConfig, OutlierMode};
use crate::gate::{Gate, is_finite};
use crate::outlier::{self, Search};
use crate::voxel;
use runtime_sdk::schemas::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Outlier {
    None,
    Statistical { k: usize, std_ratio: f32 },
    Radius { radius: f32, min_neighbours: usize },
}

#[derive(Clone, Debug)]
pub struct Pipeline {
    gate: Option<Gate>,
    clutter: Option<StaticClutter>,
    voxel_leaf: f32,
    voxel_max_range: f32,
    outlier: Outlier,
}

/// One frame's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Filtered {
    /// The kept points (voxel centroids when the voxel stage is on).
    pub points: Vec<Point>,
    /// Per input point: the index in `points` of the point it was kept as, `None` if removed.
    pub kept_as: Vec<Option<usize>>,
}

impl Filtered {
    /// Per input point: 0 = kept, −1 = removed.
    pub fn labels(&self) -> Vec<i32> {
        self.kept_as
            .iter()
            .map(|k| if k.is_some() { 0 } else { -1 })
            .collect()
    }
}

impl Pipeline {
    /// From a validated config.
    pub fn new(c: &DenoiseConfig) -> Self {
        let (min, max) = match &c.scene {
            Some(s) => ([s.x[0], s.y[0], s.z[0]], [s.x[1], s.y[1], s.z[1]]),
            None => ([c.x_min, c.y_min, c.z_min], [c.x_max, c.y_max, c.z_max]),
        };
        let gate = c.gate.then(|| Gate {
            min,
            max,
            range: c.range_gate.then_some((c.range_min, c.range_max)),
        });
        let clutter = c.clutter.then(|| {
            StaticClutter::new(
                c.clutter_speed,
                c.clutter_cell,
                c.clutter_window,
                c.clutter_min_hits,
            )
            .protecting(c.clutter_protect_frames)
            .remembering(c.clutter_background_frames)
        });
        let outlier = match c.outlier {
            OutlierMode::None => Outlier::None,
            OutlierMode::Statistical => Outlier::Statistical {
                k: c.k,
                std_ratio: c.std_ratio,
            },
            OutlierMode::Radius => Outlier::Radius {
                radius: c.radius,
                min_neighbours: c.min_neighbours,
            },
        };
        Pipeline {
            gate,
            clutter,
            voxel_leaf: c.voxel_leaf,
            voxel_max_range: c.voxel_max_range,
            outlier,
        }
    }

    /// Filter one frame. Never fails: bad points are removed, not errors.
    pub fn run(&mut self, points: &[Point]) -> Filtered {
        // Input indices still alive, in input order.
        let mut alive: Vec<usize> = (0..points.len())
            .filter(|&i| {
                is_finite(&points[i]) && self.gate.as_ref().is_none_or(|g| g.keeps(&points[i]))
            })
            .collect();
        let pick = |alive: &[usize]| -> Vec<Point> { alive.iter().map(|&i| points[i]).collect() };
        if let Some(clutter) = &mut self.clutter {
            let is_clutter = clutter.frame(&pick(&alive));
            alive = alive
                .iter()
                .zip(is_clutter)
                .filter(|(_, c)| !c)
                .map(|(&i, _)| i)
                .collect();
        }
        let voxels = voxel::downsample_within(&pick(&alive), self.voxel_leaf, self.voxel_max_range);
        let keep = self.outlier_keep(&voxels.centroids);
        // Renumber the surviving centroids densely, keeping their order.
        let mut renumbered = Vec::with_capacity(keep.len());
        let mut kept = Vec::new();
        for (centroid, keep) in voxels.centroids.iter().zip(&keep) {
            renumbered.push(keep.then_some(kept.len()));
            if *keep {
                kept.push(*centroid);
            }
        }
        let mut kept_as = vec![None; points.len()];
        for (&input, &voxel) in alive.iter().zip(&voxels.voxel_of) {
            kept_as[input] = renumbered[voxel];
        }
        Filtered {
            points: kept,
            kept_as,
        }
    }

    fn outlier_keep(&self, points: &[Point]) -> Vec<bool> {
        let positions: Vec<[f64; 3]> = points
            .iter()
            .map(|p| [p.x as f64, p.y as f64, p.z as f64])
            .collect();
        let search = Search::for_len(positions.len());
        match self.outlier {
            Outlier::None => vec![true; points.len()],
            Outlier::Statistical { k, std_ratio } => {
                outlier::statistical(&positions, k, std_ratio, search)
            }
            Outlier::Radius {
                radius,
                min_neighbours,
            } => outlier::radius(&positions, radius, min_neighbours, search),
        }
    }
}
