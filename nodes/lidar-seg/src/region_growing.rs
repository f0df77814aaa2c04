//! Region growing (PCL's `RegionGrowing`, smooth mode): seeds in order of increasing
//! curvature; a region takes in a neighbour whose normal is within `smoothness_deg` of
//! the point being expanded, and expands from it further only if its curvature is below
//! `curvature_threshold` (edges join a region but do not carry it across).

use crate::euclidean::{Clusters, label_components};
use crate::normals::{Surface, estimate};

#[derive(Clone, Debug, PartialEq)]
pub struct RegionParams {
    /// Neighbours per point, for the normals and for growing (itself included).
    pub k: usize,
    pub smoothness_deg: f32,
    pub curvature_threshold: f32,
    pub min_size: usize,
    pub max_size: usize,
}

/// Regions of finite points; labels like [`Clusters`] (ids in order of each region's
/// lowest point index, −1 for regions outside `min_size..=max_size`).
pub fn region_growing(xyz: &[[f32; 3]], params: &RegionParams) -> Clusters {
    let surface = estimate(xyz, params.k);
    grow(&surface, params)
}

/// The growing step on precomputed normals (split out so tests can feed exact normals).
pub fn grow(surface: &Surface, params: &RegionParams) -> Clusters {
    let n = surface.normals.len();
    let cos_smooth = (params.smoothness_deg as f64).to_radians().cos() as f32;
    let mut order: Vec<usize> = (0..n).collect();
    // Stable: equal curvatures keep index order, so the result depends only on the input.
    order.sort_by(|&a, &b| surface.curvature[a].total_cmp(&surface.curvature[b]));
    let mut assigned = vec![false; n];
    let mut components = Vec::new();
    for seed in order {
        if assigned[seed] {
            continue;
        }
        assigned[seed] = true;
        let mut region = vec![seed];
        let mut frontier = std::collections::VecDeque::from([seed]);
        while let Some(current) = frontier.pop_front() {
            let normal = surface.normals[current];
            for &j in surface.neighbours_of(current) {
                let j = j as usize;
                if assigned[j] {
                    continue;
                }
                let other = surface.normals[j];
                let cos =
                    (normal[0] * other[0] + normal[1] * other[1] + normal[2] * other[2]).abs();
                if cos < cos_smooth {
                    continue;
                }
                assigned[j] = true;
                region.push(j);
                if surface.curvature[j] < params.curvature_threshold {
                    frontier.push_back(j);
                }
            }
        }
        region.sort_unstable();
        components.push(region);
    }
    components.sort_unstable_by_key(|r| r[0]);
    label_components(n, components, params.min_size, params.max_size)
}
